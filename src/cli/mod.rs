//! Subcommands of the `psmodel` tool: thin adapters over the library (no physics here).

pub mod aircraft;
pub mod batch;
pub mod common;
pub mod envelope;
pub mod flight;
pub mod limits;
pub mod plot;
pub mod point;
