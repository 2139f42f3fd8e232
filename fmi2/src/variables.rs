//! The variable table a model declares once: every `<ScalarVariable>` with its value reference,
//! base type, causality, variability, start value, unit and description. The layer derives from it
//! both the O(1) value-reference index the binary uses and the modelDescription.xml, so the two
//! can never disagree.

// 44 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use crate::block::{Block, Shape};
use model_description::{Causality, Initial, Variability};

/// `valueReference` of a variable.
pub type ValueReference = u32;

/// FMI 2.0 base type of a variable. Enumerations are read and written with the Integer functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl BaseType {
    /// The type whose C function family accesses this one (`Integer` for `Enumeration`).
    pub fn family(self) -> BaseType {
        match self {
            BaseType::Enumeration => BaseType::Integer,
            other => other,
        }
    }

    /// The standard's name of the type (`Real`, …, `Enumeration`).
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
            BaseType::Enumeration => "Enumeration",
        }
    }

    /// Name of the C function family that accesses this type (`Real` for `fmi2GetReal`, …).
    pub fn access_name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer | BaseType::Enumeration => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        }
    }
}

impl std::fmt::Display for BaseType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A start value, typed like the variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// As in modelDescription.xml: the number, `true`/`false`, or the quoted text.
impl std::fmt::Display for Start {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Start::Real(x) => write!(f, "{x}"),
            Start::Integer(i) => write!(f, "{i}"),
            Start::Boolean(b) => write!(f, "{b}"),
            Start::String(s) => write!(f, "'{s}'"),
        }
    }
}

impl From<f64> for Start {
    fn from(v: f64) -> Self {
        Start::Real(v)
    }
}
impl From<i32> for Start {
    fn from(v: i32) -> Self {
        Start::Integer(v)
    }
}
impl From<bool> for Start {
    fn from(v: bool) -> Self {
        Start::Boolean(v)
    }
}
impl From<&str> for Start {
    fn from(v: &str) -> Self {
        Start::String(v.to_owned())
    }
}
impl From<String> for Start {
    fn from(v: String) -> Self {
        Start::String(v)
    }
}

/// One scalar variable. Build it with [`real`], [`integer`], [`boolean`], [`string`] or
/// [`enumeration`] and the chained setters below.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: ValueReference,
    pub base_type: BaseType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None`: the attribute is omitted and the standard's default for causality/variability applies.
    pub initial: Option<Initial>,
    pub description: Option<String>,
    /// Name of a `<SimpleType>`; mandatory for enumerations.
    pub declared_type: Option<String>,
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    /// Lower bound; `fmi2Set*` rejects a value below it (Real, Integer, Enumeration).
    pub min: Option<f64>,
    /// Upper bound; `fmi2Set*` rejects a value above it.
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    pub start: Option<Start>,
    /// For outputs: the inputs (by value reference) this output depends on directly within a
    /// communication step (`ModelStructure/Outputs`). `None` = "depends on all inputs" (attribute
    /// omitted); `Some(vec![])` = no direct feedthrough.
    pub depends_on: Option<Vec<ValueReference>>,
    /// For initial unknowns (outputs with initial approx/calculated, calculated parameters): the knowns of
    /// initialization (inputs, parameters with initial exact) their value in Initialization Mode and
    /// after fmi2ExitInitializationMode is computed from (`ModelStructure/InitialUnknowns`). `None` =
    /// "depends on all knowns" (attribute omitted; masters then assume every input feeds every output at
    /// initialization and report algebraic loops that are not there); `Some(vec![])` = on none.
    pub initial_depends_on: Option<Vec<ValueReference>>,
}

fn variable(
    name: &str,
    value_reference: ValueReference,
    base_type: BaseType,
    causality: Causality,
    variability: Variability,
) -> Variable {
    Variable {
        name: name.to_owned(),
        value_reference,
        base_type,
        causality,
        variability,
        initial: None,
        description: None,
        declared_type: None,
        quantity: None,
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        nominal: None,
        start: None,
        depends_on: None,
        initial_depends_on: None,
    }
}

/// A Real variable.
pub fn real(
    name: &str,
    vr: ValueReference,
    causality: Causality,
    variability: Variability,
) -> Variable {
    variable(name, vr, BaseType::Real, causality, variability)
}
/// An Integer variable.
pub fn integer(
    name: &str,
    vr: ValueReference,
    causality: Causality,
    variability: Variability,
) -> Variable {
    variable(name, vr, BaseType::Integer, causality, variability)
}
/// A Boolean variable.
pub fn boolean(
    name: &str,
    vr: ValueReference,
    causality: Causality,
    variability: Variability,
) -> Variable {
    variable(name, vr, BaseType::Boolean, causality, variability)
}
/// A String variable.
pub fn string(
    name: &str,
    vr: ValueReference,
    causality: Causality,
    variability: Variability,
) -> Variable {
    variable(name, vr, BaseType::String, causality, variability)
}
/// An Enumeration variable of the declared `<SimpleType>` `type_name` (accessed as Integer).
pub fn enumeration(
    name: &str,
    vr: ValueReference,
    type_name: &str,
    causality: Causality,
    variability: Variability,
) -> Variable {
    let mut v = variable(name, vr, BaseType::Enumeration, causality, variability);
    v.declared_type = Some(type_name.to_owned());
    v
}

impl Variable {
    pub fn description(mut self, text: &str) -> Self {
        self.description = Some(text.to_owned());
        self
    }
    pub fn unit(mut self, unit: &str) -> Self {
        self.unit = Some(unit.to_owned());
        self
    }
    pub fn display_unit(mut self, unit: &str) -> Self {
        self.display_unit = Some(unit.to_owned());
        self
    }
    pub fn quantity(mut self, quantity: &str) -> Self {
        self.quantity = Some(quantity.to_owned());
        self
    }
    pub fn declared_type(mut self, type_name: &str) -> Self {
        self.declared_type = Some(type_name.to_owned());
        self
    }
    pub fn start(mut self, start: impl Into<Start>) -> Self {
        self.start = Some(start.into());
        self
    }
    pub fn initial(mut self, initial: Initial) -> Self {
        self.initial = Some(initial);
        self
    }
    pub fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }
    pub fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }
    pub fn nominal(mut self, nominal: f64) -> Self {
        self.nominal = Some(nominal);
        self
    }
    /// Direct-feedthrough inputs of an output (see [`Variable::depends_on`]).
    pub fn depends_on(mut self, inputs: &[ValueReference]) -> Self {
        self.depends_on = Some(inputs.to_vec());
        self
    }
    /// The knowns an initial unknown is computed from (see [`Variable::initial_depends_on`]).
    pub fn initial_depends_on(mut self, knowns: &[ValueReference]) -> Self {
        self.initial_depends_on = Some(knowns.to_vec());
        self
    }
}

/// Several variables declared together: a structured-name array `name[i]` (1-based) or matrix
/// `name[i,j]` with consecutive value references. Every setter applies to every element.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableArray {
    pub variables: Vec<Variable>,
}

/// `name[1]` … `name[n]` with value references `first_vr` … `first_vr + n - 1`.
pub fn real_array(
    name: &str,
    first_vr: ValueReference,
    n: usize,
    causality: Causality,
    variability: Variability,
) -> VariableArray {
    VariableArray {
        variables: (0..n)
            .map(|i| {
                real(
                    &format!("{name}[{}]", i + 1),
                    first_vr + i as u32,
                    causality,
                    variability,
                )
            })
            .collect(),
    }
}

/// `name[i,j]` for i in 1..=rows, j in 1..=cols, row-major: value reference
/// `first_vr + (i-1)*cols + (j-1)`.
pub fn real_matrix(
    name: &str,
    first_vr: ValueReference,
    rows: usize,
    cols: usize,
    causality: Causality,
    variability: Variability,
) -> VariableArray {
    let mut variables = Vec::with_capacity(rows * cols);
    for i in 0..rows {
        for j in 0..cols {
            let vr = first_vr + (i * cols + j) as u32;
            variables.push(real(
                &format!("{name}[{},{}]", i + 1, j + 1),
                vr,
                causality,
                variability,
            ));
        }
    }
    VariableArray { variables }
}

/// The Real variables of `block`: `name`, `name[i]` or `name[i,j]` as its [`Shape`] says, with the
/// block's value references.
pub fn real_block(
    name: &str,
    block: Block,
    causality: Causality,
    variability: Variability,
) -> VariableArray {
    let n = block.len as usize;
    match block.shape {
        Shape::Scalar => VariableArray {
            variables: vec![real(name, block.first, causality, variability)],
        },
        Shape::Vector => real_array(name, block.first, n, causality, variability),
        Shape::Matrix { columns } => {
            let columns = columns as usize;
            real_matrix(
                name,
                block.first,
                n / columns,
                columns,
                causality,
                variability,
            )
        }
    }
}

impl VariableArray {
    fn each(mut self, f: impl Fn(Variable) -> Variable) -> Self {
        self.variables = self.variables.into_iter().map(f).collect();
        self
    }
    pub fn len(&self) -> usize {
        self.variables.len()
    }
    pub fn is_empty(&self) -> bool {
        self.variables.is_empty()
    }
    pub fn description(self, text: &str) -> Self {
        self.each(|v| v.description(text))
    }
    /// One description per element, e.g. `|i| format!("force of thruster {i}")` (1-based index
    /// in element order).
    pub fn describe_each(mut self, f: impl Fn(usize) -> String) -> Self {
        for (i, v) in self.variables.iter_mut().enumerate() {
            v.description = Some(f(i + 1));
        }
        self
    }
    pub fn unit(self, unit: &str) -> Self {
        self.each(|v| v.unit(unit))
    }
    pub fn display_unit(self, unit: &str) -> Self {
        self.each(|v| v.display_unit(unit))
    }
    pub fn quantity(self, quantity: &str) -> Self {
        self.each(|v| v.quantity(quantity))
    }
    pub fn declared_type(self, type_name: &str) -> Self {
        self.each(|v| v.declared_type(type_name))
    }
    pub fn initial(self, initial: Initial) -> Self {
        self.each(|v| v.initial(initial))
    }
    pub fn min(self, min: f64) -> Self {
        self.each(|v| v.min(min))
    }
    pub fn max(self, max: f64) -> Self {
        self.each(|v| v.max(max))
    }
    pub fn nominal(self, nominal: f64) -> Self {
        self.each(|v| v.nominal(nominal))
    }
    pub fn depends_on(self, inputs: &[ValueReference]) -> Self {
        self.each(|v| v.depends_on(inputs))
    }
    /// The same initialization dependencies for every element (see [`Variable::initial_depends_on`]).
    pub fn initial_depends_on(self, knowns: &[ValueReference]) -> Self {
        self.each(|v| v.initial_depends_on(knowns))
    }
    /// One list of initialization dependencies per element (1-based index), e.g. `eta[i]` on `eta0[i]`.
    pub fn initial_depends_on_each(mut self, f: impl Fn(usize) -> Vec<ValueReference>) -> Self {
        for (i, v) in self.variables.iter_mut().enumerate() {
            v.initial_depends_on = Some(f(i + 1));
        }
        self
    }
    /// The same start value for every element.
    pub fn start_all(self, start: f64) -> Self {
        self.each(|v| v.start(start))
    }
    /// One start value per element (row-major for matrices).
    ///
    /// # Panics
    /// If `starts.len()` differs from the number of elements (a definition bug, caught by the
    /// FMU crate's own tests of its `model_description()`).
    pub fn starts(mut self, starts: &[f64]) -> Self {
        assert_eq!(
            starts.len(),
            self.variables.len(),
            "{} start values given for {} elements starting at {:?}",
            starts.len(),
            self.variables.len(),
            self.variables.first().map(|v| &v.name)
        );
        for (v, s) in self.variables.iter_mut().zip(starts) {
            v.start = Some(Start::Real(*s));
        }
        self
    }
    /// Value references of the elements, in order (e.g. for [`Variable::depends_on`]).
    pub fn value_references(&self) -> Vec<ValueReference> {
        self.variables.iter().map(|v| v.value_reference).collect()
    }
}

/// Anything that adds variables to a [`crate::Definition`]: one [`Variable`] or a [`VariableArray`].
pub trait IntoVariables {
    fn into_variables(self) -> Vec<Variable>;
}
impl IntoVariables for Variable {
    fn into_variables(self) -> Vec<Variable> {
        vec![self]
    }
}
impl IntoVariables for VariableArray {
    fn into_variables(self) -> Vec<Variable> {
        self.variables
    }
}
impl IntoVariables for Vec<Variable> {
    fn into_variables(self) -> Vec<Variable> {
        self
    }
}
