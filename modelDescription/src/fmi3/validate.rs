//! The FMI 3.0 rules beyond the XSD that matter to an importer, each with a severity.
//!
//! The split follows the importer's question "would a co-simulation with this FMU be wrong?":
//! an [`Severity::Error`] is a rule whose breach leaves the master unable to address or size the
//! FMU's values (a value reference used twice, a dimension that resolves to nothing, start values that
//! do not fit the array, no interface type, a modelIdentifier that cannot name the library); a
//! [`Severity::Warning`] is a rule the FMU breaks without making the exchanged values wrong (a
//! causality × variability or `initial` combination outside the table, ModelStructure lists that
//! do not match the causalities, undefined units or types). The master refuses errors and reports
//! warnings, as the lenient FMI 2.0 importer does; a strict import refuses both.
//!
//! Section numbers are those of the FMI 3.0 standard: §2.4.1 root, §2.4.3 units, §2.4.4 types,
//! §2.4.7 model variables (§2.4.7.3 Dimension, §2.4.7.4 causality, variability, initial), §2.4.8
//! ModelStructure.
use std::collections::{HashMap, HashSet};
use std::fmt;

use super::rules::initial_rule;
use super::{
    Causality, ModelDescription, ShapeError, TypeKind, Variable, VariableKind, VariableType,
};
use crate::{is_c_identifier, is_structured_name, Initial, Variability, VariableNamingConvention};

/// Whether a broken rule stops an import.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Severity {
    /// Reported; the FMU is imported.
    Warning,
    /// The FMU cannot be co-simulated correctly: the import is refused.
    Error,
}

/// Which rule a [`Violation`] breaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Rule {
    /// §2.4.1: at least one of ModelExchange, CoSimulation, ScheduledExecution.
    NoInterfaceType,
    /// §2.4.1: `modelIdentifier` is the library's name and the functions' prefix: a C identifier.
    ModelIdentifier,
    /// §2.4.1: `canSerializeFMUState` needs `canGetAndSetFMUState`.
    Capabilities,
    /// §2.4.7: variable and alias names are unique.
    DuplicateName,
    /// §2.4.7: value references are unique (FMI 3.0 has no aliasing by value reference).
    DuplicateValueReference,
    /// §2.4.7.3: a `<Dimension>` has exactly one of start and valueReference, and a valueReference
    /// names a UInt64 structural parameter or constant; clocks are never arrays.
    Dimension,
    /// §2.4.7: an array's start attribute holds one value per element (row-major).
    StartCount,
    /// §2.4.7.4: a start value when initial is exact or approx, or causality is input.
    StartMissing,
    /// §2.4.7.4: the causality × variability combination is not in the table.
    CausalityVariability,
    /// §2.4.7.4: only Float32/Float64 variables are continuous.
    ContinuousNotFloat,
    /// §2.4.7.4: `initial` not allowed for the causality × variability.
    Initial,
    /// §2.4.7: exactly one independent variable, a Float64 (Float32 allowed) without start.
    Independent,
    /// §2.4.4, §2.4.7: `declaredType` names a type definition of the variable's type.
    DeclaredType,
    /// §2.4.3: `unit`/`displayUnit` name a defined unit and one of its display units.
    UndefinedUnit,
    /// §2.4.7: `derivative` names a float variable.
    Derivative,
    /// §2.4.8: ModelStructure entries and dependencies name existing variables; Output lists the
    /// outputs, each once; `dependenciesKind` matches `dependencies` in length.
    ModelStructure,
    /// §2.4.5: stopTime ≥ startTime, tolerance and stepSize positive.
    DefaultExperiment,
    /// §2.4.7.2: names obey the declared variableNamingConvention.
    VariableName,
}

/// One broken rule, with a message naming the element and variable concerned.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Violation {
    pub rule: Rule,
    pub severity: Severity,
    pub message: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let tag = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(f, "{tag}: {}", self.message)
    }
}

impl ModelDescription {
    /// Every violation of the rules in [`Rule`], errors and warnings, in document order.
    pub fn validate(&self) -> Vec<Violation> {
        let mut c = Checker {
            md: self,
            out: Vec::new(),
        };
        c.root();
        c.variables();
        c.model_structure();
        c.out
    }
}

struct Checker<'a> {
    md: &'a ModelDescription,
    out: Vec<Violation>,
}

impl Checker<'_> {
    fn push(&mut self, rule: Rule, severity: Severity, message: String) {
        self.out.push(Violation {
            rule,
            severity,
            message,
        });
    }

    fn root(&mut self) {
        let md = self.md;
        let interfaces = [
            (
                "ModelExchange",
                md.model_exchange.as_ref().map(|m| &m.interface),
            ),
            (
                "CoSimulation",
                md.co_simulation.as_ref().map(|c| &c.interface),
            ),
            (
                "ScheduledExecution",
                md.scheduled_execution.as_ref().map(|s| &s.interface),
            ),
        ];
        if interfaces.iter().all(|(_, i)| i.is_none()) {
            self.push(
                Rule::NoInterfaceType,
                Severity::Error,
                "fmiModelDescription has none of <ModelExchange>, <CoSimulation>, <ScheduledExecution>"
                    .into(),
            );
        }
        for (element, interface) in interfaces {
            let Some(i) = interface else { continue };
            if !is_c_identifier(&i.model_identifier) {
                self.push(
                    Rule::ModelIdentifier,
                    Severity::Error,
                    format!(
                        "<{element}> modelIdentifier '{}' is not a C identifier",
                        i.model_identifier
                    ),
                );
            }
            if i.can_serialize_fmu_state && !i.can_get_and_set_fmu_state {
                self.push(
                    Rule::Capabilities,
                    Severity::Warning,
                    format!("<{element}>: canSerializeFMUState without canGetAndSetFMUState"),
                );
            }
        }
        if let Some(de) = &md.default_experiment {
            let positive = |x: f64| x > 0.0 && x.is_finite();
            let bad = matches!((de.start_time, de.stop_time), (Some(a), Some(b)) if b < a)
                || de.tolerance.is_some_and(|t| !positive(t))
                || de.step_size.is_some_and(|h| !positive(h));
            if bad {
                self.push(
                    Rule::DefaultExperiment,
                    Severity::Warning,
                    format!("<DefaultExperiment> {de:?}: needs stopTime >= startTime and positive tolerance and stepSize"),
                );
            }
        }
    }

    fn variables(&mut self) {
        let md = self.md;
        let mut names = HashSet::new();
        let mut vrs: HashMap<u32, &str> = HashMap::new();
        let mut independents = 0;
        for v in &md.model_variables {
            let what = format!("<{}> '{}'", v.variable_type(), v.name);
            for name in std::iter::once(&v.name).chain(v.aliases.iter().map(|a| &a.name)) {
                if !names.insert(name.as_str()) {
                    self.push(
                        Rule::DuplicateName,
                        Severity::Error,
                        format!("{what}: the name '{name}' is used twice"),
                    );
                }
                if md.variable_naming_convention == Some(VariableNamingConvention::Structured)
                    && !is_structured_name(name)
                {
                    self.push(
                        Rule::VariableName,
                        Severity::Warning,
                        format!("{what}: '{name}' is not a legal structured name"),
                    );
                }
            }
            if let Some(other) = vrs.insert(v.value_reference, &v.name) {
                self.push(
                    Rule::DuplicateValueReference,
                    Severity::Error,
                    format!(
                        "{what}: value reference {} is also that of '{other}'",
                        v.value_reference
                    ),
                );
            }
            self.dimensions(v, &what);
            self.combination(v, &what);
            if v.causality == Causality::Independent {
                independents += 1;
                if !matches!(
                    v.variable_type(),
                    VariableType::Float64 | VariableType::Float32
                ) || v.start_count().is_some()
                {
                    self.push(
                        Rule::Independent,
                        Severity::Warning,
                        format!("{what}: the independent variable must be a float without start"),
                    );
                }
            }
            self.declared_type(v, &what);
        }
        if independents != 1 {
            self.push(
                Rule::Independent,
                Severity::Warning,
                format!("{independents} variables have causality independent; FMI 3.0 wants exactly one"),
            );
        }
    }

    fn dimensions(&mut self, v: &Variable, what: &str) {
        if v.variable_type() == VariableType::Clock && !v.dimensions.is_empty() {
            self.push(
                Rule::Dimension,
                Severity::Error,
                format!("{what}: a clock cannot have <Dimension>s"),
            );
            return;
        }
        for (i, d) in v.dimensions.iter().enumerate() {
            if d.start.is_some() && d.value_reference.is_some() {
                self.push(
                    Rule::Dimension,
                    Severity::Error,
                    format!(
                        "{what}: <Dimension> #{} has both start and valueReference",
                        i + 1
                    ),
                );
            }
        }
        match self.md.shape(v) {
            Err(e @ (ShapeError::Unsized { .. } | ShapeError::Unresolved { .. })) => {
                self.push(Rule::Dimension, Severity::Error, e.to_string())
            }
            Ok(shape) => {
                let elements: u64 = shape.iter().product();
                if let Some(n) = v.start_count() {
                    if n as u64 != elements {
                        self.push(
                            Rule::StartCount,
                            Severity::Error,
                            format!(
                                "{what}: {n} start value(s) for {elements} element(s) (shape {shape:?})"
                            ),
                        );
                    }
                }
            }
        }
    }

    fn combination(&mut self, v: &Variable, what: &str) {
        let t = v.variable_type();
        let variability = v.effective_variability();
        if variability == Variability::Continuous
            && !matches!(t, VariableType::Float32 | VariableType::Float64)
        {
            self.push(
                Rule::ContinuousNotFloat,
                Severity::Warning,
                format!("{what}: only Float32 and Float64 variables can be continuous"),
            );
        }
        if t == VariableType::Clock {
            return;
        }
        let Some(rule) = initial_rule(v.causality, variability) else {
            self.push(
                Rule::CausalityVariability,
                Severity::Warning,
                format!(
                    "{what}: causality {} with variability {variability} is not allowed ({})",
                    v.causality,
                    crate::combination_reason(super::rules::fmi2_column(v.causality), variability)
                ),
            );
            return;
        };
        if let Some(initial) = v.initial {
            if !rule.allowed.contains(&initial) {
                self.push(
                    Rule::Initial,
                    Severity::Warning,
                    format!(
                        "{what}: initial=\"{initial}\" is not allowed for causality {} and variability {variability}",
                        v.causality
                    ),
                );
            }
        }
        let needs_start = v.causality == Causality::Input
            || matches!(
                v.effective_initial(),
                Some(Initial::Exact | Initial::Approx)
            );
        if needs_start && v.start_count().is_none() {
            self.push(
                Rule::StartMissing,
                Severity::Warning,
                format!(
                    "{what}: no start value (required for causality input or initial exact/approx)"
                ),
            );
        }
    }

    fn declared_type(&mut self, v: &Variable, what: &str) {
        let md = self.md;
        if let Some(name) = &v.declared_type {
            let matches = md.type_definition(name).is_some_and(|t| {
                matches!(
                    (&t.kind, v.variable_type()),
                    (TypeKind::Float32(_), VariableType::Float32)
                        | (TypeKind::Float64(_), VariableType::Float64)
                        | (TypeKind::Int8(_), VariableType::Int8)
                        | (TypeKind::UInt8(_), VariableType::UInt8)
                        | (TypeKind::Int16(_), VariableType::Int16)
                        | (TypeKind::UInt16(_), VariableType::UInt16)
                        | (TypeKind::Int32(_), VariableType::Int32)
                        | (TypeKind::UInt32(_), VariableType::UInt32)
                        | (TypeKind::Int64(_), VariableType::Int64)
                        | (TypeKind::UInt64(_), VariableType::UInt64)
                        | (TypeKind::Boolean, VariableType::Boolean)
                        | (TypeKind::String, VariableType::String)
                        | (TypeKind::Binary { .. }, VariableType::Binary)
                        | (TypeKind::Enumeration { .. }, VariableType::Enumeration)
                        | (TypeKind::Clock(_), VariableType::Clock)
                )
            });
            if !matches {
                self.push(
                    Rule::DeclaredType,
                    Severity::Warning,
                    format!("{what}: declaredType '{name}' is not a type definition of its type"),
                );
            }
        }
        let (unit, display_unit) = match &v.kind {
            VariableKind::Float32(f) => (md.unit_of(v), f.attributes.display_unit.as_deref()),
            VariableKind::Float64(f) => (md.unit_of(v), f.attributes.display_unit.as_deref()),
            _ => (None, None),
        };
        if let Some(unit) = unit {
            match md.unit_definitions.iter().find(|u| u.name == unit) {
                None => self.push(
                    Rule::UndefinedUnit,
                    Severity::Warning,
                    format!("{what}: unit '{unit}' is not in <UnitDefinitions>"),
                ),
                Some(u) => {
                    if let Some(d) = display_unit {
                        if !u.display_units.iter().any(|x| x.name == d) {
                            self.push(
                                Rule::UndefinedUnit,
                                Severity::Warning,
                                format!(
                                    "{what}: displayUnit '{d}' is not a display unit of '{unit}'"
                                ),
                            );
                        }
                    }
                }
            }
        }
        let derivative = match &v.kind {
            VariableKind::Float32(f) => f.derivative,
            VariableKind::Float64(f) => f.derivative,
            _ => None,
        };
        if let Some(vr) = derivative {
            let ok = md.variable_by_value_reference(vr).is_some_and(|s| {
                matches!(
                    s.variable_type(),
                    VariableType::Float32 | VariableType::Float64
                )
            });
            if !ok {
                self.push(
                    Rule::Derivative,
                    Severity::Warning,
                    format!(
                        "{what}: derivative={vr} is not the value reference of a float variable"
                    ),
                );
            }
        }
    }

    fn model_structure(&mut self) {
        let md = self.md;
        let ms = &md.model_structure;
        let lists = [
            ("Output", &ms.outputs),
            (
                "ContinuousStateDerivative",
                &ms.continuous_state_derivatives,
            ),
            ("ClockedState", &ms.clocked_states),
            ("InitialUnknown", &ms.initial_unknowns),
            ("EventIndicator", &ms.event_indicators),
        ];
        for (tag, list) in lists {
            for u in list {
                let what = format!(
                    "ModelStructure <{tag} valueReference=\"{}\">",
                    u.value_reference
                );
                if md.variable_by_value_reference(u.value_reference).is_none() {
                    self.push(
                        Rule::ModelStructure,
                        Severity::Warning,
                        format!("{what}: no variable has this value reference"),
                    );
                }
                for d in u.dependencies.iter().flatten() {
                    if md.variable_by_value_reference(*d).is_none() {
                        self.push(
                            Rule::ModelStructure,
                            Severity::Warning,
                            format!("{what}: dependency {d} is not a variable's value reference"),
                        );
                    }
                }
                if let Some(kinds) = &u.dependencies_kind {
                    if u.dependencies.as_ref().map(Vec::len) != Some(kinds.len()) {
                        self.push(
                            Rule::ModelStructure,
                            Severity::Warning,
                            format!("{what}: dependenciesKind needs a dependencies list of the same length"),
                        );
                    }
                }
            }
        }
        let listed: Vec<u32> = ms.outputs.iter().map(|u| u.value_reference).collect();
        let outputs: Vec<u32> = md
            .model_variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| v.value_reference)
            .collect();
        let mut sorted_listed = listed.clone();
        sorted_listed.sort_unstable();
        let mut sorted_outputs = outputs;
        sorted_outputs.sort_unstable();
        if sorted_listed != sorted_outputs {
            self.push(
                Rule::ModelStructure,
                Severity::Warning,
                format!(
                    "ModelStructure: <Output> lists value references {listed:?}, but the outputs are {sorted_outputs:?}"
                ),
            );
        }
    }
}
