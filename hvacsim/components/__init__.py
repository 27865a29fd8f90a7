"""Equipment components: each one's parameters and formulas, written once.

- :mod:`~hvacsim.components.air_handler`: the zones' supply-air fans and cooling coil
  (chiller), cooling only.
- :mod:`~hvacsim.components.battery`: the battery models ``paper`` and ``split``.
- :mod:`~hvacsim.components.pv`: the PV models ``paper`` (α·P_rated, or a measured
  profile) and ``pvwatts`` (pvlib's PVWatts chain).

A component gives, from the same parameters, the numpy evaluation that the plant and the
rule-based controllers use and the terms of the MPC models (docs/architecture.md).
"""

from hvacsim.components.air_handler import AirHandler
from hvacsim.components.battery import BATTERY_MODELS, Battery, PaperBattery, SplitBattery
from hvacsim.components.pv import PV, PaperPV, PVWattsPV

__all__ = [
    "BATTERY_MODELS",
    "PV",
    "AirHandler",
    "Battery",
    "PVWattsPV",
    "PaperBattery",
    "PaperPV",
    "SplitBattery",
]
