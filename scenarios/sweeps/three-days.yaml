# Three consecutive paper days, each starting where the previous one ended.
#   hvacsim sweep scenarios/sweeps/three-days.yaml     (about 2 minutes)
# chain: true runs the cases in order; each day's building.nodes.<n>.initial_temp_c and
# battery.soc_initial are the previous day's final state (its kpis.json final_state).
# Day 1 starts from the base scenario's 23.5 °C and 25 % SOC. The built-in weather
# repeats the same summer day; each day draws its own forecast error (seeds 7, 8, 9).
name: three-days
description: Pattern 2 with battery and PV, 15–17 July, state carried from day to day
base: ../paper-occupancy-2.yaml
chain: true
zip:
  time.start: ["2026-07-15 00:00", "2026-07-16 00:00", "2026-07-17 00:00"]
  forecast_error.seed: [7, 8, 9]
