//! FMI 2.0 `modelDescription.xml` as Rust types (FMI 2.0.x standard, section 2.2).
//!
//! One set of types serves both directions: the FMU crates build a [`ModelDescription`] from their
//! variable table and the packager writes it ([`ModelDescription::to_xml`]); the master reads any FMU's
//! file back ([`ModelDescription::from_xml`], [`ModelDescription::from_xml_bytes`]). Field names follow
//! the XML attribute names of the standard in snake case; optional attributes are `Option`s so a round
//! trip keeps "absent" distinct from "default".
//!
//! - Writing: [`ModelDescription::to_xml`] — XSD element and attribute order, reals in shortest
//!   round-trip form ([`format_real`]), escaping that survives a read back.
//! - Reading: [`ModelDescription::from_xml`] — any well-formed FMI 2.0 file; errors are
//!   [`ParseError`]s with line and column.
//! - Checking: [`ModelDescription::validate`] — the standard's rules beyond the XSD, as a list of
//!   [`Violation`]s tagged with a [`Rule`]; the tables behind it are [`initial_rule`] and
//!   [`combination_allowed`] (FMI 2.0 §2.2.7).
//! - Queries: [`ModelDescription::variable_by_name`], [`ModelDescription::variable_by_index`],
//!   [`ModelDescription::variables_with_causality`], [`ModelDescription::variables_with_value_reference`],
//!   [`ModelDescription::output_unknown`], [`ModelDescription::direct_feedthrough_inputs`],
//!   [`ModelDescription::unit_of`], [`ScalarVariable::base_type`], [`ScalarVariable::effective_initial`].
//! - Identity: [`interface_guid`] — a GUID that is a hash of the interface, stable across builds.
//!
//! ```
//! use model_description::*;
//!
//! let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
//! <fmiModelDescription fmiVersion="2.0" modelName="Gain" guid="{0}">
//!   <CoSimulation modelIdentifier="Gain"/>
//!   <ModelVariables>
//!     <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
//!     <ScalarVariable name="y" valueReference="1" causality="output"><Real/></ScalarVariable>
//!   </ModelVariables>
//!   <ModelStructure>
//!     <Outputs><Unknown index="2" dependencies="1"/></Outputs>
//!     <InitialUnknowns><Unknown index="2" dependencies="1"/></InitialUnknowns>
//!   </ModelStructure>
//! </fmiModelDescription>"#;
//! let mut md = ModelDescription::from_xml(xml)?;
//! md.validate().expect("valid FMI 2.0");
//! let (index, y) = md.variable_by_name("y").unwrap();
//! assert_eq!((index, y.effective_initial()), (2, Some(Initial::Calculated)));
//! assert_eq!(md.direct_feedthrough_inputs("y"), Some(vec![1])); // y depends on u directly
//! md.guid = interface_guid(&md);
//! assert_eq!(ModelDescription::from_xml(&md.to_xml())?, md);
//! # Ok::<(), ParseError>(())
//! ```

mod guid;
mod lookup;
mod naming;
mod reader;
mod rules;
mod validate;
mod writer;

pub use guid::{guid_of, interface_guid, InterfaceVariable};
pub use lookup::BaseType;
pub use naming::is_structured_name;
pub use reader::{fmi_version_of, ParseError};
pub use rules::{
    combination_allowed, combination_reason, default_initial, initial_rule, is_c_identifier,
    InitialRule,
};
pub use validate::{Rule, Severity, Violation};
pub use writer::format_real;

/// `<fmiModelDescription>`: the root element.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// Always "2.0" for this crate's writer; the reader rejects anything else.
    pub fmi_version: String,
    pub model_name: String,
    /// Checked by `fmi2Instantiate` against the binary; see [`interface_guid`].
    pub guid: String,
    pub description: Option<String>,
    pub author: Option<String>,
    pub version: Option<String>,
    pub copyright: Option<String>,
    pub license: Option<String>,
    pub generation_tool: Option<String>,
    /// An `xs:dateTime`, e.g. `2026-12-13T12:00:00Z` (checked by [`ModelDescription::validate`]).
    pub generation_date_and_time: Option<String>,
    pub variable_naming_convention: VariableNamingConvention,
    pub number_of_event_indicators: Option<u32>,
    pub model_exchange: Option<ModelExchange>,
    pub co_simulation: Option<CoSimulation>,
    /// Empty lists are not written (the XSD wants at least one child when the element is present).
    pub unit_definitions: Vec<Unit>,
    pub type_definitions: Vec<SimpleType>,
    pub log_categories: Vec<LogCategory>,
    pub default_experiment: Option<DefaultExperiment>,
    pub model_variables: Vec<ScalarVariable>,
    pub model_structure: ModelStructure,
}

/// `variableNamingConvention` (FMI 2.0 §2.2.9): `structured` names look like `eta[1]`, `a.b`, `der(x)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VariableNamingConvention {
    #[default]
    Flat,
    Structured,
}

/// `<ModelExchange>`: a co-simulation master only needs to know it is there (to say "not CS"), but the
/// capability flags are kept so that a third-party file survives a read/write round trip.
/// (`<SourceFiles>` of either interface type is skipped by the reader: we only ship binaries.)
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelExchange {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub completed_integrator_step_not_needed: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

/// `<CoSimulation>` and its capability flags (all default to false / 0 in the standard).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoSimulation {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

/// `<Unit>` in `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Unit {
    pub name: String,
    pub base_unit: Option<BaseUnit>,
    pub display_units: Vec<DisplayUnit>,
}

/// `<BaseUnit>`: exponents of the SI base units, plus factor and offset.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
    pub factor: f64,
    pub offset: f64,
}

impl Default for BaseUnit {
    fn default() -> Self {
        Self {
            kg: 0,
            m: 0,
            s: 0,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad: 0,
            factor: 1.0,
            offset: 0.0,
        }
    }
}

/// `<DisplayUnit>`: value_display = factor * value_unit + offset (e.g. deg from rad).
#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnit {
    pub name: String,
    pub factor: f64,
    pub offset: f64,
}

/// `<SimpleType>` in `<TypeDefinitions>`.
#[derive(Debug, Clone, PartialEq)]
pub struct SimpleType {
    pub name: String,
    pub description: Option<String>,
    pub kind: SimpleTypeKind,
}

#[derive(Debug, Clone, PartialEq)]
pub enum SimpleTypeKind {
    Real {
        quantity: Option<String>,
        unit: Option<String>,
        display_unit: Option<String>,
        relative_quantity: Option<bool>,
        min: Option<f64>,
        max: Option<f64>,
        nominal: Option<f64>,
        unbounded: Option<bool>,
    },
    Integer {
        quantity: Option<String>,
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean,
    String,
    Enumeration {
        quantity: Option<String>,
        items: Vec<EnumerationItem>,
    },
}

/// `<Item>` of an enumeration type.
#[derive(Debug, Clone, PartialEq)]
pub struct EnumerationItem {
    pub name: String,
    pub value: i32,
    pub description: Option<String>,
}

/// `<Category>` in `<LogCategories>`.
#[derive(Debug, Clone, PartialEq)]
pub struct LogCategory {
    pub name: String,
    pub description: Option<String>,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

/// `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    /// Unique per C API type (Real, Integer/Enumeration, Boolean, String) except for aliases.
    pub value_reference: u32,
    pub description: Option<String>,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` = attribute absent (the standard then implies a default from causality/variability:
    /// see [`ScalarVariable::effective_initial`]).
    pub initial: Option<Initial>,
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    pub kind: VariableKind,
}

/// The base type of a variable and its type-specific attributes (the child element of `<ScalarVariable>`).
#[derive(Debug, Clone, PartialEq)]
pub enum VariableKind {
    Real(RealAttributes),
    Integer(IntegerAttributes),
    Boolean {
        declared_type: Option<String>,
        start: Option<bool>,
    },
    String {
        declared_type: Option<String>,
        start: Option<String>,
    },
    Enumeration(EnumerationAttributes),
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct RealAttributes {
    pub declared_type: Option<String>,
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub relative_quantity: Option<bool>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    pub unbounded: Option<bool>,
    pub start: Option<f64>,
    /// 1-based index of the state this variable is the derivative of (Model Exchange).
    pub derivative: Option<u32>,
    pub reinit: Option<bool>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct IntegerAttributes {
    pub declared_type: Option<String>,
    pub quantity: Option<String>,
    pub min: Option<i32>,
    pub max: Option<i32>,
    pub start: Option<i32>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct EnumerationAttributes {
    /// Mandatory in FMI 2.0 for enumerations.
    pub declared_type: String,
    pub quantity: Option<String>,
    pub min: Option<i32>,
    pub max: Option<i32>,
    pub start: Option<i32>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    #[default]
    Local,
    Independent,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    #[default]
    Continuous,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelStructure {
    pub outputs: Vec<Unknown>,
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

/// `<Unknown>`: `index` is the 1-based position in `model_variables`; `dependencies` likewise.
/// `dependencies: None` means the attribute is absent (depends on all knowns, per the standard);
/// `Some(vec![])` means it depends on nothing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Unknown {
    pub index: u32,
    pub dependencies: Option<Vec<u32>>,
    pub dependencies_kind: Option<Vec<DependencyKind>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DependencyKind {
    Dependent,
    Constant,
    Fixed,
    Tunable,
    Discrete,
}

/// The spelling of the enumeration attributes in modelDescription.xml, both ways.
macro_rules! xml_enum {
    ($ty:ident { $($variant:ident => $text:literal),+ $(,)? }) => {
        impl $ty {
            /// Every value, in the order the XSD lists them.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];

            /// The attribute value as written in modelDescription.xml.
            pub fn as_str(self) -> &'static str {
                match self {
                    $($ty::$variant => $text),+
                }
            }

            /// Parses the attribute value (exact, case-sensitive spelling of the XSD).
            pub fn from_xml_str(s: &str) -> Option<Self> {
                match s {
                    $($text => Some($ty::$variant),)+
                    _ => None,
                }
            }

            /// "a, b, c": the accepted spellings, for error messages.
            pub(crate) fn expected() -> String {
                [$($text),+].join(", ")
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

xml_enum!(Causality {
    Parameter => "parameter",
    CalculatedParameter => "calculatedParameter",
    Input => "input",
    Output => "output",
    Local => "local",
    Independent => "independent",
});

xml_enum!(Variability {
    Constant => "constant",
    Fixed => "fixed",
    Tunable => "tunable",
    Discrete => "discrete",
    Continuous => "continuous",
});

xml_enum!(Initial {
    Exact => "exact",
    Approx => "approx",
    Calculated => "calculated",
});

xml_enum!(DependencyKind {
    Dependent => "dependent",
    Constant => "constant",
    Fixed => "fixed",
    Tunable => "tunable",
    Discrete => "discrete",
});

pub mod fmi3;
