//! The C ABI of libpsmodel (`include/psmodel.h`, generated from this crate by cbindgen).
//!
//! A thin adapter over the `psmodel` crate: it checks what C passes in, converts it,
//! calls the core and maps the result or error back. No equation lives here. It is its
//! own package, so the `psm_` symbols are in `libpsmodel.so`/`.a` only: the core, the
//! CLI and the FMU link none of them.
//!
//! Conventions (repeated in the header):
//! * every symbol starts with `psm_` (functions) or `Psm` / `PSM_` (types, constants);
//! * a fallible function returns a `PsmStatus`; outputs are written only on `PSM_OK`;
//!   `psm_last_error_message()` then says what went wrong (per thread);
//! * every pointer is checked (NULL → `PSM_ERR_NULL_POINTER`), NaN/Inf and out-of-range
//!   values give `PSM_ERR_OUT_OF_RANGE`, and no Rust panic crosses the boundary
//!   (`PSM_ERR_INTERNAL`);
//! * functions are named `psm_<object>_<verb>` (`psm_point_evaluate`,
//!   `psm_batch_evaluate`, `psm_aircraft_free`); the names of 0.2 that did not follow
//!   it are kept as `#define` aliases in the header (`cbindgen.toml`);
//! * handles are opaque, immutable and thread-safe; `_free(NULL)` is a no-op;
//! * optional inputs are selected explicitly (`*_kind`, `has_*`, or a NULL batch
//!   column), never by a NaN sentinel.

// Declared in the order of the header (cbindgen follows it): errors and version first,
// then the aircraft, one point, many points, limits, fuel, air data, the whole flight,
// many flights.
pub mod status;

pub mod version;

pub mod args;

pub mod aircraft;

pub mod aircraft_info;

pub mod point;

pub mod flags;

pub mod batch;

pub mod limits;

pub mod fuel;

pub mod air_data;

pub mod flight;

pub mod fleet;

pub use air_data::*;
pub use aircraft::*;
pub use aircraft_info::*;
pub use batch::*;
pub use flags::*;
pub use fleet::*;
pub use flight::*;
pub use fuel::*;
pub use limits::*;
pub use point::*;
pub use status::{
    last_error, psm_last_error_message, psm_status_string, PsmStatus, LAST_ERROR_CAPACITY,
};
pub use version::*;

#[cfg(test)]
mod tests;
