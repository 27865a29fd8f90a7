# Identified by hvacsim identify (docs/identify.md)
# data: trace.csv of `hvacsim run scenarios/energyplus/identify/small-office-chicago-july-3w.yaml` (EnergyPlus, thermostat)
# template: 3r2c
# training: 2026-07-01T00:00:00-05:00 … 2026-07-14T23:45:00-05:00 (1344 samples)
# validation: 2026-07-15T00:00:00-05:00 … 2026-07-21T23:45:00-05:00 (672 samples)
# Jacobian rank 53 of 53 (parameters and unmeasured initial temperatures); residual standard deviation 0.2957 K
# train free run: RMSE 0.2945 K, CV(RMSE) 1.208 %, NMBE -0.0031 % (n 6715)
# train ahead 24h: RMSE 0.3635 K, CV(RMSE) 1.492 %, NMBE -0.5311 % (n 149760)
# validate free run: RMSE 0.6392 K, CV(RMSE) 2.562 %, NMBE -1.6649 % (n 3355)
# validate ahead 24h: RMSE 0.4659 K, CV(RMSE) 1.862 %, NMBE -0.3708 % (n 69120)
#   zone core, train free_run: RMSE 0.2123 K, CV(RMSE) 0.872 %, NMBE -0.1620 % (n 1343)
#   zone core, train ahead_24h: RMSE 0.2920 K, CV(RMSE) 1.200 %, NMBE -0.5230 % (n 29952)
#   zone core, validate free_run: RMSE 0.7202 K, CV(RMSE) 2.908 %, NMBE -2.3846 % (n 671)
#   zone core, validate ahead_24h: RMSE 0.4366 K, CV(RMSE) 1.759 %, NMBE -0.9719 % (n 13824)
#   zone south, train free_run: RMSE 0.2355 K, CV(RMSE) 0.963 %, NMBE +0.1746 % (n 1343)
#   zone south, train ahead_24h: RMSE 0.3268 K, CV(RMSE) 1.336 %, NMBE -0.5856 % (n 29952)
#   zone south, validate free_run: RMSE 0.4837 K, CV(RMSE) 1.928 %, NMBE -1.4741 % (n 671)
#   zone south, validate ahead_24h: RMSE 0.3250 K, CV(RMSE) 1.291 %, NMBE -0.1159 % (n 13824)
#   zone east, train free_run: RMSE 0.4230 K, CV(RMSE) 1.753 %, NMBE +0.0717 % (n 1343)
#   zone east, train ahead_24h: RMSE 0.4639 K, CV(RMSE) 1.924 %, NMBE -0.3990 % (n 29952)
#   zone east, validate free_run: RMSE 0.5859 K, CV(RMSE) 2.366 %, NMBE -0.5207 % (n 671)
#   zone east, validate ahead_24h: RMSE 0.5826 K, CV(RMSE) 2.344 %, NMBE +0.5760 % (n 13824)
#   zone north, train free_run: RMSE 0.1826 K, CV(RMSE) 0.746 %, NMBE -0.0477 % (n 1343)
#   zone north, train ahead_24h: RMSE 0.2577 K, CV(RMSE) 1.053 %, NMBE -0.3825 % (n 29952)
#   zone north, validate free_run: RMSE 0.5569 K, CV(RMSE) 2.223 %, NMBE -1.8131 % (n 671)
#   zone north, validate ahead_24h: RMSE 0.3196 K, CV(RMSE) 1.272 %, NMBE -0.4742 % (n 13824)
#   zone west, train free_run: RMSE 0.3478 K, CV(RMSE) 1.424 %, NMBE -0.0520 % (n 1343)
#   zone west, train ahead_24h: RMSE 0.4326 K, CV(RMSE) 1.771 %, NMBE -0.7639 % (n 29952)
#   zone west, validate free_run: RMSE 0.7979 K, CV(RMSE) 3.194 %, NMBE -2.1386 % (n 671)
#   zone west, validate ahead_24h: RMSE 0.5893 K, CV(RMSE) 2.348 %, NMBE -0.8663 % (n 13824)
# parameter, value, 95 % interval, determined by the data:
#   C[core] = 1.03812e+06 J/K, [6.2214e+05, 1.7322e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[core] = 0.0207892 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[core] = 0.0407876 -, [0.0077852, 0.21369], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[core_mass] = 1.13383e+08 J/K, [7.9264e+07, 1.6219e+08], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[core_mass] = 0.471123 m², [0.009859, 22.513], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south] = 1.60606e+06 J/K, [1.3434e+06, 1.9201e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south] = 0.496626 m², [0.11424, 2.159], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[south] = 0.432086 -, [0.37404, 0.49914], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south_mass] = 1.45879e+09 J/K, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south_mass] = 0.24456 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east] = 586824 J/K, [5.6339e+05, 6.1123e+05], determined
#   a[east] = 0.473699 m², [0.33449, 0.67083], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[east] = 0.0787244 -, [0.070317, 0.088137], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east_mass] = 5.42453e+06 J/K, [4.3995e+06, 6.6884e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[east_mass] = 0.0286633 m², [1.4058e-05, 58.441], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[north] = 981377 J/K, [7.8108e+05, 1.233e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[north] = 0.149958 m², [0.0050787, 4.4278], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[north] = 0.181799 -, [0.15619, 0.21161], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[north_mass] = 1.46537e+07 J/K, [6.5125e+06, 3.2972e+07], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[north_mass] = 4.12895 m², [0.050913, 334.85], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[west] = 555700 J/K, [5.2742e+05, 5.855e+05], determined
#   a[west] = 0.02 m², [2.2582e-06, 177.13], NOT DETERMINED: at a bound of its range
#   f[west] = 0.0276843 -, [0.01637, 0.046819], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[west_mass] = 6.80962e+06 J/K, [1.592e+06, 2.9128e+07], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[west_mass] = 8.80402 m², [1.0329, 75.041], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–core_mass] = 0.0005304 K/W, [0.00039278, 0.00071624], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core_mass–outdoor] = 1.85267 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–outdoor] = 1.63932 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–south_mass] = 0.0284807 K/W, [6.1926e-05, 13.099], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south_mass–outdoor] = 0.00816643 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–outdoor] = 0.0106058 K/W, [0.0070007, 0.016067], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–east_mass] = 0.00313755 K/W, [0.0027828, 0.0035375], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east_mass–outdoor] = 0.0268265 K/W, [0.017373, 0.041425], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–outdoor] = 0.255688 K/W, [0.013724, 4.7637], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–north_mass] = 0.00833929 K/W, [0.00025946, 0.26803], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north_mass–outdoor] = 0.00876396 K/W, [0.00010892, 0.70517], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–outdoor] = 0.0179167 K/W, [0.0107, 0.030001], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–west_mass] = 0.0159448 K/W, [0.007047, 0.036077], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west_mass–outdoor] = 0.00692373 K/W, [0.00071021, 0.067498], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–outdoor] = 1.91685 K/W, [1.2926e-10, 2.8425e+10], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–south] = 0.000243746 K/W, [0.00017114, 0.00034716], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–east] = 0.990323 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–north] = 0.000356227 K/W, [0.00013267, 0.00095649], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–west] = 0.999999 K/W, unbounded, NOT DETERMINED: at a bound of its range
#   R[south–east] = 0.00234666 K/W, [0.001627, 0.0033847], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–north] = 0.00329655 K/W, [0.0021753, 0.0049957], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–west] = 0.999992 K/W, unbounded, NOT DETERMINED: at a bound of its range
#   R[west–south] = 0.000938722 K/W, [0.00072716, 0.0012118], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
# WARNING: the data do not determine C[core], a[core], f[core], C[core_mass], a[core_mass], C[south], a[south], f[south], C[south_mass], a[south_mass], a[east], f[east], C[east_mass], a[east_mass], C[north], a[north], f[north], C[north_mass], a[north_mass], a[west], f[west], C[west_mass], a[west_mass], R[core–core_mass], R[core_mass–outdoor], R[core–outdoor], R[south–south_mass], R[south_mass–outdoor], R[south–outdoor], R[east–east_mass], R[east_mass–outdoor], R[east–outdoor], R[north–north_mass], R[north_mass–outdoor], R[north–outdoor], R[west–west_mass], R[west_mass–outdoor], R[west–outdoor], R[core–south], R[core–east], R[core–north], R[core–west], R[south–east], R[east–north], R[north–west], R[west–south]: their values are the fit's, but others would fit as well
building:
  cp_air_j_per_kg_k: 1005.0
  cop: 3.5
  return_ratio: 0.0
  hvac_power_max_kw: 40.0
  initial_temp_c: 22.0
  nodes:
    core: {capacitance_j_per_k: 1038120.9800897308, solar_aperture_m2: 0.020789170631144955, internal_gain_fraction: 0.04078758450717749}
    core_mass: {capacitance_j_per_k: 113382662.24127561, solar_aperture_m2: 0.4711230067678574}
    south: {capacitance_j_per_k: 1606063.0171882482, solar_aperture_m2: 0.49662569389624484, internal_gain_fraction: 0.4320858010793103}
    south_mass: {capacitance_j_per_k: 1458791380.3104632, solar_aperture_m2: 0.24455975759495982}
    east: {capacitance_j_per_k: 586823.5628420416, solar_aperture_m2: 0.47369891293134836, internal_gain_fraction: 0.07872436709931799}
    east_mass: {capacitance_j_per_k: 5424528.365744066, solar_aperture_m2: 0.028663332701625324}
    north: {capacitance_j_per_k: 981377.2230150179, solar_aperture_m2: 0.1499580896832901, internal_gain_fraction: 0.18179929179689158}
    north_mass: {capacitance_j_per_k: 14653672.232509451, solar_aperture_m2: 4.128953562422463}
    west: {capacitance_j_per_k: 555699.9620020577, solar_aperture_m2: 0.020000000373200738, internal_gain_fraction: 0.0276842545391026}
    west_mass: {capacitance_j_per_k: 6809624.741181668, solar_aperture_m2: 8.804020877511439}
  resistances_k_per_w:
  - [core, core_mass, 0.0005304004417874022]
  - [core_mass, outdoor, 1.852666833394679]
  - [core, outdoor, 1.6393161717299805]
  - [south, south_mass, 0.028480716782564267]
  - [south_mass, outdoor, 0.008166428843262874]
  - [south, outdoor, 0.010605784809710994]
  - [east, east_mass, 0.003137548288862393]
  - [east_mass, outdoor, 0.026826536583269205]
  - [east, outdoor, 0.2556884627235896]
  - [north, north_mass, 0.008339289653893953]
  - [north_mass, outdoor, 0.008763955325638301]
  - [north, outdoor, 0.01791668100572158]
  - [west, west_mass, 0.01594478569799591]
  - [west_mass, outdoor, 0.006923734746086954]
  - [west, outdoor, 1.9168477753446092]
  - [core, south, 0.00024374628761691984]
  - [core, east, 0.990322779398065]
  - [core, north, 0.00035622731806025156]
  - [core, west, 0.9999994135278227]
  - [south, east, 0.0023466623316617825]
  - [east, north, 0.0032965452889384943]
  - [north, west, 0.9999915667498075]
  - [west, south, 0.0009387219808043201]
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
