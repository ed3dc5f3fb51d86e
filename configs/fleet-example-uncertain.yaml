# Example fleet for `wheelmaint plan` with an uncertain vehicle parameter (issue 26, item 4; written by hand):
# the example fleet (wheelsets in the CSV) with the lateral damping cy known to a standard deviation of 10 %.
vehicle: crh3                     # shipped preset, or a vehicle YAML path relative to this file
speed_levels_kmh: [300, 250]      # the levels the operator may choose from
speed_variation_kmh: 1.0          # constant-speed control holds the set speed to about +-1 km/h on plain line
wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}
wear:
  radius_loss_mm_per_10k_km: 0.05 # natural tread wear (Chinese high-speed lines: 0.03-0.06)
  km_per_day: 2500
  start_date: 2026-12-01
  law: paper                      # eq. 19 of the paper (the default); 'energy' for a sensitivity study
turning:
  interval_km: 200000             # routine turning every 200,000 km (EMUs of this class: 150,000-250,000)
  cut_mm: 3.0                     # a routine turning removes at least 3 mm of diameter
  bogie_difference_mm: 2.0        # largest diameter difference within a bogie after a turning
  car_difference_mm: 4.0          # ... and within a car
structure:
  id_pattern: '(?P<trainset>CR3-[0-9]{3})-(?P<car>[0-9]{2})-(?P<axle>[0-9])'   # trainset-car-axle
  axles_per_bogie: 2              # axles 1-2 are bogie 1, axles 3-4 bogie 2
risk: {high_efolds_per_mm: 2.0, medium_efolds_per_mm: 0.0, reference_polygon_um: 1.0, high_probability: 0.2}
planning: {horizon_km: 100000, reprofile_margin_mm: 0.2}
vehicle_uncertainty:              # each at most 30 % (one sd), at most two; 2k + 1 parameter sets for k of them
  lateral_damping_kNs_per_m: {sd_percent: 10}   # cy: sets the Hopf band's width (calibrated to the band edges)
wheelsets_csv: ../data/fleet-example-wheelsets.csv   # columns: id, diameter_mm, speed_kmh, km_since_reprofile
