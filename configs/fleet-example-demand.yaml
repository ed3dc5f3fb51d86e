# Example fleet with route demand (issue 25): the calibrated example's wheelsets, prices and policy, and
# each speed level's routes needing a fixed number of trainsets. The plan assigns the trainsets to the
# levels at the least expected cost and names the roster swaps.
vehicle: crh3
speed_levels_kmh:                 # each level's routes need this many trainsets (they add up to the fleet's 6)
  300: {trainsets: 4}
  250: {trainsets: 2}
speed_variation_kmh: 1.0
wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}
wear:
  radius_loss_mm_per_10k_km: 0.05
  km_per_day: 2500
  start_date: 2026-12-01
  law: paper
turning:
  interval_km: 200000
  cut_mm: 3.0
  bogie_difference_mm: 2.0
  car_difference_mm: 4.0
structure:
  id_pattern: '(?P<trainset>CR3-[0-9]{3})-(?P<car>[0-9]{2})-(?P<axle>[0-9])'
  axles_per_bogie: 2
risk: {high_efolds_per_mm: 2.0, medium_efolds_per_mm: 0.0, reference_polygon_um: 1.0, high_probability: 0.2}
planning: {horizon_km: 100000, reprofile_margin_mm: 0.2}
policy: optimal                   # rule (default) | optimal | routine
costs:                            # the prices of docs/decisions.md (issue 25), stated as a depot would
  lathe_visit_eur: 3000           # one trainset at the lathe off its schedule
  wheelset_turning_eur: 250       # each wheelset turned
  diameter_eur_per_mm: 90         # a wheel pair of about EUR 8,000 over 90 mm of usable diameter
  replacement_eur: 2000           # fitting a new wheelset
  polygon_eur_per_km: 0.02        # each wheelset-km with a polygon above polygon_exposure_um
  polygon_exposure_um: 10
  polygon_hard_limit_um: 30
  level_change_eur: 500           # a roster change (planning, crew diagrams) per trainset moved
fixed_frequency_from: ../data/example-measurements.csv
wheelsets_csv: ../data/fleet-example-wheelsets.csv
