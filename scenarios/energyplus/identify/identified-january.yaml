# Identified by hvacsim identify (docs/identify.md)
# data: trace.csv of `hvacsim run scenarios/energyplus/identify/small-office-chicago-january-3w-smooth.yaml` (EnergyPlus, thermostat at a quarter of its default gains)
# template: 3r2c
# training: 2026-01-07T00:00:00-06:00 … 2026-01-20T23:45:00-06:00 (1344 samples)
# validation: 2026-01-21T00:00:00-06:00 … 2026-01-27T23:45:00-06:00 (672 samples)
# Jacobian rank 53 of 53 (parameters and unmeasured initial temperatures); residual standard deviation 0.3954 K
# train free run: RMSE 0.3939 K, CV(RMSE) 2.086 %, NMBE +0.0024 % (n 6715)
# train ahead 24h: RMSE 0.5849 K, CV(RMSE) 3.105 %, NMBE +0.0703 % (n 149760)
# validate free run: RMSE 0.4955 K, CV(RMSE) 2.612 %, NMBE -0.3509 % (n 3355)
# validate ahead 24h: RMSE 0.5094 K, CV(RMSE) 2.682 %, NMBE +0.0800 % (n 69120)
#   zone core, train free_run: RMSE 0.5280 K, CV(RMSE) 2.689 %, NMBE -0.0439 % (n 1343)
#   zone core, train ahead_24h: RMSE 0.6626 K, CV(RMSE) 3.382 %, NMBE -0.0291 % (n 29952)
#   zone core, validate free_run: RMSE 0.6895 K, CV(RMSE) 3.488 %, NMBE -0.0478 % (n 671)
#   zone core, validate ahead_24h: RMSE 0.6505 K, CV(RMSE) 3.289 %, NMBE +0.0414 % (n 13824)
#   zone south, train free_run: RMSE 0.4262 K, CV(RMSE) 2.232 %, NMBE +0.0159 % (n 1343)
#   zone south, train ahead_24h: RMSE 0.5657 K, CV(RMSE) 2.969 %, NMBE +0.0165 % (n 29952)
#   zone south, validate free_run: RMSE 0.4448 K, CV(RMSE) 2.324 %, NMBE +0.4087 % (n 671)
#   zone south, validate ahead_24h: RMSE 0.4688 K, CV(RMSE) 2.445 %, NMBE +0.3925 % (n 13824)
#   zone east, train free_run: RMSE 0.3554 K, CV(RMSE) 1.919 %, NMBE -0.0455 % (n 1343)
#   zone east, train ahead_24h: RMSE 0.5891 K, CV(RMSE) 3.186 %, NMBE +0.1624 % (n 29952)
#   zone east, validate free_run: RMSE 0.4574 K, CV(RMSE) 2.465 %, NMBE -1.0553 % (n 671)
#   zone east, validate ahead_24h: RMSE 0.4881 K, CV(RMSE) 2.625 %, NMBE -0.2360 % (n 13824)
#   zone north, train free_run: RMSE 0.2986 K, CV(RMSE) 1.609 %, NMBE -0.0211 % (n 1343)
#   zone north, train ahead_24h: RMSE 0.5453 K, CV(RMSE) 2.943 %, NMBE +0.0938 % (n 29952)
#   zone north, validate free_run: RMSE 0.4377 K, CV(RMSE) 2.349 %, NMBE -0.7335 % (n 671)
#   zone north, validate ahead_24h: RMSE 0.4695 K, CV(RMSE) 2.514 %, NMBE -0.0234 % (n 13824)
#   zone west, train free_run: RMSE 0.3160 K, CV(RMSE) 1.701 %, NMBE +0.1087 % (n 1343)
#   zone west, train ahead_24h: RMSE 0.5543 K, CV(RMSE) 2.989 %, NMBE +0.1154 % (n 29952)
#   zone west, validate free_run: RMSE 0.3918 K, CV(RMSE) 2.096 %, NMBE -0.3708 % (n 671)
#   zone west, validate ahead_24h: RMSE 0.4425 K, CV(RMSE) 2.362 %, NMBE +0.2176 % (n 13824)
# parameter, value, 95 % interval, determined by the data:
#   C[core] = 1.19378e+06 J/K, [7.2575e+05, 1.9636e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[core] = 0.0202308 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[core] = 0.711295 -, [0.6581, 0.76879], determined
#   C[core_mass] = 6.47297e+07 J/K, [5.826e+07, 7.1917e+07], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[core_mass] = 9.11955 m², [6.4662, 12.862], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south] = 891923 J/K, [6.6719e+05, 1.1923e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south] = 10.2384 m², [8.8787, 11.806], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[south] = 0.0285323 -, [0.010306, 0.078993], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south_mass] = 1.08304e+09 J/K, [1.0372e-12, 1.1308e+30], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south_mass] = 0.108948 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east] = 36630.8 J/K, [4.2953e-09, 3.1239e+17], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[east] = 0.020045 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[east] = 0.130222 -, [0.057093, 0.29702], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east_mass] = 1.53784e+09 J/K, [1.3352e+06, 1.7712e+12], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[east_mass] = 0.0511068 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[north] = 27921.3 J/K, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[north] = 0.0200001 m², unbounded, NOT DETERMINED: at a bound of its range
#   f[north] = 0.01636 -, [2.0015e-07, 1337.3], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[north_mass] = 8.09094e+06 J/K, [6.4328e+06, 1.0176e+07], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[north_mass] = 10.4959 m², [8.4771, 12.995], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[west] = 1.78817e+06 J/K, [1.0041e+06, 3.1846e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[west] = 0.0200954 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[west] = 0.220914 -, [0.10768, 0.45323], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[west_mass] = 4.14829e+08 J/K, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[west_mass] = 0.0557446 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–core_mass] = 0.000359617 K/W, [0.00033123, 0.00039043], determined
#   R[core_mass–outdoor] = 0.00896495 K/W, [0.0060475, 0.01329], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–outdoor] = 0.237197 K/W, [2.5182e-05, 2234.3], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–south_mass] = 0.0157778 K/W, [0.00536, 0.046444], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south_mass–outdoor] = 0.00106642 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–outdoor] = 0.0115788 K/W, [0.0097569, 0.013741], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–east_mass] = 0.00164881 K/W, [0.0012496, 0.0021755], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east_mass–outdoor] = 0.29128 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–outdoor] = 0.0310721 K/W, [0.0077123, 0.12519], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–north_mass] = 0.00165568 K/W, [0.0014144, 0.0019382], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north_mass–outdoor] = 0.0138998 K/W, [0.0068677, 0.028132], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–outdoor] = 1.22043 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–west_mass] = 0.00699042 K/W, [0.001316, 0.037133], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west_mass–outdoor] = 0.000200038 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–outdoor] = 1.94754 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–south] = 0.000496825 K/W, [0.00043832, 0.00056314], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–east] = 0.993516 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–north] = 0.608894 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–west] = 0.00101855 K/W, [0.00045416, 0.0022844], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–east] = 0.605565 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–north] = 0.0001 K/W, [5.5217e-05, 0.0001811], NOT DETERMINED: at a bound of its range
#   R[north–west] = 0.0001 K/W, [4.7624e-05, 0.00020998], NOT DETERMINED: at a bound of its range
#   R[west–south] = 0.00154875 K/W, [0.00026681, 0.00899], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
# WARNING: the data do not determine C[core], a[core], C[core_mass], a[core_mass], C[south], a[south], f[south], C[south_mass], a[south_mass], C[east], a[east], f[east], C[east_mass], a[east_mass], C[north], a[north], f[north], C[north_mass], a[north_mass], C[west], a[west], f[west], C[west_mass], a[west_mass], R[core_mass–outdoor], R[core–outdoor], R[south–south_mass], R[south_mass–outdoor], R[south–outdoor], R[east–east_mass], R[east_mass–outdoor], R[east–outdoor], R[north–north_mass], R[north_mass–outdoor], R[north–outdoor], R[west–west_mass], R[west_mass–outdoor], R[west–outdoor], R[core–south], R[core–east], R[core–north], R[core–west], R[south–east], R[east–north], R[north–west], R[west–south]: their values are the fit's, but others would fit as well
building:
  cp_air_j_per_kg_k: 1005.0
  cop: 3.5
  return_ratio: 0.0
  hvac_power_max_kw: 40.0
  initial_temp_c: 22.0
  nodes:
    core: {capacitance_j_per_k: 1193779.6303574685, solar_aperture_m2: 0.02023079274010367, internal_gain_fraction: 0.7112946360081289}
    core_mass: {capacitance_j_per_k: 64729705.04432384, solar_aperture_m2: 9.119546078440028}
    south: {capacitance_j_per_k: 891922.7889413295, solar_aperture_m2: 10.23838675832826, internal_gain_fraction: 0.02853234814063816}
    south_mass: {capacitance_j_per_k: 1083035899.466215, solar_aperture_m2: 0.10894780574294852}
    east: {capacitance_j_per_k: 36630.81302621734, solar_aperture_m2: 0.02004497207931004, internal_gain_fraction: 0.13022153954373847}
    east_mass: {capacitance_j_per_k: 1537843272.249963, solar_aperture_m2: 0.05110683484905121}
    north: {capacitance_j_per_k: 27921.341733295903, solar_aperture_m2: 0.020000138139987973, internal_gain_fraction: 0.01636003623126377}
    north_mass: {capacitance_j_per_k: 8090942.364302686, solar_aperture_m2: 10.495855312408048}
    west: {capacitance_j_per_k: 1788169.2519381125, solar_aperture_m2: 0.02009544797022108, internal_gain_fraction: 0.22091384122070645}
    west_mass: {capacitance_j_per_k: 414828800.0903228, solar_aperture_m2: 0.05574456434395119}
  resistances_k_per_w:
  - [core, core_mass, 0.000359616749910313]
  - [core_mass, outdoor, 0.008964952985744845]
  - [core, outdoor, 0.23719672250344961]
  - [south, south_mass, 0.01577775693134897]
  - [south_mass, outdoor, 0.001066422109973769]
  - [south, outdoor, 0.011578810518186029]
  - [east, east_mass, 0.001648807380745452]
  - [east_mass, outdoor, 0.29127991702575734]
  - [east, outdoor, 0.031072088582922642]
  - [north, north_mass, 0.0016556820072255894]
  - [north_mass, outdoor, 0.013899791294985373]
  - [north, outdoor, 1.2204263437093041]
  - [west, west_mass, 0.006990415436716312]
  - [west_mass, outdoor, 0.00020003776096093228]
  - [west, outdoor, 1.9475419200148327]
  - [core, south, 0.0004968248051242331]
  - [core, east, 0.9935162883972917]
  - [core, north, 0.608894325524746]
  - [core, west, 0.0010185543888431414]
  - [south, east, 0.6055649442634142]
  - [east, north, 0.00010000000000000026]
  - [north, west, 0.00010000000000000026]
  - [west, south, 0.0015487513212057056]
  zones:
    core: {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 1.0, fan_rated_power_w: 600.0,
      fan_rated_flow_kg_s: 1.0}
    south: {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 1.0, fan_rated_power_w: 600.0,
      fan_rated_flow_kg_s: 1.0}
    east: {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 1.0, fan_rated_power_w: 600.0,
      fan_rated_flow_kg_s: 1.0}
    north: {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 1.0, fan_rated_power_w: 600.0,
      fan_rated_flow_kg_s: 1.0}
    west: {supply_air_temp_c: 13.0, flow_min_kg_s: 0.0, flow_max_kg_s: 1.0, fan_rated_power_w: 600.0,
      fan_rated_flow_kg_s: 1.0}
