"""Whole flights from a pandas DataFrame (`psm_flight_run`)."""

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
)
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
        return numeric_array("time_s", values).astype(np.float64, copy=False)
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
        seconds[given] = numbers.to_numpy(dtype=np.float64, na_value=np.nan)[given]
    return seconds


def _float_column(df: pd.DataFrame, name: str) -> np.ndarray:
    series = df[name]
    if series.dtype == object:  # text cells: unreadable ones become NaN, as in the CLI
        series = pd.to_numeric(series, errors="coerce")
    return np.ascontiguousarray(numeric_array(name, series), dtype=np.float64)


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
    """Runs a whole flight (``psm_flight_run``): the paper's full flight profile.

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
      with ``wind_direction_deg`` (from, degrees true); ``latitude_deg``,
      ``heading_deg``, ``track_deg``. Other columns are ignored.

    Missing values (NaN, None, unreadable text) are bad data of that row.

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
    (points, summary): ``points`` has the index of ``df`` and the columns of
    ``PsmFlightOutput`` (``mass_kg``, ``fuel_flow_kg_s``, ``thrust_n``, ...; ``phase``,
    ``point_status`` and ``bad_data`` as names; ``after_gap`` and ``spike_unchecked``
    as bools); ``summary`` is the ``PsmFlightSummary`` as a dict (``trip_fuel_kg``,
    ``phases`` per phase, ``bridged_by_reason``, ``warnings`` as a list, ...).

    Raises
    ------
    ValueError : a required column group is missing, or a pair is incomplete.
    psmodel.PsmError : the library refused the flight (e.g. initial mass out of range).
    """
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"df must be a pandas DataFrame, not {type(df).__name__}")
    handle = get(aircraft)
    count = len(df)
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
    has_speed, has_direction = "wind_speed_m_s" in df.columns, "wind_direction_deg" in df.columns
    if has_speed != has_direction:
        raise ValueError("wind_speed_m_s and wind_direction_deg must be given together")
    if has_speed:
        columns["wind_speed_m_s"] = _float_column(df, "wind_speed_m_s")
        columns["wind_from_deg"] = _float_column(df, "wind_direction_deg")
    elif "wind_u_m_s" in df.columns or "wind_v_m_s" in df.columns:
        raise ValueError(
            "wind_u_m_s/wind_v_m_s are not taken by psm_flight_run; give wind_speed_m_s "
            "and wind_direction_deg (the direction the wind blows from, degrees true)"
        )
    for name in ("latitude_deg", "heading_deg", "track_deg"):
        if name in df.columns:
            columns[name] = _float_column(df, name)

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
    summary = _capi.PsmFlightSummary()
    check(
        _capi.lib.psm_flight_run(
            handle._handle,
            ctypes.byref(options),
            float(initial_mass_kg),
            count,
            ctypes.byref(flight_in),
            ctypes.byref(flight_out),
            ctypes.byref(summary),
        )
    )
    del columns

    points = pd.DataFrame({name: results[name] for name in _FLOAT_OUT}, index=df.index, copy=False)
    points["phase"] = pd.Categorical.from_codes(results["phase"].astype(np.int64), PHASES)
    points["point_status"] = pd.Categorical.from_codes(
        results["point_status"].astype(np.int64), POINT_STATUSES
    )
    points["bad_data"] = pd.Categorical.from_codes(results["bad_data"].astype(np.int64), BAD_DATA)
    points["model_flags"] = results["model_flags"]
    points["limit_flags"] = results["limit_flags"]
    points["after_gap"] = results["after_gap"].astype(bool)
    points["spike_unchecked"] = results["spike_unchecked"].astype(bool)
    return points, summary_dict(summary)


def summary_dict(summary: _capi.PsmFlightSummary) -> dict:
    """A PsmFlightSummary as a plain dict (per-phase and per-reason values by name)."""
    out = {}
    for name, _ in _capi.PsmFlightSummary._fields_:
        if name in (
            "phase_fuel_kg",
            "phase_time_s",
            "phase_points",
            "bridged_by_reason",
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
    text = summary.warnings.decode(errors="replace")
    out["warning_count"] = summary.warning_count
    out["warnings"] = text.split("; ") if text else []
    return out
