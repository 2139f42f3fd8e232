//! Queries an importer (the master) and an exporter (the packager) need: variables by name and by
//! index, base types, the effective `initial`, units, and the dependencies of outputs.
//!
//! Indices are the standard's *ScalarVariable index*: 1-based position in `model_variables`, the
//! numbers ModelStructure uses.
use crate::rules::initial_rule;
use crate::{
    Causality, Initial, ModelDescription, ModelStructure, ScalarVariable, SimpleType,
    SimpleTypeKind, Unit, Unknown, VariableKind,
};

/// The base type of a variable: which `fmi2Get*/fmi2Set*` family and which XML element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl BaseType {
    /// The element name in modelDescription.xml.
    pub fn as_str(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
            BaseType::Enumeration => "Enumeration",
        }
    }

    /// The type of the C API that accesses it: enumerations are read and written with
    /// `fmi2GetInteger`/`fmi2SetInteger`, so Integer and Enumeration share one value-reference space
    /// (FMI 2.0 §2.2.7, valueReference).
    pub fn api_type(self) -> BaseType {
        match self {
            BaseType::Enumeration => BaseType::Integer,
            t => t,
        }
    }
}

impl std::fmt::Display for BaseType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl ScalarVariable {
    pub fn base_type(&self) -> BaseType {
        match self.kind {
            VariableKind::Real(_) => BaseType::Real,
            VariableKind::Integer(_) => BaseType::Integer,
            VariableKind::Boolean { .. } => BaseType::Boolean,
            VariableKind::String { .. } => BaseType::String,
            VariableKind::Enumeration(_) => BaseType::Enumeration,
        }
    }

    /// The `declaredType` attribute of the type element, if any.
    pub fn declared_type(&self) -> Option<&str> {
        match &self.kind {
            VariableKind::Real(r) => r.declared_type.as_deref(),
            VariableKind::Integer(i) => i.declared_type.as_deref(),
            VariableKind::Boolean { declared_type, .. }
            | VariableKind::String { declared_type, .. } => declared_type.as_deref(),
            VariableKind::Enumeration(e) => Some(&e.declared_type),
        }
    }

    /// Whether the type element has a `start` attribute.
    pub fn has_start(&self) -> bool {
        match &self.kind {
            VariableKind::Real(r) => r.start.is_some(),
            VariableKind::Integer(i) => i.start.is_some(),
            VariableKind::Boolean { start, .. } => start.is_some(),
            VariableKind::String { start, .. } => start.is_some(),
            VariableKind::Enumeration(e) => e.start.is_some(),
        }
    }

    /// The `initial` that applies: the attribute if present, else the default of FMI 2.0 §2.2.7's
    /// table for this causality and variability. `None` for inputs and the independent variable
    /// (which have no `initial`) and for combinations the standard does not allow.
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial
            .or_else(|| initial_rule(self.causality, self.variability)?.default)
    }
}

impl Unknown {
    /// `dependencies` absent: per FMI 2.0 §2.2.8 the unknown must be assumed to depend on all knowns.
    pub fn depends_on_all_knowns(&self) -> bool {
        self.dependencies.is_none()
    }
}

impl ModelStructure {
    /// The `<Outputs>` entry of the variable with this ScalarVariable index.
    pub fn output(&self, index: u32) -> Option<&Unknown> {
        self.outputs.iter().find(|u| u.index == index)
    }

    /// The `<Derivatives>` entry of the variable with this ScalarVariable index.
    pub fn derivative(&self, index: u32) -> Option<&Unknown> {
        self.derivatives.iter().find(|u| u.index == index)
    }

    /// The `<InitialUnknowns>` entry of the variable with this ScalarVariable index.
    pub fn initial_unknown(&self, index: u32) -> Option<&Unknown> {
        self.initial_unknowns.iter().find(|u| u.index == index)
    }
}

impl ModelDescription {
    /// The variable called `name` and its ScalarVariable index (1-based).
    pub fn variable_by_name(&self, name: &str) -> Option<(u32, &ScalarVariable)> {
        self.model_variables
            .iter()
            .position(|v| v.name == name)
            .map(|i| (i as u32 + 1, &self.model_variables[i]))
    }

    /// The variable with this ScalarVariable index (1-based, as in ModelStructure).
    pub fn variable_by_index(&self, index: u32) -> Option<&ScalarVariable> {
        let i = usize::try_from(index).ok()?.checked_sub(1)?;
        self.model_variables.get(i)
    }

    /// All variables with this causality, with their ScalarVariable indices, in file order.
    pub fn variables_with_causality(
        &self,
        causality: Causality,
    ) -> impl Iterator<Item = (u32, &ScalarVariable)> + '_ {
        (1u32..)
            .zip(self.model_variables.iter())
            .filter(move |(_, v)| v.causality == causality)
    }

    /// The variables a value reference addresses through one C API type (`api_type` Integer covers
    /// Integer and Enumeration variables): one variable, or an alias set, or none.
    pub fn variables_with_value_reference(
        &self,
        api_type: BaseType,
        value_reference: u32,
    ) -> impl Iterator<Item = (u32, &ScalarVariable)> + '_ {
        let api_type = api_type.api_type();
        (1u32..)
            .zip(self.model_variables.iter())
            .filter(move |(_, v)| {
                v.value_reference == value_reference && v.base_type().api_type() == api_type
            })
    }

    /// The `<Outputs>` entry of the output called `name`.
    pub fn output_unknown(&self, name: &str) -> Option<&Unknown> {
        let (index, _) = self.variable_by_name(name)?;
        self.model_structure.output(index)
    }

    /// The inputs (ScalarVariable indices, ascending) that the output called `name` depends on
    /// directly at a communication point: its direct feedthrough, which fixes the order in which a
    /// master must propagate values. All inputs when `dependencies` is absent (the standard's
    /// "depends on all knowns"); `None` if `name` is not listed in `<Outputs>`.
    pub fn direct_feedthrough_inputs(&self, name: &str) -> Option<Vec<u32>> {
        let unknown = self.output_unknown(name)?;
        Some(match &unknown.dependencies {
            None => self
                .variables_with_causality(Causality::Input)
                .map(|(i, _)| i)
                .collect(),
            Some(deps) => deps
                .iter()
                .copied()
                .filter(|&i| {
                    self.variable_by_index(i)
                        .is_some_and(|v| v.causality == Causality::Input)
                })
                .collect(),
        })
    }

    /// The `<SimpleType>` called `name`.
    pub fn simple_type(&self, name: &str) -> Option<&SimpleType> {
        self.type_definitions.iter().find(|t| t.name == name)
    }

    /// The `<Unit>` called `name`.
    pub fn unit(&self, name: &str) -> Option<&Unit> {
        self.unit_definitions.iter().find(|u| u.name == name)
    }

    /// The unit of a Real variable: its own `unit`, else the one of its declared type.
    pub fn unit_of<'a>(&'a self, v: &'a ScalarVariable) -> Option<&'a str> {
        let VariableKind::Real(r) = &v.kind else {
            return None;
        };
        r.unit.as_deref().or_else(
            || match &self.simple_type(r.declared_type.as_deref()?)?.kind {
                SimpleTypeKind::Real { unit, .. } => unit.as_deref(),
                _ => None,
            },
        )
    }

    /// The display unit of a Real variable: its own `displayUnit`, else the one of its declared type.
    pub fn display_unit_of<'a>(&'a self, v: &'a ScalarVariable) -> Option<&'a str> {
        let VariableKind::Real(r) = &v.kind else {
            return None;
        };
        r.display_unit.as_deref().or_else(|| {
            match &self.simple_type(r.declared_type.as_deref()?)?.kind {
                SimpleTypeKind::Real { display_unit, .. } => display_unit.as_deref(),
                _ => None,
            }
        })
    }
}
