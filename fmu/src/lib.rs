//! # psmodel-fmu — the Poll–Schumann model as an FMI 2.0 Co-Simulation FMU
//!
//! The cdylib exports the 34 `fmi2*` functions of FMI 2.0 Co-Simulation over the core
//! library `psmodel`; `build-fmu` packs it with the `modelDescription.xml` and the
//! documentation page produced from the same variable table ([`variables::VARIABLES`]).
//! See `fmu/README.md` for the interface and how to build and test.
//!
//! Layers, as the Modelica Reference-FMUs separate fmi2Functions.c from model.c:
//! [`fmi2`] (the C types), [`export`] (C ABI: panic boundary, pointer checks),
//! [`instance`] (the FMI call layer: argument and state checks, messages), [`mode`]
//! (the state machine's states and per-function masks), [`logging`] (categories and
//! the logger), [`snapshot`] (FMU states and their checked byte form), [`model`] (the
//! values and the adapter to the core: no equation here), [`variables`] (the table),
//! [`model_description`] and [`documentation`] (generated files).

pub mod documentation;
pub mod export;
pub mod export3;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod logging;
pub mod mode;
pub mod model;
pub mod model_description;
pub mod snapshot;
pub mod variables;
