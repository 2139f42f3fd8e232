//! What a model implements: [`Model`] (behaviour) and [`Definition`] (its interface, declared once).

// 23 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::path::PathBuf;

use model_description::{
    BaseUnit, DefaultExperiment, DisplayUnit, EnumerationItem, SimpleType, SimpleTypeKind, Unit,
};

use crate::logging::Logger;
use crate::variables::{IntoVariables, ValueReference, Variable};

/// The interface of an FMU: model attributes, units, types and the variable table.
///
/// The layer adds what is the same for every FMU of this project: the CoSimulation capabilities
/// (design.md §4), the log categories, the ModelStructure (from each output's `depends_on`) and the
/// GUID (a hash of the whole interface).
#[derive(Debug, Clone, PartialEq)]
pub struct Definition {
    /// `modelIdentifier`: the binary's file name and the `<CoSimulation>` identifier.
    pub model_identifier: String,
    /// `modelName`; defaults to the identifier.
    pub model_name: String,
    pub description: Option<String>,
    pub author: Option<String>,
    pub version: Option<String>,
    pub copyright: Option<String>,
    pub license: Option<String>,
    pub units: Vec<Unit>,
    pub types: Vec<SimpleType>,
    pub default_experiment: Option<DefaultExperiment>,
    pub variables: Vec<Variable>,
}

impl Definition {
    pub fn new(model_identifier: &str) -> Self {
        Definition {
            model_identifier: model_identifier.to_owned(),
            model_name: model_identifier.to_owned(),
            description: None,
            author: None,
            version: None,
            copyright: None,
            license: None,
            units: Vec::new(),
            types: Vec::new(),
            default_experiment: None,
            variables: Vec::new(),
        }
    }
    pub fn model_name(mut self, name: &str) -> Self {
        self.model_name = name.to_owned();
        self
    }
    pub fn description(mut self, text: &str) -> Self {
        self.description = Some(text.to_owned());
        self
    }
    pub fn author(mut self, text: &str) -> Self {
        self.author = Some(text.to_owned());
        self
    }
    pub fn version(mut self, text: &str) -> Self {
        self.version = Some(text.to_owned());
        self
    }
    pub fn copyright(mut self, text: &str) -> Self {
        self.copyright = Some(text.to_owned());
        self
    }
    pub fn license(mut self, text: &str) -> Self {
        self.license = Some(text.to_owned());
        self
    }
    /// Adds a `<Unit>`; see [`unit()`] and [`unit_with_display`].
    pub fn unit(mut self, unit: Unit) -> Self {
        self.units.push(unit);
        self
    }
    /// Adds a `<SimpleType>`; see [`enumeration_type`].
    pub fn simple_type(mut self, simple_type: SimpleType) -> Self {
        self.types.push(simple_type);
        self
    }
    pub fn default_experiment(mut self, start_time: f64, stop_time: f64, step_size: f64) -> Self {
        self.default_experiment = Some(DefaultExperiment {
            start_time: Some(start_time),
            stop_time: Some(stop_time),
            tolerance: None,
            step_size: Some(step_size),
        });
        self
    }
    /// Adds one variable or an array of them (in modelDescription order).
    pub fn variable(mut self, v: impl IntoVariables) -> Self {
        self.variables.extend(v.into_variables());
        self
    }
}

/// A `<Unit>` with its SI base-unit exponents, e.g. `unit("m/s", BaseUnit { m: 1, s: -1, ..Default::default() })`.
pub fn unit(name: &str, base: BaseUnit) -> Unit {
    Unit {
        name: name.to_owned(),
        base_unit: Some(base),
        display_units: Vec::new(),
    }
}

/// A `<Unit>` with one `<DisplayUnit>`: `display = factor * value + offset`, e.g.
/// `unit_with_display("rad", BaseUnit { rad: 1, ..Default::default() }, "deg", 180.0 / PI, 0.0)`.
pub fn unit_with_display(
    name: &str,
    base: BaseUnit,
    display: &str,
    factor: f64,
    offset: f64,
) -> Unit {
    Unit {
        name: name.to_owned(),
        base_unit: Some(base),
        display_units: vec![DisplayUnit {
            name: display.to_owned(),
            factor,
            offset,
        }],
    }
}

/// An enumeration `<SimpleType>` from `(item name, value, description)` triples.
pub fn enumeration_type(name: &str, description: &str, items: &[(&str, i32, &str)]) -> SimpleType {
    SimpleType {
        name: name.to_owned(),
        description: Some(description.to_owned()),
        kind: SimpleTypeKind::Enumeration {
            quantity: None,
            items: items
                .iter()
                .map(|(n, v, d)| EnumerationItem {
                    name: (*n).to_owned(),
                    value: *v,
                    description: if d.is_empty() {
                        None
                    } else {
                        Some((*d).to_owned())
                    },
                })
                .collect(),
        },
    }
}

/// What the importer told `fmi2Instantiate` about this instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    pub instance_name: String,
    /// The FMU's `resources/` directory, from `fmuResourceLocation` (`file:///…`, `file:////…`,
    /// `file:/…`, percent-decoded); `None` if the importer passed NULL or a non-file URI.
    pub resource_dir: Option<PathBuf>,
}

/// Why `do_step` did not complete the communication step.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StepError {
    /// `fmi2Discard`: the step could not be computed, the model kept its state at the start of the
    /// step (last successful time = current communication point); the instance enters
    /// `stepFailed` and the master may restore an FMU state or terminate.
    Discard(String),
    /// `fmi2Error`: the instance enters `error` (only Get*, Reset, SetFMUstate, FreeInstance remain).
    Error(String),
}

impl From<String> for StepError {
    fn from(message: String) -> Self {
        StepError::Error(message)
    }
}
impl From<&str> for StepError {
    fn from(message: &str) -> Self {
        StepError::Error(message.to_owned())
    }
}

/// A model exported as an FMI 2.0 co-simulation FMU by [`crate::export_fmu!`].
///
/// The layer has already checked everything the standard lets it check before a method is called:
/// the instance's state, null pointers, that `vr` exists and has this base type, that causality and
/// variability allow the set now, that a Real is not NaN and lies within `min`/`max`. A method is
/// therefore only called for value references the [`Definition`] declares with the matching type.
/// Errors are returned as messages; the layer logs them with the function name and returns
/// `fmi2Error`. A panic is caught, logged, and puts the instance into the `error` state.
pub trait Model: Sized + Send + 'static {
    /// Everything that evolves during a simulation (for `fmi2Get/SetFMUstate`): snapshots are
    /// independent clones.
    type State: Clone + Send + 'static;

    /// The interface; called once per process (the layer caches the table it builds from it).
    fn definition() -> Definition;

    /// A new instance with every variable at its start value (`fmi2Instantiate`).
    fn instantiate(env: &Environment) -> Result<Self, String>;

    /// Current value of a Real variable (called for every declared Real, in every state where
    /// the standard allows fmi2GetReal). Must be O(1) and must not allocate.
    fn get_real(&self, vr: ValueReference) -> f64;
    /// Sets an input or parameter (already validated as settable now).
    fn set_real(&mut self, vr: ValueReference, value: f64) -> Result<(), String>;

    /// The array variable holding Real `vr`, from `vr` to its end, where the model keeps it as one
    /// slice (the values [`Model::get_real`] returns). Lets fmi2GetReal copy arrays instead of calling
    /// `get_real` per value: called one value at a time, the layer cost more per step than a closed
    /// loop's own arithmetic. The default keeps none.
    fn real_block(&self, _vr: ValueReference) -> Option<&[f64]> {
        None
    }

    /// `values[i] = get_real(vrs[i])` for a whole fmi2GetReal call (same lengths, every reference a
    /// declared Real), copying the [`Model::real_block`]s as slices ([`crate::gather`]).
    #[inline]
    fn get_reals(&self, vrs: &[ValueReference], values: &mut [f64]) {
        crate::gather(
            vrs,
            values,
            |vr| self.real_block(vr),
            |vr| self.get_real(vr),
        );
    }

    /// `set_real(vrs[i], values[i])` for a whole fmi2SetReal call, already validated by the layer;
    /// on `Err((i, reason))` element `i` was refused. The default stops there with the elements
    /// before it set; an override (with [`crate::scatter`]) should check every value first and set
    /// none when one is refused.
    #[inline]
    fn set_reals(&mut self, vrs: &[ValueReference], values: &[f64]) -> Result<(), (usize, String)> {
        for (i, (vr, value)) in vrs.iter().zip(values).enumerate() {
            self.set_real(*vr, *value).map_err(|e| (i, e))?;
        }
        Ok(())
    }

    /// Integer and Enumeration variables. The default reports the definition bug (a declared
    /// Integer without an implementation) as an error.
    fn get_integer(&self, vr: ValueReference) -> Result<i32, String> {
        Err(format!(
            "Integer variable {vr} is declared but get_integer is not implemented"
        ))
    }
    fn set_integer(&mut self, vr: ValueReference, _value: i32) -> Result<(), String> {
        Err(format!(
            "Integer variable {vr} is declared but set_integer is not implemented"
        ))
    }
    fn get_boolean(&self, vr: ValueReference) -> Result<bool, String> {
        Err(format!(
            "Boolean variable {vr} is declared but get_boolean is not implemented"
        ))
    }
    fn set_boolean(&mut self, vr: ValueReference, _value: bool) -> Result<(), String> {
        Err(format!(
            "Boolean variable {vr} is declared but set_boolean is not implemented"
        ))
    }
    fn get_string(&self, vr: ValueReference) -> Result<String, String> {
        Err(format!(
            "String variable {vr} is declared but get_string is not implemented"
        ))
    }
    fn set_string(&mut self, vr: ValueReference, _value: &str) -> Result<(), String> {
        Err(format!(
            "String variable {vr} is declared but set_string is not implemented"
        ))
    }

    /// `fmi2EnterInitializationMode`, after `fmi2SetupExperiment`: parameters and inputs are set.
    fn enter_initialization(&mut self, _start_time: f64, _log: &Logger) -> Result<(), String> {
        Ok(())
    }
    /// `fmi2ExitInitializationMode`: compute the initial state and outputs from the parameters.
    fn exit_initialization(&mut self, _log: &Logger) -> Result<(), String> {
        Ok(())
    }
    /// `fmi2DoStep`: advance from `t` over `h > 0` with the inputs held. On `Err` the model must
    /// keep its state at `t` (last good state). Warnings go through `log`
    /// ([`Logger::warning`] makes the call return `fmi2Warning`).
    fn do_step(&mut self, t: f64, h: f64, log: &Logger) -> Result<(), StepError>;
    /// `fmi2Reset`: back to the state right after `instantiate`. The default re-instantiates.
    fn reset(&mut self, env: &Environment) -> Result<(), String> {
        *self = Self::instantiate(env)?;
        Ok(())
    }

    /// A copy of everything that evolves (`fmi2GetFMUstate`).
    fn snapshot(&self) -> Self::State;
    /// Makes `state` the current state (`fmi2SetFMUstate`); `state` stays valid.
    fn restore(&mut self, state: &Self::State);
    /// Appends a portable encoding of `state` (little-endian, fixed layout) to `out`. The layer
    /// writes the header (magic, format version, GUID, time) around it.
    fn serialize_state(state: &Self::State, out: &mut Vec<u8>);
    /// Inverse of [`Model::serialize_state`]; must reject a payload of the wrong length or content.
    fn deserialize_state(bytes: &[u8]) -> Result<Self::State, String>;
}
