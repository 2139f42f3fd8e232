//! The AUV of the paper as the FMI 2.0 co-simulation FMU `AuvPlant` (design.md §4): the variable table
//! ([`variables`]) and a thin adapter to [`auv::plant`] ([`model`]); the `fmi2*` entry points, the state
//! machine and FMU-state handling come from the `fmi2` export layer.
//!
//! The crate is a `cdylib` (the FMU binary) and an `rlib` (for the packager, which calls
//! [`model_description()`], and for tests that call the exported functions through the C ABI).

pub mod model;
pub mod variables;

pub use model::AuvPlant;

fmi2::export_fmu!(crate::model::AuvPlant);
