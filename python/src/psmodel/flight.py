"""Whole flights from a pandas DataFrame (`psm_flight_run_flights`)."""

from __future__ import annotations

import ctypes
from typing import Optional, Tuple, Union

import numpy as np
import pandas as pd

from . import _capi
from ._arrays import KNOT_M_S, model_options, numeric_array, pointer, uint32_pointer
from .aircraft import Aircraft, get
from .errors import check

FOOT_M = 0.3048

#: Names of the PsmPhase values (index = code), as in `psmodel flight`'s `phase` column.
PHASES = ("ground", "take_off", "climb", "cruise", "descent", "approach", "unknown")
#: Names of the PsmFlightPointStatus values (first word of the CLI's `status`).
POINT_STATUSES = ("ok", "lto", "ground", "filtered", "bridged")
#: Names of the PsmBadData values (0: not bridged for bad data).
BAD_DATA = (
    "",
    "invalid_time",
    "duplicate_time",
    "time_not_monotonic",
    "invalid_altitude",
    "invalid_speed",
    "invalid_track",
    "invalid_temperature",
    "invalid_vertical_rate",
    "invalid_wind",
    "invalid_latitude",
    "invalid_heading",
    "spike_altitude",
    "spike_speed",
    "model_rejected",
    "altitude_burst",
    "above_ceiling",
    "below_minimum_speed",
)

#: Names of the PsmLtoModeKind values (the mode word of the CLI's `lto|...` status).
LTO_MODES = ("", "take_off", "climb_out", "approach")
#: Names of the PsmGroundReason values (the word after `ground|` in the CLI's status).
GROUND_REASONS = ("", "on_ground_flag", "ground_no_altitude", "stale_speed")
#: Names of the PsmBadDataContext values: what a bridged row's refused value was
#: compared with (``bad_data_reference`` and ``bad_data_bound`` hold the numbers).
BAD_DATA_CONTEXTS = (
    "",
    "allowed",
    "repeated",
    "before_previous",
    "after_next",
    "spike",
    "range",
    "burst",
)
#: Names of the PsmFlightStart values (`start_reason` of a flight in the summary).
FLIGHT_STARTS = ("record_start", "ground_stop", "long_interval")

#: Column names of ADS-B exports (traffic, pyopensky, OpenSky state vectors) and the
#: column each stands for, as ``psmodel flight`` reads them (docs/flight.md); a
#: unit-suffixed column of the same group wins.
SOURCE_ALIASES = {
    "altitude": "pressure_altitude_ft",
    "groundspeed": "groundspeed_kt",
    "track": "track_deg",
    "vertical_rate": "vertical_rate_ft_min",
    "onground": "on_ground",
    "heading": "heading_deg",
    "latitude": "latitude_deg",
    "longitude": "longitude_deg",
}
# A plain-number timestamp at or above this is Unix milliseconds (as the CLI reads it).
_MILLISECOND_TIMESTAMP_FROM = 1e11

# The recognised input columns, first present wins in each group (as `psmodel flight`,
# docs/flight.md), with the PsmFlightInput field each fills and its unit conversion.
_TIME = ("time_s", "timestamp")
_ALTITUDE = {
    "flight_level": lambda x: x,
    "pressure_altitude_ft": lambda x: x / 100.0,
    "pressure_altitude_m": lambda x: x / FOOT_M / 100.0,
}
_SPEED = {
    "mach": ("mach", None),
    "true_airspeed_m_s": ("true_airspeed_m_s", None),
    "true_airspeed_kt": ("true_airspeed_m_s", KNOT_M_S),
    "calibrated_airspeed_kt": ("calibrated_airspeed_m_s", KNOT_M_S),
    "groundspeed_kt": ("groundspeed_m_s", KNOT_M_S),
}
_TEMPERATURE = ("air_temperature_k", "isa_deviation_k")
_VERTICAL = ("rate_of_climb_m_s", "vertical_rate_ft_min")

_UINT32_OUT = (
    "point_status",
    "bad_data",
    "phase",
    "model_flags",
    "limit_flags",
    "after_gap",
    "spike_unchecked",
    "lto_mode",
    "long_interval",
    "mass_floor",
    "ground_reason",
    "new_flight",
    "bad_data_context",
)
# uint32 columns returned as names, and as bools.
_CATEGORIES = {
    "phase": PHASES,
    "point_status": POINT_STATUSES,
    "bad_data": BAD_DATA,
    "lto_mode": LTO_MODES,
    "ground_reason": GROUND_REASONS,
    "bad_data_context": BAD_DATA_CONTEXTS,
}
_BOOLS = ("after_gap", "spike_unchecked", "long_interval", "mass_floor", "new_flight")
_FLOAT_OUT = tuple(name for name, _ in _capi.PsmFlightOutput._fields_ if name not in _UINT32_OUT)


def _first(df: pd.DataFrame, group) -> Optional[str]:
    for name in group:
        if name in df.columns:
            return name
    return None


def time_seconds(values: pd.Series) -> np.ndarray:
    """Seconds from a time column: numbers as they are, datetimes and ISO 8601 strings
    as Unix seconds (nanoseconds x 1e-9, as `psmodel flight` computes them)."""
    if pd.api.types.is_numeric_dtype(values.dtype) and not pd.api.types.is_bool_dtype(values.dtype):
        return _unix_seconds(numeric_array("time_s", values).astype(np.float64))
    if pd.api.types.is_datetime64_any_dtype(values.dtype):
        times = pd.to_datetime(values, utc=True)
    else:  # text: ISO 8601 (no offset: UTC), or Unix seconds written as a number
        text = values.astype("string").str.strip()
        numbers = pd.to_numeric(text, errors="coerce")
        times = pd.to_datetime(
            text.where(numbers.isna()), utc=True, errors="coerce", format="ISO8601"
        )
    ns = times.dt.as_unit("ns").to_numpy(dtype="datetime64[ns]").view(np.int64)
    seconds = ns.astype(np.float64) * 1e-9
    seconds[times.isna().to_numpy()] = np.nan
    if not pd.api.types.is_datetime64_any_dtype(values.dtype):
        given = numbers.notna().to_numpy()
        seconds[given] = _unix_seconds(numbers.to_numpy(dtype=np.float64, na_value=np.nan))[given]
    return seconds


def _unix_seconds(numbers: np.ndarray) -> np.ndarray:
    """Plain-number timestamps in seconds: from 1e11 on they are Unix milliseconds."""
    ms = np.abs(numbers) >= _MILLISECOND_TIMESTAMP_FROM
    if ms.any():
        numbers = np.where(ms, numbers * 1e-3, numbers)
    return numbers


def on_ground_flags(values: pd.Series) -> np.ndarray:
    """The source's on-ground flag as PsmFlightInput.on_ground bytes: 1 on the ground,
    0 not, 255 unknown (missing, unreadable), read as ``psmodel flight`` reads it
    (bools; 1/0; true/false, True/False, TRUE/FALSE, 1.0/0.0 as text)."""
    if pd.api.types.is_bool_dtype(values.dtype) and not values.hasnans:
        return values.to_numpy(dtype=np.uint8)
    if pd.api.types.is_numeric_dtype(values.dtype) and not pd.api.types.is_bool_dtype(values.dtype):
        x = values.to_numpy(dtype=np.float64, na_value=np.nan)
        return np.where(x == 1.0, 1, np.where(x == 0.0, 0, 255)).astype(np.uint8)
    words = {
        "true": 1, "True": 1, "TRUE": 1, "1": 1, "1.0": 1,
        "false": 0, "False": 0, "FALSE": 0, "0": 0, "0.0": 0,
    }  # fmt: skip

    def flag(cell) -> int:
        if isinstance(cell, (bool, np.bool_)):
            return int(cell)
        if isinstance(cell, str):
            return words.get(cell.strip(), 255)
        return 255

    return np.fromiter((flag(c) for c in values), dtype=np.uint8, count=len(values))


def _with_aliases(df: pd.DataFrame) -> pd.DataFrame:
    """`df` with ADS-B column names read as the columns they stand for (not copied)."""
    groups = (tuple(_ALTITUDE), tuple(_SPEED), _VERTICAL)
    renames = {}
    for alias, canonical in SOURCE_ALIASES.items():
        if alias not in df.columns:
            continue
        group = next((g for g in groups if canonical in g), (canonical,))
        if not any(name in df.columns for name in group):
            renames[alias] = canonical
    return df.rename(columns=renames) if renames else df


def _float_column(df: pd.DataFrame, name: str) -> np.ndarray:
    series = df[name]
    # Text cells (object, or pandas' string dtype, the default for text in pandas 3):
    # unreadable ones become NaN, as in the CLI, and get a per-row status. Any other
    # dtype that is not a real number (bool, datetime, ...) is refused for the call.
    if series.dtype == object or pd.api.types.is_string_dtype(series.dtype):
        series = pd.to_numeric(series, errors="coerce")
    return np.ascontiguousarray(numeric_array(name, series), dtype=np.float64)


def trajectory_columns(df: pd.DataFrame) -> dict:
    """The PsmFlightInput columns of `df` (its ADS-B names read as `_with_aliases`
    reads them), by the column names of ``psmodel flight``: the time, altitude and
    speed groups (first present wins), temperature, vertical rate, one wind pair,
    latitude, heading, track and the on-ground flag. Shared by `flight` and `fleet`."""
    df = _with_aliases(df)
    columns = {}
    time_name = _first(df, _TIME)
    altitude_name = _first(df, _ALTITUDE)
    speed_name = _first(df, _SPEED)
    for what, name, group in (
        ("time", time_name, _TIME),
        ("altitude", altitude_name, _ALTITUDE),
        ("speed", speed_name, _SPEED),
    ):
        if name is None:
            raise ValueError(
                f"no {what} column: expected one of {list(group)} (found: {list(df.columns)})"
            )
    columns["time_s"] = np.ascontiguousarray(time_seconds(df[time_name]))
    columns["flight_level"] = np.ascontiguousarray(
        _ALTITUDE[altitude_name](_float_column(df, altitude_name))
    )
    field, factor = _SPEED[speed_name]
    speed = _float_column(df, speed_name)
    columns[field] = speed * factor if factor is not None else speed
    if speed_name == "groundspeed_kt" and "track_deg" not in df.columns:
        raise ValueError(
            "groundspeed_kt needs a track_deg column (ground track, deg from true North)"
        )
    temperature = _first(df, _TEMPERATURE)
    if temperature:
        columns[temperature] = _float_column(df, temperature)
    vertical = _first(df, _VERTICAL)
    if vertical:
        columns[vertical] = _float_column(df, vertical)
    # One wind pair: speed and direction wins over the components (as the CLI).
    for a, b, fields in (
        ("wind_speed_m_s", "wind_direction_deg", ("wind_speed_m_s", "wind_from_deg")),
        ("wind_u_m_s", "wind_v_m_s", ("wind_u_m_s", "wind_v_m_s")),
    ):
        if (a in df.columns) != (b in df.columns):
            raise ValueError(f"{a} and {b} must be given together")
        if a in df.columns and "wind_speed_m_s" not in columns:
            columns[fields[0]] = _float_column(df, a)
            columns[fields[1]] = _float_column(df, b)
    for name in ("latitude_deg", "heading_deg", "track_deg"):
        if name in df.columns:
            columns[name] = _float_column(df, name)
    if "on_ground" in df.columns:
        columns["on_ground"] = on_ground_flags(df["on_ground"])
    return columns


def flight(
    df: pd.DataFrame,
    aircraft: Union[str, Aircraft],
    initial_mass_kg: float,
    *,
    smoothing_window_s: Optional[float] = None,
    lto: bool = False,
    filter_envelope: bool = False,
    taxi_fuel: bool = False,
    deterioration_factor: Optional[float] = None,
    lower_calorific_value_j_kg: Optional[float] = None,
    flight_idle_floor: Optional[bool] = None,
    constant_gravity: Optional[bool] = None,
) -> Tuple[pd.DataFrame, dict]:
    """Runs a whole flight (``psm_flight_run_flights``): the paper's full flight profile.

    Derived rates (smoothed over a centred window), phases, the point model at every
    row, the relaxed envelope, and the mass integrated from ``initial_mass_kg`` (RK4
    between good points). Rows with bad data are bridged and reported, never dropped.

    ``df`` has one row per trajectory point with the columns of ``psmodel flight``
    (docs/flight.md; the first present in each group is used):

    - time (required): ``time_s`` (s) or ``timestamp`` (datetime64, ISO 8601 text or
      Unix seconds);
    - altitude (required): ``flight_level``, ``pressure_altitude_ft`` or
      ``pressure_altitude_m`` (pressure altitude, not geometric height);
    - speed (required): ``mach``, ``true_airspeed_m_s``, ``true_airspeed_kt``,
      ``calibrated_airspeed_kt`` or ``groundspeed_kt`` (needs ``track_deg``);
    - optional: ``air_temperature_k`` or ``isa_deviation_k``; ``rate_of_climb_m_s``
      (true dh/dt) or ``vertical_rate_ft_min`` (barometric, Eq. 15); ``wind_speed_m_s``
      with ``wind_direction_deg`` (from, degrees true) or ``wind_u_m_s`` with
      ``wind_v_m_s`` (east and north components, m/s; the first pair wins when both
      are given); ``latitude_deg``, ``heading_deg``, ``track_deg``; ``on_ground`` (the
      source's flag: bools, 1/0 or true/false text; anything else is unknown). Other
      columns are ignored.
    - ADS-B names (a traffic or pyopensky DataFrame as it comes): ``altitude`` (ft),
      ``groundspeed`` (kt), ``track``, ``vertical_rate`` (ft/min), ``onground``,
      ``heading``, ``latitude``, as ``psmodel flight`` reads them (see
      :data:`SOURCE_ALIASES`).

    A record with ground stops (an arrival, a turnaround and the next departure) is
    split into flights, each from ``initial_mass_kg``. Missing values (NaN, None,
    unreadable text) are bad data of that row.

    Parameters
    ----------
    aircraft : ICAO type code or :class:`psmodel.Aircraft`.
    initial_mass_kg : the mass at the first row, kg (0.3-1.5 MTOM).
    smoothing_window_s : width of the derivative window, s (None: library default 30;
        0: central differences).
    lto, filter_envelope, taxi_fuel : as ``psmodel flight --lto / --filter-envelope /
        --taxi-fuel``.
    deterioration_factor, lower_calorific_value_j_kg, flight_idle_floor, constant_gravity :
        the point model's options (None: the library default).

    Returns
    -------
    (points, summary): ``points`` has the index of ``df``, the columns of
    ``PsmFlightOutput`` (``mass_kg``, ``fuel_flow_kg_s``, ``thrust_n``, ...) and
    ``flight`` (1, 2, ...: the flight of the row). As names (categoricals):
    ``phase``, ``point_status``, ``bad_data`` (why a row was bridged), ``lto_mode``
    (the Section 8 mode of an ``lto`` row), ``ground_reason``, ``bad_data_context``
    (with the numbers ``bad_data_value``, ``bad_data_reference``,
    ``bad_data_bound``); as bools: ``after_gap``, ``spike_unchecked``,
    ``long_interval``, ``mass_floor``, ``new_flight``. ``summary`` is the
    ``PsmFlightSummary`` as a dict (``trip_fuel_kg``, ``phases`` per phase,
    ``bridged_by_reason``, ``ground_by_reason``, ``long_intervals``,
    ``points_at_mass_floor``, ``warnings`` as a list, ...) and ``flights``: one dict
    per flight (``PsmRecordFlight``: ``start_reason``, ``trip_fuel_kg``, ``phases``,
    ...), the keys of ``psmodel flight --summary-json``'s ``flights``.

    Raises
    ------
    ValueError : a required column group is missing, or a pair is incomplete.
    psmodel.PsmError : the library refused the flight (e.g. initial mass out of range).
    """
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"df must be a pandas DataFrame, not {type(df).__name__}")
    handle = get(aircraft)
    count = len(df)
    columns = trajectory_columns(df)

    flight_in = _capi.PsmFlightInput()
    for name, array in columns.items():
        setattr(flight_in, name, pointer(array))
    results = {}
    flight_out = _capi.PsmFlightOutput()
    for name in _FLOAT_OUT:
        results[name] = np.empty(count, dtype=np.float64)
        setattr(flight_out, name, pointer(results[name]))
    for name in _UINT32_OUT:
        results[name] = np.empty(count, dtype=np.uint32)
        setattr(flight_out, name, uint32_pointer(results[name]))

    options = _capi.lib.psm_flight_options_default()
    options.model = model_options(
        deterioration_factor, lower_calorific_value_j_kg, flight_idle_floor, constant_gravity
    )
    if smoothing_window_s is not None:
        options.smoothing_window_s = float(smoothing_window_s)
    options.lto = 1 if lto else 0
    options.filter_envelope = 1 if filter_envelope else 0
    options.taxi_fuel = 1 if taxi_fuel else 0
    flight_numbers = np.empty(count, dtype=np.uint32)
    summary = _capi.PsmFlightSummary()
    found = ctypes.c_size_t()
    # Room for the flights of a typical record; a record with more (each flight needs a
    # 10-minute ground stop or a day-long gap, so rarely) is run again with room for all.
    capacity = 1 + count // 512
    while True:
        flights = (_capi.PsmRecordFlight * capacity)()
        check(
            _capi.lib.psm_flight_run_flights(
                handle._handle,
                ctypes.byref(options),
                float(initial_mass_kg),
                count,
                ctypes.byref(flight_in),
                ctypes.byref(flight_out),
                flight_numbers.ctypes.data,
                ctypes.byref(summary),
                flights,
                capacity,
                ctypes.byref(found),
            )
        )
        if found.value <= capacity:
            break
        capacity = found.value
    del columns

    points = pd.DataFrame({name: results[name] for name in _FLOAT_OUT}, index=df.index, copy=False)
    points["flight"] = flight_numbers
    for name, names in _CATEGORIES.items():
        points[name] = pd.Categorical.from_codes(results[name].astype(np.int64), names)
    points["model_flags"] = results["model_flags"]
    points["limit_flags"] = results["limit_flags"]
    for name in _BOOLS:
        points[name] = results[name].astype(bool)
    out = summary_dict(summary)
    out["flights"] = [record_flight_dict(f) for f in flights[: found.value]]
    return points, out


def summary_dict(summary: _capi.PsmFlightSummary) -> dict:
    """A PsmFlightSummary as a plain dict (per-phase and per-reason values by name)."""
    out = {}
    for name, _ in _capi.PsmFlightSummary._fields_:
        if name in (
            "phase_fuel_kg",
            "phase_time_s",
            "phase_points",
            "bridged_by_reason",
            "ground_by_reason",
            "warnings",
            "warning_count",
        ):
            continue
        out[name] = getattr(summary, name)
    out["phases"] = {
        phase: {
            "fuel_kg": summary.phase_fuel_kg[i],
            "time_s": summary.phase_time_s[i],
            "points": summary.phase_points[i],
        }
        for i, phase in enumerate(PHASES)
    }
    out["bridged_by_reason"] = {
        reason: summary.bridged_by_reason[i] for i, reason in enumerate(BAD_DATA) if i > 0
    }
    out["ground_by_reason"] = {
        reason: summary.ground_by_reason[i] for i, reason in enumerate(GROUND_REASONS) if i > 0
    }
    text = summary.warnings.decode(errors="replace")
    out["warning_count"] = summary.warning_count
    out["warnings"] = text.split("; ") if text else []
    return out


def record_flight_dict(flight: _capi.PsmRecordFlight) -> dict:
    """A PsmRecordFlight as a dict, with the keys of ``psmodel flight``'s JSON
    ``flights[]`` (``start_reason`` by name, ``phases`` by name)."""
    out = {}
    for name, _ in _capi.PsmRecordFlight._fields_:
        if name not in ("phase_fuel_kg", "phase_time_s", "phase_points"):
            out[name] = getattr(flight, name)
    out["start_reason"] = FLIGHT_STARTS[flight.start_reason]
    out["phases"] = {
        phase: {
            "fuel_kg": flight.phase_fuel_kg[i],
            "time_s": flight.phase_time_s[i],
            "points": flight.phase_points[i],
        }
        for i, phase in enumerate(PHASES)
    }
    return out
