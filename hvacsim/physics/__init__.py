"""Physical components as pure functions of parameters (no Pyomo, no plotting)."""
