# Daily cost against battery size for three PV ratings: 3 × 3 = 9 paper days.
#   hvacsim sweep scenarios/sweeps/battery-pv.yaml --workers 2    (2–3 minutes on 2 cores)
# Writes results/battery-pv/: summary.csv and sweep.png (total_cost against
# battery.capacity_kwh, one line per pv.rated_kw), drawn because the sweep is a grid of
# two numeric parameters.
name: battery-pv
description: "Pattern 2: daily cost against battery capacity, one line per PV rating"
base: ../paper-occupancy-2.yaml
grid:
  battery.capacity_kwh: [3.0, 6.0, 12.0]
  pv.rated_kw: [0.0, 4.0, 8.0]
