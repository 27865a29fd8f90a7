# Five of the paper's rooms in a row, each with a 9 kW heat pump into its room air, the
# row's battery (30 kWh) and PV (20 kW), for a full year of Chicago's typical year (TMY3) as
# one run; the NL-EMPC predicts with a reduced model (controller.reduction, docs/model.md).
# Generated from hvacsim.generators.row_of_rooms(5) (its network, loads, tariff and
# forecast error) with the heat pumps, the weather, the time and the comfort bands of
# scenarios/year/chicago-heat-pump.yaml. The speed benchmark's 5-zone year (benchmarks/README.md).
name: row-of-five-rooms-year
description: Five paper rooms in a row (hvacsim.generators.row_of_rooms(5)), each with a heat pump; Chicago
  TMY3, a full year as one run, the controller on a reduced model
time:
  start: 2025-01-01 00:00
  timezone: America/Chicago
  step: 15min
  duration: 1y
building:
  cp_air_j_per_kg_k: 1005.0
  cop: 3.5
  return_ratio: 0.0
  hvac_power_max_kw: 40.0
  initial_temp_c: 21.0
  nodes:
    wall_n_0:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.6
    wall_s_0:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.9
    wall_w:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.9
    floor_0:
      capacitance_j_per_k: 12000000.0
    ceiling_0:
      capacitance_j_per_k: 8000000.0
      solar_aperture_m2: 2.5
    room_0:
      capacitance_j_per_k: 2000000.0
      solar_aperture_m2: 4.0
      internal_gain_fraction: 0.2
    wall_n_1:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.6
    wall_s_1:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.9
    floor_1:
      capacitance_j_per_k: 12000000.0
    ceiling_1:
      capacitance_j_per_k: 8000000.0
      solar_aperture_m2: 2.5
    wall_0_1:
      capacitance_j_per_k: 5000000.0
    room_1:
      capacitance_j_per_k: 2000000.0
      solar_aperture_m2: 4.0
      internal_gain_fraction: 0.2
    wall_n_2:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.6
    wall_s_2:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.9
    floor_2:
      capacitance_j_per_k: 12000000.0
    ceiling_2:
      capacitance_j_per_k: 8000000.0
      solar_aperture_m2: 2.5
    wall_1_2:
      capacitance_j_per_k: 5000000.0
    room_2:
      capacitance_j_per_k: 2000000.0
      solar_aperture_m2: 4.0
      internal_gain_fraction: 0.2
    wall_n_3:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.6
    wall_s_3:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.9
    floor_3:
      capacitance_j_per_k: 12000000.0
    ceiling_3:
      capacitance_j_per_k: 8000000.0
      solar_aperture_m2: 2.5
    wall_2_3:
      capacitance_j_per_k: 5000000.0
    room_3:
      capacitance_j_per_k: 2000000.0
      solar_aperture_m2: 4.0
      internal_gain_fraction: 0.2
    wall_n_4:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.6
    wall_s_4:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.9
    wall_e:
      capacitance_j_per_k: 5000000.0
      solar_aperture_m2: 0.9
    floor_4:
      capacitance_j_per_k: 12000000.0
    ceiling_4:
      capacitance_j_per_k: 8000000.0
      solar_aperture_m2: 2.5
    wall_3_4:
      capacitance_j_per_k: 5000000.0
    room_4:
      capacitance_j_per_k: 2000000.0
      solar_aperture_m2: 4.0
      internal_gain_fraction: 0.2
  resistances_k_per_w:
  - - wall_n_0
    - outdoor
    - 0.0333
  - - wall_n_0
    - room_0
    - 0.0333
  - - wall_s_0
    - outdoor
    - 0.0333
  - - wall_s_0
    - room_0
    - 0.0333
  - - wall_w
    - outdoor
    - 0.0333
  - - wall_w
    - room_0
    - 0.0333
  - - floor_0
    - outdoor
    - 0.08
  - - floor_0
    - room_0
    - 0.01
  - - ceiling_0
    - outdoor
    - 0.045
  - - ceiling_0
    - room_0
    - 0.012
  - - room_0
    - outdoor
    - 0.0128
  - - wall_n_1
    - outdoor
    - 0.0333
  - - wall_n_1
    - room_1
    - 0.0333
  - - wall_s_1
    - outdoor
    - 0.0333
  - - wall_s_1
    - room_1
    - 0.0333
  - - floor_1
    - outdoor
    - 0.08
  - - floor_1
    - room_1
    - 0.01
  - - ceiling_1
    - outdoor
    - 0.045
  - - ceiling_1
    - room_1
    - 0.012
  - - wall_0_1
    - room_0
    - 0.0333
  - - wall_0_1
    - room_1
    - 0.0333
  - - room_1
    - outdoor
    - 0.0128
  - - wall_n_2
    - outdoor
    - 0.0333
  - - wall_n_2
    - room_2
    - 0.0333
  - - wall_s_2
    - outdoor
    - 0.0333
  - - wall_s_2
    - room_2
    - 0.0333
  - - floor_2
    - outdoor
    - 0.08
  - - floor_2
    - room_2
    - 0.01
  - - ceiling_2
    - outdoor
    - 0.045
  - - ceiling_2
    - room_2
    - 0.012
  - - wall_1_2
    - room_1
    - 0.0333
  - - wall_1_2
    - room_2
    - 0.0333
  - - room_2
    - outdoor
    - 0.0128
  - - wall_n_3
    - outdoor
    - 0.0333
  - - wall_n_3
    - room_3
    - 0.0333
  - - wall_s_3
    - outdoor
    - 0.0333
  - - wall_s_3
    - room_3
    - 0.0333
  - - floor_3
    - outdoor
    - 0.08
  - - floor_3
    - room_3
    - 0.01
  - - ceiling_3
    - outdoor
    - 0.045
  - - ceiling_3
    - room_3
    - 0.012
  - - wall_2_3
    - room_2
    - 0.0333
  - - wall_2_3
    - room_3
    - 0.0333
  - - room_3
    - outdoor
    - 0.0128
  - - wall_n_4
    - outdoor
    - 0.0333
  - - wall_n_4
    - room_4
    - 0.0333
  - - wall_s_4
    - outdoor
    - 0.0333
  - - wall_s_4
    - room_4
    - 0.0333
  - - wall_e
    - outdoor
    - 0.0333
  - - wall_e
    - room_4
    - 0.0333
  - - floor_4
    - outdoor
    - 0.08
  - - floor_4
    - room_4
    - 0.01
  - - ceiling_4
    - outdoor
    - 0.045
  - - ceiling_4
    - room_4
    - 0.012
  - - wall_3_4
    - room_3
    - 0.0333
  - - wall_3_4
    - room_4
    - 0.0333
  - - room_4
    - outdoor
    - 0.0128
  zones:
    room_0:
      supply_air_temp_c: 13.0
      flow_min_kg_s: 0.0
      flow_max_kg_s: 1.0
      fan_rated_power_w: 600.0
      fan_rated_flow_kg_s: 1.0
      heating:
        capacity_kw: 9.0
    room_1:
      supply_air_temp_c: 13.0
      flow_min_kg_s: 0.0
      flow_max_kg_s: 1.0
      fan_rated_power_w: 600.0
      fan_rated_flow_kg_s: 1.0
      heating:
        capacity_kw: 9.0
    room_2:
      supply_air_temp_c: 13.0
      flow_min_kg_s: 0.0
      flow_max_kg_s: 1.0
      fan_rated_power_w: 600.0
      fan_rated_flow_kg_s: 1.0
      heating:
        capacity_kw: 9.0
    room_3:
      supply_air_temp_c: 13.0
      flow_min_kg_s: 0.0
      flow_max_kg_s: 1.0
      fan_rated_power_w: 600.0
      fan_rated_flow_kg_s: 1.0
      heating:
        capacity_kw: 9.0
    room_4:
      supply_air_temp_c: 13.0
      flow_min_kg_s: 0.0
      flow_max_kg_s: 1.0
      fan_rated_power_w: 600.0
      fan_rated_flow_kg_s: 1.0
      heating:
        capacity_kw: 9.0
occupancy:
  occupied:
  - - 06:00
    - '18:00'
  comfort_occupied_c:
  - 21.0
  - 24.0
  comfort_unoccupied_c:
  - 16.0
  - 28.0
  internal_gain_w:
    occupied: 2500.0
    unoccupied: 750.0
weather:
  epw:
    tmy3: USA_IL_Chicago-OHare.Intl.AP.725300
tariff:
  currency: USD
  tou:
  - - 00:00
    - 07:00
    - 0.1
  - - 07:00
    - '17:00'
    - 0.14
  - - '17:00'
    - '21:00'
    - 0.22
  - - '21:00'
    - '22:00'
    - 0.14
  - - '22:00'
    - '24:00'
    - 0.1
loads:
  inflexible_kw:
    occupied: 5.0
    unoccupied: 1.5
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
  reduction:
    tolerance_k: 0.05
pv:
  rated_kw: 20.0
battery:
  model: paper
  capacity_kwh: 30.0
  soc_initial: 0.25
  soc_min: 0.25
  soc_max: 0.95
  charge_max_kw: 7.5
  discharge_max_kw: 7.5
  efficiency: 0.95
  decay_per_step: 0.0001
