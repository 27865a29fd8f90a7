# Identification data (docs/identify.md, "Identified on an excitation experiment"):
# small-office-chicago-july-3w-smooth.yaml with controller.kind: excitation instead of the
# thermostat. Each zone's supply flow (and heat, where it has a heat pump) follows its own
# seeded pseudo-random sequence of levels, each held 1-4 h, independent between zones, so
# that the data tell which zone's air cools (or heats) which room; the guard cools or heats
# a room outside [18, 28] °C. identified-july-excitation.yaml is fitted to this run's trace.csv.
name: small-office-chicago-july-3w-excitation
description: Identification data - the DOE small office in EnergyPlus under an excitation experiment (independent pseudo-random inputs per zone), Chicago TMY3, three weeks from 2026-07-01
time: {start: "2026-07-01 00:00", timezone: America/Chicago, step: 15min, duration: 21d}
building:
  cp_air_j_per_kg_k: 1005
  cop: 3.5                    # packaged DX cooling
  return_ratio: 0.8           # 20 % outdoor air at the coil (the zones see only the supply air)
  hvac_power_max_kw: 40.0
  initial_temp_c: 24.0        # the Kalman filter starts here; EnergyPlus starts from its warm-up
  nodes:
    # room: zone air ρ c_p V + 5 % of the furniture; mass: slab (4" concrete) + 45 % of
    # the furniture; wall: the
    # 8" concrete of the exterior walls (outside the insulation)
    core:        {capacitance_j_per_k: 2.02e6, internal_gain_fraction: 0.108}
    core_mass:   {capacitance_j_per_k: 4.16e7, internal_gain_fraction: 0.184}
    south:       {capacitance_j_per_k: 1.53e6, solar_aperture_m2: 1.21, internal_gain_fraction: 0.082}
    south_mass:  {capacitance_j_per_k: 3.16e7, solar_aperture_m2: 2.82, internal_gain_fraction: 0.140}
    south_wall:  {capacitance_j_per_k: 2.43e7, solar_aperture_m2: 22.3}
    east:        {capacitance_j_per_k: 9.1e5, solar_aperture_m2: 0.65, internal_gain_fraction: 0.049}
    east_mass:   {capacitance_j_per_k: 1.87e7, solar_aperture_m2: 1.52, internal_gain_fraction: 0.083}
    east_wall:   {capacitance_j_per_k: 1.72e7, solar_aperture_m2: 15.8}
    north:       {capacitance_j_per_k: 1.53e6, solar_aperture_m2: 0.59, internal_gain_fraction: 0.082}
    north_mass:  {capacitance_j_per_k: 3.16e7, solar_aperture_m2: 1.37, internal_gain_fraction: 0.140}
    north_wall:  {capacitance_j_per_k: 2.58e7, solar_aperture_m2: 14.2}
    west:        {capacitance_j_per_k: 9.1e5, solar_aperture_m2: 0.65, internal_gain_fraction: 0.049}
    west_mass:   {capacitance_j_per_k: 1.87e7, solar_aperture_m2: 1.52, internal_gain_fraction: 0.083}
    west_wall:   {capacitance_j_per_k: 1.72e7, solar_aperture_m2: 15.8}
  resistances_k_per_w:
    - [core, core_mass, 0.00142]
    - [core, outdoor, 0.0163]          # ceiling to the attic + infiltration
    - [south, south_mass, 0.00188]
    - [south, outdoor, 0.0109]         # windows + infiltration
    - [south_wall, outdoor, 0.00227]
    - [south_wall, south, 0.0202]
    - [east, east_mass, 0.00316]
    - [east, outdoor, 0.0196]
    - [east_wall, outdoor, 0.00321]
    - [east_wall, east, 0.0286]
    - [north, north_mass, 0.00188]
    - [north, outdoor, 0.0126]
    - [north_wall, outdoor, 0.00214]
    - [north_wall, north, 0.0190]
    - [west, west_mass, 0.00316]
    - [west, outdoor, 0.0196]
    - [west_wall, outdoor, 0.00321]
    - [west_wall, west, 0.0286]
    - [core, south, 0.00741]           # interior walls
    - [core, north, 0.00741]
    - [core, east, 0.0155]
    - [core, west, 0.0155]
    - [south, east, 0.0185]
    - [east, north, 0.0185]
    - [north, west, 0.0185]
    - [west, south, 0.0185]
  zones:
    core:  {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 1.0, fan_rated_power_w: 600, fan_rated_flow_kg_s: 1.0}
    south: {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 0.8, fan_rated_power_w: 480, fan_rated_flow_kg_s: 0.8}
    east:  {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 0.6, fan_rated_power_w: 360, fan_rated_flow_kg_s: 0.6}
    north: {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 0.8, fan_rated_power_w: 480, fan_rated_flow_kg_s: 0.8}
    west:  {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 0.6, fan_rated_power_w: 360, fan_rated_flow_kg_s: 0.6}
occupancy:
  occupied: [["08:00", "17:00"]]
  comfort_occupied_c: [21.0, 24.0]
  comfort_unoccupied_c: null
  # the sensible internal gains EnergyPlus computes from the office's own schedules, for
  # the three weeks and a day after them, by `python -m hvacsim.energyplus gains
  # small-office-chicago-july-3w.yaml data/small-office-chicago-july-3w-gains.csv`
  internal_gain_csv: data/small-office-chicago-july-3w-gains.csv
weather: {epw: {tmy3: USA_IL_Chicago-OHare.Intl.AP.725300}}
tariff:
  currency: USD
  tou: [["00:00","07:00",0.10], ["07:00","17:00",0.14], ["17:00","21:00",0.22], ["21:00","22:00",0.14], ["22:00","24:00",0.10]]
# lights and plug loads (their heat is in EnergyPlus's gains): 0.9 × 21.5 W/m² × 511 m²
loads: {inflexible_kw: {occupied: 9.9, unoccupied: 2.5}}
pv: {rated_kw: 20.0}
battery: {model: split, capacity_kwh: 20.0, soc_initial: 0.3, soc_min: 0.2, soc_max: 0.95, charge_max_kw: 10.0, discharge_max_kw: 10.0, charge_efficiency: 0.95, discharge_efficiency: 0.95, decay_per_step: 1.0e-4}
# EnergyPlus meets the weather file's weather: the truth is that weather and the controller
# is told BOPTEST's AR(1) forecast of it (the paper's white model would put the noise on
# the truth, which EnergyPlus does not see)
forecast_error: {model: ar1, seed: 11, uncertainty: medium}
controller:
  kind: excitation
  # each zone its own sequence of levels within its limits, held 1-4 h; seed 1
  excitation: {seed: 1, hold_min: 1h, hold_max: 4h, guard_c: [18.0, 28.0]}
  horizon: 24h                # the gains CSV covers the run and a 24 h window after it
  horizon_mode: receding
  comfort_penalty_per_kh: 10.0
  estimator: {kind: kalman}
  solver: {name: cyipopt, options: {tol: 1.0e-6}}
plant:
  kind: energyplus
  model: {reference: RefBldgSmallOfficeNew2004_Chicago}
  zones: {core: Core_ZN, south: Perimeter_ZN_1, east: Perimeter_ZN_2, north: Perimeter_ZN_3, west: Perimeter_ZN_4}
