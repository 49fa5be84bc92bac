"""Turning user inputs into the C library's contiguous float64 columns, and options."""

from __future__ import annotations

from typing import Optional

import numpy as np
import pandas as pd

from . import _capi

KNOT_M_S = 1852.0 / 3600.0  # the international knot, as the CLI's constant


def numeric_array(name: str, value) -> np.ndarray:
    """`value` as an ndarray of a real number dtype (no copy when it already is one)."""
    if isinstance(value, (pd.Series, pd.Index)) and not isinstance(value.dtype, np.dtype):
        # A pandas extension dtype (Float64, Int64 with <NA>): missing becomes NaN.
        if pd.api.types.is_numeric_dtype(value.dtype) and not pd.api.types.is_bool_dtype(
            value.dtype
        ):
            value = value.to_numpy(dtype=np.float64, na_value=np.nan)
    array = np.asarray(value)
    if array.dtype.kind not in "iuf":
        raise TypeError(
            f"{name} must hold real numbers (int or float dtype), not {array.dtype} "
            f"(e.g. {np.ravel(array)[:1].tolist()})"
        )
    return array


def broadcast_shape(columns: dict) -> tuple:
    """The common shape of the given columns (a ValueError naming them if none)."""
    shapes = {name: np.shape(a) for name, a in columns.items()}
    try:
        return np.broadcast_shapes(*shapes.values())
    except ValueError:
        detail = ", ".join(f"{n} {s}" for n, s in shapes.items())
        raise ValueError(f"the inputs do not broadcast to one shape: {detail}") from None


def column(array: np.ndarray, shape: tuple) -> np.ndarray:
    """A C-contiguous float64 1-D view of `array` broadcast to `shape`.

    No copy when `array` already is float64, C-contiguous and of the full shape;
    otherwise one converted (or broadcast) copy.
    """
    if array.shape != shape:
        array = np.broadcast_to(array, shape)
    return np.ascontiguousarray(array, dtype=np.float64).reshape(-1)


def pointer(array: Optional[np.ndarray]) -> Optional[int]:
    """The address of the array's data for a column pointer field, or NULL for None."""
    if array is None:
        return None
    return array.ctypes.data


# The columns' element type is set by the dtype the caller allocated (float64 or uint32).
uint32_pointer = pointer


def is_scalar_zero(value) -> bool:
    """True for the scalar 0 (a column the C library takes as 0 when it is NULL)."""
    return np.ndim(value) == 0 and float(value) == 0.0 and not isinstance(value, bool)


def model_options(
    deterioration_factor: Optional[float],
    lower_calorific_value_j_kg: Optional[float],
    flight_idle_floor: Optional[bool],
    constant_gravity: Optional[bool],
) -> _capi.PsmOptions:
    """`psm_options_default()` with the given keywords changed (None: the default)."""
    options = _capi.lib.psm_options_default()
    if deterioration_factor is not None:
        options.deterioration_factor = float(deterioration_factor)
    if lower_calorific_value_j_kg is not None:
        options.lower_calorific_value_j_kg = float(lower_calorific_value_j_kg)
    if flight_idle_floor is not None:
        options.flight_idle_floor = 1 if flight_idle_floor else 0
    if constant_gravity is not None:
        options.constant_gravity = 1 if constant_gravity else 0
    return options
