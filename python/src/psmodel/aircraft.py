"""Aircraft handles and the embedded database (Tables 1 and 2 of the paper)."""

from __future__ import annotations

import ctypes
import functools
import os
import threading
from typing import Union

import pandas as pd

from . import _capi
from .errors import check

# Aircraft info fields, in the header's order (PsmAircraftInfo).
INFO_FIELDS = tuple(name for name, _ in _capi.PsmAircraftInfo._fields_)


class Aircraft:
    """One aircraft type, ready for evaluation: a `PsmAircraft` handle.

    Immutable and thread-safe; functions taking ``aircraft`` accept either an
    ``Aircraft`` or an ICAO type code (``"A320"``, case-insensitive, looked up once and
    cached). ``Aircraft.from_csv(path, code)`` reads a user database with the columns
    of ``data/aircraft.csv``.
    """

    __slots__ = ("_handle", "code", "__weakref__")

    def __init__(self, code: str):
        handle = ctypes.POINTER(_capi.PsmAircraft)()
        check(_capi.lib.psm_aircraft_new(code.encode(), ctypes.byref(handle)))
        self._adopt(handle)

    @classmethod
    def from_csv(cls, path: Union[str, os.PathLike], code: str) -> "Aircraft":
        """The aircraft `code` from a CSV file with the columns of data/aircraft.csv."""
        handle = ctypes.POINTER(_capi.PsmAircraft)()
        check(
            _capi.lib.psm_aircraft_from_csv(os.fsencode(path), code.encode(), ctypes.byref(handle))
        )
        self = cls.__new__(cls)
        self._adopt(handle)
        return self

    def _adopt(self, handle) -> None:
        self._handle = handle
        code = ctypes.c_char_p()
        check(_capi.lib.psm_aircraft_code(handle, ctypes.byref(code)))
        self.code: str = code.value.decode()

    def info(self) -> dict:
        """Every value of the aircraft's row of Tables 1 and 2 and the derived ones."""
        info = _capi.PsmAircraftInfo()
        check(_capi.lib.psm_aircraft_info(self._handle, ctypes.byref(info)))
        return {"icao": self.code, **{f: getattr(info, f) for f in INFO_FIELDS}}

    def __repr__(self) -> str:
        return f"Aircraft({self.code!r})"

    def __del__(self) -> None:
        handle = getattr(self, "_handle", None)
        if handle and _capi is not None and _capi.lib is not None:  # not at shutdown
            _capi.lib.psm_aircraft_free(handle)
            self._handle = None


_cache_lock = threading.Lock()


@functools.lru_cache(maxsize=None)
def _cached(code_upper: str) -> Aircraft:
    return Aircraft(code_upper)


def get(aircraft: Union[str, Aircraft]) -> Aircraft:
    """An Aircraft from a type code (cached) or the Aircraft itself."""
    if isinstance(aircraft, Aircraft):
        return aircraft
    if not isinstance(aircraft, str):
        raise TypeError(
            f"aircraft must be an ICAO type code (str) or a psmodel.Aircraft, not "
            f"{type(aircraft).__name__}"
        )
    with _cache_lock:
        return _cached(aircraft.strip().upper())


def codes() -> list:
    """The ICAO type codes of the embedded database, in database order."""
    out = []
    for i in range(_capi.lib.psm_database_count()):
        code = ctypes.c_char_p()
        check(_capi.lib.psm_database_code(i, ctypes.byref(code)))
        out.append(code.value.decode())
    return out


def aircraft() -> pd.DataFrame:
    """The embedded database (Tables 1 and 2 and derived values) as a DataFrame.

    One row per type, indexed by the ICAO code; the columns are the fields of
    `PsmAircraftInfo` (units in the names, as in data/aircraft.csv: ``mtom_kg``,
    ``wing_area_m2``, ``max_takeoff_thrust_kn`` all engines, ...).
    """
    rows = [get(code).info() for code in codes()]
    return pd.DataFrame(rows).set_index("icao")
