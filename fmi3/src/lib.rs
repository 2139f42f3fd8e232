//! FMI 3.0 co-simulation for the models of the [`fmi2`] layer: the C types of the FMI 3.0 headers
//! ([`types`]) and an export layer — one macro, [`export_fmu3!`] — that gives a [`fmi2::Model`] every
//! `fmi3*` entry point beside its `fmi2*` ones, in the same binary. One implementation of each model,
//! two interfaces: the variable table ([`fmi2::Definition`]), the model trait, the FMU-state payload and
//! the logging categories are the FMI 2.0 layer's; this crate adds what differs between the versions:
//! the FMI 3.0 variables (arrays, [`mod@interface`]), the state machine ([`state_machine`]), the entry points
//! ([`entry`]), the FMU-state header ([`serialize`]) and the FMI 3.0 modelDescription ([`describe()`]).
//!
//! # Behaviour at the C boundary (what an importer sees)
//! - Variables: a family `eta[1]` … `eta[6]` of the FMI 2.0 table is the FMI 3.0 array `eta` (value
//!   reference of `eta[1]`, `<Dimension start="6"/>`), read and written whole: `nValues` must equal the
//!   number of values the listed variables hold, and the value reference of an element other than the
//!   first is not a variable. Real → Float64, Integer → Int32, Enumeration → Enumeration (accessed with
//!   the Int64 functions), plus the independent variable `time`. Getters and setters of types the model
//!   has no variable of check their arguments the same way and refuse every value reference.
//! - State machine: Instantiated → (fmi3EnterInitializationMode) Initialization Mode →
//!   (fmi3ExitInitializationMode) Step Mode → (fmi3Terminate) Terminated; no Event Mode
//!   (`hasEventMode="false"`; `eventModeUsed=true` is refused at instantiation), no intermediate update,
//!   no clocks, no Configuration Mode. An illegal call returns `fmi3Error` and logs "`fmi3Xxx`: illegal
//!   call in state S"; misuse leaves the instance unchanged; a model failure enters Error; a discarded step
//!   enters Step Discarded; a failed fmi3Reset enters Fatal.
//! - Checks: those of the FMI 2.0 layer (NULL instance, NULL arrays with a non-zero length, unknown value
//!   references, wrong type, sets forbidden by causality/variability in the current state, NaN or
//!   out-of-range values, enumeration values that are not items, an instantiationToken that is not this
//!   binary's, step size ≤ 0, a communication point other than the FMU's time, a step past stopTime,
//!   panics caught), plus `nValues` against the variables' sizes and NULL out-arguments of fmi3DoStep.
//! - Unsupported functions (Model Exchange, Scheduled Execution, Event Mode, clocks, Configuration Mode,
//!   directional/adjoint derivatives, output derivatives) return `fmi3Error` with the reason;
//!   fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution return NULL and log why.
//! - fmi3GetNumberOfVariableDependencies/fmi3GetVariableDependencies answer per element
//!   (`providesPerElementDependencies="true"`) for outputs, from the FMI 2.0 table's `depends_on`.
//! - FMU states are those of the FMI 2.0 layer (independent copies including time and state, owned by the
//!   instance, freed with it), serialized with an FMI 3.0 header ([`serialize`]).

mod describe;
pub mod entry;
mod export;
mod instance;
pub mod interface;
pub mod serialize;
pub mod state_machine;
#[cfg(feature = "testing")]
pub mod testing;
pub mod types;

pub use model_description;

pub use export::EXPORTED_FUNCTIONS;
pub use interface::{Interface, Variable3, VariableType};
pub use state_machine::{Function, Phase};

/// The FMI 3.0 modelDescription a model's definition yields (what `model_description_fmi3()` of an
/// exported FMU returns), checked against the FMI 3.0 rules `model_description::fmi3` validates.
pub fn describe<M: fmi2::Model>() -> Result<model_description::fmi3::ModelDescription, String> {
    let interface = interface::Interface::build(fmi2::Table::build(M::definition())?)?;
    let md = describe::model_description(&interface);
    let errors: Vec<String> = md
        .validate()
        .into_iter()
        .filter(|v| v.severity == model_description::fmi3::Severity::Error)
        .map(|v| v.message)
        .collect();
    if errors.is_empty() {
        Ok(md)
    } else {
        Err(format!(
            "the FMI 3.0 modelDescription breaks FMI 3.0 rules: {}",
            errors.join("; ")
        ))
    }
}

/// The FMI 3.0 interface of a model (its variables and instantiationToken), without exporting it.
pub fn interface<M: fmi2::Model>() -> Result<Interface, String> {
    interface::Interface::build(fmi2::Table::build(M::definition())?)
}
