# An example year: 365 consecutive days, each starting where the previous one ended.
#   hvacsim sweep scenarios/sweeps/year-2026.yaml      (about 4 hours: the days run in
#   order, one at a time; a killed run picks up at the first unfinished day)
# The days come from a sequence {start, step, count}; chain: true carries every node's
# temperature and the battery's SOC from each day's end into the next day's start.
# A fixed UTC−8 offset (Pacific standard time all year) keeps the days 24 hours long, so
# that each one starts exactly where the previous one ended; in America/Los_Angeles the
# two daylight-saving days would be 23 and 25 hours long (the sweep log warns of such a
# jump). The TOU hours are then standard time. The built-in weather is the same summer
# day all year: put a weather CSV file (weather.csv) in the base for real seasons. Each
# day draws its own forecast error (seeds 1 … 365).
name: year-2026
description: Pattern 2 with battery and PV, every day of 2026, state carried from day to day
base: ../paper-occupancy-2.yaml
chain: true
set:
  time.timezone: Etc/GMT+8
zip:
  time.start: {start: "2026-01-01 00:00", step: 1d, count: 365}
  forecast_error.seed: {start: 1, step: 1, count: 365}
