//! # psmodel-fmu — the Poll–Schumann model as an FMI 2.0 Co-Simulation FMU
//!
//! The cdylib exports the 34 `fmi2*` functions of FMI 2.0 Co-Simulation over the core
//! library `psmodel`; `build-fmu` packs it with the `modelDescription.xml` and the
//! documentation page produced from the same variable table ([`variables::VARIABLES`]).
//! See `fmu/README.md` for the interface and how to build and test.
//!
//! Layers: [`fmi2`] (the C types), [`export`] (C ABI: panic boundary, pointer checks),
//! [`instance`] (the FMI state machine, Get/Set, DoStep, FMU state), [`model`] (the
//! adapter to the core: no equation here), [`variables`] (the table),
//! [`model_description`] and [`documentation`] (generated files).

pub mod documentation;
pub mod export;
pub mod fmi2;
pub mod instance;
pub mod model;
pub mod model_description;
pub mod variables;
