//! # psmodel — the Poll–Schumann aircraft performance model
//!
//! A reference implementation of D.I.A. Poll and U. Schumann, "An estimation method for
//! the fuel burn and other performance characteristics of civil transport aircraft;
//! part 3 full flight profile when the trajectory is specified", The Aeronautical
//! Journal (2025), doi:10.1017/aer.2024.141. Equation numbers in the doc comments are
//! the paper's.
//!
//! ```
//! use psmodel::{evaluate, AircraftDatabase, FlightState, ModelOptions};
//! let a320 = AircraftDatabase::embedded().get("A320").unwrap();
//! let point = evaluate(a320, &FlightState::steady(65_000.0, 0.78, 350.0), &ModelOptions::default()).unwrap();
//! assert!(point.fuel_flow_kg_s > 0.6 && point.fuel_flow_kg_s < 0.75);
//! ```

pub mod aerodynamics;
pub mod air_data;
pub mod aircraft;
pub mod atmosphere;
pub mod batch;
pub mod constants;
pub mod csv_rows;
pub mod decimal;
pub mod engine;
pub mod error;
pub mod flags;
pub mod fleet;
pub mod flight_idle;
pub mod gravity;
pub mod integration;
pub mod kinematics;
pub mod lanes;
pub mod limits;
pub mod lto;
pub mod math;
pub mod parallel;
pub mod performance;
pub mod point;
pub mod ranges;
pub mod trajectory;
pub mod trig;

#[cfg(test)]
mod test_rng;

pub use aircraft::{Aircraft, AircraftDatabase, AircraftRecord};
pub use atmosphere::Atmosphere;
pub use batch::{evaluate_batch, evaluate_batch_parallel};
pub use error::ModelError;
pub use flags::{LimitFlags, ModelFlags};
pub use performance::evaluate;
pub use point::{AirTemperature, FlightState, GroundTrack, ModelOptions, PointResult};
