//! Fleet inventories: many flights of many types in one run, each through the same
//! processing as one flight (`trajectory`), with the type resolved from its designator,
//! the initial mass set by a rule, and the emissions that follow from the fuel.
//!
//! - [`assemble`]: interleaved rows of many aircraft put together into flights, with
//!   bounded memory;
//! - [`types`]: designator → modelled type (the database and `data/aircraft_synonyms.csv`);
//! - [`mass`]: the take-off mass estimated from the flight's own trip;
//! - [`emissions`]: CO₂, H₂O and SO₂ from the fuel;
//! - [`flight`]: one record of an inventory (one or more flights), end to end;
//! - [`run`]: rows told apart by a flight id, and records run on every core.
//!
//! The method, its defaults and its sources are in `docs/fleet.md`.

pub mod assemble;
pub mod emissions;
pub mod flight;
pub mod mass;
pub mod run;
pub mod types;

pub use assemble::{AssembledFlight, FlightAssembler};
pub use emissions::{EmissionIndices, Emissions};
pub use flight::{
    run_flight, FleetData, FleetOptions, FlightInput, FlightResult, FlightStatus, MassRule,
    MassSource,
};
pub use mass::{estimate_take_off_mass, MassEstimate, MassEstimateRule, MassTable, TypeMasses};
pub use run::{records_by_id, run_records};
pub use types::{Resolution, TypeTable};
