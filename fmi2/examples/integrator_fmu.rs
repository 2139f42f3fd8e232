//! The layer's test model as a real FMU binary (`cargo build -p fmi2 --example integrator_fmu`):
//! packaged by the packaging tests and validated with fmpy before the AUV FMUs exist.

#[path = "integrator_model/mod.rs"]
pub mod integrator_model;

fmi2::export_fmu!(integrator_model::Integrator);
