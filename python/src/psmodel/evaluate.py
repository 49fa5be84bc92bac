"""The point model over numpy arrays (`psm_batch_evaluate`) and the operating limits."""

from __future__ import annotations

import ctypes
import math
from typing import Dict, Iterable, Mapping, Optional, Sequence, Union

import numpy as np
import pandas as pd

from . import _capi
from ._arrays import (
    KNOT_M_S,
    broadcast_shape,
    column,
    is_scalar_zero,
    model_options,
    numeric_array,
    pointer,
    uint32_pointer,
)
from .aircraft import Aircraft, get
from .errors import check, last_error

ArrayLike = Union[float, int, np.ndarray, Sequence[float], pd.Series]

#: Every result column `psm_batch_evaluate` can fill (PsmBatchOutput), in its order.
ALL_COLUMNS = tuple(
    name for name, _ in _capi.PsmBatchOutput._fields_ if name not in ("status", "limit_flags")
)
_UINT32_COLUMNS = frozenset({"flight_idle", "model_flags", "iterations", "limit_flags", "status"})

#: The columns returned by default (those of `psmodel batch`, plus the model flags).
DEFAULT_COLUMNS = (
    "lift_coefficient",
    "drag_coefficient",
    "lift_to_drag",
    "thrust_n",
    "thrust_coefficient",
    "overall_efficiency_in_service",
    "fuel_flow_kg_s",
    "flight_idle",
    "model_flags",
)


def _resolve_columns(columns) -> tuple:
    if columns is None:
        return DEFAULT_COLUMNS
    if isinstance(columns, str):
        if columns == "all":
            return ALL_COLUMNS
        columns = (columns,)
    wanted = tuple(columns)
    unknown = [c for c in wanted if c not in ALL_COLUMNS]
    if unknown:
        raise ValueError(
            f"unknown result column(s) {unknown}; choose from {list(ALL_COLUMNS)} or 'all'"
        )
    return wanted


def evaluate(
    aircraft: Union[str, Aircraft],
    mass_kg: ArrayLike,
    *,
    flight_level: ArrayLike,
    mach: Optional[ArrayLike] = None,
    true_airspeed_m_s: Optional[ArrayLike] = None,
    calibrated_airspeed_kt: Optional[ArrayLike] = None,
    calibrated_airspeed_m_s: Optional[ArrayLike] = None,
    equivalent_airspeed_m_s: Optional[ArrayLike] = None,
    air_temperature_k: Optional[ArrayLike] = None,
    isa_deviation_k: Optional[ArrayLike] = None,
    rate_of_climb_m_s: ArrayLike = 0.0,
    tas_rate_m_s2: ArrayLike = 0.0,
    tailwind_m_s: ArrayLike = 0.0,
    tailwind_rate_m_s2: ArrayLike = 0.0,
    latitude_deg: Optional[ArrayLike] = None,
    groundspeed_m_s: Optional[ArrayLike] = None,
    track_deg: Optional[ArrayLike] = None,
    columns: Union[None, str, Iterable[str]] = None,
    limits: bool = False,
    relaxed_limits: bool = False,
    deterioration_factor: Optional[float] = None,
    lower_calorific_value_j_kg: Optional[float] = None,
    flight_idle_floor: Optional[bool] = None,
    constant_gravity: Optional[bool] = None,
    output: str = "pandas",
    out: Optional[Mapping[str, np.ndarray]] = None,
    threads: Optional[int] = None,
) -> Union[pd.DataFrame, Dict[str, np.ndarray]]:
    """Evaluates the Poll-Schumann point model (Sections 2-7) at many points at once.

    One call of the C library's ``psm_batch_evaluate`` (the GIL is released during it):
    lift, drag, thrust (Eq. 13, mass-loss term included), engine overall efficiency and
    fuel flow (Eq. 19, or flight idle, Section 7) for every point.

    Inputs (SI units; flight levels are pressure altitudes in hundreds of feet) are
    scalars or numpy arrays / pandas Series of any int or float dtype, broadcast
    together as numpy does. float64 C-contiguous arrays of the full shape are passed
    to C without a copy; anything else (float32, strided, broadcast) is converted once.

    Parameters
    ----------
    aircraft : ICAO type code (``"A320"``) or :class:`psmodel.Aircraft`; one type per
        call (group a mixed fleet by type, as examples/dask_parquet.py does).
    mass_kg : total aircraft mass, kg.
    flight_level : flight level (FL, -20 to 650).
    mach | true_airspeed_m_s | calibrated_airspeed_kt | calibrated_airspeed_m_s | ... :
        the airspeed (... = equivalent_airspeed_m_s): give exactly one (CAS and EAS
        use the point's pressure, Appendix B; 1 kt = 1852/3600 m/s).
    air_temperature_k, isa_deviation_k : static air temperature, or the deviation from
        ISA; at most one (neither: ISA).
    rate_of_climb_m_s : true rate of climb dh/dt, m/s (default 0).
    tas_rate_m_s2 : dV/dt, m/s^2 (default 0).
    tailwind_m_s, tailwind_rate_m_s2 : tail-wind component and its rate (Eqs 12-13).
    latitude_deg : geodetic latitude for local gravity (Appendix A); None: constant g.
    groundspeed_m_s, track_deg : both or neither, with latitude_deg: Eotvos term (Eq. 7).
    columns : result columns, default :data:`DEFAULT_COLUMNS` (lift_coefficient,
        drag_coefficient, lift_to_drag, thrust_n, thrust_coefficient,
        overall_efficiency_in_service, fuel_flow_kg_s, flight_idle, model_flags);
        ``"all"`` for every one of :data:`ALL_COLUMNS` (static_pressure_pa,
        true_airspeed_m_s, reynolds_number, wave_drag_coefficient, ...), or a list.
        Fewer columns run faster.
    limits : also return ``limit_flags`` (:class:`psmodel.LimitFlag` bits, Section 5);
        ``relaxed_limits`` applies footnote 12's 20 % relaxation.
    deterioration_factor, lower_calorific_value_j_kg, flight_idle_floor, constant_gravity :
        the model options; None keeps the library's default (0.975, 43.13e6 J/kg,
        True, False).
    output : ``"pandas"`` (a DataFrame, inputs of at most one dimension) or ``"numpy"``
        (a dict of arrays shaped like the broadcast inputs).
    out : result arrays to write into instead of new ones, by column name (e.g. the
        dict of a previous ``output="numpy"`` call): C-contiguous, writable, of the
        broadcast shape, float64 (uint32 for ``status``, ``limit_flags``,
        ``flight_idle``, ``model_flags``, ``iterations``). Columns not in ``out`` are
        allocated. Reusing buffers saves the page faults of fresh memory, which cost
        more than the model itself when many columns are wanted.
    threads : None (default): one call of ``psm_batch_evaluate`` on the calling
        thread. An int: ``psm_batch_evaluate_parallel`` splits the rows into that many
        contiguous parts, each on its own thread (0: one per available core; fewer
        when a part would have under 4096 rows). The results, statuses and
        ``first_error`` are the serial call's, bit for bit, for any number of threads.

    Returns
    -------
    The wanted columns and ``status``: the :class:`psmodel.Status` code of each row
    (0 = OK). A row that cannot be evaluated (NaN, out of range, too steep) gets its
    status, NaN in the float columns and 0 in the integer ones; the other rows are
    unaffected and no exception is raised. The DataFrame's ``attrs["first_error"]``
    holds the library's message for the first failed row ("" if none).

    Raises
    ------
    TypeError : an input that is not real numbers (strings, bool, complex, object).
    ValueError : inputs that do not broadcast, no or several speeds, two temperatures,
        an unknown column name.
    psmodel.PsmError : the library refused the call as a whole (e.g. an option out of
        range: ``err.status`` is the C status, ``err.message`` its message);
        ``UnknownAircraftError`` for an unknown type code.

    Example
    -------
    >>> import psmodel
    >>> df = psmodel.evaluate("A320", 65000.0, mach=[0.76, 0.78], flight_level=350.0)
    >>> df[["fuel_flow_kg_s", "status"]]  # doctest: +SKIP
    """
    handle = get(aircraft)
    speeds = {
        "mach": mach,
        "true_airspeed_m_s": true_airspeed_m_s,
        "calibrated_airspeed_kt": calibrated_airspeed_kt,
        "calibrated_airspeed_m_s": calibrated_airspeed_m_s,
        "equivalent_airspeed_m_s": equivalent_airspeed_m_s,
    }
    given = [k for k, v in speeds.items() if v is not None]
    if len(given) != 1:
        raise ValueError(f"give exactly one speed of {list(speeds)} (got {given or 'none'})")
    if air_temperature_k is not None and isa_deviation_k is not None:
        raise ValueError("give at most one of air_temperature_k and isa_deviation_k")
    if (groundspeed_m_s is None) != (track_deg is None):
        raise ValueError("give groundspeed_m_s and track_deg together (or neither)")
    if output not in ("pandas", "numpy"):
        raise ValueError(f"output must be 'pandas' or 'numpy', not {output!r}")
    wanted = _resolve_columns(columns)
    if threads is not None and (
        isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 0
    ):
        raise ValueError(f"threads must be None or an int >= 0 (0: one per core), not {threads!r}")

    # Every input, by its PsmBatchInput field name; zero rates stay NULL (C default 0).
    raw = {
        "mass_kg": mass_kg,
        "flight_level": flight_level,
        "air_temperature_k": air_temperature_k,
        "isa_deviation_k": isa_deviation_k,
        "latitude_deg": latitude_deg,
        "groundspeed_m_s": groundspeed_m_s,
        "track_deg": track_deg,
    }
    speed_name = given[0]
    speed_field = (
        "calibrated_airspeed_m_s" if speed_name == "calibrated_airspeed_kt" else speed_name
    )
    optional_rates = {
        "rate_of_climb_m_s": rate_of_climb_m_s,
        "true_airspeed_rate_m_s2": tas_rate_m_s2,
        "tailwind_m_s": tailwind_m_s,
        "tailwind_rate_m_s2": tailwind_rate_m_s2,
    }
    arrays = {k: numeric_array(k, v) for k, v in raw.items() if v is not None}
    arrays[speed_field] = numeric_array(speed_name, speeds[speed_name])
    for k, v in optional_rates.items():
        if v is None:
            raise TypeError(f"{k} must be a number or an array, not None")
        if not is_scalar_zero(numeric_array(k, v)):
            arrays[k] = numeric_array(k, v)
    shape = broadcast_shape(arrays)
    if output == "pandas" and len(shape) > 1:
        raise ValueError(
            f"the inputs broadcast to shape {shape}; a DataFrame needs at most one "
            "dimension (use output='numpy')"
        )
    index = _common_index(raw, speeds[speed_name], optional_rates, shape)
    inputs = {k: column(a, shape) for k, a in arrays.items()}
    if speed_name == "calibrated_airspeed_kt":
        inputs[speed_field] = inputs[speed_field] * KNOT_M_S
    count = math.prod(shape)

    batch_in = _capi.PsmBatchInput()
    for k, a in inputs.items():
        setattr(batch_in, k, pointer(a))
    batch_in.relaxed_limits = 1 if relaxed_limits else 0
    names = wanted + (("limit_flags",) if limits else ()) + ("status",)
    fresh = _fresh_columns([n for n in names if out is None or n not in out], count)
    results = {}
    batch_out = _capi.PsmBatchOutput()
    for name in names:
        dtype = np.uint32 if name in _UINT32_COLUMNS else np.float64
        results[name] = fresh[name] if name in fresh else _output_array(name, dtype, shape, out)
        setattr(
            batch_out,
            name,
            uint32_pointer(results[name]) if dtype == np.uint32 else pointer(results[name]),
        )
    if out is not None:
        for name, result in results.items():
            for k, a in inputs.items():
                if np.may_share_memory(result, a):
                    raise ValueError(f"out[{name!r}] overlaps the input {k}")
    options = model_options(
        deterioration_factor, lower_calorific_value_j_kg, flight_idle_floor, constant_gravity
    )

    first_error = ""
    if count > 0:
        args = (
            handle._handle,
            ctypes.byref(options),
            count,
            ctypes.byref(batch_in),
            ctypes.byref(batch_out),
        )
        if threads is None:
            code = _capi.lib.psm_batch_evaluate(*args)
        else:
            code = _capi.lib.psm_batch_evaluate_parallel(*args, int(threads))
        if code == _capi.PSM_ERR_ROWS_FAILED:
            first_error = last_error(code).message
        else:
            check(code)
    # The inputs are referenced until here (the C call read them through pointers).
    del inputs

    if output == "numpy":
        return {k: v.reshape(shape) for k, v in results.items()}
    frame = pd.DataFrame(results, index=index, copy=False)
    frame.attrs["first_error"] = first_error
    return frame


def _fresh_columns(names: Sequence[str], count: int) -> Dict[str, np.ndarray]:
    """New flat result columns: those of one dtype are the rows of one 2-D array.

    One large allocation instead of one per column: the kernel then maps the fresh
    memory in huge pages (numpy asks for them on large arrays), so the first writes,
    inside the C call, fault far fewer pages than many separate column arrays do. A
    column keeps the whole block alive (``df[["fuel_flow_kg_s"]].copy()`` to keep one).
    """
    columns = {}
    for dtype in (np.float64, np.uint32):
        group = [n for n in names if (n in _UINT32_COLUMNS) == (dtype == np.uint32)]
        if group:
            columns.update(zip(group, np.empty((len(group), count), dtype=dtype)))
    return columns


def _output_array(name: str, dtype, shape: tuple, out) -> np.ndarray:
    """A flat result column from the caller's `out` (checked)."""
    given = out[name]
    if not isinstance(given, np.ndarray) or given.dtype != dtype:
        raise TypeError(f"out[{name!r}] must be a numpy array of dtype {np.dtype(dtype).name}")
    if given.shape != shape or not given.flags.c_contiguous or not given.flags.writeable:
        raise ValueError(
            f"out[{name!r}] must be C-contiguous and writable with shape {shape} "
            f"(got shape {given.shape})"
        )
    return given.reshape(-1)


def _common_index(raw: dict, speed, rates: dict, shape: tuple):
    """The index of the first pandas Series among the inputs, if it fits the shape."""
    for value in (*raw.values(), speed, *rates.values()):
        if isinstance(value, pd.Series) and value.shape == shape:
            return value.index
    return None


def limits(
    aircraft: Union[str, Aircraft],
    mass_kg: float,
    *,
    mach: Optional[float] = None,
    isa_deviation_k: float = 0.0,
    relaxed: bool = False,
) -> dict:
    """The operating envelope (Section 5) at one mass, ISA deviation and Mach number.

    ``psm_envelope_compute``: the manoeuvre (buffet) boundary at this Mach (Eq. 47), the
    aerodynamic ceiling (exact and Eqs 52-53), the service ceiling (exact, Eq. E2, and
    Eqs E7-E13), the cabin-pressure limit (Eq. 58), the maximum-speed limits
    (Eqs 59-63), the 250 kt rule (Eq. 64) and the design optimum (Eq. 48).

    Parameters
    ----------
    aircraft : ICAO type code or :class:`psmodel.Aircraft`.
    mass_kg : aircraft mass, kg.
    mach : Mach number (default: the type's design optimum M_DO).
    isa_deviation_k : constant deviation from ISA, K (-60 to 60).
    relaxed : footnote 12's 20 % relaxation (as for recorded data).

    Returns
    -------
    dict of the ``PsmEnvelope`` fields (flight levels in hundreds of feet, SI units);
    a quantity without a solution is None (its ``has_*`` flag is dropped).

    Raises psmodel.PsmError for inputs out of range.
    """
    handle = get(aircraft)
    if mach is None:
        mach = handle.info()["m_do"]
    envelope = _capi.PsmEnvelope()
    check(
        _capi.lib.psm_envelope_compute(
            handle._handle,
            float(mass_kg),
            float(isa_deviation_k),
            1 if relaxed else 0,
            float(mach),
            ctypes.byref(envelope),
        )
    )
    out = {
        "aircraft": handle.code,
        "mass_kg": float(mass_kg),
        "mach": float(mach),
        "isa_deviation_k": float(isa_deviation_k),
        "relaxed": bool(relaxed),
    }
    has = {
        "service_ceiling_flight_level": envelope.has_service_ceiling,
        "service_ceiling_approx_flight_level": envelope.has_service_ceiling_approx,
        "max_speed_min_flight_level": envelope.has_max_speed_min_flight_level,
    }
    for name, _ in _capi.PsmEnvelope._fields_:
        if name.startswith("has_") or name == "reserved":
            continue
        value = getattr(envelope, name)
        out[name] = None if has.get(name, 1) == 0 else value
    return out


def flight_idle_fuel_flow(aircraft: Union[str, Aircraft], flight_level: float) -> float:
    """Total flight-idle fuel flow at a flight level, Eq. (65), kg/s."""
    value = ctypes.c_double()
    check(
        _capi.lib.psm_flight_idle_compute(
            get(aircraft)._handle, float(flight_level), ctypes.byref(value)
        )
    )
    return value.value
