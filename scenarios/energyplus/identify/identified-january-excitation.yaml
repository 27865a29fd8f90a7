# Identified by hvacsim identify (docs/identify.md)
# data: trace.csv of small-office-chicago-january-3w-excitation.yaml (docs/identify.md, "Identified on an excitation experiment")
# template: 3r2c
# options: --starts 1 --seed 0 --loss linear --couple core:south --couple core:east --couple core:north --couple core:west --couple south:east --couple east:north --couple north:west --couple west:south
# training: 2026-01-07T00:00:00-06:00 … 2026-01-20T23:45:00-06:00 (1344 samples)
# validation: 2026-01-21T00:00:00-06:00 … 2026-01-27T23:45:00-06:00 (672 samples)
# Jacobian rank 53 of 53 (parameters and unmeasured initial temperatures); residual standard deviation 0.6598 K
# train free run: RMSE 0.6572 K, CV(RMSE) 3.072 %, NMBE +0.0107 % (n 6715)
# train ahead 24h: RMSE 0.7241 K, CV(RMSE) 3.386 %, NMBE -0.1353 % (n 149760)
# validate free run: RMSE 0.7996 K, CV(RMSE) 3.732 %, NMBE +0.6465 % (n 3355)
# validate ahead 24h: RMSE 0.7778 K, CV(RMSE) 3.641 %, NMBE +0.3559 % (n 69120)
#   zone core, train free_run: RMSE 0.4862 K, CV(RMSE) 2.419 %, NMBE +0.0722 % (n 1343)
#   zone core, train ahead_24h: RMSE 0.5283 K, CV(RMSE) 2.639 %, NMBE -0.1372 % (n 29952)
#   zone core, validate free_run: RMSE 0.5935 K, CV(RMSE) 2.966 %, NMBE +0.7343 % (n 671)
#   zone core, validate ahead_24h: RMSE 0.5170 K, CV(RMSE) 2.586 %, NMBE +0.5418 % (n 13824)
#   zone south, train free_run: RMSE 0.7006 K, CV(RMSE) 3.166 %, NMBE -0.0068 % (n 1343)
#   zone south, train ahead_24h: RMSE 0.7713 K, CV(RMSE) 3.482 %, NMBE -0.0367 % (n 29952)
#   zone south, validate free_run: RMSE 1.0421 K, CV(RMSE) 4.738 %, NMBE +1.8663 % (n 671)
#   zone south, validate ahead_24h: RMSE 0.9075 K, CV(RMSE) 4.166 %, NMBE +0.7983 % (n 13824)
#   zone east, train free_run: RMSE 0.6867 K, CV(RMSE) 3.248 %, NMBE +0.0322 % (n 1343)
#   zone east, train ahead_24h: RMSE 0.7334 K, CV(RMSE) 3.464 %, NMBE -0.1892 % (n 29952)
#   zone east, validate free_run: RMSE 0.7641 K, CV(RMSE) 3.562 %, NMBE -0.0991 % (n 671)
#   zone east, validate ahead_24h: RMSE 0.8359 K, CV(RMSE) 3.909 %, NMBE -0.1014 % (n 13824)
#   zone north, train free_run: RMSE 0.6809 K, CV(RMSE) 3.066 %, NMBE -0.0272 % (n 1343)
#   zone north, train ahead_24h: RMSE 0.7755 K, CV(RMSE) 3.495 %, NMBE -0.1905 % (n 29952)
#   zone north, validate free_run: RMSE 0.7682 K, CV(RMSE) 3.490 %, NMBE -0.2060 % (n 671)
#   zone north, validate ahead_24h: RMSE 0.8235 K, CV(RMSE) 3.731 %, NMBE +0.0223 % (n 13824)
#   zone west, train free_run: RMSE 0.7048 K, CV(RMSE) 3.299 %, NMBE -0.0107 % (n 1343)
#   zone west, train ahead_24h: RMSE 0.7802 K, CV(RMSE) 3.644 %, NMBE -0.1250 % (n 29952)
#   zone west, validate free_run: RMSE 0.7647 K, CV(RMSE) 3.540 %, NMBE +0.9358 % (n 671)
#   zone west, validate ahead_24h: RMSE 0.7462 K, CV(RMSE) 3.457 %, NMBE +0.5317 % (n 13824)
# parameter, value, 95 % interval, determined by the data:
#   C[core] = 1.60943e+06 J/K, [1.5397e+06, 1.6823e+06], determined
#   a[core] = 0.02 m², [6.354e-13, 6.2952e+08], NOT DETERMINED: at a bound of its range
#   f[core] = 0.29492 -, [0.27869, 0.3121], determined
#   C[core_mass] = 4.22256e+07 J/K, [3.4773e+07, 5.1275e+07], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[core_mass] = 6.1238 m², [4.3469, 8.627], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south] = 1.45173e+06 J/K, [1.4111e+06, 1.4935e+06], determined
#   a[south] = 6.57243 m², [6.1274, 7.0498], determined
#   f[south] = 0.147203 -, [0.13367, 0.1621], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south_mass] = 1.0683e+08 J/K, [8.5284e+07, 1.3382e+08], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south_mass] = 7.7115 m², [4.1088, 14.473], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east] = 827180 J/K, [8.0782e+05, 8.47e+05], determined
#   a[east] = 1.40127 m², [1.1273, 1.7419], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[east] = 0.0915877 -, [0.082483, 0.1017], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east_mass] = 1.04106e+08 J/K, [7.9944e+07, 1.3557e+08], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[east_mass] = 0.850029 m², [0.008581, 84.204], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[north] = 1.38591e+06 J/K, [1.3488e+06, 1.4241e+06], determined
#   a[north] = 0.02 m², [2.9235e-12, 1.3682e+08], NOT DETERMINED: at a bound of its range
#   f[north] = 0.241867 -, [0.22746, 0.25718], determined
#   C[north_mass] = 1.52248e+08 J/K, [1.2492e+08, 1.8556e+08], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[north_mass] = 0.02 m², unbounded, NOT DETERMINED: at a bound of its range
#   C[west] = 842449 J/K, [8.2061e+05, 8.6487e+05], determined
#   a[west] = 0.256294 m², [0.081047, 0.81047], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[west] = 0.140773 -, [0.13141, 0.15081], determined
#   C[west_mass] = 1.77009e+08 J/K, [1.1454e+08, 2.7354e+08], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[west_mass] = 14.3363 m², [6.6212, 31.041], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–core_mass] = 0.00121006 K/W, [0.0011473, 0.0012762], determined
#   R[core_mass–outdoor] = 0.02149 K/W, [0.014632, 0.031561], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–outdoor] = 0.0244763 K/W, [0.018294, 0.032747], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–south_mass] = 0.00153904 K/W, [0.0014721, 0.0016091], determined
#   R[south_mass–outdoor] = 0.0544593 K/W, [0.01404, 0.21125], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–outdoor] = 0.00858832 K/W, [0.0078436, 0.0094037], determined
#   R[east–east_mass] = 0.00216002 K/W, [0.0020471, 0.0022791], determined
#   R[east_mass–outdoor] = 0.0551407 K/W, [0.021068, 0.14432], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–outdoor] = 0.0226211 K/W, [0.019766, 0.025888], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–north_mass] = 0.0012457 K/W, [0.0012004, 0.0012927], determined
#   R[north_mass–outdoor] = 0.0141596 K/W, [0.010825, 0.018522], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–outdoor] = 0.0175622 K/W, [0.015058, 0.020483], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–west_mass] = 0.00202043 K/W, [0.0019154, 0.0021313], determined
#   R[west_mass–outdoor] = 0.018817 K/W, [0.0086631, 0.040872], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–outdoor] = 0.0152761 K/W, [0.013863, 0.016833], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–south] = 0.0252244 K/W, [0.016769, 0.037943], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–east] = 0.0467821 K/W, [0.022261, 0.098312], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–north] = 0.0338712 K/W, [0.019137, 0.059951], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–west] = 1 K/W, [1.0319e-07, 9.691e+06], NOT DETERMINED: at a bound of its range
#   R[south–east] = 0.220046 K/W, [0.019593, 2.4713], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–north] = 0.0517432 K/W, [0.028896, 0.092654], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–west] = 1 K/W, [9.235e-06, 1.0828e+05], NOT DETERMINED: at a bound of its range
#   R[west–south] = 0.126664 K/W, [0.028709, 0.55883], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
# WARNING: the data do not determine a[core], C[core_mass], a[core_mass], f[south], C[south_mass], a[south_mass], a[east], f[east], C[east_mass], a[east_mass], a[north], C[north_mass], a[north_mass], a[west], C[west_mass], a[west_mass], R[core_mass–outdoor], R[core–outdoor], R[south_mass–outdoor], R[east_mass–outdoor], R[east–outdoor], R[north_mass–outdoor], R[north–outdoor], R[west_mass–outdoor], R[west–outdoor], R[core–south], R[core–east], R[core–north], R[core–west], R[south–east], R[east–north], R[north–west], R[west–south]: their values are the fit's, but others would fit as well
building:
  cp_air_j_per_kg_k: 1005.0
  cop: 3.5
  return_ratio: 0.0
  hvac_power_max_kw: 40.0
  initial_temp_c: 22.0
  nodes:
    core: {capacitance_j_per_k: 1609431.2799702697, solar_aperture_m2: 0.020000000005316824, internal_gain_fraction: 0.2949199257694731}
    core_mass: {capacitance_j_per_k: 42225612.02219809, solar_aperture_m2: 6.123800415444541}
    south: {capacitance_j_per_k: 1451734.3741109755, solar_aperture_m2: 6.572431818393897, internal_gain_fraction: 0.1472031427850423}
    south_mass: {capacitance_j_per_k: 106829927.35236046, solar_aperture_m2: 7.711500915640638}
    east: {capacitance_j_per_k: 827180.1223193794, solar_aperture_m2: 1.4012749495495516, internal_gain_fraction: 0.09158766886908078}
    east_mass: {capacitance_j_per_k: 104105543.99096324, solar_aperture_m2: 0.8500292854488218}
    north: {capacitance_j_per_k: 1385908.871318574, solar_aperture_m2: 0.020000000698403447, internal_gain_fraction: 0.24186731376166434}
    north_mass: {capacitance_j_per_k: 152248460.30410036, solar_aperture_m2: 0.020000004849318916}
    west: {capacitance_j_per_k: 842448.7817097622, solar_aperture_m2: 0.25629371860857125, internal_gain_fraction: 0.14077314940456953}
    west_mass: {capacitance_j_per_k: 177008632.76609612, solar_aperture_m2: 14.336265299321392}
  resistances_k_per_w:
  - [core, core_mass, 0.0012100601418677567]
  - [core_mass, outdoor, 0.02148998267456256]
  - [core, outdoor, 0.024476316770237636]
  - [south, south_mass, 0.001539042244185924]
  - [south_mass, outdoor, 0.054459294811332375]
  - [south, outdoor, 0.008588320915760653]
  - [east, east_mass, 0.002160022994583682]
  - [east_mass, outdoor, 0.0551407422388183]
  - [east, outdoor, 0.02262111707870065]
  - [north, north_mass, 0.001245698730403956]
  - [north_mass, outdoor, 0.01415959780951341]
  - [north, outdoor, 0.01756224185309521]
  - [west, west_mass, 0.002020428939577295]
  - [west_mass, outdoor, 0.018816977054115426]
  - [west, outdoor, 0.015276095479957572]
  - [core, south, 0.025224369658283147]
  - [core, east, 0.046782101826028245]
  - [core, north, 0.03387118647715249]
  - [core, west, 0.9999999988715238]
  - [south, east, 0.22004645880390086]
  - [east, north, 0.05174323286435687]
  - [north, west, 0.9999999999984169]
  - [west, south, 0.12666408797612058]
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
