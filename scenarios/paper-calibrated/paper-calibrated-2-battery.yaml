# Paper case, occupancy pattern 2, battery: FITTED to the paper's Table I by
# scripts/calibrate_paper.py (the paper does not publish these inputs); see README.md here.
name: paper-calibrated-2-battery
description: 'Paper case fitted to Table I: occupancy pattern 2, loads + battery (inputs fitted by scripts/calibrate_paper.py,
  not published)'
time:
  start: 2026-07-15 00:00
  timezone: America/Los_Angeles
  step: 15min
  duration: 24h
building:
  cp_air_j_per_kg_k: 1005
  cop: 3.5
  return_ratio: 0.0
  hvac_power_max_kw: 8.0
  initial_temp_c: 23.5
  nodes:
    wall_1:
      capacitance_j_per_k: 4386920.0
    wall_2:
      capacitance_j_per_k: 6317170.0
      solar_aperture_m2: 0.234116
    wall_3:
      capacitance_j_per_k: 4386920.0
    wall_4:
      capacitance_j_per_k: 6317170.0
    floor:
      capacitance_j_per_k: 6317170.0
    ceiling:
      capacitance_j_per_k: 6317170.0
    room:
      capacitance_j_per_k: 2168680.0
      solar_aperture_m2: 0.99174
      internal_gain_fraction: 1.0
  resistances_k_per_w:
  - - wall_1
    - outdoor
    - 0.0115907
  - - wall_1
    - room
    - 0.00882388
  - - wall_2
    - outdoor
    - 0.0160982
  - - wall_2
    - room
    - 0.012335
  - - wall_3
    - outdoor
    - 0.0231814
  - - wall_3
    - room
    - 0.0177624
  - - wall_4
    - outdoor
    - 0.00804909
  - - wall_4
    - room
    - 0.0061277
  - - floor
    - outdoor
    - 0.0643927
  - - floor
    - room
    - 0.012335
  - - ceiling
    - outdoor
    - 0.0643927
  - - ceiling
    - room
    - 0.012335
  zones:
    room:
      supply_air_temp_c: 13.0
      flow_min_kg_s: 0.0
      flow_max_kg_s: 1.0
      fan_rated_power_w: 600
      fan_rated_flow_kg_s: 1.0
occupancy:
  occupied:
  - - 06:00
    - '18:00'
  comfort_occupied_c:
  - 21.0
  - 25.0
  comfort_unoccupied_c: null
  internal_gain_w:
    occupied: 500
    unoccupied: 150
weather:
  builtin: paper-summer-day
tariff:
  currency: USD
  tou:
  - - 00:00
    - 07:00
    - 0.08
  - - 07:00
    - '17:00'
    - 0.2
  - - '17:00'
    - '21:00'
    - 0.22
  - - '21:00'
    - '24:00'
    - 0.08
loads:
  csv: loads-pattern-2.csv
pv: null
battery:
  model: paper
  capacity_kwh: 6.0
  soc_initial: 0.25
  soc_min: 0.25
  soc_max: 0.95
  charge_max_kw: 0.241023
  discharge_max_kw: 0.241023
  efficiency: 0.95
  decay_per_step: 0.0001
forecast_error:
  seed: 7
  std:
    outdoor_temp_c: 1.4142
    solar_w_m2: 1.4142
    internal_gain_w: 1.4142
controller:
  kind: nl-empc
  horizon: 24h
  horizon_mode: receding
  comfort_penalty_per_kh: 10.0
  solver:
    name: cyipopt
    options:
      tol: 1.0e-08
