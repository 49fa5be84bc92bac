"""Fleet inventories from a pandas DataFrame of many flights (`psm_fleet_run`)."""

from __future__ import annotations

import ctypes
from typing import Optional, Sequence, Union

import numpy as np
import pandas as pd

from . import _capi
from ._arrays import model_options, pointer
from .errors import check
from .flight import _first, _float_column, trajectory_columns

#: Names of the PsmFleetStatus values (index = code), as in `psmodel fleet`'s `status`.
STATUSES = ("computed", "not_modelled", "unknown_type", "failed")
#: Names of the PsmTypeResolution values.
TYPE_RESOLUTIONS = ("modelled", "synonym", "not_modelled", "unknown_type")
#: Names of the PsmMassSource values (0: not set).
MASS_SOURCES = (
    "",
    "fraction",
    "column",
    "estimate",
    "estimate_at_mtom",
    "estimate_at_landing_limit",
)
#: Names of the PsmFlightStart values.
FLIGHT_STARTS = ("record_start", "ground_stop", "long_interval")
_NO_TYPE = 0xFFFFFFFF
_NUMBERS = (
    "start_time_s",
    "end_time_s",
    "duration_s",
    "distance_km",
    "initial_mass_kg",
    "trip_fuel_kg",
    "co2_kg",
    "h2o_kg",
    "so2_kg",
)
_COUNTS = ("points", "points_computed", "points_bridged", "points_ground")


def _key_columns(df: pd.DataFrame, flight_id) -> list:
    if flight_id is not None:
        names = [flight_id] if isinstance(flight_id, str) else list(flight_id)
    elif "flight_id" in df.columns:
        names = ["flight_id"]
    elif "icao24" in df.columns and "callsign" in df.columns:
        names = ["icao24", "callsign"]
    elif "icao24" in df.columns:
        names = ["icao24"]
    else:
        raise ValueError(
            "no flight id column (flight_id, or icao24 and callsign): give flight_id= "
            f"(columns: {list(df.columns)})"
        )
    for name in names:
        if name not in df.columns:
            raise ValueError(f"flight_id: no column {name!r} (columns: {list(df.columns)})")
    return names


def fleet(
    df: pd.DataFrame,
    *,
    flight_id: Union[str, Sequence[str], None] = None,
    typecode: str = "typecode",
    aircraft: Optional[str] = None,
    initial_mass_fraction: Optional[float] = None,
    mass_column: Optional[str] = None,
    load_factor: float = 0.7,
    ei_co2_kg_per_kg: Optional[float] = None,
    ei_h2o_kg_per_kg: Optional[float] = None,
    ei_so2_kg_per_kg: Optional[float] = None,
    threads: int = 0,
    smoothing_window_s: Optional[float] = None,
    lto: bool = False,
    filter_envelope: bool = False,
    taxi_fuel: bool = False,
    deterioration_factor: Optional[float] = None,
    lower_calorific_value_j_kg: Optional[float] = None,
    flight_idle_floor: Optional[bool] = None,
    constant_gravity: Optional[bool] = None,
) -> pd.DataFrame:
    """A fuel and emissions inventory of many flights (``psm_fleet_run``), as
    ``psmodel fleet`` computes it (docs/fleet.md).

    ``df`` holds the rows of many flights, interleaved in time or grouped, with the
    trajectory columns of :func:`psmodel.flight` (``latitude`` and ``onground`` are
    taken too). Each flight goes through the whole-flight processing; a flight id's
    rows split at ground stops give one row per flight.

    Parameters
    ----------
    flight_id : the column(s) that tell flights apart (default ``flight_id`` if
        present, else ``icao24`` + ``callsign``, else ``icao24``).
    typecode : the column of ICAO type designators (modelled types, synonyms from
        data/aircraft_synonyms.csv; others are reported, not computed).
    aircraft : the designator of flights without one (None: they are ``unknown_type``).
    initial_mass_fraction : every flight at this fraction of MTOM (0.3-1.5).
    mass_column : each flight's own initial mass, kg (first finite value; flights
        without one: 0.8 MTOM). Neither: the take-off mass is estimated from each
        flight's own trip at ``load_factor`` of the maximum payload.
    ei_*_kg_per_kg : emission indices, kg per kg of fuel (None: the library's, CO2
        3.16, H2O 1.23, SO2 1.2e-3 from 600 ppm of sulphur; docs/fleet.md).
    threads : worker threads (0: one per core); the result does not depend on it.
    smoothing_window_s, lto, filter_envelope, taxi_fuel, deterioration_factor,
    lower_calorific_value_j_kg, flight_idle_floor, constant_gravity : as
        :func:`psmodel.flight`.

    Returns
    -------
    One row per flight, in the order of the flight ids' first rows: the key columns,
    ``flight`` (1, 2, ... within a flight id), ``typecode``, ``aircraft`` (the
    modelled type used), ``type_resolution``, ``status``, ``reason``, ``start_reason``,
    ``start_time_s``, ``end_time_s``, ``duration_s``, ``distance_km``,
    ``initial_mass_kg``, ``mass_source``, ``trip_fuel_kg``, ``co2_kg``, ``h2o_kg``,
    ``so2_kg``, ``points``, ``points_computed``, ``points_bridged``, ``points_ground``.

    Raises
    ------
    ValueError : a column is missing, or both mass options are given.
    psmodel.PsmError : the library refused the arguments (e.g. a load factor of 2).
    """
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"df must be a pandas DataFrame, not {type(df).__name__}")
    if initial_mass_fraction is not None and mass_column is not None:
        raise ValueError("give initial_mass_fraction or mass_column, not both")
    count = len(df)
    keys = _key_columns(df, flight_id)
    ids = (
        df.groupby(keys, sort=False, dropna=False).ngroup().to_numpy(dtype=np.uint64)
        if count
        else np.zeros(0, dtype=np.uint64)
    )
    first_rows = df[keys].drop_duplicates().reset_index(drop=True)

    if typecode in df.columns:
        types = df[typecode].astype("string").str.strip().replace("", pd.NA)
    elif aircraft is None:
        raise ValueError(f"no type column {typecode!r}: give typecode= or aircraft=")
    else:
        types = pd.Series(pd.NA, index=df.index, dtype="string")
    if aircraft is not None:
        types = types.fillna(aircraft)
    codes, uniques = pd.factorize(types, use_na_sentinel=True)
    type_index = np.ascontiguousarray(
        np.where(codes < 0, _NO_TYPE, codes).astype(np.uint32, copy=False)
    )
    encoded = [str(u).encode() for u in uniques]
    designators = (ctypes.c_char_p * max(len(encoded), 1))(*encoded)

    columns = trajectory_columns(df)
    columns["flight_id"] = np.ascontiguousarray(ids)
    columns["type_index"] = type_index
    longitude = _first(df, ("longitude_deg", "longitude"))
    if longitude:
        columns["longitude_deg"] = _float_column(df, longitude)
    if mass_column is not None:
        if mass_column not in df.columns:
            raise ValueError(f"mass_column: no column {mass_column!r}")
        columns["mass_kg"] = _float_column(df, mass_column)

    fleet_in = _capi.PsmFleetInput()
    for name, array in columns.items():
        if name in ("flight_id", "type_index", "longitude_deg", "mass_kg"):
            setattr(fleet_in, name, pointer(array))
        else:
            setattr(fleet_in.trajectory, name, pointer(array))
    fleet_in.designators = designators
    fleet_in.designator_count = len(encoded)

    options = _capi.lib.psm_fleet_options_default()
    options.flight.model = model_options(
        deterioration_factor, lower_calorific_value_j_kg, flight_idle_floor, constant_gravity
    )
    if smoothing_window_s is not None:
        options.flight.smoothing_window_s = float(smoothing_window_s)
    options.flight.lto = 1 if lto else 0
    options.flight.filter_envelope = 1 if filter_envelope else 0
    options.flight.taxi_fuel = 1 if taxi_fuel else 0
    if initial_mass_fraction is not None:
        options.mass_rule = 1
        options.initial_mass_fraction = float(initial_mass_fraction)
    elif mass_column is not None:
        options.mass_rule = 2
    else:
        options.mass_rule = 0
    options.load_factor = float(load_factor)
    for name, value in (
        ("ei_co2_kg_per_kg", ei_co2_kg_per_kg),
        ("ei_h2o_kg_per_kg", ei_h2o_kg_per_kg),
        ("ei_so2_kg_per_kg", ei_so2_kg_per_kg),
    ):
        if value is not None:
            setattr(options, name, float(value))
    options.threads = int(threads)

    # Room for every record and some split ones; a record split more often than that
    # runs again with the room the first call asked for (the run is deterministic).
    capacity = len(first_rows) + len(first_rows) // 2 + 16
    written = ctypes.c_size_t(0)
    while True:
        flights = (_capi.PsmFleetFlight * capacity)()
        check(
            _capi.lib.psm_fleet_run(
                ctypes.byref(options),
                count,
                ctypes.byref(fleet_in),
                flights,
                capacity,
                ctypes.byref(written),
            )
        )
        if written.value <= capacity:
            break
        capacity = written.value
    del columns
    n = written.value
    raw = np.ctypeslib.as_array(flights)[:n] if n else None

    out = {}
    record = [int(flights[k].flight_id) for k in range(n)]
    for name in keys:
        out[name] = first_rows[name].to_numpy()[record] if n else []
    out["flight"] = np.array([flights[k].flight for k in range(n)], dtype=np.int64)
    out["typecode"] = [
        uniques[t] if (t := flights[k].type_index) != _NO_TYPE else "" for k in range(n)
    ]
    out["aircraft"] = [flights[k].aircraft.decode() for k in range(n)]
    out["type_resolution"] = [TYPE_RESOLUTIONS[flights[k].type_resolution] for k in range(n)]
    out["status"] = [STATUSES[flights[k].status] for k in range(n)]
    out["reason"] = [flights[k].reason.decode(errors="replace") for k in range(n)]
    out["start_reason"] = [FLIGHT_STARTS[flights[k].start_reason] for k in range(n)]
    for name in _NUMBERS:
        out[name] = raw[name].astype(np.float64) if n else np.zeros(0)
    out["mass_source"] = [MASS_SOURCES[flights[k].mass_source] for k in range(n)]
    for name in _COUNTS:
        out[name] = raw[name].astype(np.int64) if n else np.zeros(0, dtype=np.int64)
    return pd.DataFrame(out)
