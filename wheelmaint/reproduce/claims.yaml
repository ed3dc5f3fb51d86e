# The quantitative claims of Dong & Cao (2024), Lubricants 12, 313, that `wheelmaint reproduce` tests.
#
# One record per claim, in the order of the report. Fields:
#   id         stable name of the claim (claims.csv, tests/data/reproduce_claims_quick.csv)
#   figure     where the paper makes the claim
#   section    the report section whose table lists it: the ${claims_<section>} placeholder of report_template.md
#   claim      the claim, in the paper's terms
#   paper      the paper's value, in words
#   compute    the function of wheelmaint/reproduce/findings.py that computes wheelmaint's value
#   args       keyword arguments of that function (the paper's numbers it needs, tolerances)
#   criterion  when the claim agrees, on the quantity the function returns:
#                {quantity: x, at_most | at_least | below | above: LIMIT}
#                {quantity: x, within: TOLERANCE, of: TARGET}        |x - TARGET| <= TOLERANCE
#                {holds: "condition in words"}                        the function returns a truth value
#              LIMIT and TOLERANCE are numbers or names of wheelmaint/reproduce/plan.py THRESHOLDS
#   wear_law   true: the value depends on the wear law, the claim is evaluated under each law
#   note       how the verdict is reached and, where it differs, why: a text, or texts by key (the function
#              picks one; "default" when it names none). ${name} placeholders: the function's facts, the args,
#              the thresholds, ${law}
#   cause      why the claim differs where it does: model (the model's physics says otherwise), paper (the
#              paper's numbers contradict each other), frequency (the paper's speeds imply another f2)

# --- Figure 3: linear stability -----------------------------------------------------------------

- id: fig3a-band-lower-edge
  figure: Fig. 3a, 4a
  section: figure3
  claim: Hopf band lower edge beta1 at P0 = 80 kN
  paper: "0.6"
  by_construction: true
  compute: band_edge
  args: {edge: lower}
  criterion: {quantity: beta1, within: BAND_EDGE_TOLERANCE, of: 0.6}
  note: &calibration_target
    calibrated: >-
      calibration target of this parameter set (${targets}; ky sets f2, cy and psi the band edges): it agrees by
      construction and tests nothing
    uncalibrated: the parameter set names no calibration targets

- id: fig3a-band-upper-edge
  figure: Fig. 3a, 4a
  section: figure3
  claim: Hopf band upper edge beta2 at P0 = 80 kN
  paper: "2.1"
  by_construction: true
  compute: band_edge
  args: {edge: upper}
  criterion: {quantity: beta2, within: BAND_EDGE_TOLERANCE, of: 2.1}
  note: *calibration_target

- id: fig3a-beta1-falls-with-p0
  figure: Fig. 3a
  section: figure3
  claim: As P0 increases, beta1 decreases slightly
  paper: beta1 decreases
  compute: edge_against_load
  args: {edge: lower}
  criterion: {quantity: change of beta1, below: 0}
  note: "the change is ${fraction} of the band width: invisible on a plot"

- id: fig3a-beta2-rises-with-p0
  figure: Fig. 3a
  section: figure3
  claim: As P0 increases, beta2 increases (the unstable region expands)
  paper: beta2 increases
  compute: edge_against_load
  args: {edge: upper, relative: true}
  criterion: {quantity: rise of beta2 / band width, at_least: VISIBLE_CHANGE_FRACTION}
  note: >-
    the band widens by ${widening} over the whole P0 range. P0 enters the lateral cubic only through
    g_s = -sigma0 |vry| / (mu_y P0), a term that hardly moves the Hopf condition

- id: fig3b-band-constant-xi-via-cy
  figure: Fig. 3b
  section: figure3
  claim: beta3 and beta4 are constant as the damping ratio xi increases (xi varied through cy)
  paper: constant
  compute: band_against_damping_via_cy
  criterion: {quantity: largest move of an edge, at_most: BAND_EDGE_TOLERANCE}
  note: >-
    cy is the positive damping that the bristle's negative damping sigma1 g_w(v) must beat, so the band narrows
    strongly as cy rises (Routh-Hurwitz a1 a2 - a3 ~ (ky/my)(cy - sigma1 g_w)/my, my the lateral modal mass). The paper does not say how it
    varied xi; see the next row

- id: fig3b-band-constant-xi-via-ky
  figure: Fig. 3b
  section: figure3
  claim: beta3 and beta4 are constant as xi increases (xi varied through ky at fixed cy)
  paper: constant
  compute: band_against_damping_via_ky
  criterion: {quantity: largest move of an edge, at_most: BAND_EDGE_TOLERANCE}
  note: >-
    varying xi through ky keeps the band but moves f2 (${f2_range} Hz over this range); the paper's constancy fits
    this reading only

- id: fig4b-f2-eigenvalue
  figure: Fig. 4b
  section: figure3
  claim: "f2 = 586.2 Hz (linear: the unstable eigenvalue pair)"
  paper: 586.2 Hz
  by_construction: true
  compute: eigenvalue_f2
  criterion: {quantity: "f2 [Hz]", within: 0.5, of: 586.2}
  note: *calibration_target

- id: fig4b-f2-eigenvalue-speed-independent
  figure: Fig. 4b
  section: figure3
  claim: f2 is independent of the running speed (eigenvalues across the band)
  paper: independent
  compute: eigenvalue_f2_spread
  criterion: {quantity: relative spread of f2, at_most: FREQUENCY_SPREAD_LIMIT}
  note: "f2 is essentially sqrt(ky/my)/2pi = ${estimate} Hz (my the lateral modal mass). Data: f2_across_band_eigenvalue.csv"

- id: fig3c-phase-portraits
  figure: Fig. 3c
  section: figure3
  claim: Stable spiral below beta1, limit cycle between beta1 and beta2, stable focus again above beta2
  paper: spiral in / limit cycle / spiral in
  compute: phase_portraits
  args: {sustained_ratio: 0.5}
  criterion:
    holds: end over kick amplitude >= ${sustained_ratio} inside the band, < ${sustained_ratio} outside
  note: a ratio >= ${sustained_ratio} counts as a sustained vibration, < ${sustained_ratio} as a spiral into the focus

# --- Figure 4a, 4b: time domain -----------------------------------------------------------------

- id: fig4a-self-excited-range
  figure: Fig. 4a
  section: figure4
  claim: No self-excited vibration for beta < 0.6 or beta > 2.1; self-excited vibration in between
  paper: 0.6 < beta < 2.1
  compute: self_excited_range
  args: {margin: 0.005}
  criterion: {holds: "self-excited at every beta of the sweep inside the paper's band, at none outside (${margin} from its edges)"}
  note: >-
    time-domain verdict: lateral velocity amplitude above ${velocity_fraction} of the creepage velocity after settling

- id: fig4a-amplitude-peak
  figure: Fig. 4a
  section: figure4
  claim: The limit-cycle amplitude is greatest at beta = 1.4
  paper: beta = 1.4
  compute: amplitude_peak
  args: {beta: 1.4}
  criterion: {quantity: shortfall of the amplitude at beta 1.4 below the largest, at_most: AMPLITUDE_SPREAD_LIMIT}
  note: >-
    the amplitude has a flat top (within AMPLITUDE_SPREAD_LIMIT = ${AMPLITUDE_SPREAD_LIMIT} of the largest over beta
    ${top}): "greatest at beta = 1.4" holds if 1.4 is on it. The calibration fixes where the amplitude vanishes (the
    band edges), not where it peaks; the linear growth rate peaks at beta ${growth_peak}

- id: fig4b-f2-limit-cycle
  figure: Fig. 4b
  section: figure4
  claim: f2 = 586.2 Hz (simulated nonlinear limit cycle)
  paper: 586.2 Hz
  compute: limit_cycle_f2
  criterion: {quantity: "mean f2 [Hz]", within: 1.0, of: 586.2}
  note: >-
    ky is calibrated to the eigenvalue f2; that the nonlinear limit cycle keeps it is a check of the simulation, not
    of the paper

- id: fig4b-f2-limit-cycle-speed-independent
  figure: Fig. 4b
  section: figure4
  claim: f2 is independent of the running speed (simulated limit cycles)
  paper: independent
  compute: limit_cycle_f2_spread
  criterion: {quantity: relative spread of f2, at_most: FREQUENCY_SPREAD_LIMIT}

- id: fig4a-supercritical-beta1
  figure: Fig. 4a
  section: figure4
  claim: Supercritical Hopf bifurcation at beta1 = 0.6
  paper: supercritical
  compute: lower_edge_kind
  args: {tolerance_kmh: 1.0}
  criterion: {holds: "amplitude^2 rises linearly into the band from a zero within ${tolerance_kmh} km/h of the edge"}
  note: "fit over ${offsets} km/h inside the edge; ${settling}. Data: hopf_edges_amplitude.csv"

- id: fig4a-subcritical-beta2
  figure: Fig. 4a
  section: figure4
  claim: Subcritical Hopf bifurcation at beta2 = 2.1
  paper: subcritical
  compute: upper_edge_kind
  args: {tolerance_kmh: 1.0}
  criterion:
    holds: >-
      a start above beta2 keeps at least half its amplitude, or amplitude^2 below the edge vanishes more than
      ${tolerance_kmh} km/h from it
  note:
    supercritical: >-
      a subcritical edge would keep a large limit cycle alive above beta2 (bistability) and jump to a finite
      amplitude at it; the model shows neither, its upper edge is supercritical too. Data: hopf_upper_edge_kicks.csv,
      hopf_edges_amplitude.csv
    subcritical: "Data: hopf_upper_edge_kicks.csv, hopf_edges_amplitude.csv"

- id: fig4b-three-components
  figure: Fig. 4b
  section: figure4
  claim: "The response holds three components: f1 (mass eccentricity), 3 f1 (3rd-order initial polygon) and f2"
  paper: f1, 3f1, f2
  compute: frequency_components
  criterion: {quantity: weakest line / spectrum floor, at_least: LINE_TO_FLOOR_THRESHOLD}
  note: >-
    floor: the median spectrum ${ring} Hz either side of the line; f2 is ${over_f1} x the f1 line and ${over_3f1} x
    the 3 f1 line

# --- Figure 4c: wear against speed --------------------------------------------------------------

- id: fig4c-harmonic-wear-in-band
  figure: Fig. 4c
  section: figure4c
  claim: Uniform wear at beta = 2.2 (no vibration); obvious harmonic wear at beta = 1.2 and 1.4
  paper: uniform / harmonic
  compute: harmonic_wear_in_band
  wear_law: true
  criterion: {quantity: smaller in-band modulation depth / depth outside the band, at_least: 10}
  note: >-
    outside the band: beta ${stable}. In the model n = ${ns} in the band, not near integers: the harmonic wear is a
    superposition that ${accumulation}

# --- Figure 5: lateral damping cy ---------------------------------------------------------------

- id: fig5a-supercritical-in-cy
  figure: Fig. 5a
  section: figure5
  claim: At cy = 1.0 kN s/m the system loses stability through a supercritical Hopf bifurcation
  paper: supercritical, unstable
  compute: hopf_in_lateral_damping
  args: {tolerance_percent: 1.0}
  criterion:
    holds: >-
      self-excited at cy = 1 kN s/m, and amplitude^2 vanishes linearly within ${tolerance_percent} % of the Hopf
      point in cy
  note: the paper's Fig. 5a is read as the bifurcation in cy at beta = ${beta}

- id: fig5b-f2-constant-in-cy
  figure: Fig. 5b
  section: figure5
  claim: The fixed frequency stays constant as cy rises (1-20 kN s/m)
  paper: constant
  compute: f2_spread
  args: {key: cy, paper_range: true}
  criterion: {quantity: relative spread of f2, at_most: FREQUENCY_SPREAD_LIMIT}

- id: fig5b-amplitude-rises-with-cy
  figure: Fig. 5b
  section: figure5
  claim: The vibration amplitude increases as cy rises (1-20 kN s/m)
  paper: increases
  compute: amplitude_against_lateral_damping
  criterion: {quantity: relative change of the amplitude, above: 0}
  note: >-
    cy is the positive damping opposing the bristle's negative damping: more cy, a smaller limit cycle, vanishing at
    the Hopf point cy = ${critical_cy} kN s/m

- id: fig5c-order-constant-in-cy
  figure: Fig. 5c
  section: figure5
  claim: The polygon order does not change with cy (1-20 kN s/m)
  paper: unchanged
  compute: polygon_order_constant
  args: {key: cy}
  wear_law: true
  criterion: {holds: the order of the largest wear per revolution is the same at every cy of the paper's range}
  note: >-
    the order follows n = f2/f1, and f2 does not move with cy; at the calibrated cy = ${calibrated}: order
    ${calibrated_order}, depth ${calibrated_depth}

- id: fig5c-polygon-rises-with-cy
  figure: Fig. 5c
  section: figure5
  claim: The polygon amplitude increases with cy (1-20 kN s/m)
  paper: increases
  compute: polygon_depth_trend
  args: {key: cy, rises: true}
  wear_law: true
  criterion: {holds: "its depth per revolution is larger at 20 than at 1 kN s/m"}
  note: >-
    depth: one revolution's wear at that order over one revolution's mean wear (the amplitude after N revolutions at
    a non-integer n = ${n} is a beat that depends on N; both in the CSV). It follows the limit-cycle amplitude, which
    falls with cy; at the calibrated cy = ${calibrated}: order ${calibrated_order}, depth ${calibrated_depth}

# --- Figure 6: lateral stiffness ky -------------------------------------------------------------

- id: fig6a-two-hopf-points-in-ky
  figure: Fig. 6a
  section: figure6
  claim: As ky varies the system first loses stability (supercritical Hopf) and then regains it (subcritical Hopf)
  paper: two Hopf points in ky
  compute: hopf_points_in_lateral_stiffness
  criterion: {quantity: sign changes of the growth rate, at_least: 2}
  note: >-
    ky barely enters the Hopf condition: for ky >> cy |g_s| the Routh-Hurwitz margin is (ky/my)(cy - sigma1 g_w)/my,
    whose sign does not depend on ky

- id: fig6b-f2-rises-with-ky
  figure: Fig. 6b
  section: figure6
  claim: The fixed frequency rises with ky
  paper: rises
  compute: f2_rises_with_lateral_stiffness
  criterion: {holds: f2 rises at every step of the paper's ky range}
  note: f2 ~ sqrt(ky/my)/2pi, my the lateral modal mass

- id: fig6b-f2-586-with-paper-ky
  figure: Fig. 6b, Table 1
  section: figure6
  claim: f2 = 586.2 Hz with ky in 2250-6570 MN/m and mw = 1627 kg
  paper: 586.2 Hz
  compute: f2_at_paper_lateral_stiffness
  args: {f2_hz: 586.2, tolerance_hz: 1.0}
  criterion: {holds: "some ky of the paper's range gives f2 within ${tolerance_hz} Hz of ${f2_hz} Hz"}
  note: >-
    with the lateral modal mass of this parameter set (my = ${my} kg) ${f2_hz} Hz needs ky = my (2 pi f2)^2 =
    ${ky_needed} MN/m, which wheelmaint calibrates; the paper's numbers agree only if my is a modal mass of 166-484 kg
    (the crh3-modal reading, docs/decisions.md), not Table 1's wheelset mass
  cause: paper

- id: fig6b-amplitude-falls-with-ky
  figure: Fig. 6b
  section: figure6
  claim: The amplitude shows an overall downward trend as ky rises
  paper: falls
  compute: amplitude_falls_with_lateral_stiffness
  criterion: {quantity: relative change of the amplitude over the range, below: -0.05}
  note: >-
    a fall counts when it exceeds the "almost no effect" spread, AMPLITUDE_SPREAD_LIMIT = ${AMPLITUDE_SPREAD_LIMIT}

- id: fig6c-order-rises-with-ky
  figure: Fig. 6c
  section: figure6
  claim: The polygon order increases with ky (2250-6570 MN/m)
  paper: increases
  compute: polygon_order_rises
  args: {key: ky}
  wear_law: true
  criterion: {holds: the order of the largest wear per revolution never falls and ends higher}
  note: >-
    n = f2/f1 = ${ns} rises with sqrt(ky); the order written is one of the family k n (k = 1, 2, 3); at the
    calibrated ky = ${calibrated} MN/m: order ${calibrated_order}, depth ${calibrated_depth}

- id: fig6c-polygon-falls-with-ky
  figure: Fig. 6c
  section: figure6
  claim: The polygon amplitude decreases as ky rises (2250-6570 MN/m)
  paper: decreases
  compute: polygon_depth_trend
  args: {key: ky, rises: false}
  wear_law: true
  criterion: {holds: its depth per revolution is smaller at 6570 than at 2250 MN/m}
  note: >-
    depth: one revolution's wear at that order over one revolution's mean wear; at the calibrated ky =
    ${calibrated} MN/m: order ${calibrated_order}, depth ${calibrated_depth}

# --- Figure 7: primary suspension ---------------------------------------------------------------

- id: fig7-k1-limit-cycle-unchanged
  figure: Fig. 7
  section: figure7
  claim: primary stiffness k1 (7 - 7000 kN/m) has almost no effect on the fixed frequency and its amplitude
  paper: almost none
  compute: limit_cycle_unchanged
  args: {key: k1}
  criterion: &limit_cycle_unchanged
    holds: f2 spread <= ${FREQUENCY_SPREAD_LIMIT} and amplitude spread <= ${AMPLITUDE_SPREAD_LIMIT}

- id: fig7-k1-polygon-unchanged
  figure: Fig. 7
  section: figure7
  claim: primary stiffness k1 has little effect on the polygon order and amplitude
  paper: little
  compute: polygon_unchanged
  args: {key: k1}
  wear_law: true
  criterion: &polygon_unchanged
    holds: one order of the largest wear per revolution, and its depth spread <= ${POLYGON_SPREAD_LIMIT}

- id: fig7-c1-limit-cycle-unchanged
  figure: Fig. 7
  section: figure7
  claim: primary damping c1 (5 - 50 kN s/m) has almost no effect on the fixed frequency and its amplitude
  paper: almost none
  compute: limit_cycle_unchanged
  args: {key: c1}
  criterion: *limit_cycle_unchanged

- id: fig7-c1-polygon-unchanged
  figure: Fig. 7
  section: figure7
  claim: primary damping c1 has little effect on the polygon order and amplitude
  paper: little
  compute: polygon_unchanged
  args: {key: c1}
  wear_law: true
  criterion: *polygon_unchanged

# --- Figure 8: rail fastener --------------------------------------------------------------------

- id: fig8-kr-f2-unchanged
  figure: Fig. 8
  section: figure8
  claim: The fastener stiffness kR (0.2 - 200 MN/m) has no effect on the fixed frequency
  paper: none
  compute: f2_spread
  args: {key: kr}
  criterion: {quantity: relative spread of f2, at_most: FREQUENCY_SPREAD_LIMIT}

- id: fig8-kr-3f1-rises
  figure: Fig. 8
  section: figure8
  claim: The response to the initial polygon (3 f1 line) increases with kR
  paper: increases
  compute: polygon_line_rises_with_fastener_stiffness
  criterion: {holds: the 3 f1 line rises at every step of kR}

- id: fig8-kr-3f1-exceeds-f2
  figure: Fig. 8
  section: figure8
  claim: At high kR the 3 f1 response even exceeds the fixed-frequency amplitude
  paper: 3f1 > f2
  compute: polygon_line_against_f2_line
  criterion: {holds: the 3 f1 line exceeds the f2 line at the stiffest fastener}
  note:
    below: >-
      the polygon drives the contact force through kR and so the lateral creep force through mu Fz: a forced lateral
      response, ${factor} x below the self-excited limit cycle at f2 even at the stiffest fastener
    default: the polygon drives the contact force through kR and so the lateral creep force through mu Fz

- id: fig8-kr-initial-polygon-wear-rises
  figure: Fig. 8
  section: figure8
  claim: The wear evolution of the initial polygon becomes more visible as kR rises
  paper: increases
  compute: initial_polygon_wear_rises
  wear_law: true
  criterion: {holds: "the initial polygon's order grows over the wear run, and more at every step of kR"}
  note: >-
    signed change of the amplitude of order ${n0} (the initial polygon) over the wear run (negative: the wear
    removes it); ${sign}

- id: fig8-cr-limit-cycle-unchanged
  figure: Fig. 8
  section: figure8
  claim: fastener damping cR (5 - 40 kN s/m) has almost no effect on the fixed frequency and its amplitude
  paper: almost none
  compute: limit_cycle_unchanged
  args: {key: cr}
  criterion: *limit_cycle_unchanged

- id: fig8-cr-polygon-unchanged
  figure: Fig. 8
  section: figure8
  claim: fastener damping cR has little effect on the polygon order and amplitude
  paper: little
  compute: polygon_unchanged
  args: {key: cr}
  wear_law: true
  criterion: *polygon_unchanged

# --- Section 5: the paper's arithmetic ----------------------------------------------------------

- id: section5-one-fixed-frequency
  figure: Section 5, Fig. 9
  section: section5
  claim: >-
    Section 5's numbers follow from the fixed frequency it states: the risky diameters 915.1 mm (n = 20) and
    869.4 mm (n = 19) at 300 km/h, and the integer-division speeds 197.6, 252.3, 308.7 km/h (and the speeds between
    them, 194.0, 247.0, 299.9 km/h, non-integer) at f2 = 586.2 Hz, D = 920 mm
  paper: 586.2 Hz
  compute: section5_frequencies
  args: {f2_hz: 586.2, tolerance_hz: 1.0}
  criterion: {holds: "every frequency Section 5's numbers imply lies within ${tolerance_hz} Hz of ${f2_hz} Hz"}
  note: >-
    one inconsistency, not eight: the speeds imply about ${by_speed} Hz, the diameters ${by_diameter} Hz, the text
    states ${f2_hz} Hz. What happens at each of these speeds under the model's f2 (${f2} Hz) is in the table of
    Figure 9; the integer-division rule itself is tested at the model's own integer speeds and at the paper's own
    non-integer n (its speed ratios) below
  cause: paper

# --- Figure 9: wear at constant speed -----------------------------------------------------------

- id: fig9-speed-105.8
  figure: Fig. 9
  section: figure9
  claim: At 105.8 km/h there is no self-excited vibration and the wear is uniform
  paper: no vibration
  compute: paper_speed
  args: {speed_kmh: 105.8}
  wear_law: true
  criterion: &no_vibration {holds: the model does not vibrate there and no order grows}
  note: &vibrates
    default: ""
    vibrates: the model vibrates at beta = ${beta}
    vibrates_in_paper_band: >-
      beta = ${beta} lies inside the paper's own band 0.6 < beta < 2.1, so the paper contradicts itself here; the
      model vibrates
  cause: model

- id: fig9-speed-370.4
  figure: Fig. 9
  section: figure9
  claim: At 370.4 km/h there is no self-excited vibration and the wear is uniform
  paper: no vibration
  compute: paper_speed
  args: {speed_kmh: 370.4}
  wear_law: true
  criterion: *no_vibration
  note: *vibrates
  cause: paper

- id: fig9-integer-n-accumulates
  figure: Fig. 9
  section: figure9
  claim: At integer n = f2/f1 wear accumulates into a polygon of order n (model's own speeds)
  paper: accumulates
  compute: integer_orders_grow
  wear_law: true
  criterion: {holds: order n grows (seeded) on one side of every integer n at least}
  note: >-
    grown: the order's seeded (+-a) growth, measured as the wear atlas measures it, exceeds
    ${SEEDED_GROWTH_THRESHOLD} e-folds per mm of radial wear. It changes sign at the integer itself, so it is
    measured either side of it at the paper's resolution (its speeds are stated to 0.1 km/h: n within
    N x ${PAPER_SPEED_ROUNDING_KMH} / v of N)

- id: fig9-non-integer-neighbours-quiet
  figure: Fig. 9
  section: figure9
  claim: >-
    At non-integer n the orders next to n do not accumulate (the paper's non-integer n: 18.53, 22.47, 28.52 beside
    its 299.9, 247.0, 194.0 km/h, run at the model's f2)
  paper: no accumulation
  compute: neighbours_of_half_integer_quiet
  wear_law: true
  criterion: {holds: neither order next to n grows (seeded) at any of the paper's non-integer n}
  note: >-
    grown: seeded growth above ${SEEDED_GROWTH_THRESHOLD} e-folds per mm; the paper's n at its non-integer speeds is
    the n of its neighbouring integer speed times their speed ratio (n scales as 1 / v)

- id: fig9-non-integer-no-polygon
  figure: Fig. 9
  section: figure9
  claim: >-
    At non-integer n the wheel shows only a superposition of harmonics, no polygon (the orders the wear can excite:
    next to n, nearest 2n and 3n; the paper's non-integer n 18.53, 22.47, 28.52, run at the model's f2)
  paper: no polygon
  compute: half_integer_no_polygon
  wear_law: true
  criterion: {holds: no order next to n or nearest 2n or 3n grows (seeded) at any of the paper's non-integer n}
  note:
    default: >-
      the wear carries f2 and its harmonics, so order 2n is tested at the paper's own detuning 2n - m (not where
      2n is an integer): ${orders_2n}
    grown_2n: >-
      the wear carries f2 and its harmonics, so order 2n is tested at the paper's own detuning 2n - m: ${orders_2n}.
      Under the '${law}' law the order nearest 2n = ${grown_2n} grows at speeds the paper calls safe

- id: fig9-order-is-n
  figure: Fig. 9
  section: figure9
  claim: The polygon order is the ratio of the fixed frequency to the rotation frequency
  paper: order n
  compute: leading_order_is_n
  wear_law: true
  criterion: {holds: the leading order is n at every integer n}
  note: >-
    orders n, 2n (and n +- 3, side bands of the initial 3rd-order polygon) can grow together at integer n; which
    leads depends on the wear law ('${law}' here), on n and on the revolutions run. Order 2n: ${orders_2n}

# --- Figure 10: two-stage speed change ----------------------------------------------------------

- id: fig10a-paper-order-forms
  figure: Fig. 10a
  section: figure10
  claim: An 18th-order polygon forms in stage 1 at 308.7 km/h (paper's speeds)
  paper: order 18 forms
  compute: first_stage_polygon
  args: {path: paper}
  wear_law: true
  criterion: &forms {holds: order 18 grows (seeded) at the stage 1 speed}
  note: &not_formed
    default: ""
    not_formed: order ${order} does not grow (seeded) at n = ${n} in the model at this speed
  cause: frequency

- id: fig10b-paper-order-fades
  figure: Fig. 10b
  section: figure10
  claim: At the non-integer second speed (247 km/h) the 18th order fades (paper's speeds)
  paper: fades
  compute: first_stage_polygon_fades
  args: {path: paper}
  wear_law: true
  criterion: &fades {holds: order 18 formed in stage 1 and is smaller at the end of stage 2}
  note: &fades_note
    default: >-
      off resonance the contact wears a polygon away only slowly: x ${ratio} over ${wear_um} um of radial wear,
      ${per_mm} e-folds per mm
    not_formed: there was no ${order}th-order polygon to fade
  cause: frequency

- id: fig10b-paper-no-new-order
  figure: Fig. 10b
  section: figure10
  claim: At the non-integer second speed no new obvious order develops (paper's speeds)
  paper: none
  compute: no_new_order_off_integer
  args: {path: paper}
  wear_law: true
  criterion: &no_new_order {holds: no order other than 18 next to n or nearest 2n or 3n grows (seeded) at the stage 2 speed}
  note: &near_integer_2n
    default: ""
    near_integer_2n: "2n = ${two_n} is near an integer: ${order_2n}"
  cause: frequency

- id: fig10c-paper-order-22-grows
  figure: Fig. 10c
  section: figure10
  claim: At the integer second speed (252.3 km/h) the 18th order evolves into a 22nd (paper's speeds)
  paper: order 22 grows
  compute: target_order_grows
  args: {path: paper}
  wear_law: true
  criterion: &target_grows {holds: order 22 grows (seeded) at the stage 2 speed}
  note: &target_note
    default: ""
    below_first: the ${target}nd grows but stays below the ${order}th after ${revolutions} revolutions
    not_grown: order ${target} does not grow (seeded) at n = ${n} in the model at this speed
  cause: frequency

- id: fig10a-model-order-forms
  figure: Fig. 10a
  section: figure10
  claim: An 18th-order polygon forms in stage 1 at n = 18 (model's speeds)
  paper: order 18 forms
  compute: first_stage_polygon
  args: {path: model}
  wear_law: true
  criterion: *forms
  note: *not_formed

- id: fig10b-model-order-fades
  figure: Fig. 10b
  section: figure10
  claim: At the non-integer second speed (n = 22.47, the paper's 247.0 km/h beside 252.3) the 18th order fades (model's speeds)
  paper: fades
  compute: first_stage_polygon_fades
  args: {path: model}
  wear_law: true
  criterion: *fades
  note: *fades_note

- id: fig10b-model-no-new-order
  figure: Fig. 10b
  section: figure10
  claim: At the non-integer second speed (n = 22.47) no new obvious order develops (model's speeds)
  paper: none
  compute: no_new_order_off_integer
  args: {path: model}
  wear_law: true
  criterion: *no_new_order
  note: *near_integer_2n

- id: fig10c-model-order-22-grows
  figure: Fig. 10c
  section: figure10
  claim: At the integer second speed (n = 22) the 18th order evolves into a 22nd (model's speeds)
  paper: order 22 grows
  compute: target_order_grows
  args: {path: model}
  wear_law: true
  criterion: *target_grows
  note: *target_note
