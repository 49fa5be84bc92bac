//! The full flight profile from a recorded or planned trajectory (the paper's title job).
//!
//! Given the aircraft, the initial (take-off) mass and a time series, the module derives
//! what each point lacks — Mach and true airspeed from whatever speed is given
//! (Appendix B, Eq. 14), the rate of climb from the flight-level series (Eq. 15), the
//! acceleration and wind-rate terms of Eq. (13) from smoothed slopes — labels the phase,
//! evaluates the point model (Sections 2–7, flight idle in descent), checks the relaxed
//! operating envelope (Section 5, footnote 12) and integrates the mass forward in time.
//!
//! **Mass integration.** dm/dt = −ṁ_f(m, state(t)). Between two consecutive good points
//! the state is taken to vary linearly and the ODE is integrated with the classical RK4
//! scheme (`integration::integrate_checked`, one step per interval up to 60 s, more beyond;
//! for the usual short interval `integration::integrate_prepared_interval`, from states
//! prepared eight intervals at a time in SIMD lanes, and the runs of consecutive clean
//! intervals by `integration::integrate_prepared_chain`, all eight steps' stages in the
//! lanes at once, to ~5e-13 of the exact stages' mass per step); its error is far
//! below the model's (a 20-minute step agrees with 1-s steps to 1 g).
//! Intervals touching a ground or Section 8 point use the trapezoidal rule on the two
//! end fuel flows. Bad points and, with `filter_envelope`, points outside the envelope
//! are bridged: the interval runs from the last good point to the next one, and the
//! bridged points get the mass interpolated linearly in time.
//!
//! Memory: `FlightProcessor` keeps about one smoothing window of points; it never holds
//! the record (see `process`, which drives the stages: `timing`, `garbage`, `spike`,
//! `rates`, `integrate`, `summary`).

/// Declares a field-less enum from one table of variants and their output names, with
/// `ALL` (every value in declaration order, so `value as usize` indexes it) and `name`
/// (the text written in status columns and summary keys): a variant cannot be added to
/// one list and forgotten in another.
macro_rules! named_enum {
    ($(#[$meta:meta])* pub enum $enum:ident {
        $($(#[$variant_meta:meta])* $variant:ident => $name:literal,)*
    }) => {
        $(#[$meta])*
        pub enum $enum {
            $($(#[$variant_meta])* $variant,)*
        }

        impl $enum {
            /// Every value, in declaration order.
            pub const ALL: [$enum; [$($enum::$variant),*].len()] = [$($enum::$variant),*];

            /// The name written in outputs.
            pub fn name(self) -> &'static str {
                match self {
                    $($enum::$variant => $name,)*
                }
            }
        }
    };
}

pub mod air;
pub mod garbage;
pub mod input;
pub mod integrate;
pub mod phases;
pub mod process;
pub mod rates;
pub mod smoothing;
pub mod spike;
pub mod status;
pub mod summary;
pub mod synthetic;
pub mod timing;

pub use input::{ColumnError, ColumnMap, Sample, Speed, Vertical, Wind};
pub use phases::Phase;
pub use process::{
    run_trajectory, FlightProcessor, PointOutput, TrajectoryOptions, DEFAULT_SMOOTHING_WINDOW_S,
};
pub use status::{BadData, GroundReason, Status, StatusKind};
pub use summary::{FlightStart, FlightSummary, PhaseTotals, Summary};
