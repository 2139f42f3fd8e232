//! Queries the master needs of an FMI 3.0 description: variables by name and value reference, types,
//! effective variability and initial, units, and the shape of array variables.
use super::{
    rules, Initial, ModelDescription, TypeDefinition, TypeKind, Variability, Variable,
    VariableKind, VariableType,
};

/// Why the shape of an array variable cannot be known from the description alone.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShapeError {
    #[error("variable '{variable}': <Dimension> #{index} has neither start nor valueReference")]
    Unsized { variable: String, index: usize },
    #[error(
        "variable '{variable}': <Dimension> #{index} refers to value reference {vr}, which is not a \
         UInt64 structural parameter or constant with a single start value"
    )]
    Unresolved {
        variable: String,
        index: usize,
        vr: u32,
    },
}

impl ModelDescription {
    pub fn variable_by_name(&self, name: &str) -> Option<&Variable> {
        self.model_variables.iter().find(|v| v.name == name)
    }

    pub fn variable_by_value_reference(&self, vr: u32) -> Option<&Variable> {
        self.model_variables
            .iter()
            .find(|v| v.value_reference == vr)
    }

    pub fn type_definition(&self, name: &str) -> Option<&TypeDefinition> {
        self.type_definitions.iter().find(|t| t.name == name)
    }

    /// The unit of a float variable: its own, else its declared type's.
    pub fn unit_of<'a>(&'a self, v: &'a Variable) -> Option<&'a str> {
        let own = match &v.kind {
            VariableKind::Float32(f) => f.attributes.unit.as_deref(),
            VariableKind::Float64(f) => f.attributes.unit.as_deref(),
            _ => return None,
        };
        own.or_else(
            || match &self.type_definition(v.declared_type.as_deref()?)?.kind {
                TypeKind::Float32(t) => t.unit.as_deref(),
                TypeKind::Float64(t) => t.unit.as_deref(),
                _ => None,
            },
        )
    }

    /// The sizes of `v`'s dimensions (empty for a scalar). A dimension given by value reference
    /// takes the start value of that variable, which must be a UInt64 structural parameter or
    /// constant (FMI 3.0 §2.4.7.3): the size an FMU has unless the importer changes it in
    /// configuration mode, which fmu-master does not do.
    pub fn shape(&self, v: &Variable) -> Result<Vec<u64>, ShapeError> {
        v.dimensions
            .iter()
            .enumerate()
            .map(|(i, d)| match (d.start, d.value_reference) {
                (Some(n), _) => Ok(n),
                (None, Some(vr)) => self
                    .variable_by_value_reference(vr)
                    .filter(|s| {
                        s.dimensions.is_empty()
                            && (s.causality == super::Causality::StructuralParameter
                                || s.effective_variability() == Variability::Constant)
                    })
                    .and_then(|s| match &s.kind {
                        VariableKind::UInt64(u) => match u.start.as_deref() {
                            Some([n]) => Some(*n),
                            _ => None,
                        },
                        _ => None,
                    })
                    .ok_or_else(|| ShapeError::Unresolved {
                        variable: v.name.clone(),
                        index: i + 1,
                        vr,
                    }),
                (None, None) => Err(ShapeError::Unsized {
                    variable: v.name.clone(),
                    index: i + 1,
                }),
            })
            .collect()
    }

    /// The number of scalar elements of `v` (1 for a scalar): the product of its shape.
    pub fn element_count(&self, v: &Variable) -> Result<u64, ShapeError> {
        Ok(self.shape(v)?.iter().product())
    }
}

impl Variable {
    pub fn variable_type(&self) -> VariableType {
        match self.kind {
            VariableKind::Float32(_) => VariableType::Float32,
            VariableKind::Float64(_) => VariableType::Float64,
            VariableKind::Int8(_) => VariableType::Int8,
            VariableKind::UInt8(_) => VariableType::UInt8,
            VariableKind::Int16(_) => VariableType::Int16,
            VariableKind::UInt16(_) => VariableType::UInt16,
            VariableKind::Int32(_) => VariableType::Int32,
            VariableKind::UInt32(_) => VariableType::UInt32,
            VariableKind::Int64(_) => VariableType::Int64,
            VariableKind::UInt64(_) => VariableType::UInt64,
            VariableKind::Boolean { .. } => VariableType::Boolean,
            VariableKind::String { .. } => VariableType::String,
            VariableKind::Binary { .. } => VariableType::Binary,
            VariableKind::Enumeration(_) => VariableType::Enumeration,
            VariableKind::Clock(_) => VariableType::Clock,
        }
    }

    /// The variability, or the type's default when the attribute is absent.
    pub fn effective_variability(&self) -> Variability {
        self.variability
            .unwrap_or_else(|| rules::default_variability(self.variable_type()))
    }

    /// The `initial`, or the standard's default for the causality × variability combination.
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial.or_else(|| {
            rules::initial_rule(self.causality, self.effective_variability())
                .and_then(|r| r.default)
        })
    }

    /// The number of start values given (`None`: no start attribute or element).
    pub fn start_count(&self) -> Option<usize> {
        match &self.kind {
            VariableKind::Float32(f) => f.start.as_ref().map(Vec::len),
            VariableKind::Float64(f) => f.start.as_ref().map(Vec::len),
            VariableKind::Int8(i) => i.start.as_ref().map(Vec::len),
            VariableKind::UInt8(i) => i.start.as_ref().map(Vec::len),
            VariableKind::Int16(i) => i.start.as_ref().map(Vec::len),
            VariableKind::UInt16(i) => i.start.as_ref().map(Vec::len),
            VariableKind::Int32(i) => i.start.as_ref().map(Vec::len),
            VariableKind::UInt32(i) => i.start.as_ref().map(Vec::len),
            VariableKind::Int64(i) => i.start.as_ref().map(Vec::len),
            VariableKind::UInt64(i) => i.start.as_ref().map(Vec::len),
            VariableKind::Enumeration(i) => i.start.as_ref().map(Vec::len),
            VariableKind::Boolean { start } => start.as_ref().map(Vec::len),
            VariableKind::String { start } => (!start.is_empty()).then_some(start.len()),
            VariableKind::Binary { start, .. } => (!start.is_empty()).then_some(start.len()),
            VariableKind::Clock(_) => None,
        }
    }
}
