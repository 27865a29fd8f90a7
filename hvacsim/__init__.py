"""hvacsim: nonlinear economic MPC of building HVAC with battery, PV and loads."""

import sys
from pathlib import Path

__version__ = "0.1.0"

# `make install` builds cyipopt against CasADi's Ipopt 3.14.19 into <environment>/lib/
# hvacsim-ipopt (README, Install). Where it is, it is imported instead of the cyipopt of
# the cyipopt-wheels dependency; `hvacsim doctor` says which Ipopt is in use.
IPOPT_BUILD_DIR = Path(sys.prefix) / "lib" / "hvacsim-ipopt"
if (IPOPT_BUILD_DIR / "cyipopt").is_dir() and str(IPOPT_BUILD_DIR) not in sys.path:
    sys.path.insert(0, str(IPOPT_BUILD_DIR))
