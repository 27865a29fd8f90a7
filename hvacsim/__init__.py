"""hvacsim: nonlinear economic MPC of building HVAC with battery, PV and loads."""

__all__ = ["__version__"]

__version__ = "0.1.0"
