# Bad input: controller.reduction.order 1 in a two-zone building; expected error: "controller.reduction.order (1) is below the building's 2 zones"
# Two rooms side by side sharing one wall, each with its own supply air.
# Same envelope assumptions as the paper building (scenarios/README.md), split in two;
# room_b faces west (more afternoon sun) and has a higher internal gain share.
name: two-zone
description: Two rooms sharing a wall, each with its own supply air; battery and PV
time: {start: "2026-07-15 00:00", timezone: America/Los_Angeles, step: 15min, duration: 24h}
building:
  cp_air_j_per_kg_k: 1005
  cop: 3.5
  return_ratio: 0.0
  hvac_power_max_kw: 10.0
  initial_temp_c: 23.5
  nodes:
    wall_a:  {capacitance_j_per_k: 1.0e7, solar_aperture_m2: 1.2}     # room_a's outer walls
    wall_b:  {capacitance_j_per_k: 1.0e7, solar_aperture_m2: 1.8}     # room_b's outer walls (west)
    wall_ab: {capacitance_j_per_k: 3.0e6}                            # the shared wall
    floor:   {capacitance_j_per_k: 1.2e7}
    ceiling: {capacitance_j_per_k: 8.0e6, solar_aperture_m2: 2.5}
    room_a:  {capacitance_j_per_k: 1.0e6, solar_aperture_m2: 1.5, internal_gain_fraction: 0.4}
    room_b:  {capacitance_j_per_k: 1.0e6, solar_aperture_m2: 2.5, internal_gain_fraction: 0.6}
  resistances_k_per_w:
    - [wall_a, outdoor, 0.0167]
    - [wall_a, room_a, 0.0167]
    - [wall_b, outdoor, 0.0167]
    - [wall_b, room_b, 0.0167]
    - [wall_ab, room_a, 0.02]
    - [wall_ab, room_b, 0.02]
    - [floor, outdoor, 0.08]
    - [floor, room_a, 0.02]
    - [floor, room_b, 0.02]
    - [ceiling, outdoor, 0.045]
    - [ceiling, room_a, 0.024]
    - [ceiling, room_b, 0.024]
    - [room_a, outdoor, 0.0256]    # windows + infiltration
    - [room_b, outdoor, 0.0256]
  zones:
    room_a: {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 0.6, fan_rated_power_w: 350, fan_rated_flow_kg_s: 0.6}
    room_b: {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 0.6, fan_rated_power_w: 350, fan_rated_flow_kg_s: 0.6}
occupancy:
  occupied: [["08:00", "18:00"]]
  comfort_occupied_c: [21.0, 25.0]
  comfort_unoccupied_c: null
  internal_gain_w: {occupied: 800, unoccupied: 200}
weather: {builtin: paper-summer-day}
tariff:
  currency: USD
  tou: [["00:00","07:00",0.10], ["07:00","17:00",0.14], ["17:00","21:00",0.22], ["21:00","22:00",0.14], ["22:00","24:00",0.10]]
loads: {inflexible_kw: {occupied: 1.5, unoccupied: 0.4}}
pv: {rated_kw: 4.0}
battery: {model: split, capacity_kwh: 6.0, soc_initial: 0.3, soc_min: 0.2, soc_max: 0.95, charge_max_kw: 2.0, discharge_max_kw: 2.0, charge_efficiency: 0.95, discharge_efficiency: 0.95, decay_per_step: 1.0e-4}
forecast_error: {seed: 11, std: {outdoor_temp_c: 1.4142, solar_w_m2: 1.4142, internal_gain_w: 1.4142}}
controller:
  kind: nl-empc
  reduction: {order: 1}
  horizon: 24h
  horizon_mode: receding
  comfort_penalty_per_kh: 10.0
  solver: {name: cyipopt, options: {tol: 1.0e-8}}
