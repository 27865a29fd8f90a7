# The source paper's Table I on the calibrated paper building (inputs FITTED to Table I by
# scripts/calibrate_paper.py, not published; README.md here says which are which).
#   hvacsim sweep scenarios/paper-calibrated/table.yaml   (writes results/paper-calibrated-table/)
# Each case is paper-calibrated-2-pv.yaml with the overrides below, which make it the same
# scenario as paper-calibrated-<pattern>-<system>.yaml in this folder.
name: paper-calibrated-table
description: The paper's six cases on the building fitted to Table I, daily cost by occupancy pattern and system
base: paper-calibrated-2-pv.yaml

cases:
  - id: paper-calibrated-1-loads
    label: pattern 1, loads
    tags: {occupancy: pattern 1 (night), system: Loads}
    set:
      name: paper-calibrated-1-loads
      occupancy.occupied: [["00:00", "06:00"], ["18:00", "24:00"]]
      loads.csv: loads-pattern-1.csv
      pv: null
      battery: null
  - id: paper-calibrated-1-battery
    label: pattern 1, loads + battery
    tags: {occupancy: pattern 1 (night), system: Loads + Battery}
    set:
      name: paper-calibrated-1-battery
      occupancy.occupied: [["00:00", "06:00"], ["18:00", "24:00"]]
      loads.csv: loads-pattern-1.csv
      pv: null
  - id: paper-calibrated-1-pv
    label: pattern 1, loads + battery + PV
    tags: {occupancy: pattern 1 (night), system: Loads + Battery + PV}
    set:
      name: paper-calibrated-1-pv
      occupancy.occupied: [["00:00", "06:00"], ["18:00", "24:00"]]
      loads.csv: loads-pattern-1.csv
  - id: paper-calibrated-2-loads
    label: pattern 2, loads
    tags: {occupancy: pattern 2 (day), system: Loads}
    set: {name: paper-calibrated-2-loads, pv: null, battery: null}
  - id: paper-calibrated-2-battery
    label: pattern 2, loads + battery
    tags: {occupancy: pattern 2 (day), system: Loads + Battery}
    set: {name: paper-calibrated-2-battery, pv: null}
  - id: paper-calibrated-2-pv
    label: pattern 2, loads + battery + PV
    tags: {occupancy: pattern 2 (day), system: Loads + Battery + PV}

pivot:
  rows: occupancy
  columns: system
  metric: total_cost
  format: ".2f"
  title: "Daily cost (USD) of the calibrated building beside the paper's Table I"
  reference:
    name: paper
    values:
      pattern 1 (night): {Loads: 3.54, Loads + Battery: 3.38, Loads + Battery + PV: 1.97}
      pattern 2 (day): {Loads: 3.98, Loads + Battery: 3.82, Loads + Battery + PV: 2.41}
