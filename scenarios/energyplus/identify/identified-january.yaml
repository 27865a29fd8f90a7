# Identified by hvacsim identify (docs/identify.md)
# data: trace.csv of `hvacsim run scenarios/energyplus/identify/small-office-chicago-january-3w-smooth.yaml` (EnergyPlus, thermostat at a quarter of its default gains)
# template: 2r2c
# command: hvacsim identify RUN/trace.csv --building 2r2c --couple core:south --couple core:east
#   --couple core:north --couple core:west --couple south:east --couple east:north --couple
#   north:west --couple west:south --train 2026-01-07T00:00-06:00/2026-01-21T00:00-06:00
#   --validate 2026-01-21T00:00-06:00/2026-01-28T00:00-06:00 --starts 1 -o identified-january.yaml
#   (docs/identify.md)
# training: 2026-01-07T00:00:00-06:00 … 2026-01-20T23:45:00-06:00 (1344 samples)
# validation: 2026-01-21T00:00:00-06:00 … 2026-01-27T23:45:00-06:00 (672 samples)
# Jacobian rank 48 of 48 (parameters and unmeasured initial temperatures); residual standard deviation 0.3990 K
# train free run: RMSE 0.3975 K, CV(RMSE) 2.105 %, NMBE +0.0010 % (n 6715)
# train ahead 24h: RMSE 0.5946 K, CV(RMSE) 3.156 %, NMBE -0.0319 % (n 149760)
# validate free run: RMSE 0.4970 K, CV(RMSE) 2.620 %, NMBE -0.7156 % (n 3355)
# validate ahead 24h: RMSE 0.5206 K, CV(RMSE) 2.741 %, NMBE -0.2904 % (n 69120)
#   zone core, train free_run: RMSE 0.5173 K, CV(RMSE) 2.634 %, NMBE -0.0261 % (n 1343)
#   zone core, train ahead_24h: RMSE 0.6728 K, CV(RMSE) 3.434 %, NMBE -0.0810 % (n 29952)
#   zone core, validate free_run: RMSE 0.6114 K, CV(RMSE) 3.093 %, NMBE -0.6289 % (n 671)
#   zone core, validate ahead_24h: RMSE 0.6161 K, CV(RMSE) 3.115 %, NMBE -0.3980 % (n 13824)
#   zone south, train free_run: RMSE 0.4499 K, CV(RMSE) 2.356 %, NMBE +0.0492 % (n 1343)
#   zone south, train ahead_24h: RMSE 0.6224 K, CV(RMSE) 3.266 %, NMBE -0.0415 % (n 29952)
#   zone south, validate free_run: RMSE 0.4120 K, CV(RMSE) 2.153 %, NMBE -0.1378 % (n 671)
#   zone south, validate ahead_24h: RMSE 0.5064 K, CV(RMSE) 2.641 %, NMBE -0.3542 % (n 13824)
#   zone east, train free_run: RMSE 0.3553 K, CV(RMSE) 1.919 %, NMBE -0.0488 % (n 1343)
#   zone east, train ahead_24h: RMSE 0.5856 K, CV(RMSE) 3.167 %, NMBE +0.0115 % (n 29952)
#   zone east, validate free_run: RMSE 0.5222 K, CV(RMSE) 2.814 %, NMBE -1.6397 % (n 671)
#   zone east, validate ahead_24h: RMSE 0.4893 K, CV(RMSE) 2.631 %, NMBE -0.5112 % (n 13824)
#   zone north, train free_run: RMSE 0.2990 K, CV(RMSE) 1.611 %, NMBE +0.1264 % (n 1343)
#   zone north, train ahead_24h: RMSE 0.5401 K, CV(RMSE) 2.915 %, NMBE +0.1159 % (n 29952)
#   zone north, validate free_run: RMSE 0.4560 K, CV(RMSE) 2.447 %, NMBE -0.9247 % (n 671)
#   zone north, validate ahead_24h: RMSE 0.4679 K, CV(RMSE) 2.506 %, NMBE -0.1320 % (n 13824)
#   zone west, train free_run: RMSE 0.3234 K, CV(RMSE) 1.741 %, NMBE -0.0956 % (n 1343)
#   zone west, train ahead_24h: RMSE 0.5416 K, CV(RMSE) 2.921 %, NMBE -0.1609 % (n 29952)
#   zone west, validate free_run: RMSE 0.4594 K, CV(RMSE) 2.457 %, NMBE -0.2775 % (n 671)
#   zone west, validate ahead_24h: RMSE 0.5105 K, CV(RMSE) 2.725 %, NMBE -0.0502 % (n 13824)
# parameter, value, 95 % interval, determined by the data:
#   C[core] = 2.35397e+06 J/K, [1.8961e+06, 2.9224e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[core] = 0.0200199 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[core] = 0.674555 -, [0.6136, 0.74156], determined
#   C[core_mass] = 5.68383e+07 J/K, [4.9851e+07, 6.4805e+07], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[core_mass] = 2.58272 m², [0.71485, 9.3313], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south] = 645654 J/K, [1.8278e+05, 2.2807e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south] = 9.59782 m², [6.6139, 13.928], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[south] = 0.0940455 -, [0.044417, 0.19913], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south_mass] = 2.76521e+09 J/K, [8.5381e+05, 8.9555e+12], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south_mass] = 0.0483429 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east] = 1.53925e+06 J/K, [8.1639e+05, 2.9022e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[east] = 0.02 m², unbounded, NOT DETERMINED: at a bound of its range
#   f[east] = 0.163177 -, [0.068251, 0.39013], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east_mass] = 6.98477e+08 J/K, [3.6731e+06, 1.3282e+11], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[east_mass] = 0.0203357 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[north] = 24320 J/K, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[north] = 0.02 m², unbounded, NOT DETERMINED: at a bound of its range
#   f[north] = 0.0349425 -, [0.00022677, 5.3843], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[north_mass] = 5.28464e+07 J/K, [2572.1, 1.0858e+12], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[north_mass] = 0.0269133 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[west] = 25637.1 J/K, [3.6203e-17, 1.8155e+25], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[west] = 0.0200002 m², unbounded, NOT DETERMINED: at a bound of its range
#   f[west] = 0.142721 -, [0.07786, 0.26162], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[west_mass] = 1.48809e+07 J/K, [1.2306e+07, 1.7995e+07], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[west_mass] = 24.4679 m², [19.694, 30.399], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–core_mass] = 0.000427263 K/W, [0.00038612, 0.00047279], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core_mass–outdoor] = 0.009931 K/W, [0.0081404, 0.012115], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–south_mass] = 0.00253698 K/W, [0.0018435, 0.0034913], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south_mass–outdoor] = 0.00246848 K/W, [3.5702e-08, 170.67], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–east_mass] = 0.00209721 K/W, [0.0011525, 0.0038165], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east_mass–outdoor] = 0.3723 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–north_mass] = 0.00761195 K/W, [0.00051091, 0.11341], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north_mass–outdoor] = 0.00179879 K/W, [5.8517e-09, 552.94], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–west_mass] = 0.00122886 K/W, [0.0010448, 0.0014454], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west_mass–outdoor] = 0.00311695 K/W, [0.0026122, 0.0037192], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–south] = 0.000655478 K/W, [0.00044312, 0.00096961], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–east] = 1 K/W, unbounded, NOT DETERMINED: at a bound of its range
#   R[core–north] = 0.00116239 K/W, [0.00043573, 0.0031009], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–west] = 0.998978 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–east] = 0.99995 K/W, unbounded, NOT DETERMINED: at a bound of its range
#   R[east–north] = 0.0001 K/W, [4.5027e-05, 0.00022209], NOT DETERMINED: at a bound of its range
#   R[north–west] = 0.000215955 K/W, [0.00015342, 0.00030398], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–south] = 0.000187509 K/W, [0.00014232, 0.00024704], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
# WARNING: the data do not determine C[core], a[core], C[core_mass], a[core_mass], C[south], a[south], f[south], C[south_mass], a[south_mass], C[east], a[east], f[east], C[east_mass], a[east_mass], C[north], a[north], f[north], C[north_mass], a[north_mass], C[west], a[west], f[west], C[west_mass], a[west_mass], R[core–core_mass], R[core_mass–outdoor], R[south–south_mass], R[south_mass–outdoor], R[east–east_mass], R[east_mass–outdoor], R[north–north_mass], R[north_mass–outdoor], R[west–west_mass], R[west_mass–outdoor], R[core–south], R[core–east], R[core–north], R[core–west], R[south–east], R[east–north], R[north–west], R[west–south]: their values are the fit's, but others would fit as well
building:
  cp_air_j_per_kg_k: 1005.0
  cop: 3.5
  return_ratio: 0.0
  hvac_power_max_kw: 40.0
  initial_temp_c: 22.0
  nodes:
    core: {capacitance_j_per_k: 2353974.3050362635, solar_aperture_m2: 0.020019870411006255, internal_gain_fraction: 0.6745547331987062}
    core_mass: {capacitance_j_per_k: 56838319.850507446, solar_aperture_m2: 2.582721645613047}
    south: {capacitance_j_per_k: 645654.0615499157, solar_aperture_m2: 9.597818916255152, internal_gain_fraction: 0.09404552032412437}
    south_mass: {capacitance_j_per_k: 2765207077.0113316, solar_aperture_m2: 0.04834287920096107}
    east: {capacitance_j_per_k: 1539251.4602227653, solar_aperture_m2: 0.020000000000532644, internal_gain_fraction: 0.1631768580015499}
    east_mass: {capacitance_j_per_k: 698477126.1075975, solar_aperture_m2: 0.020335709190603138}
    north: {capacitance_j_per_k: 24320.025424242318, solar_aperture_m2: 0.020000000145725637, internal_gain_fraction: 0.034942518827943574}
    north_mass: {capacitance_j_per_k: 52846390.42368559, solar_aperture_m2: 0.02691330802914672}
    west: {capacitance_j_per_k: 25637.06831759584, solar_aperture_m2: 0.020000184224628882, internal_gain_fraction: 0.14272135542569223}
    west_mass: {capacitance_j_per_k: 14880933.618105937, solar_aperture_m2: 24.4678774688316}
  resistances_k_per_w:
  - [core, core_mass, 0.00042726281187944153]
  - [core_mass, outdoor, 0.009930997244938681]
  - [south, south_mass, 0.0025369815822287854]
  - [south_mass, outdoor, 0.0024684765391521177]
  - [east, east_mass, 0.002097214340757993]
  - [east_mass, outdoor, 0.3723001139728854]
  - [north, north_mass, 0.0076119498283339195]
  - [north_mass, outdoor, 0.0017987879033315283]
  - [west, west_mass, 0.001228861572129149]
  - [west_mass, outdoor, 0.0031169506709621433]
  - [core, south, 0.0006554780270763181]
  - [core, east, 0.9999999570496196]
  - [core, north, 0.001162387396018275]
  - [core, west, 0.9989783675017733]
  - [south, east, 0.999950117781168]
  - [east, north, 0.00010000000000000026]
  - [north, west, 0.00021595488696962722]
  - [west, south, 0.0001875089850923317]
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
