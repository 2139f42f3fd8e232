//! The paper's controllers as the FMI 2.0 and FMI 3.0 co-simulation FMU `AuvController` (design.md §4): the variable
//! table ([`variables`]) and a thin adapter to [`auv::control`] ([`model`]); the `fmi2*` and `fmi3*` entry points, the
//! state machine and FMU-state handling come from the `fmi2` and `fmi3` export layers.
//!
//! The crate is a `cdylib` (the FMU binary) and an `rlib` (for the packager, which calls
//! [`model_description()`], and for tests that call the exported functions through the C ABI).

pub mod model;
pub mod variables;

pub use model::AuvController;

fmi2::export_fmu!(crate::model::AuvController);
// The same model through FMI 3.0 (`fmi3*` entry points, `model_description_fmi3()`): one binary serves the
// FMI 2.0 archive `AuvController.fmu` and the FMI 3.0 archive `AuvController-fmi3.fmu`.
fmi3::export_fmu3!(crate::model::AuvController);
