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
//! scheme (`integration::integrate_checked`, one step per interval up to 60 s, more beyond);
//! its error is far below the model's (a 20-minute step agrees with 1-s steps to 1 g).
//! Intervals touching a ground or Section 8 point use the trapezoidal rule on the two
//! end fuel flows. Bad points and, with `filter_envelope`, points outside the envelope
//! are bridged: the interval runs from the last good point to the next one, and the
//! bridged points get the mass interpolated linearly in time.
//!
//! Memory: `FlightProcessor` keeps about one smoothing window of points; it never holds
//! the record (see `process`, which drives the stages: `timing`, `garbage`, `spike`,
//! `rates`, `integrate`, `summary`).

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
