# wheelmaint vehicle parameter set. Units are in the key names; every entry names its source
# (Table 1 / Section N of Dong & Cao 2024, calibrated, assumed, literature) and what it is.
# Calibrated entries are rewritten by `wheelmaint calibrate`; edit the others freely.
name: crh3-modal
description: 'CRH3 EMU under the modal reading of the lateral mass (docs/decisions.md): 1/8 car body, 1/4 bogie frame, 1/2 wheelset on a fastener-supported rail (Figure 1)'
reference: Dong & Cao, Lubricants 2024, 12, 313, doi:10.3390/lubricants12090313
calibration:
  produced_by: wheelmaint calibrate --fixed-frequency-hz 586.2 --lower-beta 0.6 --upper-beta 2.1 --set lateral_modal_mass_kg=325
  targets:
    fixed_frequency_hz: 586.2
    lower_beta: 0.6
    upper_beta: 2.1
  achieved:
    fixed_frequency_hz: 586.2
    lower_beta: 0.6
    upper_beta: 2.1
service:
  max_operating_speed_kmh: {value: 350.0, source: literature, note: 'the CRH3C (Siemens Velaro CN) maximum operating speed in service, 350 km/h from 2008 (Beijing-Tianjin); not from the paper; a fleet speed level above it is refused'}
parameters:
  car_body_mass_kg: {value: 40384.0, source: Table 1, note: mb; a 1/8 share of the car body}
  frame_mass_kg: {value: 2056.0, source: Table 1, note: mf; a 1/4 share of the bogie frame}
  wheelset_mass_kg: {value: 1627.0, source: Table 1, note: mw; a 1/2 wheelset; mass of the vertical and longitudinal wheelset modes}
  lateral_modal_mass_kg: {value: 325.0, source: Section 4, note: 'my; the modal reading: the mass that puts ky at the centre of the paper''s sweep (4,410 MN/m of 2,250-6,570, Section 4.2.2) at f2 = 586.2 Hz; the sweep implies 166-484 kg'}
  secondary_stiffness_MN_per_m: {value: 0.8, source: Table 1, note: k2}
  secondary_damping_kNs_per_m: {value: 30.0, source: Table 1, note: c2}
  primary_stiffness_MN_per_m: {value: 2.08, source: Table 1, note: k1}
  primary_damping_kNs_per_m: {value: 20.0, source: Table 1, note: c1}
  wheel_diameter_mm: {value: 920.0, source: Table 1, note: new-wheel diameter; wear and planning set each wheel's own}
  wheel_load_kN: {value: 80.0, source: Table 1, note: static wheel load P0}
  fastener_stiffness_MN_per_m: {value: 25.0, source: Table 1, note: kR; sets the vertical response to the polygon}
  fastener_damping_kNs_per_m: {value: 15.0, source: Table 1, note: cR}
  mass_eccentricity_um: {value: 1.0, source: Table 1, note: ew; drives the f1 line}
  longitudinal_stiffness_MN_per_m: {value: 15.0, source: assumed, note: 'kx, not given; primary longitudinal positioning class value; the longitudinal mode does not feed back into lateral stability or wear'}
  longitudinal_damping_kNs_per_m: {value: 20.0, source: assumed, note: 'cx, not given; affects the longitudinal mode only'}
  lateral_stiffness_MN_per_m: {value: 4406.659, source: calibrated, note: to f2 = 586.2 Hz (lateral eigenvalue pair at the band's peak growth); the paper's ky range 2250-6570 MN/m gives 419-716 Hz with lateral_modal_mass_kg = 325; this ky is inside it}
  lateral_damping_kNs_per_m: {value: 68.57127, source: calibrated, note: 'with yaw_angle_deg, to the Hopf band edges beta = 0.6 and 2.1 at P0 = 80 kN; sets the band width through cy/sigma1'}
  yaw_angle_deg: {value: 0.2491609, source: calibrated, note: 'with lateral_damping_kNs_per_m, to the band edges; sets the band position through tan(psi)/vs (Section 4 gives 0.3 deg; vs kept at 0.2 m/s)'}
  creep_a: {value: 0.53, source: Section 2.2, note: a of eq. 2 (ref. 26)}
  creep_b_s_per_m: {value: 0.43, source: Section 2.2, note: b of eq. 2 (ref. 26)}
  creep_c: {value: 0.53, source: Section 2.2, note: c of eq. 2 (ref. 26); a = c keeps the odd extension continuous}
  creep_d_s_per_m: {value: 8.64, source: Section 2.2, note: d of eq. 2 (ref. 26)}
  lugre_stiffness_N_per_m: {value: 4050000.0, source: Section 4, note: sigma0 of eq. 4}
  lugre_damping_Ns_per_m: {value: 333000.0, source: Section 4, note: sigma1 of eq. 4; its product with the Stribeck slope is the negative damping}
  stribeck_velocity_m_per_s: {value: 0.2, source: Section 4, note: vs of eq. 4; also the reference of beta = v/(250 vs)}
  stribeck_exponent: {value: 0.9, source: Section 4, note: phi of eq. 4}
  max_static_friction: {value: 0.5, source: Section 4, note: mu_m of eq. 4}
  sliding_friction: {value: 0.25, source: Section 4, note: mu_s of eq. 4}
  initial_polygon_order: {value: 3, source: Section 2.1, note: n0 of eq. 5}
  initial_polygon_amplitude_um: {value: 10.0, source: assumed, note: 'A0 of eq. 5, not given; a typical out-of-round of a freshly turned wheel; sets the 3f1 line'}
  initial_polygon_phase_deg: {value: 0.0, source: assumed, note: 'phi0 of eq. 5, not given; only relabels the wheel angle'}
  wheel_density_kg_per_m3: {value: 7800.0, source: literature, note: 'rho of eq. 19, wheel steel; scales wear depth (absorbed by the wear calibration)'}
  wear_band_width_mm: {value: 20.0, source: assumed, note: 'bw of eq. 19, not given; width of the worn tread band; scales wear depth (absorbed by the wear calibration)'}
  wear_coefficient_mild_kg_per_J: {value: 3.0e-09, source: Section 3, note: Kw of eq. 17 below the threshold}
  wear_coefficient_severe_kg_per_J: {value: 2.0e-08, source: Section 3, note: Kw of eq. 17 above the threshold}
  wear_work_threshold_J_per_m2: {value: 4000000.0, source: Section 3, note: 'eq. 17 threshold; the paper writes J, compares J/m^2: read as work per tread area and passage'}
