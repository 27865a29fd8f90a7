# The bad-input corpus: each file and the message fragment and key path its error must show.
# tests/cli/test_bad_inputs.py runs `hvacsim validate` on every file.
- file: yaml-syntax-unclosed.yaml
  fragment: 'YAML syntax error'
  key: null
- file: yaml-tab-indent.yaml
  fragment: 'YAML syntax error'
  key: null
- file: empty-file.yaml
  fragment: 'the file is empty'
  key: null
- file: comments-only.yaml
  fragment: 'the file is empty'
  key: null
- file: top-level-list.yaml
  fragment: 'expected a mapping'
  key: null
- file: unknown-top-key.yaml
  fragment: "unknown key — did you mean 'battery'"
  key: 'batery'
- file: misspelled-nested-key.yaml
  fragment: "did you mean 'capacity_kwh'"
  key: 'battery.capcity_kwh'
- file: capacitance-wrong-type.yaml
  fragment: 'valid number'
  key: 'building.nodes.wall_n.capacitance_j_per_k'
- file: capacitance-negative.yaml
  fragment: 'greater than 0'
  key: 'building.nodes.room.capacitance_j_per_k'
- file: capacitance-zero.yaml
  fragment: 'greater than 0'
  key: 'building.nodes.floor.capacitance_j_per_k'
- file: resistance-negative.yaml
  fragment: 'resistance must be positive'
  key: 'building.resistances_k_per_w'
- file: resistance-zero.yaml
  fragment: 'resistance must be positive'
  key: 'building.resistances_k_per_w'
- file: resistance-unknown-node.yaml
  fragment: "unknown node 'flor'"
  key: 'building.resistances_k_per_w.9'
- file: resistance-self-loop.yaml
  fragment: 'two different nodes'
  key: 'building.resistances_k_per_w'
- file: resistance-bad-shape.yaml
  fragment: 'expected [node, node-or-outdoor, R]'
  key: 'building.resistances_k_per_w'
- file: resistance-duplicate-pair.yaml
  fragment: 'repeats the pair'
  key: 'building.resistances_k_per_w.10'
- file: node-disconnected.yaml
  fragment: 'not connected to the outdoor air'
  key: 'building.nodes.attic'
- file: zone-not-a-node.yaml
  fragment: 'is not a node'
  key: 'building.zones.lobby'
- file: zone-no-supply-air.yaml
  fragment: 'greater than 0'
  key: 'building.zones.room.flow_max_kg_s'
- file: zone-flow-min-above-max.yaml
  fragment: 'must not exceed flow_max_kg_s'
  key: 'building.zones.room.flow_min_kg_s'
- file: zone-missing-key.yaml
  fragment: 'required key is missing'
  key: 'building.zones.room.fan_rated_power_w'
- file: no-zones.yaml
  fragment: 'at least one entry'
  key: 'building.zones'
- file: soc-min-above-max.yaml
  fragment: 'must not exceed soc_max'
  key: 'battery.soc_min'
- file: soc-initial-outside.yaml
  fragment: 'must lie in [soc_min, soc_max]'
  key: 'battery.soc_initial'
- file: battery-terminal-rule-unknown.yaml
  fragment: "'none', 'soc_min' or 'value'"
  key: 'battery.terminal.rule'
- file: battery-terminal-soc-min-with-rule-none.yaml
  fragment: "applies to rule 'soc_min' only"
  key: 'battery.terminal.soc_min'
- file: battery-terminal-value-without-price.yaml
  fragment: "rule 'value' needs value_per_kwh"
  key: 'battery.terminal.value_per_kwh'
- file: battery-terminal-value-negative.yaml
  fragment: "greater than or equal to 0"
  key: 'battery.terminal.value_per_kwh'
- file: battery-terminal-soc-min-outside.yaml
  fragment: "must lie in [soc_min, soc_max]"
  key: 'battery.terminal.soc_min'
- file: battery-terminal-soc-min-unreachable.yaml
  fragment: "reaches at most"
  key: 'battery.terminal.soc_min'
- file: soc-as-percent.yaml
  fragment: 'less than or equal to 1'
  key: 'battery.soc_max'
- file: battery-unknown-model.yaml
  fragment: "'paper' or 'split'"
  key: 'battery.model'
- file: battery-option-of-other-model.yaml
  fragment: "do not apply to battery model 'paper'"
  key: 'battery.charge_efficiency'
- file: comfort-band-inverted.yaml
  fragment: 'T_min < T_max'
  key: 'occupancy.comfort_occupied_c'
- file: comfort-band-three-values.yaml
  fragment: 'T_min < T_max'
  key: 'occupancy.comfort_occupied_c'
- file: occupancy-end-before-start.yaml
  fragment: 'must come before end'
  key: 'occupancy.occupied'
- file: occupancy-bad-clock.yaml
  fragment: "time of day 'HH:MM'"
  key: 'occupancy.occupied'
- file: internal-gain-negative.yaml
  fragment: 'greater than or equal to 0'
  key: 'occupancy.internal_gain_w.occupied'
- file: tariff-gap.yaml
  fragment: 'gap from 07:00 to 08:00'
  key: 'tariff.tou'
- file: tariff-overlap.yaml
  fragment: 'overlaps'
  key: 'tariff.tou'
- file: tariff-negative-price.yaml
  fragment: 'must not be negative'
  key: 'tariff.tou'
- file: tariff-short-day.yaml
  fragment: 'must cover the whole day'
  key: 'tariff.tou'
- file: tariff-hour-25.yaml
  fragment: 'between 00:00 and 24:00'
  key: 'tariff.tou'
- file: time-with-offset.yaml
  fragment: 'without offset'
  key: 'time.start'
- file: time-dst-ambiguous.yaml
  fragment: 'ambiguous or does not exist'
  key: 'time.start'
- file: time-dst-nonexistent.yaml
  fragment: 'ambiguous or does not exist'
  key: 'time.start'
- file: time-unparsable.yaml
  fragment: 'expected a local time'
  key: 'time.start'
- file: time-unknown-zone.yaml
  fragment: 'IANA time zone'
  key: 'time.timezone'
- file: step-not-dividing-duration.yaml
  fragment: 'does not divide a day'
  key: 'time.step'
- file: duration-not-whole-steps.yaml
  fragment: 'not a whole number of steps'
  key: 'time.duration'
- file: duration-without-unit.yaml
  fragment: 'duration with a unit'
  key: 'time.duration'
- file: horizon-shorter-than-step.yaml
  fragment: 'shorter than one step'
  key: 'controller.horizon'
- file: horizon-not-whole-steps.yaml
  fragment: 'not a whole number of steps'
  key: 'controller.horizon'
- file: weather-two-sources.yaml
  fragment: "exactly one of 'builtin', 'csv' or 'epw'"
  key: 'weather'
- file: weather-unknown-builtin.yaml
  fragment: 'paper-summer-day'
  key: 'weather.builtin'
- file: forecast-std-negative.yaml
  fragment: 'greater than or equal to 0'
  key: 'forecast_error.std.outdoor_temp_c'
- file: forecast-std-unknown-quantity.yaml
  fragment: 'outdoor_temp_c'
  key: 'forecast_error.std.wind_m_s'
- file: solver-unknown.yaml
  fragment: "'cyipopt' or 'ipopt'"
  key: 'controller.solver.name'
- file: return-ratio-above-one.yaml
  fragment: 'less than or equal to 1'
  key: 'building.return_ratio'
- file: cop-zero.yaml
  fragment: 'greater than 0'
  key: 'building.cop'
- file: comfort-margin-too-wide.yaml
  fragment: 'less than half the band'
  key: 'controller.comfort_margin_k'
- file: csv-missing-column.yaml
  fragment: 'missing column'
  key: 'weather.csv'
- file: csv-nan.yaml
  fragment: 'missing or non-numeric value'
  key: 'weather.csv'
- file: csv-duplicate-time.yaml
  fragment: 'duplicate timestamp'
  key: 'weather.csv'
- file: csv-unsorted.yaml
  fragment: 'not sorted'
  key: 'weather.csv'
- file: csv-gap.yaml
  fragment: 'uneven spacing'
  key: 'weather.csv'
- file: csv-naive-times.yaml
  fragment: 'has no UTC offset'
  key: 'weather.csv'
- file: csv-is-a-directory.yaml
  fragment: 'expected a CSV file, found a directory'
  key: 'weather.csv'
- file: csv-character-device.yaml
  fragment: 'expected a CSV file, found a character device'
  key: 'weather.csv'
- file: csv-too-short.yaml
  fragment: 'the run with its prediction window needs'
  key: 'weather.csv'
- file: csv-header-only.yaml
  fragment: 'header but no rows'
  key: 'weather.csv'
- file: csv-missing-file.yaml
  fragment: 'file not found'
  key: 'weather.csv'
- file: csv-empty-file.yaml
  fragment: 'expected a CSV file'
  key: 'weather.csv'
- file: csv-binary-file.yaml
  fragment: 'expected a CSV file'
  key: 'weather.csv'
- file: binary-file.yaml
  fragment: 'binary data'
  key: null
- file: occupancy-two-sources.yaml
  fragment: "exactly one of 'occupied' (daily intervals) or 'csv'"
  key: 'occupancy'
- file: occupancy-csv-fraction-above-one.yaml
  fragment: 'must be 0/1 or a fraction in [0, 1]'
  key: 'occupancy.csv'
- file: occupancy-csv-missing-column.yaml
  fragment: "missing column(s) ['occupied']"
  key: 'occupancy.csv'
- file: internal-gain-two-sources.yaml
  fragment: "exactly one of 'internal_gain_w' or 'internal_gain_csv'"
  key: 'occupancy'
- file: internal-gain-csv-negative.yaml
  fragment: 'internal_gain_w must not be negative'
  key: 'occupancy.internal_gain_csv'
- file: tariff-two-sources.yaml
  fragment: "exactly one of 'tou' or 'csv'"
  key: 'tariff'
- file: tariff-csv-gap.yaml
  fragment: 'uneven spacing'
  key: 'tariff.csv'
- file: demand-charge-negative.yaml
  fragment: 'greater than or equal to 0'
  key: 'tariff.demand_charge_per_kw'
- file: demand-interval-longer-than-step.yaml
  fragment: 'must divide time.step'
  key: 'tariff.demand_interval'
- file: billing-period-unknown.yaml
  fragment: "'run' or 'month'"
  key: 'tariff.billing_period'
- file: pv-latitude-out-of-range.yaml
  fragment: 'less than or equal to 90'
  key: 'pv.location.latitude'
- file: pv-pvwatts-without-tilt.yaml
  fragment: "pv.model 'pvwatts' needs tilt_deg"
  key: 'pv.tilt_deg'
- file: pv-pvwatts-without-location.yaml
  fragment: 'needs pv.location'
  key: 'pv.location'
- file: pv-paper-with-pvwatts-key.yaml
  fragment: "apply to pv.model 'pvwatts' only"
  key: 'pv.azimuth_deg'
- file: pv-unknown-model.yaml
  fragment: "'paper' or 'pvwatts'"
  key: 'pv.model'
- file: weather-csv-dni-without-dhi.yaml
  fragment: 'give both dni_w_m2 and dhi_w_m2'
  key: 'weather.csv'
- file: weather-coerce-year-without-epw.yaml
  fragment: 'applies to an EPW file'
  key: 'weather.coerce_year'
- file: weather-tmy3-unknown-name.yaml
  fragment: "no installed typical-year (TMY3) file is named 'USA_IL_Chicago'; the installed ones are: "
  key: 'weather.epw.tmy3'
- file: weather-tmy3-coerce-year-false.yaml
  fragment: "is always read in the run's years"
  key: 'weather.coerce_year'
- file: weather-epw-a-list.yaml
  fragment: 'expected the path of an EPW file or {tmy3: NAME}'
  key: 'weather.epw'
- file: duration-zero-years.yaml
  fragment: "expected a positive duration, found '0y'"
  key: 'time.duration'
- file: duration-year-ends-in-dst-gap.yaml
  fragment: 'ends at 2026-03-08 02:30, which is ambiguous or does not exist in America/Chicago'
  key: 'time.duration'
- file: weather-builtin-and-epw.yaml
  fragment: "exactly one of 'builtin', 'csv' or 'epw'"
  key: 'weather'
- file: loads-csv-negative.yaml
  fragment: 'load_kw must not be negative'
  key: 'loads.csv'
- file: thermostat-setpoint-outside-band.yaml
  fragment: 'lies outside the occupied comfort band'
  key: 'controller.thermostat.setpoint_c'
- file: linearisation-flow-outside-range.yaml
  fragment: 'lies outside the flow range'
  key: 'controller.linearisation.flow_kg_s'
- file: node-named-min.yaml
  fragment: "node name 'min' is reserved: its column 'temp_min_c'"
  key: 'building.nodes.min'
- file: zone-named-max.yaml
  fragment: "node name 'max' is reserved: its column 'temp_max_c'"
  key: 'building.nodes.max'
- file: demand-charge-with-5-minute-steps.yaml
  fragment: 'must divide time.step (5min)'
  key: 'tariff.demand_interval'
- file: initial-temp-nan.yaml
  fragment: 'Input should be a finite number'
  key: 'building.initial_temp_c'
- file: cp-air-inf.yaml
  fragment: 'Input should be a finite number'
  key: 'building.cp_air_j_per_kg_k'
- file: solar-aperture-inf.yaml
  fragment: 'Input should be a finite number'
  key: 'building.nodes.room.solar_aperture_m2'
- file: flow-max-inf.yaml
  fragment: 'Input should be a finite number'
  key: 'building.zones.room.flow_max_kg_s'
- file: internal-gain-inf.yaml
  fragment: 'Input should be a finite number'
  key: 'occupancy.internal_gain_w.occupied'
- file: loads-inf.yaml
  fragment: 'Input should be a finite number'
  key: 'loads.inflexible_kw.occupied'
- file: pv-rated-inf.yaml
  fragment: 'Input should be a finite number'
  key: 'pv.rated_kw'
- file: forecast-std-inf.yaml
  fragment: 'Input should be a finite number'
  key: 'forecast_error.std.outdoor_temp_c'
- file: battery-capacity-nan.yaml
  fragment: 'Input should be a finite number'
  key: 'battery.capacity_kwh'
- file: capacitance-tiny.yaml
  fragment: 'times shorter than the step'
  key: 'building.nodes.room'
- file: capacitance-tiny-finite-but-wrong.yaml
  fragment: 'lost to rounding the invariance of a uniform temperature'
  key: 'building.nodes.room'
- file: resistance-tiny.yaml
  fragment: 'times shorter than the step'
  key: 'building.nodes.wall_n'
- file: csv-inf.yaml
  fragment: "column 'outdoor_temp_c': inf is not a finite number"
  key: 'weather.csv'
- file: loads-csv-1e400.yaml
  fragment: "row 11 (time 2026-07-15T16:15:00-07:00), column 'load_kw': inf is not a finite number"
  key: 'loads.csv'
- file: yaml-duplicate-key.yaml
  fragment: "duplicate key 'cop': first at line 10, again at line 11"
  key: 'building.cop'
- file: yaml-duplicate-key-in-flow-mapping.yaml
  fragment: "duplicate key 'occupied'"
  key: 'loads.inflexible_kw.occupied'
- file: yaml-alias-bomb.yaml
  fragment: 'aliases expand the document to more than'
  key: null
- file: yaml-recursive-alias.yaml
  fragment: 'an alias refers to itself'
  key: null
- file: yaml-long-value.yaml
  fragment: 'characters)'
  key: 'building.nodes.room.capacitance_j_per_k'
- file: solver-option-out-of-range.yaml
  fragment: '0 < (1e-08) <= +inf'
  key: 'controller.solver.options.tol'
- file: solver-option-unknown.yaml
  fragment: 'It is not a valid option'
  key: 'controller.solver.options.mu_strategie'
- file: solver-linear-solver-missing.yaml
  fragment: 'part of this Ipopt build'
  key: 'controller.solver.options.linear_solver'
- file: forecast-model-unknown.yaml
  fragment: "expected forecast_error.model 'white' or 'ar1' (found 'gaussian')"
  key: 'forecast_error.model'
- file: forecast-ar1-without-uncertainty.yaml
  fragment: "model ar1 needs BOPTEST's uncertainty (low, medium or high)"
  key: 'forecast_error.uncertainty'
- file: forecast-ar1-temperature-in-std.yaml
  fragment: 'std applies to internal_gain_w and load_kw only'
  key: 'forecast_error.std.outdoor_temp_c'
- file: forecast-ar1-unknown-level.yaml
  fragment: "'low', 'medium' or 'high'"
  key: 'forecast_error.uncertainty'
- file: forecast-white-with-ar1-key.yaml
  fragment: "['uncertainty'] apply to forecast_error.model 'ar1' only (the model is 'white')"
  key: 'forecast_error.uncertainty'
- file: forecast-seed-negative.yaml
  fragment: 'greater than or equal to 0'
  key: 'forecast_error.seed'
- file: forecast-ar1-phi-above-one.yaml
  fragment: 'less than or equal to 1'
  key: 'forecast_error.outdoor_temp_c.phi'
- file: yaml-deep-nesting.yaml
  fragment: 'nest deeper than 100 levels at line 6'
  key: null
- file: time-start-before-1900.yaml
  fragment: "lies before the years 1900 to 2999"
  key: 'time.start'
- file: time-start-year-9999.yaml
  fragment: "lies after the years 1900 to 2999"
  key: 'time.start'
- file: time-local-mean-time.yaml
  fragment: "Europe/Amsterdam is UTC+01:19:32 at 1930-07-15 15:00"
  key: 'time.start'
- file: time-window-ends-after-2999.yaml
  fragment: "ends on 2999-12-31 02:00; expected it to end by 2999-12-31 00:00"
  key: 'controller.horizon'
- file: time-start-invalid-date-unquoted.yaml
  fragment: "found '2026-13-01' (month must be in 1..12)"
  key: 'time.start'
- file: horizon-3650-days.yaml
  fragment: "controller.horizon (3650d) is 350400 steps of 15min; expected at most 2880 steps"
  key: 'controller.horizon'
- file: horizon-shrinking-over-a-long-run.yaml
  fragment: "the first window is the whole run, 5760 steps of 15min; expected at most 2880 steps"
  key: 'time.duration'
- file: name-parent-folder.yaml
  fragment: "found '../outside'"
  key: 'name'
- file: name-absolute-path.yaml
  fragment: "found '/tmp/hvacsim-bad-input-name'"
  key: 'name'
- file: sweep-name-parent-folder.yaml
  fragment: "found '../outside'"
  key: 'name'
  command: sweep
- file: sweep-name-absolute-path.yaml
  fragment: "found '/tmp/hvacsim-sweep-outside'"
  key: 'name'
  command: sweep
- file: energyplus-plant-without-zones.yaml
  fragment: "plant.kind 'energyplus' needs plant.zones"
  key: 'plant.zones'
- file: energyplus-unknown-reference.yaml
  fragment: "no shipped EnergyPlus model is named 'RefBldgSmallOffice2004_Chicago'; did you mean RefBldgSmallOfficeNew2004_Chicago"
  key: 'plant.model.reference'
- file: energyplus-model-for-rc-plant.yaml
  fragment: "plant.model applies to plant.kind 'energyplus' only"
  key: 'plant.model'
- file: energyplus-zones-not-the-buildings.yaml
  fragment: 'not mapped: perimeter_zn_4; not in building.zones: lobby'
  key: plant.zones
- file: energyplus-weather-not-epw.yaml
  fragment: give an EPW file in weather.epw
  key: weather.epw
- file: energyplus-model-missing.yaml
  fragment: energyplus-no-such-office.idf' does not exist (expected an IDF or epJSON file
  key: plant.model
- file: energyplus-model-broken-epjson.yaml
  fragment: energyplus-model-broken.epJSON' is no epJSON document
  key: plant.model
- file: energyplus-model-broken-idf.yaml
  fragment: energyplus-model-broken.idf' cannot be read
  key: plant.model
- file: energyplus-zone-not-in-model.yaml
  fragment: 'has no zone ''Core_Zone''; its zones are: Attic, Core_ZN, Perimeter_ZN_1, Perimeter_ZN_2, Perimeter_ZN_3, Perimeter_ZN_4'
  key: plant.zones.core_zn
- file: energyplus-heat-pump-into-mass.yaml
  fragment: "puts a heat pump's heat into its zone's air: expected heating.node 'core_zn' or none, found 'core_zn_mass'"
  key: building.zones.core_zn.heating.node
- file: energyplus-white-noise-weather.yaml
  fragment: Use forecast_error.model 'ar1'
  key: forecast_error.std
- file: energyplus-step-not-a-zone-step.yaml
  fragment: expected a step of 60 minutes divided by one of
  key: time.step
- file: csv-kelvin.yaml
  fragment: "column 'outdoor_temp_c': every value lies in 303.15 … 303.15, hotter than anywhere on Earth as °C and 30.00 … 30.00 °C as kelvin: the values look like kelvin"
  key: 'weather.csv'
- file: flow-min-fans-above-power-max.yaml
  fragment: "is less than the 0.6 kW the fans draw at the zones' flow_min_kg_s: no control could respect it"
  key: 'building.hvac_power_max_kw'
- file: heating-capacity-negative.yaml
  fragment: 'greater than 0'
  key: 'building.zones.room.heating.capacity_kw'
- file: heating-node-unknown.yaml
  fragment: "heats node 'flor', which is not a node"
  key: 'building.zones.room.heating.node'
- file: heating-cop-carnot-cooling.yaml
  fragment: 'a heat pump heats from the outdoor air'
  key: 'building.zones.room.heating.cop.source_temp_c'
- file: heating-cop-table-not-increasing.yaml
  fragment: 'must increase strictly'
  key: 'building.zones.room.heating.cop.points.1'
- file: heating-cop-unknown-model.yaml
  fragment: "expected COP model 'constant', 'table' or 'carnot'"
  key: 'building.zones.room.heating.cop.model'
- file: heating-misspelled-key.yaml
  fragment: "did you mean 'capacity_kw'"
  key: 'building.zones.room.heating.capacity'
- file: chiller-cop-carnot-heating.yaml
  fragment: 'the chiller rejects heat to the outdoor air'
  key: 'building.cop.sink_temp_c'
- file: chiller-cop-unknown-model.yaml
  fragment: 'expected a number or COP model'
  key: 'building.cop.model'
- file: floor-area-negative.yaml
  fragment: "Input should be greater than 0 (found -10)"
  key: 'building.floor_area_m2'
- file: thermostat-heating-setpoint-outside-band.yaml
  fragment: 'heating set-point 19.0 °C lies outside the occupied comfort band'
  key: 'controller.thermostat.heating_setpoint_c'
- file: thermostat-heating-setpoint-above-cooling.yaml
  fragment: 'does not lie above its heating set-point 24.5 °C'
  key: 'controller.thermostat.heating_setpoint_c'
- file: thermostat-heating-gain-without-heat-pump.yaml
  fragment: 'applies to zones with a heat pump, and no zone has one'
  key: 'controller.thermostat.heating_gain_per_k'
- file: controller-reduction-order-below-zones.yaml
  fragment: "controller.reduction.order (1) is below the building's 2 zones"
  key: 'controller.reduction.order'
- file: controller-reduction-order-above-nodes.yaml
  fragment: "exceeds the 7 nodes of the building's network"
  key: 'controller.reduction.order'
- file: controller-reduction-order-and-tolerance.yaml
  fragment: "give exactly one of tolerance_k"
  key: 'controller.reduction.tolerance_k'
- file: controller-reduction-thermostat.yaml
  fragment: "controller.reduction applies to the MPC kinds"
  key: 'controller.reduction'
- file: controller-reduction-tolerance-zero.yaml
  fragment: "Input should be greater than 0"
  key: 'controller.reduction.tolerance_k'
- file: controller-stages-linear-mpc.yaml
  fragment: "applies to controller.kind nl-empc only; the linear-mpc"
  key: 'controller.stages'
- file: controller-stages-thermostat.yaml
  fragment: "applies to controller.kind nl-empc only; the thermostat predicts nothing"
  key: 'controller.stages'
- file: controller-stages-fine-not-whole-steps.yaml
  fragment: "controller.stages.fine (50min) is not a whole number of steps of time.step (15min)"
  key: 'controller.stages.fine'
- file: controller-stages-no-fine-part.yaml
  fragment: "controller.stages.fine (0h) is shorter than one step of time.step (15min)"
  key: 'controller.stages.fine'
- file: controller-stages-coarse-not-longer.yaml
  fragment: "controller.stages.coarse (15min) is not longer than time.step (15min)"
  key: 'controller.stages.coarse'
- file: controller-stages-coarse-not-whole-steps.yaml
  fragment: "controller.stages.coarse (40min) is not a whole number of steps of time.step (15min)"
  key: 'controller.stages.coarse'
- file: controller-stages-fine-not-shorter-than-horizon.yaml
  fragment: "controller.stages.fine (3h) is not shorter than the window (controller.horizon 3h)"
  key: 'controller.stages.fine'
- file: controller-stages-demand-charge.yaml
  fragment: "controller.stages cannot be used with a demand charge"
  key: 'controller.stages'
- file: controller-excitation-hold-not-steps.yaml
  fragment: "is not a whole number of steps of time.step (15min)"
  key: 'controller.excitation.hold_min'
- file: controller-excitation-hold-order.yaml
  fragment: "expected hold_max (1h) not below hold_min (4h)"
  key: 'controller.excitation.hold_max'
- file: controller-excitation-guard-inverted.yaml
  fragment: "expected a band [T_low, T_high] with T_low < T_high"
  key: 'controller.excitation.guard_c'
