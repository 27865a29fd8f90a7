# The source paper's Table I as a sweep: daily cost of the six paper cases,
# 2 occupancy patterns × {loads, loads + battery, loads + battery + PV}.
#   hvacsim sweep scenarios/paper-table.yaml      (writes results/paper-table/)
# Each case is paper-occupancy-2.yaml with the overrides below, which make it the same
# scenario as scenarios/<case id>.yaml (tests/unit/test_sweep_spec.py checks this).
# table.md pivots total_cost by the two tags and shows the paper's numbers beside ours.
name: paper-table
description: The paper's six cases, daily cost by occupancy pattern and system (Table I)
base: paper-occupancy-2.yaml            # loads + 6 kWh battery + 4 kW PV, pattern 2

cases:
  - id: paper-occupancy-1-loads
    label: pattern 1, loads
    tags: {occupancy: pattern 1 (night), system: Loads}
    set:
      occupancy.occupied: [["00:00", "06:00"], ["18:00", "24:00"]]
      pv: null
      battery: null
  - id: paper-occupancy-1-battery
    label: pattern 1, loads + battery
    tags: {occupancy: pattern 1 (night), system: Loads + Battery}
    set:
      occupancy.occupied: [["00:00", "06:00"], ["18:00", "24:00"]]
      pv: null
  - id: paper-occupancy-1
    label: pattern 1, loads + battery + PV
    tags: {occupancy: pattern 1 (night), system: Loads + Battery + PV}
    set:
      occupancy.occupied: [["00:00", "06:00"], ["18:00", "24:00"]]
  - id: paper-occupancy-2-loads
    label: pattern 2, loads
    tags: {occupancy: pattern 2 (day), system: Loads}
    set: {pv: null, battery: null}
  - id: paper-occupancy-2-battery
    label: pattern 2, loads + battery
    tags: {occupancy: pattern 2 (day), system: Loads + Battery}
    set: {pv: null}
  - id: paper-occupancy-2
    label: pattern 2, loads + battery + PV
    tags: {occupancy: pattern 2 (day), system: Loads + Battery + PV}

pivot:
  rows: occupancy
  columns: system
  metric: total_cost
  format: ".2f"
  title: "Daily cost (USD): hvacsim beside the paper's Table I"
  reference:
    name: paper
    values:
      pattern 1 (night): {Loads: 3.54, Loads + Battery: 3.38, Loads + Battery + PV: 1.97}
      pattern 2 (day): {Loads: 3.98, Loads + Battery: 3.82, Loads + Battery + PV: 2.41}
