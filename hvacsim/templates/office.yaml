# hvacsim scenario __NAME__, from the `office` template (hvacsim init __NAME__ --template office).
# A small office on a commercial tariff: occupied 08:00-18:00, a demand charge on the peak
# 15-minute grid power besides TOU energy prices, 8 kW of south-facing PV modelled with
# pvlib's PVWatts chain at the site below, and a 10 kWh battery. The envelope is the paper
# building's (scenarios/README.md) with a larger air handler and more internal gains.
# Replace the built-in weather by your site's EPW file to use measured irradiance:
#   weather: {epw: my-site.epw}      (pv.location may then be left out: the EPW has one)
# Check it with `hvacsim validate __NAME__.yaml`; `hvacsim schema` lists every key and unit.
name: __NAME__
description: Small office, TOU energy prices and a demand charge, 8 kW pvwatts PV, 10 kWh battery
time:
  start: "2026-07-15 00:00"
  timezone: America/Los_Angeles
  step: 15min                    # a whole number of tariff.demand_interval
  duration: 24h
building:
  cp_air_j_per_kg_k: 1005         # c_a [J/(kg K)]
  cop: 3.5                        # chiller COP [-]
  return_ratio: 0.3               # d_p: 30 % return air in the supply mix [-]
  hvac_power_max_kw: 12.0         # P_H,max [kW]
  initial_temp_c: 23.5            # [°C]
  nodes:                          # C_i [J/K], solar aperture [m2], share of internal gains [-]
    wall_n:  {capacitance_j_per_k: 5.0e6, solar_aperture_m2: 0.6}
    wall_e:  {capacitance_j_per_k: 5.0e6, solar_aperture_m2: 0.9}
    wall_s:  {capacitance_j_per_k: 5.0e6, solar_aperture_m2: 0.9}
    wall_w:  {capacitance_j_per_k: 5.0e6, solar_aperture_m2: 0.9}
    floor:   {capacitance_j_per_k: 1.2e7}
    ceiling: {capacitance_j_per_k: 8.0e6, solar_aperture_m2: 2.5}
    office:  {capacitance_j_per_k: 3.0e6, solar_aperture_m2: 4.0, internal_gain_fraction: 1.0}
  resistances_k_per_w:            # [node, node-or-"outdoor", R in K/W]
    - [wall_n, outdoor, 0.0333]
    - [wall_n, office, 0.0333]
    - [wall_e, outdoor, 0.0333]
    - [wall_e, office, 0.0333]
    - [wall_s, outdoor, 0.0333]
    - [wall_s, office, 0.0333]
    - [wall_w, outdoor, 0.0333]
    - [wall_w, office, 0.0333]
    - [floor, outdoor, 0.08]
    - [floor, office, 0.01]
    - [ceiling, outdoor, 0.045]
    - [ceiling, office, 0.012]
    - [office, outdoor, 0.0128]   # windows + infiltration
  zones:
    office: {supply_air_temp_c: 13.0, flow_min_kg_s: 0.05, flow_max_kg_s: 1.5, fan_rated_power_w: 900, fan_rated_flow_kg_s: 1.5}
occupancy:
  occupied: [["08:00", "18:00"]]          # or csv: file with columns time, occupied (0/1 or a fraction)
  comfort_occupied_c: [21.0, 24.5]        # [°C]
  comfort_unoccupied_c: [16.0, 30.0]      # a wide set-back band at night [°C]
  internal_gain_w: {occupied: 1200, unoccupied: 200}   # people, lights, computers [W]
weather: {builtin: paper-summer-day}
tariff:
  currency: USD
  tou: [["00:00","08:00",0.09], ["08:00","12:00",0.13], ["12:00","18:00",0.19], ["18:00","24:00",0.11]]   # energy [USD/kWh]
  # The demand charge is paid on the billing period's peak demand (the highest mean grid
  # power over a demand_interval). A monthly rate of about 15 USD/kW prorated to a one-day
  # run is 0.5 USD/kW; set billing_period: month for runs that span whole months.
  demand_charge_per_kw: 0.5        # [USD/kW]
  demand_interval: 15min
  billing_period: run              # run (the simulated period) or month (local calendar months)
loads: {inflexible_kw: {occupied: 2.5, unoccupied: 0.4}}   # plug loads, lights [kW]
pv:
  rated_kw: 8.0                    # DC nameplate at STC [kW]
  model: pvwatts                   # pvlib: solar position, transposition, cell temperature, PVWatts DC + inverter
  tilt_deg: 20.0                   # from horizontal [degrees]
  azimuth_deg: 180.0               # clockwise from north: 180 = south [degrees]
  location: {latitude: 34.05, longitude: -118.24, altitude_m: 87.0}   # Los Angeles
  losses_percent: 14.08            # DC system losses [%] (pvlib's pvwatts_losses() default)
  dc_ac_ratio: 1.2                 # DC nameplate / inverter AC rating [-]
battery: {model: split, capacity_kwh: 10.0, soc_initial: 0.5, soc_min: 0.1, soc_max: 0.95, charge_max_kw: 3.0, discharge_max_kw: 3.0, charge_efficiency: 0.95, discharge_efficiency: 0.95, decay_per_step: 1.0e-4}
forecast_error: {seed: 3, std: {outdoor_temp_c: 1.0, solar_w_m2: 20.0, internal_gain_w: 50.0}}
controller:
  kind: nl-empc                    # only nl-empc plans for the demand charge
  horizon: 24h
  horizon_mode: receding
  comfort_penalty_per_kh: 10.0     # [USD per K·h]
  solver: {name: cyipopt, options: {tol: 1.0e-8}}
