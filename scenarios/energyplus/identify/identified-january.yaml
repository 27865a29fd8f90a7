# Identified by hvacsim identify (docs/identify.md)
# data: trace.csv of `hvacsim run scenarios/energyplus/identify/small-office-chicago-january-3w.yaml` (EnergyPlus, thermostat)
# template: 3r2c
# training: 2026-01-07T00:00:00-06:00 … 2026-01-20T23:45:00-06:00 (1344 samples)
# validation: 2026-01-21T00:00:00-06:00 … 2026-01-27T23:45:00-06:00 (672 samples)
# Jacobian rank 53 of 53 (parameters and unmeasured initial temperatures); residual standard deviation 0.6872 K
# train free run: RMSE 0.6845 K, CV(RMSE) 3.579 %, NMBE +0.1372 % (n 6715)
# train ahead 24h: RMSE 0.8268 K, CV(RMSE) 4.332 %, NMBE -0.0737 % (n 149760)
# validate free run: RMSE 1.1176 K, CV(RMSE) 5.824 %, NMBE -2.4374 % (n 3355)
# validate ahead 24h: RMSE 0.8857 K, CV(RMSE) 4.613 %, NMBE +0.0981 % (n 69120)
#   zone core, train free_run: RMSE 0.6468 K, CV(RMSE) 3.271 %, NMBE -0.0359 % (n 1343)
#   zone core, train ahead_24h: RMSE 0.7783 K, CV(RMSE) 3.944 %, NMBE -0.2683 % (n 29952)
#   zone core, validate free_run: RMSE 0.9819 K, CV(RMSE) 4.933 %, NMBE -2.5999 % (n 671)
#   zone core, validate ahead_24h: RMSE 0.7586 K, CV(RMSE) 3.808 %, NMBE -0.0275 % (n 13824)
#   zone south, train free_run: RMSE 0.6032 K, CV(RMSE) 3.140 %, NMBE -0.0927 % (n 1343)
#   zone south, train ahead_24h: RMSE 0.7356 K, CV(RMSE) 3.836 %, NMBE -0.2799 % (n 29952)
#   zone south, validate free_run: RMSE 0.9119 K, CV(RMSE) 4.728 %, NMBE -2.5551 % (n 671)
#   zone south, validate ahead_24h: RMSE 0.7506 K, CV(RMSE) 3.883 %, NMBE -0.0224 % (n 13824)
#   zone east, train free_run: RMSE 0.7515 K, CV(RMSE) 3.981 %, NMBE +0.3243 % (n 1343)
#   zone east, train ahead_24h: RMSE 0.8970 K, CV(RMSE) 4.760 %, NMBE -0.0188 % (n 29952)
#   zone east, validate free_run: RMSE 1.2312 K, CV(RMSE) 6.521 %, NMBE -2.6342 % (n 671)
#   zone east, validate ahead_24h: RMSE 0.9885 K, CV(RMSE) 5.230 %, NMBE -0.1838 % (n 13824)
#   zone north, train free_run: RMSE 0.6602 K, CV(RMSE) 3.524 %, NMBE +0.1942 % (n 1343)
#   zone north, train ahead_24h: RMSE 0.8377 K, CV(RMSE) 4.476 %, NMBE +0.1073 % (n 29952)
#   zone north, validate free_run: RMSE 1.1238 K, CV(RMSE) 5.977 %, NMBE -2.0378 % (n 671)
#   zone north, validate ahead_24h: RMSE 0.8290 K, CV(RMSE) 4.407 %, NMBE +0.6767 % (n 13824)
#   zone west, train free_run: RMSE 0.7482 K, CV(RMSE) 3.937 %, NMBE +0.3079 % (n 1343)
#   zone west, train ahead_24h: RMSE 0.8744 K, CV(RMSE) 4.611 %, NMBE +0.1041 % (n 29952)
#   zone west, validate free_run: RMSE 1.2928 K, CV(RMSE) 6.796 %, NMBE -2.3622 % (n 671)
#   zone west, validate ahead_24h: RMSE 1.0579 K, CV(RMSE) 5.556 %, NMBE +0.0602 % (n 13824)
# parameter, value, 95 % interval, determined by the data:
#   C[core] = 1.23601e+06 J/K, [9.422e+05, 1.6214e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[core] = 0.0200713 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[core] = 0.388332 -, [0.33018, 0.45673], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[core_mass] = 6.06346e+07 J/K, [5.0714e+07, 7.2496e+07], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[core_mass] = 0.0272834 m², unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south] = 932766 J/K, [7.9759e+05, 1.0909e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south] = 3.95288 m², [2.4873, 6.2821], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[south] = 0.031053 -, [0.0065508, 0.1472], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[south_mass] = 3.79346e+06 J/K, [1.5819e+06, 9.0968e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[south_mass] = 12.4117 m², [3.8553, 39.958], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east] = 717500 J/K, [6.3699e+05, 8.0818e+05], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[east] = 3.76436 m², [2.7, 5.2483], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[east] = 0.23906 -, [0.19982, 0.28601], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[east_mass] = 3.11432e+07 J/K, [2.2589e+07, 4.2938e+07], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[east_mass] = 8.12783 m², [3.7874, 17.443], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[north] = 1.35425e+06 J/K, [1.2479e+06, 1.4697e+06], determined
#   a[north] = 0.93249 m², [0.22837, 3.8076], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[north] = 0.125503 -, [0.090271, 0.17449], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[north_mass] = 9.27678e+08 J/K, [9.3628e+07, 9.1915e+09], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[north_mass] = 173.506 m², [10.117, 2975.5], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[west] = 693293 J/K, [6.1772e+05, 7.7811e+05], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[west] = 0.0379125 m², [6.781e-18, 2.1197e+14], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   f[west] = 0.250822 -, [0.21693, 0.29001], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   C[west_mass] = 6.19358e+06 J/K, [4.2986e+06, 8.9239e+06], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   a[west_mass] = 9.76595 m², [6.1486, 15.511], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–core_mass] = 0.000560814 K/W, [0.00049204, 0.0006392], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core_mass–outdoor] = 0.235874 K/W, [7.1552e-07, 77757], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–outdoor] = 0.870188 K/W, [2.0113e-18, 3.7649e+17], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–south_mass] = 0.00610245 K/W, [0.0021936, 0.016977], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south_mass–outdoor] = 0.0104027 K/W, [0.001678, 0.06449], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–outdoor] = 0.0463812 K/W, [0.002419, 0.88932], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–east_mass] = 0.00200124 K/W, [0.0015614, 0.0025649], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east_mass–outdoor] = 0.0069132 K/W, [0.0047673, 0.010025], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–outdoor] = 0.728891 K/W, [1.3574e-09, 3.9139e+08], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–north_mass] = 0.00247897 K/W, [0.002002, 0.0030696], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north_mass–outdoor] = 0.00113453 K/W, [8.3408e-05, 0.015432], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–outdoor] = 0.0136657 K/W, [0.010638, 0.017556], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–west_mass] = 0.00269527 K/W, [0.0020188, 0.0035983], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west_mass–outdoor] = 0.00601767 K/W, [0.0030028, 0.01206], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–outdoor] = 0.568485 K/W, [1.1297e-14, 2.8608e+13], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–south] = 0.000691036 K/W, [0.00049698, 0.00096086], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–east] = 0.921069 K/W, unbounded, NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–north] = 0.00140501 K/W, [0.0010144, 0.0019459], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[core–west] = 0.00137612 K/W, [0.0010071, 0.0018803], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[south–east] = 0.00120016 K/W, [0.00089942, 0.0016015], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[east–north] = 0.00130864 K/W, [0.0010313, 0.0016606], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[north–west] = 0.00160194 K/W, [0.0012531, 0.0020479], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
#   R[west–south] = 0.00298961 K/W, [0.0018211, 0.004908], NOT DETERMINED: its 95 % interval exceeds ±10% of the value
# WARNING: the data do not determine C[core], a[core], f[core], C[core_mass], a[core_mass], C[south], a[south], f[south], C[south_mass], a[south_mass], C[east], a[east], f[east], C[east_mass], a[east_mass], a[north], f[north], C[north_mass], a[north_mass], C[west], a[west], f[west], C[west_mass], a[west_mass], R[core–core_mass], R[core_mass–outdoor], R[core–outdoor], R[south–south_mass], R[south_mass–outdoor], R[south–outdoor], R[east–east_mass], R[east_mass–outdoor], R[east–outdoor], R[north–north_mass], R[north_mass–outdoor], R[north–outdoor], R[west–west_mass], R[west_mass–outdoor], R[west–outdoor], R[core–south], R[core–east], R[core–north], R[core–west], R[south–east], R[east–north], R[north–west], R[west–south]: their values are the fit's, but others would fit as well
building:
  cp_air_j_per_kg_k: 1005.0
  cop: 3.5
  return_ratio: 0.0
  hvac_power_max_kw: 40.0
  initial_temp_c: 22.0
  nodes:
    core: {capacitance_j_per_k: 1236010.764837737, solar_aperture_m2: 0.020071321204959604, internal_gain_fraction: 0.38833202838587766}
    core_mass: {capacitance_j_per_k: 60634629.792640716, solar_aperture_m2: 0.02728342553610696}
    south: {capacitance_j_per_k: 932766.208545863, solar_aperture_m2: 3.9528829066563387, internal_gain_fraction: 0.0310529854620363}
    south_mass: {capacitance_j_per_k: 3793464.2323978497, solar_aperture_m2: 12.41170013548957}
    east: {capacitance_j_per_k: 717499.6836925755, solar_aperture_m2: 3.7643636138314647, internal_gain_fraction: 0.23905972241583423}
    east_mass: {capacitance_j_per_k: 31143235.143692356, solar_aperture_m2: 8.12783182851355}
    north: {capacitance_j_per_k: 1354245.0796942464, solar_aperture_m2: 0.9324897698662389, internal_gain_fraction: 0.12550333520248544}
    north_mass: {capacitance_j_per_k: 927678050.7780567, solar_aperture_m2: 173.50584188811777}
    west: {capacitance_j_per_k: 693292.9882667135, solar_aperture_m2: 0.037912472746251036, internal_gain_fraction: 0.25082228402602014}
    west_mass: {capacitance_j_per_k: 6193579.157642644, solar_aperture_m2: 9.7659492462679}
  resistances_k_per_w:
  - [core, core_mass, 0.0005608136064968988]
  - [core_mass, outdoor, 0.2358737279696743]
  - [core, outdoor, 0.8701881432909986]
  - [south, south_mass, 0.006102447399667461]
  - [south_mass, outdoor, 0.010402672357425409]
  - [south, outdoor, 0.046381184661808204]
  - [east, east_mass, 0.002001237637607491]
  - [east_mass, outdoor, 0.0069132006384608055]
  - [east, outdoor, 0.7288913176660189]
  - [north, north_mass, 0.002478974489474791]
  - [north_mass, outdoor, 0.0011345318578517333]
  - [north, outdoor, 0.013665742184165478]
  - [west, west_mass, 0.002695272925379384]
  - [west_mass, outdoor, 0.006017673295321272]
  - [west, outdoor, 0.5684848318887231]
  - [core, south, 0.0006910356859576864]
  - [core, east, 0.9210688713230957]
  - [core, north, 0.0014050131823628738]
  - [core, west, 0.0013761190424253628]
  - [south, east, 0.0012001639115115379]
  - [east, north, 0.0013086388655938754]
  - [north, west, 0.001601940228367271]
  - [west, south, 0.002989613487883893]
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
