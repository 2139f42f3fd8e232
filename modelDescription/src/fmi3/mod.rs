//! FMI 3.0 `modelDescription.xml` as Rust types (FMI 3.0.x standard, section 2.4).
//!
//! The FMI 3.0 counterpart of the crate root's FMI 2.0 types, for both directions: the export layer
//! writes our FMUs' FMI 3.0 description with [`ModelDescription::to_xml`] (XSD element order), the
//! master reads any FMI 3.0 FMU's file with [`ModelDescription::from_xml_bytes`] and checks it with
//! [`ModelDescription::validate`]. What did not change between the versions is shared with the FMI 2.0
//! types rather than copied: `BaseUnit`, `LogCategory`, `DefaultExperiment`, `Variability`, `Initial`,
//! `DependencyKind`, the naming convention, number formatting and the interface hash behind
//! [`instantiation_token`].
//!
//! What is new against FMI 2.0 and how it is held here:
//! - one element per C type (`<Float64>`, `<Int32>`, `<Binary>`, `<Clock>`, ...) instead of
//!   `<ScalarVariable>` with a type child: [`Variable::kind`];
//! - arrays: `<Dimension start=".."/>` or `<Dimension valueReference=".."/>` children
//!   ([`Variable::dimensions`]) and `start` as a list of values in row-major order;
//! - `<Alias>` children instead of shared value references (so value references are unique);
//! - ModelStructure names variables by value reference, not by index.
//!
//! ```
//! use model_description::fmi3::*;
//!
//! let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
//! <fmiModelDescription fmiVersion="3.0" modelName="Gain" instantiationToken="{0}">
//!   <CoSimulation modelIdentifier="Gain"/>
//!   <ModelVariables>
//!     <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
//!     <Float64 name="u" valueReference="1" causality="input" start="0 0 0"><Dimension start="3"/></Float64>
//!     <Float64 name="y" valueReference="2" causality="output"><Dimension start="3"/></Float64>
//!   </ModelVariables>
//!   <ModelStructure>
//!     <Output valueReference="2" dependencies="1"/>
//!     <InitialUnknown valueReference="2" dependencies="1"/>
//!   </ModelStructure>
//! </fmiModelDescription>"#;
//! let md = ModelDescription::from_xml(xml)?;
//! assert!(md.validate().iter().all(|v| v.severity == Severity::Warning));
//! assert_eq!(md.shape(md.variable_by_name("u").unwrap()), Ok(vec![3]));
//! assert_eq!(ModelDescription::from_xml(&md.to_xml())?, md);
//! # Ok::<(), model_description::ParseError>(())
//! ```

mod lookup;
pub(crate) mod number;
mod reader;
mod rules;
mod validate;
mod writer;

pub use lookup::ShapeError;
pub use rules::{default_variability, initial_rule};
pub use validate::{Rule, Severity, Violation};

pub use crate::{
    BaseUnit, DefaultExperiment, DependencyKind, Initial, LogCategory, Variability,
    VariableNamingConvention,
};

/// `<fmiModelDescription>`: the root element.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// "3.0" (or a later 3.x: the reader accepts `3.<minor>[.<patch>]`).
    pub fmi_version: String,
    pub model_name: String,
    /// Passed to `fmi3Instantiate*` and checked there by the FMU; see [`instantiation_token`].
    pub instantiation_token: String,
    pub description: Option<String>,
    pub author: Option<String>,
    pub version: Option<String>,
    pub copyright: Option<String>,
    pub license: Option<String>,
    pub generation_tool: Option<String>,
    pub generation_date_and_time: Option<String>,
    /// `None`: attribute absent (the standard's default is flat).
    pub variable_naming_convention: Option<VariableNamingConvention>,
    pub model_exchange: Option<ModelExchange>,
    pub co_simulation: Option<CoSimulation>,
    pub scheduled_execution: Option<ScheduledExecution>,
    /// Empty lists are not written (the XSD wants at least one child when the element is present).
    pub unit_definitions: Vec<Unit>,
    pub type_definitions: Vec<TypeDefinition>,
    pub log_categories: Vec<LogCategory>,
    pub default_experiment: Option<DefaultExperiment>,
    pub model_variables: Vec<Variable>,
    pub model_structure: ModelStructure,
}

/// The attributes every interface type shares (`fmi3InterfaceType` in the XSD).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct InterfaceType {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivatives: bool,
    pub provides_adjoint_derivatives: bool,
    pub provides_per_element_dependencies: bool,
}

/// `<ModelExchange>`: read so that a file without `<CoSimulation>` is refused with the reason.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelExchange {
    pub interface: InterfaceType,
    pub needs_completed_integrator_step: bool,
    pub provides_evaluate_discrete_states: bool,
}

/// `<CoSimulation>` and its capability flags (booleans default to false, numbers to 0).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoSimulation {
    pub interface: InterfaceType,
    pub can_handle_variable_communication_step_size: bool,
    pub fixed_internal_step_size: Option<f64>,
    pub max_output_derivative_order: u32,
    pub recommended_intermediate_input_smoothness: i32,
    pub provides_intermediate_update: bool,
    pub might_return_early_from_do_step: bool,
    pub can_return_early_after_intermediate_update: bool,
    pub has_event_mode: bool,
    pub provides_evaluate_discrete_states: bool,
}

/// `<ScheduledExecution>`: like ModelExchange, recognised only to say why it is not imported.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScheduledExecution {
    pub interface: InterfaceType,
}

/// `<Unit>`: as in FMI 2.0, but a display unit may be the inverse (FMI 3.0 §2.4.3).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Unit {
    pub name: String,
    pub base_unit: Option<BaseUnit>,
    pub display_units: Vec<DisplayUnit>,
}

/// `<DisplayUnit>`: display = factor * value + offset, or its reciprocal when `inverse`.
#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnit {
    pub name: String,
    pub factor: f64,
    pub offset: f64,
    pub inverse: bool,
}

/// The attributes of a Float32/Float64 type or variable (`fmi3RealBaseAttributes` + min/max/nominal).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FloatType<T> {
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub relative_quantity: Option<bool>,
    pub unbounded: Option<bool>,
    pub min: Option<T>,
    pub max: Option<T>,
    pub nominal: Option<T>,
}

/// The attributes of an integer or enumeration type or variable.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IntType<T> {
    pub quantity: Option<String>,
    pub min: Option<T>,
    pub max: Option<T>,
}

/// `intervalVariability` of a clock (FMI 3.0 §2.4.7.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum IntervalVariability {
    #[default]
    Constant,
    Fixed,
    Tunable,
    Changing,
    Countdown,
    Triggered,
}

/// The clock attributes (`fmi3ClockAttributes`), of a `<ClockType>` or a `<Clock>` variable.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ClockAttributes {
    pub can_be_deactivated: Option<bool>,
    pub priority: Option<u32>,
    pub interval_variability: IntervalVariability,
    pub interval_decimal: Option<f32>,
    pub shift_decimal: Option<f32>,
    pub supports_fraction: Option<bool>,
    pub resolution: Option<u64>,
    pub interval_counter: Option<u64>,
    pub shift_counter: Option<u64>,
}

/// One `<TypeDefinitions>` entry: `<Float64Type name=..>`, `<EnumerationType>`, ...
#[derive(Debug, Clone, PartialEq)]
pub struct TypeDefinition {
    pub name: String,
    pub description: Option<String>,
    pub kind: TypeKind,
}

#[derive(Debug, Clone, PartialEq)]
pub enum TypeKind {
    Float32(FloatType<f32>),
    Float64(FloatType<f64>),
    Int8(IntType<i8>),
    UInt8(IntType<u8>),
    Int16(IntType<i16>),
    UInt16(IntType<u16>),
    Int32(IntType<i32>),
    UInt32(IntType<u32>),
    Int64(IntType<i64>),
    UInt64(IntType<u64>),
    Boolean,
    String,
    Binary {
        mime_type: Option<String>,
        max_size: Option<u64>,
    },
    Enumeration {
        attributes: IntType<i64>,
        items: Vec<EnumerationItem>,
    },
    Clock(ClockAttributes),
}

/// `<Item>` of an `<EnumerationType>` (values are `xs:long` in FMI 3.0).
#[derive(Debug, Clone, PartialEq)]
pub struct EnumerationItem {
    pub name: String,
    pub value: i64,
    pub description: Option<String>,
}

/// A model variable: `<Float64 ...>`, `<Int32 ...>`, `<Binary ...>`, `<Clock ...>`, ...
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    /// Unique among all variables (FMI 3.0 has `<Alias>` children instead of shared references).
    pub value_reference: u32,
    pub description: Option<String>,
    pub causality: Causality,
    /// `None`: attribute absent; the default depends on the type ([`default_variability`]).
    pub variability: Option<Variability>,
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    /// Value references of the clocks this variable belongs to.
    pub clocks: Option<Vec<u32>>,
    /// Mandatory for enumerations.
    pub declared_type: Option<String>,
    pub initial: Option<Initial>,
    pub intermediate_update: Option<bool>,
    pub previous: Option<u32>,
    /// Empty for a scalar; one entry per array dimension otherwise.
    pub dimensions: Vec<Dimension>,
    pub aliases: Vec<Alias>,
    pub kind: VariableKind,
}

/// `<Dimension>`: a fixed size (`start`) or the value reference of the structural parameter (or
/// constant) that holds it. The standard wants exactly one of the two; both are kept so that
/// [`ModelDescription::validate`] can say what is wrong with a file that has neither or both.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Dimension {
    pub start: Option<u64>,
    pub value_reference: Option<u32>,
}

/// `<Alias>`: another name (and for floats another display unit) for the same variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Alias {
    pub name: String,
    pub description: Option<String>,
    pub display_unit: Option<String>,
}

/// A Float32/Float64 variable's attributes: its type's, the start values and derivative/reinit.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FloatVariable<T> {
    pub attributes: FloatType<T>,
    /// Row-major for arrays; `None` = attribute absent.
    pub start: Option<Vec<T>>,
    /// Value reference of the state this variable is the derivative of.
    pub derivative: Option<u32>,
    pub reinit: Option<bool>,
}

/// An integer or enumeration variable's attributes and start values.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IntVariable<T> {
    pub attributes: IntType<T>,
    pub start: Option<Vec<T>>,
}

/// The type of a variable and its type-specific attributes.
#[derive(Debug, Clone, PartialEq)]
pub enum VariableKind {
    Float32(FloatVariable<f32>),
    Float64(FloatVariable<f64>),
    Int8(IntVariable<i8>),
    UInt8(IntVariable<u8>),
    Int16(IntVariable<i16>),
    UInt16(IntVariable<u16>),
    Int32(IntVariable<i32>),
    UInt32(IntVariable<u32>),
    Int64(IntVariable<i64>),
    UInt64(IntVariable<u64>),
    Boolean {
        start: Option<Vec<bool>>,
    },
    /// Start values are `<Start value=".."/>` children (one per element).
    String {
        start: Vec<String>,
    },
    Binary {
        mime_type: Option<String>,
        max_size: Option<u64>,
        start: Vec<Vec<u8>>,
    },
    Enumeration(IntVariable<i64>),
    Clock(ClockAttributes),
}

/// Which `fmi3Get*`/`fmi3Set*` family (and which XML element) a variable belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VariableType {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Enumeration,
    Clock,
}

/// FMI 3.0 causality: FMI 2.0's plus `structuralParameter` (parameters that size arrays).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Causality {
    StructuralParameter,
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    #[default]
    Local,
    Independent,
}

/// `<ModelStructure>`: every list names variables by value reference.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelStructure {
    pub outputs: Vec<Unknown>,
    pub continuous_state_derivatives: Vec<Unknown>,
    pub clocked_states: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
    pub event_indicators: Vec<Unknown>,
}

/// `<Output>`, `<InitialUnknown>`, ...: `dependencies: None` = attribute absent (depends on all
/// knowns); `Some(vec![])` = depends on nothing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Unknown {
    pub value_reference: u32,
    pub dependencies: Option<Vec<u32>>,
    pub dependencies_kind: Option<Vec<DependencyKind>>,
}

xml_enum!(Causality {
    StructuralParameter => "structuralParameter",
    Parameter => "parameter",
    CalculatedParameter => "calculatedParameter",
    Input => "input",
    Output => "output",
    Local => "local",
    Independent => "independent",
});

xml_enum!(IntervalVariability {
    Constant => "constant",
    Fixed => "fixed",
    Tunable => "tunable",
    Changing => "changing",
    Countdown => "countdown",
    Triggered => "triggered",
});

xml_enum!(VariableType {
    Float32 => "Float32",
    Float64 => "Float64",
    Int8 => "Int8",
    UInt8 => "UInt8",
    Int16 => "Int16",
    UInt16 => "UInt16",
    Int32 => "Int32",
    UInt32 => "UInt32",
    Int64 => "Int64",
    UInt64 => "UInt64",
    Boolean => "Boolean",
    String => "String",
    Binary => "Binary",
    Enumeration => "Enumeration",
    Clock => "Clock",
});

/// The instantiation token of `md`: the same interface hash as FMI 2.0's
/// [`interface_guid`](crate::interface_guid) (fmiVersion, modelName, every variable's name, value
/// reference, type, causality, variability, declaredType and unit), with FMI 3.0's type names and,
/// for arrays, the dimensions appended to the type (`Float64[6]`, `Float64[vr 3]`), so that
/// resizing an array changes the token; an enumeration's items are appended the same way
/// (`Enumeration{off=1,on=2}`), as FMI 3.0 item values are 64-bit.
pub fn instantiation_token(md: &ModelDescription) -> String {
    let types: Vec<String> = md
        .model_variables
        .iter()
        .map(|v| {
            let mut t = v.variable_type().as_str().to_string();
            if !v.dimensions.is_empty() {
                let dims: Vec<String> = v
                    .dimensions
                    .iter()
                    .map(|d| match (d.start, d.value_reference) {
                        (Some(n), _) => n.to_string(),
                        (None, Some(vr)) => format!("vr {vr}"),
                        (None, None) => "?".to_string(),
                    })
                    .collect();
                t.push_str(&format!("[{}]", dims.join(",")));
            }
            // An enumeration's items are its interface too (FMI 2.0's token hashes them as well).
            if let Some(TypeKind::Enumeration { items, .. }) = v
                .declared_type
                .as_deref()
                .and_then(|n| md.type_definition(n))
                .map(|t| &t.kind)
            {
                let items: Vec<String> = items
                    .iter()
                    .map(|i| format!("{}={}", i.name, i.value))
                    .collect();
                t.push_str(&format!("{{{}}}", items.join(",")));
            }
            t
        })
        .collect();
    let variabilities: Vec<Variability> = md
        .model_variables
        .iter()
        .map(Variable::effective_variability)
        .collect();
    crate::guid_of(
        &md.fmi_version,
        &md.model_name,
        md.model_variables
            .iter()
            .zip(&types)
            .zip(&variabilities)
            .map(|((v, t), variability)| crate::InterfaceVariable {
                name: &v.name,
                value_reference: v.value_reference,
                base_type: t,
                causality: v.causality.as_str(),
                variability: variability.as_str(),
                declared_type: v.declared_type.as_deref(),
                unit: md.unit_of(v),
                items: None,
            }),
    )
}
