# Identified by hvacsim identify (docs/identify.md)
# data: trace.csv of small-office-chicago-july-3w-excitation.yaml (docs/identify.md, "Identified on an excitation experiment")
# template: 3r2c
# options: --starts 3 --seed 0 --loss linear --couple core:south --couple core:east --couple core:north --couple core:west --couple south:east --couple east:north --couple north:west --couple west:south
# training: 2026-07-01T00:00:00-05:00 … 2026-07-14T23:45:00-05:00 (1344 samples)
# validation: 2026-07-15T00:00:00-05:00 … 2026-07-21T23:45:00-05:00 (672 samples)
# Jacobian rank 53 of 53 (parameters and unmeasured initial temperatures); residual standard deviation 0.3923 K
# train free run: RMSE 0.3907 K, CV(RMSE) 1.980 %, NMBE +0.0564 % (n 6715)
# train ahead 24h: RMSE 0.3929 K, CV(RMSE) 1.996 %, NMBE -0.0744 % (n 149760)
# validate free run: RMSE 0.7537 K, CV(RMSE) 3.728 %, NMBE -2.6473 % (n 3355)
# validate ahead 24h: RMSE 0.4615 K, CV(RMSE) 2.285 %, NMBE -0.8194 % (n 69120)
#   zone core, train free_run: RMSE 0.3723 K, CV(RMSE) 1.911 %, NMBE +0.0502 % (n 1343)
#   zone core, train ahead_24h: RMSE 0.3724 K, CV(RMSE) 1.920 %, NMBE -0.1594 % (n 29952)
#   zone core, validate free_run: RMSE 0.9291 K, CV(RMSE) 4.774 %, NMBE -4.0094 % (n 671)
#   zone core, validate ahead_24h: RMSE 0.4132 K, CV(RMSE) 2.120 %, NMBE -1.0178 % (n 13824)
#   zone south, train free_run: RMSE 0.3641 K, CV(RMSE) 1.832 %, NMBE -0.0168 % (n 1343)
#   zone south, train ahead_24h: RMSE 0.3957 K, CV(RMSE) 1.992 %, NMBE -0.1082 % (n 29952)
#   zone south, validate free_run: RMSE 0.8336 K, CV(RMSE) 4.102 %, NMBE -2.7465 % (n 671)
#   zone south, validate ahead_24h: RMSE 0.5035 K, CV(RMSE) 2.489 %, NMBE -0.9295 % (n 13824)
#   zone east, train free_run: RMSE 0.4438 K, CV(RMSE) 2.260 %, NMBE +0.0566 % (n 1343)
#   zone east, train ahead_24h: RMSE 0.4744 K, CV(RMSE) 2.421 %, NMBE -0.1040 % (n 29952)
#   zone east, validate free_run: RMSE 0.7775 K, CV(RMSE) 3.780 %, NMBE -2.6598 % (n 671)
#   zone east, validate ahead_24h: RMSE 0.5400 K, CV(RMSE) 2.630 %, NMBE -0.8440 % (n 13824)
#   zone north, train free_run: RMSE 0.3159 K, CV(RMSE) 1.577 %, NMBE +0.0513 % (n 1343)
#   zone north, train ahead_24h: RMSE 0.2948 K, CV(RMSE) 1.480 %, NMBE -0.0489 % (n 29952)
#   zone north, validate free_run: RMSE 0.6120 K, CV(RMSE) 3.016 %, NMBE -2.5050 % (n 671)
#   zone north, validate ahead_24h: RMSE 0.3432 K, CV(RMSE) 1.691 %, NMBE -0.8525 % (n 13824)
#   zone west, train free_run: RMSE 0.4421 K, CV(RMSE) 2.255 %, NMBE +0.1419 % (n 1343)
#   zone west, train ahead_24h: RMSE 0.4058 K, CV(RMSE) 2.067 %, NMBE +0.0474 % (n 29952)
#   zone west, validate free_run: RMSE 0.5510 K, CV(RMSE) 2.704 %, NMBE -1.3921 % (n 671)
#   zone west, validate ahead_24h: RMSE 0.4809 K, CV(RMSE) 2.354 %, NMBE -0.4640 % (n 13824)
# parameter, value, 95 % interval, determined by the data:
#   C[core] = 1.51977e+06 J/K, [1.4635e+06, 1.5782e+06], determined
#   a[core] = 0.135673 m², [0.039634, 0.46443], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[core] = 0.243746 -, [0.2324, 0.25564], determined
#   C[core_mass] = 1.83052e+08 J/K, [1.605e+08, 2.0877e+08], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[core_mass] = 0.599318 m², [0.17753, 2.0232], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south] = 1.27073e+06 J/K, [1.2188e+06, 1.3249e+06], determined
#   a[south] = 0.547428 m², [0.42728, 0.70135], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[south] = 0.170454 -, [0.16152, 0.17989], determined
#   C[south_mass] = 1.80372e+08 J/K, [1.5112e+08, 2.1528e+08], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south_mass] = 3.30668 m², [2.8078, 3.8942], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east] = 722696 J/K, [6.9892e+05, 7.4728e+05], determined
#   a[east] = 0.813211 m², [0.72432, 0.91301], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[east] = 0.118319 -, [0.11298, 0.12391], determined
#   C[east_mass] = 4.1483e+07 J/K, [3.86e+07, 4.4581e+07], determined
#   a[east_mass] = 2.39708 m², [2.2405, 2.5646], determined
#   C[north] = 1.27673e+06 J/K, [1.2228e+06, 1.333e+06], determined
#   a[north] = 0.126252 m², [0.045365, 0.35137], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[north] = 0.20729 -, [0.19964, 0.21523], determined
#   C[north_mass] = 5.45491e+07 J/K, [5.1233e+07, 5.808e+07], determined
#   a[north_mass] = 3.68554 m², [3.4737, 3.9103], determined
#   C[west] = 679636 J/K, [6.5614e+05, 7.0398e+05], determined
#   a[west] = 0.02 m², [0.0001404, 2.8491], NOT DETERMINED: at a bound of its range
#   f[west] = 0.119657 -, [0.11441, 0.12514], determined
#   C[west_mass] = 1.78265e+07 J/K, [1.6832e+07, 1.888e+07], determined
#   a[west_mass] = 3.60564 m², [3.4828, 3.7328], determined
#   R[core–core_mass] = 0.00117718 K/W, [0.0011331, 0.001223], determined
#   R[core_mass–outdoor] = 0.00276216 K/W, [0.0023767, 0.0032102], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–outdoor] = 0.0172407 K/W, [0.01426, 0.020844], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–south_mass] = 0.00166373 K/W, [0.0015959, 0.0017345], determined
#   R[south_mass–outdoor] = 0.00322661 K/W, [0.0025048, 0.0041564], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–outdoor] = 0.0183178 K/W, [0.015625, 0.021475], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–east_mass] = 0.00215431 K/W, [0.0020635, 0.0022491], determined
#   R[east_mass–outdoor] = 0.0107889 K/W, [0.0095983, 0.012127], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–outdoor] = 0.0369647 K/W, [0.029313, 0.046613], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–north_mass] = 0.00149592 K/W, [0.0014434, 0.0015504], determined
#   R[north_mass–outdoor] = 0.00887241 K/W, [0.0079304, 0.0099263], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–outdoor] = 0.0269637 K/W, [0.021363, 0.034033], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–west_mass] = 0.00237956 K/W, [0.0022682, 0.0024964], determined
#   R[west_mass–outdoor] = 2 K/W, [1.995e-07, 2.005e+07], NOT DETERMINED: at a bound of its range
#   R[west–outdoor] = 0.0225572 K/W, [0.018892, 0.026934], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–south] = 1 K/W, [2.1795e-07, 4.5882e+06], NOT DETERMINED: at a bound of its range
#   R[core–east] = 1 K/W, [1.7174e-05, 58227], NOT DETERMINED: at a bound of its range
#   R[core–north] = 1 K/W, [1.7734e-06, 5.6387e+05], NOT DETERMINED: at a bound of its range
#   R[core–west] = 1 K/W, [5.7452e-06, 1.7406e+05], NOT DETERMINED: at a bound of its range
#   R[south–east] = 1 K/W, [3.6523e-05, 27380], NOT DETERMINED: at a bound of its range
#   R[east–north] = 1 K/W, [9.1028e-05, 10986], NOT DETERMINED: at a bound of its range
#   R[north–west] = 0.0304005 K/W, [0.022549, 0.040986], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–south] = 0.0113932 K/W, [0.010082, 0.012875], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
# WARNING: the data do not determine a[core], C[core_mass], a[core_mass], a[south], C[south_mass], a[south_mass], a[east], a[north], a[west], R[core_mass–outdoor], R[core–outdoor], R[south_mass–outdoor], R[south–outdoor], R[east_mass–outdoor], R[east–outdoor], R[north_mass–outdoor], R[north–outdoor], R[west_mass–outdoor], R[west–outdoor], R[core–south], R[core–east], R[core–north], R[core–west], R[south–east], R[east–north], R[north–west], R[west–south]: their values are the fit's, but others would fit as well
building:
  cp_air_j_per_kg_k: 1005.0
  cop: 3.5
  return_ratio: 0.0
  hvac_power_max_kw: 40.0
  initial_temp_c: 22.0
  nodes:
    core: {capacitance_j_per_k: 1519771.941009329, solar_aperture_m2: 0.13567344673625512, internal_gain_fraction: 0.24374565677622817}
    core_mass: {capacitance_j_per_k: 183052278.9745504, solar_aperture_m2: 0.5993178252011522}
    south: {capacitance_j_per_k: 1270734.1187621676, solar_aperture_m2: 0.5474280803383512, internal_gain_fraction: 0.17045368991446289}
    south_mass: {capacitance_j_per_k: 180371942.41919023, solar_aperture_m2: 3.3066832963920927}
    east: {capacitance_j_per_k: 722695.6004092166, solar_aperture_m2: 0.8132109878576961, internal_gain_fraction: 0.11831893389572806}
    east_mass: {capacitance_j_per_k: 41482976.138032846, solar_aperture_m2: 2.39707806076277}
    north: {capacitance_j_per_k: 1276727.268554389, solar_aperture_m2: 0.12625190135812733, internal_gain_fraction: 0.20729018398546808}
    north_mass: {capacitance_j_per_k: 54549076.997747116, solar_aperture_m2: 3.6855376577202055}
    west: {capacitance_j_per_k: 679635.759873876, solar_aperture_m2: 0.02000000000000001, internal_gain_fraction: 0.11965686458800541}
    west_mass: {capacitance_j_per_k: 17826461.086101316, solar_aperture_m2: 3.605639279361172}
  resistances_k_per_w:
  - [core, core_mass, 0.0011771781381806376]
  - [core_mass, outdoor, 0.0027621641572246726]
  - [core, outdoor, 0.017240746320317264]
  - [south, south_mass, 0.001663731241940258]
  - [south_mass, outdoor, 0.003226613632712397]
  - [south, outdoor, 0.018317772875511912]
  - [east, east_mass, 0.0021543094191853185]
  - [east_mass, outdoor, 0.010788935748810433]
  - [east, outdoor, 0.03696467447206766]
  - [north, north_mass, 0.001495916757592278]
  - [north_mass, outdoor, 0.008872407839016048]
  - [north, outdoor, 0.026963743454647273]
  - [west, west_mass, 0.002379557140318238]
  - [west_mass, outdoor, 1.9999999999999998]
  - [west, outdoor, 0.022557209648569186]
  - [core, south, 1.0]
  - [core, east, 1.0]
  - [core, north, 1.0]
  - [core, west, 1.0]
  - [south, east, 1.0]
  - [east, north, 1.0]
  - [north, west, 0.03040050063007561]
  - [west, south, 0.011393240864030634]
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
