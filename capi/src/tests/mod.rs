//! The C ABI tested from Rust: each `psm_` function called as C would call it (raw
//! pointers, NULLs, bad selectors), and the committed header checked against the code.
//! They are unit tests of this crate because the package builds no Rust library that
//! integration tests could link (only libpsmodel.so and libpsmodel.a).

mod aircraft;
mod aircraft_mirror;
mod batch;
mod common;
mod flags_mirror;
mod flight;
mod header;
mod limits;
mod messages;
mod point;
