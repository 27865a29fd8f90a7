# Bad input: controller.stages.fine 0h (no fine part); expected error: "controller.stages.fine (0h) is shorter than one step of time.step (15min)"
# Smoke test: the paper building (pattern 2, battery + PV) for 3 hours with a 3-hour window.
# One 7-node zone (four walls, floor, ceiling, room), 15-minute steps, 24-hour window.
# RC values are assumptions (the source paper does not publish them): see scenarios/README.md.
name: smoke
description: Short run for CI — paper building, battery and PV, 3 h from 15:00 (the 17:00 peak price is in the window)
time: {start: "2026-07-15 15:00", timezone: America/Los_Angeles, step: 15min, duration: 3h}
building:
  cp_air_j_per_kg_k: 1005         # c_a, heat capacity of air [J/(kg K)]
  cop: 3.5                        # chiller COP [-]
  return_ratio: 0.0               # d_p: share of return air in the supply mix [-]
  hvac_power_max_kw: 8.0          # P_H,max [kW]
  initial_temp_c: 23.5            # every node unless a node overrides it [°C]
  nodes:                          # C_i [J/K]; a_i = solar_aperture_m2 (W per W/m2); f_i = internal_gain_fraction
    wall_n:  {capacitance_j_per_k: 5.0e6, solar_aperture_m2: 0.6}
    wall_e:  {capacitance_j_per_k: 5.0e6, solar_aperture_m2: 0.9}
    wall_s:  {capacitance_j_per_k: 5.0e6, solar_aperture_m2: 0.9}
    wall_w:  {capacitance_j_per_k: 5.0e6, solar_aperture_m2: 0.9}
    floor:   {capacitance_j_per_k: 1.2e7}
    ceiling: {capacitance_j_per_k: 8.0e6, solar_aperture_m2: 2.5}
    room:    {capacitance_j_per_k: 2.0e6, solar_aperture_m2: 4.0, internal_gain_fraction: 1.0}
  resistances_k_per_w:            # [node, node-or-"outdoor", R in K/W]
    - [wall_n, outdoor, 0.0333]
    - [wall_n, room, 0.0333]
    - [wall_e, outdoor, 0.0333]
    - [wall_e, room, 0.0333]
    - [wall_s, outdoor, 0.0333]
    - [wall_s, room, 0.0333]
    - [wall_w, outdoor, 0.0333]
    - [wall_w, room, 0.0333]
    - [floor, outdoor, 0.08]
    - [floor, room, 0.01]
    - [ceiling, outdoor, 0.045]
    - [ceiling, room, 0.012]
    - [room, outdoor, 0.0128]     # windows + infiltration
  zones:                          # the rooms that get supply air
    room: {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 1.0, fan_rated_power_w: 600, fan_rated_flow_kg_s: 1.0}
occupancy:
  occupied: [["06:00", "18:00"]]          # pattern 2 of the paper
  comfort_occupied_c: [21.0, 25.0]        # [T_min, T_max] while occupied [°C]
  comfort_unoccupied_c: null              # no limit while unoccupied
  internal_gain_w: {occupied: 500, unoccupied: 150}
weather: {builtin: paper-summer-day}      # T_out = 27 + 7 cos(2π(h−15)/24) °C; I = max(0, 900 sin(π(h−6)/12)) W/m²
tariff:
  currency: USD
  tou: [["00:00","07:00",0.10], ["07:00","17:00",0.14], ["17:00","21:00",0.22], ["21:00","22:00",0.14], ["22:00","24:00",0.10]]   # per kWh
loads: {inflexible_kw: {occupied: 1.0, unoccupied: 0.3}}
pv: {rated_kw: 4.0}                       # P_pv = irradiance/1000 · rated_kw
battery: {model: paper, capacity_kwh: 6.0, soc_initial: 0.6, soc_min: 0.25, soc_max: 0.95, charge_max_kw: 1.5, discharge_max_kw: 1.5, efficiency: 0.95, decay_per_step: 1.0e-4}
forecast_error: {seed: 7, std: {outdoor_temp_c: 1.4142, solar_w_m2: 1.4142, internal_gain_w: 1.4142}}   # variance 2, as in the paper
controller:
  kind: nl-empc
  stages: {fine: 0h, coarse: 1h}
  horizon: 3h                              # prediction window W
  horizon_mode: receding
  comfort_penalty_per_kh: 10.0             # [USD per K·h] of comfort-band violation
  solver: {name: cyipopt, options: {tol: 1.0e-8}}
