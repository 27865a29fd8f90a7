# Identified by hvacsim identify (docs/identify.md)
# data: trace.csv of `hvacsim run scenarios/energyplus/identify/small-office-chicago-july-3w-smooth.yaml` (EnergyPlus, thermostat at a quarter of its default gains)
# template: 3r2c
# command: hvacsim identify RUN/trace.csv --building 3r2c --couple core:south --couple core:east
#   --couple core:north --couple core:west --couple south:east --couple east:north --couple
#   north:west --couple west:south --train 2026-07-01T00:00-05:00/2026-07-15T00:00-05:00
#   --validate 2026-07-15T00:00-05:00/2026-07-22T00:00-05:00 --starts 3 -o identified-july.yaml
#   (docs/identify.md)
# training: 2026-07-01T00:00:00-05:00 … 2026-07-14T23:45:00-05:00 (1344 samples)
# validation: 2026-07-15T00:00:00-05:00 … 2026-07-21T23:45:00-05:00 (672 samples)
# Jacobian rank 53 of 53 (parameters and unmeasured initial temperatures); residual standard deviation 0.2417 K
# train free run: RMSE 0.2408 K, CV(RMSE) 0.973 %, NMBE +0.0009 % (n 6715)
# train ahead 24h: RMSE 0.2939 K, CV(RMSE) 1.188 %, NMBE -0.1421 % (n 149760)
# validate free run: RMSE 0.2970 K, CV(RMSE) 1.168 %, NMBE +0.2038 % (n 3355)
# validate ahead 24h: RMSE 0.3341 K, CV(RMSE) 1.310 %, NMBE +0.3315 % (n 69120)
#   zone core, train free_run: RMSE 0.2060 K, CV(RMSE) 0.839 %, NMBE +0.0218 % (n 1343)
#   zone core, train ahead_24h: RMSE 0.2686 K, CV(RMSE) 1.094 %, NMBE -0.2050 % (n 29952)
#   zone core, validate free_run: RMSE 0.2829 K, CV(RMSE) 1.130 %, NMBE -0.0345 % (n 671)
#   zone core, validate ahead_24h: RMSE 0.3375 K, CV(RMSE) 1.345 %, NMBE +0.2139 % (n 13824)
#   zone south, train free_run: RMSE 0.1747 K, CV(RMSE) 0.707 %, NMBE -0.0233 % (n 1343)
#   zone south, train ahead_24h: RMSE 0.2315 K, CV(RMSE) 0.938 %, NMBE -0.1312 % (n 29952)
#   zone south, validate free_run: RMSE 0.1814 K, CV(RMSE) 0.714 %, NMBE +0.1534 % (n 671)
#   zone south, validate ahead_24h: RMSE 0.2363 K, CV(RMSE) 0.927 %, NMBE +0.2276 % (n 13824)
#   zone east, train free_run: RMSE 0.3323 K, CV(RMSE) 1.344 %, NMBE -0.0100 % (n 1343)
#   zone east, train ahead_24h: RMSE 0.3776 K, CV(RMSE) 1.527 %, NMBE -0.1236 % (n 29952)
#   zone east, validate free_run: RMSE 0.4223 K, CV(RMSE) 1.655 %, NMBE +0.5122 % (n 671)
#   zone east, validate ahead_24h: RMSE 0.4457 K, CV(RMSE) 1.741 %, NMBE +0.5627 % (n 13824)
#   zone north, train free_run: RMSE 0.1806 K, CV(RMSE) 0.731 %, NMBE +0.0276 % (n 1343)
#   zone north, train ahead_24h: RMSE 0.2505 K, CV(RMSE) 1.014 %, NMBE -0.0853 % (n 29952)
#   zone north, validate free_run: RMSE 0.2006 K, CV(RMSE) 0.791 %, NMBE +0.3637 % (n 671)
#   zone north, validate ahead_24h: RMSE 0.2634 K, CV(RMSE) 1.036 %, NMBE +0.4861 % (n 13824)
#   zone west, train free_run: RMSE 0.2718 K, CV(RMSE) 1.086 %, NMBE -0.0111 % (n 1343)
#   zone west, train ahead_24h: RMSE 0.3175 K, CV(RMSE) 1.269 %, NMBE -0.1656 % (n 29952)
#   zone west, validate free_run: RMSE 0.3310 K, CV(RMSE) 1.285 %, NMBE +0.0236 % (n 671)
#   zone west, validate ahead_24h: RMSE 0.3471 K, CV(RMSE) 1.342 %, NMBE +0.1675 % (n 13824)
# parameter, value, 95 % interval, determined by the data:
#   C[core] = 2.34665e+06 J/K, [1.907e+06, 2.8877e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[core] = 0.448131 m², [0.13848, 1.4502], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[core] = 0.295658 -, [0.25849, 0.33816], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[core_mass] = 3e+09 J/K, [15698, 5.733e+14], NOT DETERMINED: at a bound of its range
#   a[core_mass] = 0.0236558 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south] = 824660 J/K, [5.4952e+05, 1.2376e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south] = 0.540323 m², [0.26024, 1.1219], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[south] = 0.190465 -, [0.16506, 0.21978], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south_mass] = 2.50131e+07 J/K, [1.6632e+07, 3.7617e+07], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south_mass] = 0.020035 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east] = 284310 J/K, [42115, 1.9193e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[east] = 0.0352192 m², [2.942e-08, 42162], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[east] = 0.0100017 -, [0.00027106, 0.36905], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east_mass] = 3.41682e+08 J/K, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[east_mass] = 121.291 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[north] = 30600.4 J/K, [1.5247e-08, 6.1412e+16], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[north] = 0.0332495 m², [1.0187e-12, 1.0852e+09], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[north] = 0.177706 -, [0.13953, 0.22633], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[north_mass] = 4.90667e+07 J/K, [3.5261e+07, 6.8278e+07], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[north_mass] = 0.0210321 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[west] = 403959 J/K, [3.283e+05, 4.9706e+05], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[west] = 0.02 m², [6.4204e-06, 62.301], NOT DETERMINED: at a bound of its range
#   f[west] = 0.0615336 -, [0.052075, 0.072711], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[west_mass] = 2.58888e+07 J/K, [4.3819e-09, 1.5296e+23], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[west_mass] = 76.8455 m², [3.0557e-15, 1.9325e+18], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–core_mass] = 0.00271227 K/W, [0.0019004, 0.003871], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core_mass–outdoor] = 0.492927 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–outdoor] = 1.99752 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–south_mass] = 0.00184128 K/W, [0.0015252, 0.0022229], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south_mass–outdoor] = 0.230603 K/W, [0.00018533, 286.94], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–outdoor] = 0.00904834 K/W, [0.0068329, 0.011982], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–east_mass] = 0.0124938 K/W, [0.0020555, 0.075939], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east_mass–outdoor] = 0.000390859 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–outdoor] = 0.168681 K/W, [0.0011036, 25.782], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–north_mass] = 0.000783845 K/W, [0.00064479, 0.00095289], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north_mass–outdoor] = 0.111476 K/W, [0.0011852, 10.485], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–outdoor] = 0.0208069 K/W, [0.0086089, 0.050288], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–west_mass] = 0.0215498 K/W, [0.0048959, 0.094854], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west_mass–outdoor] = 0.000903786 K/W, [3.5482e-20, 2.3021e+13], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–outdoor] = 1.98932 K/W, [3.3927e-12, 1.1664e+12], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–south] = 0.00157338 K/W, [0.00075707, 0.0032699], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–east] = 0.880789 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–north] = 0.000284172 K/W, [0.00016093, 0.00050181], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–west] = 0.981207 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–east] = 0.000616075 K/W, [0.00035441, 0.0010709], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–north] = 0.000426038 K/W, [0.00018503, 0.00098097], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–west] = 0.00104268 K/W, [0.00068847, 0.0015791], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–south] = 0.012084 K/W, [0.00070897, 0.20596], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
# WARNING: the data do not determine C[core], a[core], f[core], C[core_mass], a[core_mass], C[south], a[south], f[south], C[south_mass], a[south_mass], C[east], a[east], f[east], C[east_mass], a[east_mass], C[north], a[north], f[north], C[north_mass], a[north_mass], C[west], a[west], f[west], C[west_mass], a[west_mass], R[core–core_mass], R[core_mass–outdoor], R[core–outdoor], R[south–south_mass], R[south_mass–outdoor], R[south–outdoor], R[east–east_mass], R[east_mass–outdoor], R[east–outdoor], R[north–north_mass], R[north_mass–outdoor], R[north–outdoor], R[west–west_mass], R[west_mass–outdoor], R[west–outdoor], R[core–south], R[core–east], R[core–north], R[core–west], R[south–east], R[east–north], R[north–west], R[west–south]: their values are the fit's, but others would fit as well
building:
  cp_air_j_per_kg_k: 1005.0
  cop: 3.5
  return_ratio: 0.0
  hvac_power_max_kw: 40.0
  initial_temp_c: 22.0
  nodes:
    core: {capacitance_j_per_k: 2346647.9715331406, solar_aperture_m2: 0.4481308681911774, internal_gain_fraction: 0.2956577408706588}
    core_mass: {capacitance_j_per_k: 2999999999.999991, solar_aperture_m2: 0.023655833826258736}
    south: {capacitance_j_per_k: 824659.5103459711, solar_aperture_m2: 0.5403232589541699, internal_gain_fraction: 0.19046516963173368}
    south_mass: {capacitance_j_per_k: 25013052.737458616, solar_aperture_m2: 0.020034979396742945}
    east: {capacitance_j_per_k: 284309.6737236049, solar_aperture_m2: 0.03521924309684894, internal_gain_fraction: 0.010001677718792878}
    east_mass: {capacitance_j_per_k: 341682049.3095721, solar_aperture_m2: 121.2914524177858}
    north: {capacitance_j_per_k: 30600.357046167115, solar_aperture_m2: 0.03324954436604165, internal_gain_fraction: 0.17770595151487167}
    north_mass: {capacitance_j_per_k: 49066662.650552355, solar_aperture_m2: 0.021032097417389022}
    west: {capacitance_j_per_k: 403958.90454799286, solar_aperture_m2: 0.02000000002224308, internal_gain_fraction: 0.06153363884838337}
    west_mass: {capacitance_j_per_k: 25888839.23636804, solar_aperture_m2: 76.84546037765043}
  resistances_k_per_w:
  - [core, core_mass, 0.0027122729687906522]
  - [core_mass, outdoor, 0.4929265086871081]
  - [core, outdoor, 1.9975179412702766]
  - [south, south_mass, 0.0018412819927907404]
  - [south_mass, outdoor, 0.2306029147763364]
  - [south, outdoor, 0.009048338996410398]
  - [east, east_mass, 0.012493762725718381]
  - [east_mass, outdoor, 0.00039085912168209546]
  - [east, outdoor, 0.16868064467347504]
  - [north, north_mass, 0.0007838453575734268]
  - [north_mass, outdoor, 0.11147573806121121]
  - [north, outdoor, 0.020806944558431382]
  - [west, west_mass, 0.02154977509956683]
  - [west_mass, outdoor, 0.0009037857164583479]
  - [west, outdoor, 1.9893195483457746]
  - [core, south, 0.0015733785666866705]
  - [core, east, 0.8807886202182418]
  - [core, north, 0.0002841724872120293]
  - [core, west, 0.9812067155086575]
  - [south, east, 0.0006160751876033734]
  - [east, north, 0.0004260384254144688]
  - [north, west, 0.001042675739557783]
  - [west, south, 0.012084012896140247]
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
