"""Controllers: each maps (measured state, forecast) to the control of the step."""
