//! FMI 2.0 co-simulation for Rust models: the C types of the standard's headers ([`types`]) and an
//! export layer — one trait ([`Model`]) and one macro ([`export_fmu!`]) — that turns a model into
//! an FMU binary with every `fmi2*` entry point, the standard's state machine, argument checks,
//! logging with categories, panic safety and FMU-state get/set/serialize handling.
//!
//! A model declares its variables once ([`Definition`]); the layer derives from that table both
//! the value-reference index the binary uses (O(1), no allocation per get/set) and the
//! modelDescription (`model_description()`, emitted by the macro), so XML and binary always agree;
//! the GUID is `model_description::interface_guid` of it (a hash of the interface).
//!
//! # Example: an integrator `x' = k·u`
//! ```
//! use fmi2::{real, Causality::*, Definition, Environment, Logger, Model, StepError, Variability::*};
//! use fmi2::serialize::{StateReader, StateWriter};
//!
//! const U: u32 = 0; // input
//! const X: u32 = 1; // output (the state)
//! const K: u32 = 2; // fixed parameter (gain)
//!
//! pub struct Integrator { u: f64, x: f64, k: f64 }
//!
//! impl Model for Integrator {
//!     type State = (f64, f64, f64);
//!
//!     fn definition() -> Definition {
//!         Definition::new("Integrator")
//!             .description("x' = k u")
//!             .variable(real("u", U, Input, Continuous).start(0.0).description("rate"))
//!             .variable(real("x", X, Output, Continuous).depends_on(&[]).description("integral"))
//!             .variable(real("k", K, Parameter, Fixed).start(1.0).description("gain"))
//!     }
//!     fn instantiate(_env: &Environment) -> Result<Self, String> {
//!         Ok(Integrator { u: 0.0, x: 0.0, k: 1.0 })
//!     }
//!     fn get_real(&self, vr: u32) -> f64 {
//!         match vr { U => self.u, X => self.x, _ => self.k } // the layer only passes declared Reals
//!     }
//!     fn set_real(&mut self, vr: u32, v: f64) -> Result<(), String> {
//!         match vr { U => self.u = v, _ => self.k = v } // only inputs/parameters reach here
//!         Ok(())
//!     }
//!     fn do_step(&mut self, _t: f64, h: f64, _log: &Logger) -> Result<(), StepError> {
//!         self.x += self.k * self.u * h;
//!         Ok(())
//!     }
//!     fn snapshot(&self) -> Self::State { (self.u, self.x, self.k) }
//!     fn restore(&mut self, s: &Self::State) { (self.u, self.x, self.k) = *s; }
//!     fn serialize_state(s: &Self::State, out: &mut Vec<u8>) {
//!         let mut w = StateWriter::append_to(out);
//!         w.f64s(&[s.0, s.1, s.2]);
//!     }
//!     fn deserialize_state(bytes: &[u8]) -> Result<Self::State, String> {
//!         let mut r = StateReader::new(bytes);
//!         let s = (r.f64()?, r.f64()?, r.f64()?);
//!         r.finish()?;
//!         Ok(s)
//!     }
//! }
//!
//! // In the FMU crate (crate-type cdylib + rlib): emits fmi2Instantiate, fmi2DoStep, … and
//! // `pub fn model_description()`.
//! fmi2::export_fmu!(Integrator);
//!
//! fn main() {
//!     let md = model_description();
//!     assert_eq!(md.model_variables.len(), 3);
//!     assert!(md.guid.starts_with('{'));
//! }
//! ```
//! The macro must be invoked at module level (it emits a module and a `pub fn`).
//!
//! # Behaviour at the C boundary (what an importer sees)
//! - State machine: every function is checked against the standard's table (§4.2.4,
//!   [`state_machine`]); an illegal call returns `fmi2Error` and logs "`fmi2Xxx`: illegal call in
//!   state S". Misuse (illegal call, bad argument) leaves the instance unchanged; a model failure
//!   (`do_step`/initialization error, panic) enters `error`; a failed `fmi2Reset` enters `fatal`.
//! - Checks: NULL instance, NULL arrays with n > 0, unknown value reference, wrong base type, a set
//!   forbidden by causality/variability in the current state (outputs, locals, calculated
//!   parameters and constants never; fixed parameters only before `fmi2ExitInitializationMode`),
//!   NaN or out-of-`min`/`max` values, enumeration values that are not items, GUID mismatch,
//!   fmuType not co-simulation, step size ≤ 0 or not finite, a communication point other than the
//!   FMU's time (relative tolerance [`TIME_TOLERANCE`]), a step past a defined stopTime.
//! - Cost per call (what a master pays at every communication point): the checks above read one
//!   16-bit entry per value reference ([`Table::access`]), and fmi2GetReal/fmi2SetReal skip even that
//!   when a call repeats the previous call's list of references in the same state (values are still
//!   checked). A model that overrides [`Model::get_reals`]/[`Model::set_reals`] with [`gather`] and
//!   [`scatter`] moves its array variables as slices. No allocation on these paths.
//! - Testing an FMU crate through its C ABI: the feature `testing` adds [`testing`] (an instance
//!   with a message-keeping logger over a table of the crate's entry points, `fmi2::api!(crate)`).
//! - Unsupported functions (directional derivatives, input/output derivatives, CancelStep without
//!   asynchronous steps) return `fmi2Error` with a message; `fmi2Get*Status` answer
//!   `fmi2LastSuccessfulTime` (Real) and `fmi2Terminated` (Boolean, always false) and return
//!   `fmi2Discard` for the kinds that need asynchronous stepping.
//! - FMU states are independent copies that include time and the state-machine state, owned by the
//!   instance (foreign pointers are rejected; all are freed with the instance). The serialized form
//!   is described in [`serialize`]. Restoring a state taken after initialization is valid straight
//!   after `fmi2Instantiate` and leaves the instance in `stepComplete` at the saved time.

// Every public item says what it is: these crates are built on by others (cargo doc --workspace).
#![warn(missing_docs)]

mod arrays;
mod block;
mod checked;
pub mod entry;
mod export;
mod instance;
pub mod logging;
mod model;
pub mod resource;
pub mod serialize;
pub mod state_machine;
mod table;
#[cfg(feature = "testing")]
pub mod testing;
pub mod types;
mod variables;

pub use model_description;
pub use model_description::{BaseUnit, Causality, Initial, Variability};

pub use arrays::{check_finite, from_element, from_element_mut, gather, scatter};
pub use block::{Block, Shape};
pub use checked::CheckedList;
pub use export::EXPORTED_FUNCTIONS;
pub use instance::TIME_TOLERANCE;
pub use logging::{Category, Logger};
pub use model::{
    enumeration_type, unit, unit_with_display, Definition, Environment, Model, StepError,
};
pub use model_description::default_initial;
pub use state_machine::{Function, Phase};
pub use table::{set_forbidden, Slot, Table, MAX_VALUE_REFERENCE};
pub use variables::{
    boolean, enumeration, integer, real, real_array, real_block, real_matrix, string, BaseType,
    IntoVariables, Start, ValueReference, Variable, VariableArray,
};

/// The modelDescription a model's definition yields (what `model_description()` of an exported
/// FMU returns), without exporting it; for tools and tests.
pub fn describe<M: Model>() -> Result<model_description::ModelDescription, String> {
    Table::build(M::definition())?.model_description()
}
