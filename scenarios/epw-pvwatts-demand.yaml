# The paper building (occupancy pattern 2, loads + battery + PV) driven by an EPW weather file,
# with PV from pvlib's PVWatts chain and a demand charge on top of the TOU energy prices.
#
# - Weather: scenarios/data/paper-summer.epw, a 4-day EPW file (2026-07-14 … 07-17) that
#   hvacsim writes itself from its built-in paper-summer-day profile
#   (`python -m hvacsim.io.epw scenarios/data/paper-summer.epw`), so the temperatures and
#   GHI are the paper's; DNI and DHI come from pvlib's Erbs decomposition. Read with
#   pvlib.iotools.read_epw; irradiance is an hour-ending mean, temperature a value at the
#   end of its hour (docs/inputs.md). Point `weather.epw` at your own site's file to use it.
# - PV: 4 kW DC, south-facing at 20°, modelled with pvlib (solar position, Hay-Davies
#   transposition of GHI/DNI/DHI, SAPM cell temperature, PVWatts DC, 14.08 % losses,
#   PVWatts inverter). pv.location is left out: the EPW file's LOCATION line is used
#   (Los Angeles, 34.05 N, 118.24 W, 87 m).
# - Tariff: the paper's TOU energy prices plus a demand charge of 0.50 USD/kW on the run's
#   peak 15-minute mean grid power (a monthly 15 USD/kW prorated to one day). The
#   controller plans for it (docs/model.md); kpis.json has energy_cost, demand_cost and
#   total_bill (total_cost stays the energy cost).
# RC values and equipment are the paper building's assumptions: scenarios/README.md.
name: epw-pvwatts-demand
description: Paper building on an EPW weather file, pvlib PVWatts PV (4 kW), TOU + 0.50 USD/kW demand charge, 6 kWh battery
time: {start: "2026-07-15 00:00", timezone: America/Los_Angeles, step: 15min, duration: 24h}
building:
  cp_air_j_per_kg_k: 1005         # c_a, heat capacity of air [J/(kg K)]
  cop: 3.5                        # chiller COP [-]
  return_ratio: 0.0               # d_p: share of return air in the supply mix [-]
  hvac_power_max_kw: 8.0          # P_H,max [kW]
  initial_temp_c: 23.5            # every node unless a node overrides it [°C]
  nodes:                          # C_i [J/K]; a_i = solar_aperture_m2 (W per W/m2 of GHI); f_i = internal_gain_fraction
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
weather:
  epw: data/paper-summer.epw              # relative to this file; hourly, local standard time (UTC−8)
  coerce_year: false                      # true: use the run's year for a typical-year (TMY) file
tariff:
  currency: USD
  tou: [["00:00","07:00",0.10], ["07:00","17:00",0.14], ["17:00","21:00",0.22], ["21:00","22:00",0.14], ["22:00","24:00",0.10]]   # energy [USD/kWh]
  demand_charge_per_kw: 0.50              # [USD/kW] of the billing period's peak demand
  demand_interval: 15min                  # demand = highest mean grid power over 15 minutes
  billing_period: run                     # the simulated day
loads: {inflexible_kw: {occupied: 1.0, unoccupied: 0.3}}
pv:
  rated_kw: 4.0                           # DC nameplate at STC [kW]
  model: pvwatts
  tilt_deg: 20.0                          # [degrees from horizontal]
  azimuth_deg: 180.0                      # [degrees clockwise from north]: south
  losses_percent: 14.08                   # DC system losses [%]
  temp_coefficient_per_k: -0.0037         # gamma_pdc [1/K]
  dc_ac_ratio: 1.2                        # inverter AC rating = 4 kW / 1.2
  inverter_efficiency: 0.96               # nominal [-]
  albedo: 0.2                             # ground reflectance [-]
  sky_model: haydavies                    # pvlib transposition model
  mounting: open_rack_glass_polymer       # SAPM cell-temperature parameters
battery: {model: paper, capacity_kwh: 6.0, soc_initial: 0.25, soc_min: 0.25, soc_max: 0.95, charge_max_kw: 1.5, discharge_max_kw: 1.5, efficiency: 0.95, decay_per_step: 1.0e-4}
forecast_error: {seed: 7, std: {outdoor_temp_c: 1.4142, solar_w_m2: 1.4142, internal_gain_w: 1.4142}}   # variance 2, as in the paper
controller:
  kind: nl-empc                            # the demand charge is in its objective
  horizon: 24h                             # prediction window W
  horizon_mode: receding
  comfort_penalty_per_kh: 10.0             # [USD per K·h] of comfort-band violation
  solver: {name: cyipopt, options: {tol: 1.0e-8}}
