"""psmodel: the Poll-Schumann aircraft performance model for numpy and pandas.

A thin layer over the libpsmodel C library (bundled in the package, called through
ctypes with the GIL released): every number comes from the Rust implementation.

- :func:`evaluate` -- the point model over arrays (``psm_batch_evaluate``);
- :func:`limits` -- the operating envelope (``psm_envelope_compute``);
- :func:`aircraft` -- the 67-type database as a DataFrame;
- :func:`flight` -- a whole flight from a DataFrame (``psm_flight_run``);
- :func:`fleet` -- a fuel and emissions inventory of many flights (``psm_fleet_run``);
- :mod:`psmodel.pycontrails` -- a drop-in for pycontrails' ``PSFlight``
  (``pip install psmodel[pycontrails]``).

Reference: D.I.A. Poll and U. Schumann, The Aeronautical Journal (2025),
doi:10.1017/aer.2024.141.
"""

from __future__ import annotations

import enum

from . import _capi
from .aircraft import Aircraft, aircraft, codes
from .errors import PsmError, Status, UnknownAircraftError, status_string
from .evaluate import ALL_COLUMNS, DEFAULT_COLUMNS, evaluate, flight_idle_fuel_flow, limits
from .fleet import fleet
from .flight import flight

__version__ = "0.3.0"

#: Version of the loaded C library ("MAJOR.MINOR.PATCH").
library_version: str = _capi.lib.psm_version().decode()
if library_version != __version__:  # a PSMODEL_LIBRARY override of another version
    import warnings

    warnings.warn(
        f"psmodel {__version__} loaded libpsmodel {library_version} from {_capi.library_path()}",
        RuntimeWarning,
        stacklevel=2,
    )


class ModelFlag(enum.IntFlag):
    """Bits of the ``model_flags`` column (`PsmModelFlag`): out-of-model conditions."""

    MACH_BELOW_RANGE = 1 << 0
    MACH_ABOVE_MMO = 1 << 1
    THRUST_BELOW_EQ24_RANGE = 1 << 2
    THRUST_ABOVE_EQ24_RANGE = 1 << 3
    THRUST_NOT_POSITIVE = 1 << 4
    FLIGHT_IDLE = 1 << 5
    BELOW_CLEAN_ALTITUDE = 1 << 6
    MASS_LOSS_NOT_CONVERGED = 1 << 7
    LIFT_ABOVE_MAXIMUM = 1 << 8


class LimitFlag(enum.IntFlag):
    """Bits of the ``limit_flags`` column (`PsmLimitFlag`): operating limits violated."""

    MANOEUVRE = 1 << 0
    THRUST = 1 << 1
    SERVICE_CEILING = 1 << 2
    CABIN_PRESSURE = 1 << 3
    MAX_EAS = 1 << 4
    MAX_MACH = 1 << 5
    ATC_250_KT = 1 << 6


__all__ = [
    "ALL_COLUMNS",
    "Aircraft",
    "DEFAULT_COLUMNS",
    "LimitFlag",
    "ModelFlag",
    "PsmError",
    "Status",
    "UnknownAircraftError",
    "aircraft",
    "codes",
    "evaluate",
    "fleet",
    "flight",
    "flight_idle_fuel_flow",
    "library_version",
    "limits",
    "status_string",
]
