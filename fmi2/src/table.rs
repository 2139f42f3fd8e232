//! The immutable table built once from a model's [`Definition`]: validated variables, the dense
//! value-reference index the entry points use (O(1), no allocation, no string lookup), the
//! modelDescription and the GUID.

// 7 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::collections::{HashMap, HashSet};
use std::ffi::CString;

use model_description::{
    combination_allowed, combination_reason, default_initial, initial_rule, is_c_identifier,
};
use model_description::{
    Causality, CoSimulation, EnumerationAttributes, Initial, IntegerAttributes, LogCategory,
    ModelDescription, ModelStructure, RealAttributes, ScalarVariable, SimpleTypeKind, Unknown,
    Variability, VariableKind, VariableNamingConvention,
};

use crate::logging::{Category, LOG_ALL};
use crate::model::Definition;
use crate::state_machine::Phase;
use crate::variables::{BaseType, Start, ValueReference, Variable};

/// Value references index a dense table; this bounds its size (4 M entries, 64 MB at most).
pub const MAX_VALUE_REFERENCE: ValueReference = (1 << 22) - 1;

/// What the entry points need to know about one variable, found by value reference in O(1).
#[derive(Debug, Clone, PartialEq)]
pub struct Slot {
    /// Position in `<ModelVariables>` (0-based).
    pub index: usize,
    pub base_type: BaseType,
    pub causality: Causality,
    pub variability: Variability,
    /// The effective `initial` (the standard's default when the attribute is omitted).
    pub initial: Option<Initial>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For enumerations: the item values a set must be one of.
    pub items: Option<Vec<i32>>,
}

/// What fmi2Get*/fmi2Set* check for every element, packed in 16 bits per value reference so that
/// each check is one load, one mask and one compare: bits 0–8 the states ([`Phase`] bits) in which
/// the variable can be set, bits 9–11 its function family, bit 12 whether a set value must be
/// checked against min, max or enumeration items. [`Slot`] and [`set_forbidden`] answer the same
/// questions; they only run to explain a refusal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Access(u16);

const SETTABLE: u16 = 0x1ff;
const FAMILY_SHIFT: u16 = 9;
const FAMILY: u16 = 0b111 << FAMILY_SHIFT;
const BOUNDED: u16 = 1 << 12;

/// The family bits of the functions that access `family` (never 0: 0 is "not declared").
#[inline]
const fn family_bits(family: BaseType) -> u16 {
    let code = match family {
        BaseType::Real => 1,
        BaseType::Integer | BaseType::Enumeration => 2,
        BaseType::Boolean => 3,
        BaseType::String => 4,
    };
    code << FAMILY_SHIFT
}

impl Access {
    /// A value reference the model does not declare: matches no family, never settable.
    const UNDECLARED: Access = Access(0);

    fn of(slot: &Slot) -> Access {
        let settable = Phase::ALL
            .iter()
            .filter(|&&p| set_forbidden(slot, p).is_none())
            .fold(0, |mask, &p| mask | p.bit());
        debug_assert_eq!(settable & !SETTABLE, 0);
        let bounded = slot.min.is_some() || slot.max.is_some() || slot.items.is_some();
        Access(settable | family_bits(slot.base_type) | if bounded { BOUNDED } else { 0 })
    }

    /// Declared, and read and written by the `family` functions.
    #[inline]
    pub fn is(self, family: BaseType) -> bool {
        self.0 & FAMILY == family_bits(family)
    }

    /// Declared as a `family` variable, settable in `phase`, and without bounds to check a value
    /// against: a set needs no further check of the variable (the common case, one compare).
    #[inline]
    pub fn freely_settable(self, family: BaseType, phase: Phase) -> bool {
        self.0 & (FAMILY | BOUNDED | phase.bit()) == family_bits(family) | phase.bit()
    }
}

/// The validated interface of one FMU.
#[derive(Debug)]
pub struct Table {
    definition: Definition,
    guid: String,
    guid_c: CString,
    slots: Vec<Option<Slot>>,
    /// `access[vr]`, dense like `slots`.
    access: Vec<Access>,
}

impl Table {
    /// Validates `definition` and builds the table; the error names the offending variable.
    pub fn build(definition: Definition) -> Result<Table, String> {
        validate(&definition)?;
        let max_vr = definition
            .variables
            .iter()
            .map(|v| v.value_reference)
            .max()
            .unwrap_or(0);
        let mut slots = vec![None; max_vr as usize + 1];
        for (index, v) in definition.variables.iter().enumerate() {
            slots[v.value_reference as usize] = Some(Slot {
                index,
                base_type: v.base_type,
                causality: v.causality,
                variability: v.variability,
                initial: effective_initial(v),
                min: v.min,
                max: v.max,
                items: v.declared_type.as_ref().and_then(|t| {
                    definition
                        .types
                        .iter()
                        .find(|s| &s.name == t)
                        .and_then(|s| match &s.kind {
                            SimpleTypeKind::Enumeration { items, .. }
                                if v.base_type == BaseType::Enumeration =>
                            {
                                Some(items.iter().map(|i| i.value).collect())
                            }
                            _ => None,
                        })
                }),
            });
        }
        // The GUID straight from the definition (the same fields `interface_guid` hashes from the
        // modelDescription; a test holds the two equal): every fmi2Instantiate builds a table, and
        // building and validating a whole modelDescription there cost 0.4 ms of the controller's 0.5.
        let guid = interface_guid(&definition);
        let guid_c = CString::new(guid.as_str()).map_err(|e| e.to_string())?;
        let access = slots
            .iter()
            .map(|s| s.as_ref().map_or(Access::UNDECLARED, Access::of))
            .collect();
        Ok(Table {
            definition,
            guid,
            guid_c,
            slots,
            access,
        })
    }

    pub fn definition(&self) -> &Definition {
        &self.definition
    }
    /// The modelDescription of this table, with its GUID, checked against the standard's rules beyond
    /// what [`Table::build`] checks itself (naming grammar, ModelStructure, …).
    pub fn model_description(&self) -> Result<ModelDescription, String> {
        let mut model_description = describe(&self.definition);
        model_description.guid = self.guid.clone();
        model_description.validate().map_err(|violations| {
            let all: Vec<String> = violations.iter().map(|v| v.message.clone()).collect();
            format!(
                "the modelDescription breaks FMI 2.0 rules: {}",
                all.join("; ")
            )
        })?;
        Ok(model_description)
    }
    pub fn guid(&self) -> &str {
        &self.guid
    }
    pub(crate) fn guid_c(&self) -> &std::ffi::CStr {
        &self.guid_c
    }

    /// The slot of `vr`, if the model declares it.
    #[inline]
    pub fn slot(&self, vr: ValueReference) -> Option<&Slot> {
        self.slots.get(vr as usize).and_then(Option::as_ref)
    }

    /// What the get/set checks need to know of `vr` (undeclared ones included: they match no family).
    #[inline]
    pub fn access(&self, vr: ValueReference) -> Access {
        self.access
            .get(vr as usize)
            .copied()
            .unwrap_or(Access::UNDECLARED)
    }

    /// The variable declared with `vr`.
    pub fn variable(&self, vr: ValueReference) -> Option<&Variable> {
        self.slot(vr).map(|s| &self.definition.variables[s.index])
    }
}

/// Why a variable cannot be set in `phase`, or `None` if it can (standard §4.2.4, footnotes of
/// the fmi2Set* rows; outputs, locals, calculated parameters and constants are never set).
pub fn set_forbidden(slot: &Slot, phase: Phase) -> Option<String> {
    match slot.causality {
        Causality::Output => return Some("it is an output (computed by the FMU)".into()),
        Causality::Local => return Some("it is a local variable".into()),
        Causality::CalculatedParameter => return Some("it is a calculated parameter".into()),
        Causality::Independent => return Some("it is the independent variable".into()),
        Causality::Input => return None,
        Causality::Parameter => {}
    }
    if slot.variability == Variability::Constant {
        return Some("it is a constant".into());
    }
    match phase {
        Phase::Instantiated | Phase::InitializationMode => None,
        Phase::StepComplete if slot.variability == Variability::Tunable => None,
        Phase::StepComplete => Some(format!(
            "it is a {} parameter: only tunable parameters can be set after initialization",
            slot.variability
        )),
        other => Some(format!("no variable can be set in state {other}")),
    }
}

fn effective_initial(v: &Variable) -> Option<Initial> {
    v.initial
        .or_else(|| default_initial(v.causality, v.variability))
}

/// The FMI 2.0 rules a definition must obey before it becomes a table (the standard's rules
/// themselves are [`model_description::rules`]'s): the model, then each variable, then the references
/// between variables. The first violation is the error.
fn validate(d: &Definition) -> Result<(), String> {
    if !is_c_identifier(&d.model_identifier) {
        return Err(format!(
            "modelIdentifier '{}' is not a C identifier",
            d.model_identifier
        ));
    }
    let check = Check::new(d)?;
    let mut names = HashSet::new();
    let mut vrs = HashMap::new();
    for v in &d.variables {
        let at = format!(
            "variable '{}' (valueReference {})",
            v.name, v.value_reference
        );
        identity(v, &at, &mut names, &mut vrs)?;
        kind(v, &at)?;
        check.units(v, &at)?;
        check.declared_type(v, &at)?;
        check.initial_and_start(v, &at)?;
        bounds(v, &at)?;
        structure_flags(v, &at)?;
    }
    for v in &d.variables {
        dependencies(v, &vrs)?;
        initial_dependencies(v, &vrs)?;
    }
    Ok(())
}

/// The unit and type definitions a variable may refer to, by name.
struct Check<'a> {
    units: HashMap<&'a str, &'a model_description::Unit>,
    types: HashMap<&'a str, &'a SimpleTypeKind>,
}

impl<'a> Check<'a> {
    /// §2.2.2, §2.2.3: unit and type names are unique.
    fn new(d: &'a Definition) -> Result<Check<'a>, String> {
        let units: HashMap<&str, &model_description::Unit> =
            d.units.iter().map(|u| (u.name.as_str(), u)).collect();
        if units.len() != d.units.len() {
            return Err("two <Unit>s share a name".into());
        }
        let types: HashMap<&str, &SimpleTypeKind> =
            d.types.iter().map(|t| (t.name.as_str(), &t.kind)).collect();
        if types.len() != d.types.len() {
            return Err("two <SimpleType>s share a name".into());
        }
        Ok(Check { units, types })
    }

    /// §2.2.7: `unit` names a `<Unit>`, `displayUnit` one of its display units; both are Real attributes.
    fn units(&self, v: &Variable, at: &str) -> Result<(), String> {
        if let Some(unit) = &v.unit {
            let Some(u) = self.units.get(unit.as_str()) else {
                return Err(format!(
                    "{at}: unit '{unit}' is not in the unit definitions"
                ));
            };
            if let Some(du) = &v.display_unit {
                if !u.display_units.iter().any(|x| &x.name == du) {
                    return Err(format!(
                        "{at}: displayUnit '{du}' is not defined for unit '{unit}'"
                    ));
                }
            }
        } else if v.display_unit.is_some() {
            return Err(format!("{at}: displayUnit without unit"));
        }
        if (v.unit.is_some() || v.nominal.is_some()) && v.base_type != BaseType::Real {
            return Err(format!("{at}: unit and nominal are Real attributes"));
        }
        Ok(())
    }

    /// §2.2.3: a declared type exists and has the variable's base type; an enumeration needs one.
    fn declared_type(&self, v: &Variable, at: &str) -> Result<(), String> {
        match (&v.declared_type, v.base_type) {
            (None, BaseType::Enumeration) => {
                Err(format!("{at}: an enumeration needs a declared type"))
            }
            (None, _) => Ok(()),
            (Some(t), base) => {
                let Some(kind) = self.types.get(t.as_str()) else {
                    return Err(format!(
                        "{at}: declared type '{t}' is not in the type definitions"
                    ));
                };
                let matches = matches!(
                    (kind, base),
                    (SimpleTypeKind::Real { .. }, BaseType::Real)
                        | (SimpleTypeKind::Integer { .. }, BaseType::Integer)
                        | (SimpleTypeKind::Boolean, BaseType::Boolean)
                        | (SimpleTypeKind::String, BaseType::String)
                        | (SimpleTypeKind::Enumeration { .. }, BaseType::Enumeration)
                );
                if matches {
                    Ok(())
                } else {
                    Err(format!(
                        "{at}: declared type '{t}' is not of base type {}",
                        base
                    ))
                }
            }
        }
    }

    /// §2.2.7: `initial` only where the combination has one, and one of the values it allows; a start
    /// value exactly where inputs and initial exact/approx need one, of the variable's type, within
    /// [min, max] and, for an enumeration, one of its items.
    fn initial_and_start(&self, v: &Variable, at: &str) -> Result<(), String> {
        let rule = initial_rule(v.causality, v.variability);
        if let Some(initial) = v.initial {
            if rule.is_some_and(|r| r.default.is_none()) {
                return Err(format!(
                    "{at}: initial is not allowed for causality {}",
                    v.causality
                ));
            }
            if rule.is_some_and(|r| !r.allowed.contains(&initial)) {
                return Err(format!(
                    "{at}: initial {} is not allowed for causality {} with variability {}",
                    initial, v.causality, v.variability
                ));
            }
        }
        let initial = effective_initial(v);
        let needs_start = matches!(v.causality, Causality::Input)
            || matches!(initial, Some(Initial::Exact) | Some(Initial::Approx));
        match (&v.start, needs_start) {
            (None, true) => {
                return Err(format!(
                    "{at}: a start value is required (input or initial exact/approx)"
                ))
            }
            (Some(_), false) => {
                return Err(format!(
                    "{at}: a start value is not allowed with initial=calculated"
                ))
            }
            _ => {}
        }
        match &v.start {
            Some(start) => self.start(v, start, at),
            None => Ok(()),
        }
    }

    fn start(&self, v: &Variable, start: &Start, at: &str) -> Result<(), String> {
        let ok = matches!(
            (start, v.base_type),
            (Start::Real(_), BaseType::Real)
                | (Start::Integer(_), BaseType::Integer | BaseType::Enumeration)
                | (Start::Boolean(_), BaseType::Boolean)
                | (Start::String(_), BaseType::String)
        );
        if !ok {
            return Err(format!(
                "{at}: start value {start} does not match base type {}",
                v.base_type
            ));
        }
        let numeric = match start {
            Start::Real(x) => Some(*x),
            Start::Integer(i) => Some(f64::from(*i)),
            _ => None,
        };
        if let Some(x) = numeric {
            if x.is_nan() || v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
                return Err(format!(
                    "{at}: start value {x} outside [{}, {}]",
                    v.min.map_or("-inf".into(), |m| m.to_string()),
                    v.max.map_or("inf".into(), |m| m.to_string())
                ));
            }
        }
        if let (Start::Integer(i), BaseType::Enumeration) = (start, v.base_type) {
            if let Some(SimpleTypeKind::Enumeration { items, .. }) = v
                .declared_type
                .as_deref()
                .and_then(|t| self.types.get(t))
                .copied()
            {
                if !items.iter().any(|it| it.value == *i) {
                    return Err(format!(
                        "{at}: start value {i} is not an item of its enumeration"
                    ));
                }
            }
        }
        Ok(())
    }
}

/// A non-empty, unique name and a unique value reference within the table's bound.
fn identity<'a>(
    v: &'a Variable,
    at: &str,
    names: &mut HashSet<&'a str>,
    vrs: &mut HashMap<ValueReference, &'a Variable>,
) -> Result<(), String> {
    if v.name.is_empty() {
        return Err(format!("{at}: empty name"));
    }
    if !names.insert(v.name.as_str()) {
        return Err(format!("{at}: the name is declared twice"));
    }
    if v.value_reference > MAX_VALUE_REFERENCE {
        return Err(format!("{at}: value reference above {MAX_VALUE_REFERENCE}"));
    }
    if let Some(other) = vrs.insert(v.value_reference, v) {
        return Err(format!(
            "{at}: value reference already used by '{}'",
            other.name
        ));
    }
    Ok(())
}

/// §2.2.7: the causality × variability combination exists, and only Reals are continuous.
fn kind(v: &Variable, at: &str) -> Result<(), String> {
    if !combination_allowed(v.causality, v.variability) {
        return Err(format!(
            "{at}: causality {} with variability {} is not allowed by FMI 2.0 ({})",
            v.causality,
            v.variability,
            combination_reason(v.causality, v.variability)
        ));
    }
    if v.base_type != BaseType::Real && v.variability == Variability::Continuous {
        return Err(format!("{at}: only Real variables can be continuous"));
    }
    Ok(())
}

/// min and max only for numbers, and min <= max.
fn bounds(v: &Variable, at: &str) -> Result<(), String> {
    if (v.min.is_some() || v.max.is_some())
        && matches!(v.base_type, BaseType::Boolean | BaseType::String)
    {
        return Err(format!("{at}: min/max are not allowed for {}", v.base_type));
    }
    if let (Some(lo), Some(hi)) = (v.min, v.max) {
        if lo > hi {
            return Err(format!("{at}: min {lo} > max {hi}"));
        }
    }
    Ok(())
}

/// §2.2.8: dependencies are declared only where ModelStructure lists the variable.
fn structure_flags(v: &Variable, at: &str) -> Result<(), String> {
    if v.depends_on.is_some() && v.causality != Causality::Output {
        return Err(format!("{at}: depends_on is only meaningful for outputs"));
    }
    if v.initial_depends_on.is_some() && !is_initial_unknown(v) {
        return Err(format!(
            "{at}: initial_depends_on is only meaningful for initial unknowns (outputs with initial approx or calculated, calculated parameters)"
        ));
    }
    Ok(())
}

/// §2.2.8: an output depends on inputs only.
fn dependencies(v: &Variable, vrs: &HashMap<ValueReference, &Variable>) -> Result<(), String> {
    for dep in v.depends_on.iter().flatten() {
        match vrs.get(dep) {
            Some(input) if input.causality == Causality::Input => {}
            Some(other) => {
                return Err(format!(
                    "output '{}' depends on '{}', which is not an input",
                    v.name, other.name
                ))
            }
            None => {
                return Err(format!(
                    "output '{}' depends on unknown value reference {dep}",
                    v.name
                ))
            }
        }
    }
    Ok(())
}

/// §2.2.8: the knowns of initialization are inputs and variables with initial exact.
fn initial_dependencies(
    v: &Variable,
    vrs: &HashMap<ValueReference, &Variable>,
) -> Result<(), String> {
    for dep in v.initial_depends_on.iter().flatten() {
        match vrs.get(dep) {
            Some(known)
                if known.causality == Causality::Input
                    || effective_initial(known) == Some(Initial::Exact) => {}
            Some(other) => {
                return Err(format!(
                "initial unknown '{}' depends on '{}', which is neither an input nor initial exact",
                v.name, other.name
            ))
            }
            None => {
                return Err(format!(
                    "initial unknown '{}' depends on unknown value reference {dep}",
                    v.name
                ))
            }
        }
    }
    Ok(())
}

/// Listed in `ModelStructure/InitialUnknowns` (co-simulation): outputs with initial approx or calculated,
/// and calculated parameters.
fn is_initial_unknown(v: &Variable) -> bool {
    (v.causality == Causality::Output
        && matches!(
            effective_initial(v),
            Some(Initial::Approx) | Some(Initial::Calculated)
        ))
        || v.causality == Causality::CalculatedParameter
}

/// [`model_description::interface_guid`] of `describe(d)`, from the definition itself: the same fields
/// in the same order (unit only for Real, the declared type's when the variable has none).
fn interface_guid(d: &Definition) -> String {
    let simple_type = |name: Option<&str>| d.types.iter().find(|t| Some(t.name.as_str()) == name);
    model_description::guid_of(
        "2.0",
        &d.model_name,
        d.variables.iter().map(|v| {
            let declared_type = match v.base_type {
                BaseType::Enumeration => Some(v.declared_type.as_deref().unwrap_or("")),
                _ => v.declared_type.as_deref(),
            };
            let unit = match v.base_type {
                BaseType::Real => {
                    v.unit
                        .as_deref()
                        .or_else(|| match &simple_type(declared_type)?.kind {
                            SimpleTypeKind::Real { unit, .. } => unit.as_deref(),
                            _ => None,
                        })
                }
                _ => None,
            };
            let items = (v.base_type == BaseType::Enumeration).then(|| {
                match simple_type(declared_type).map(|t| &t.kind) {
                    Some(SimpleTypeKind::Enumeration { items, .. }) => items.as_slice(),
                    _ => &[],
                }
            });
            model_description::InterfaceVariable {
                name: &v.name,
                value_reference: v.value_reference,
                base_type: v.base_type.name(),
                causality: v.causality.as_str(),
                variability: v.variability.as_str(),
                declared_type,
                unit,
                items,
            }
        }),
    )
}

/// The modelDescription of a validated definition (GUID still empty).
fn describe(d: &Definition) -> ModelDescription {
    let vr_index: HashMap<ValueReference, u32> = d
        .variables
        .iter()
        .enumerate()
        .map(|(i, v)| (v.value_reference, i as u32 + 1))
        .collect();
    let model_variables = d.variables.iter().map(scalar_variable).collect();
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    for (i, v) in d.variables.iter().enumerate() {
        let index = i as u32 + 1;
        // ScalarVariable indexes of value references, ascending without duplicates (as §2.2.8 asks).
        let indexes = |vrs: &Option<Vec<ValueReference>>| {
            vrs.as_ref().map(|vs| {
                let mut deps: Vec<u32> = vs.iter().map(|vr| vr_index[vr]).collect();
                deps.sort_unstable();
                deps.dedup();
                deps
            })
        };
        if v.causality == Causality::Output {
            outputs.push(Unknown {
                index,
                dependencies: indexes(&v.depends_on),
                dependencies_kind: None,
            });
        }
        if is_initial_unknown(v) {
            initial_unknowns.push(Unknown {
                index,
                dependencies: indexes(&v.initial_depends_on),
                dependencies_kind: None,
            });
        }
    }
    let mut log_categories: Vec<LogCategory> = Category::ALL
        .iter()
        .map(|c| LogCategory {
            name: c.name().into(),
            description: Some(c.description().into()),
        })
        .collect();
    log_categories.push(LogCategory {
        name: LOG_ALL.into(),
        description: Some("all categories".into()),
    });
    ModelDescription {
        fmi_version: "2.0".into(),
        model_name: d.model_name.clone(),
        guid: String::new(),
        description: d.description.clone(),
        author: d.author.clone(),
        version: d.version.clone(),
        copyright: d.copyright.clone(),
        license: d.license.clone(),
        generation_tool: Some(format!("auv-fmu fmi2 {}", env!("CARGO_PKG_VERSION"))),
        generation_date_and_time: None,
        variable_naming_convention: VariableNamingConvention::Structured,
        number_of_event_indicators: None,
        model_exchange: None,
        co_simulation: Some(CoSimulation {
            model_identifier: d.model_identifier.clone(),
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
        }),
        unit_definitions: d.units.clone(),
        type_definitions: d.types.clone(),
        log_categories,
        default_experiment: d.default_experiment.clone(),
        model_variables,
        model_structure: ModelStructure {
            outputs,
            derivatives: Vec::new(),
            initial_unknowns,
        },
    }
}

fn scalar_variable(v: &Variable) -> ScalarVariable {
    let int = |x: Option<f64>| x.map(|x| x as i32);
    let kind = match v.base_type {
        BaseType::Real => VariableKind::Real(RealAttributes {
            declared_type: v.declared_type.clone(),
            quantity: v.quantity.clone(),
            unit: v.unit.clone(),
            display_unit: v.display_unit.clone(),
            min: v.min,
            max: v.max,
            nominal: v.nominal,
            start: match v.start {
                Some(Start::Real(x)) => Some(x),
                _ => None,
            },
            ..Default::default()
        }),
        BaseType::Integer => VariableKind::Integer(IntegerAttributes {
            declared_type: v.declared_type.clone(),
            quantity: v.quantity.clone(),
            min: int(v.min),
            max: int(v.max),
            start: match v.start {
                Some(Start::Integer(i)) => Some(i),
                _ => None,
            },
        }),
        BaseType::Enumeration => VariableKind::Enumeration(EnumerationAttributes {
            declared_type: v.declared_type.clone().unwrap_or_default(),
            quantity: v.quantity.clone(),
            min: int(v.min),
            max: int(v.max),
            start: match v.start {
                Some(Start::Integer(i)) => Some(i),
                _ => None,
            },
        }),
        BaseType::Boolean => VariableKind::Boolean {
            declared_type: v.declared_type.clone(),
            start: match v.start {
                Some(Start::Boolean(b)) => Some(b),
                _ => None,
            },
        },
        BaseType::String => VariableKind::String {
            declared_type: v.declared_type.clone(),
            start: match &v.start {
                Some(Start::String(s)) => Some(s.clone()),
                _ => None,
            },
        },
    };
    ScalarVariable {
        name: v.name.clone(),
        value_reference: v.value_reference,
        description: v.description.clone(),
        causality: v.causality,
        variability: v.variability,
        initial: v.initial,
        can_handle_multiple_set_per_time_instant: None,
        kind,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slot(base_type: BaseType, causality: Causality, variability: Variability) -> Slot {
        Slot {
            index: 0,
            base_type,
            causality,
            variability,
            initial: None,
            min: None,
            max: None,
            items: None,
        }
    }

    /// The packed bits give the same answers as the Slot they were made from, for every base type,
    /// causality, variability, state and bound: `is` is the family rule of fmi2Get*/fmi2Set* (an
    /// enumeration is an Integer), `freely_settable` is `set_forbidden(..).is_none()` and no bound.
    #[test]
    fn packed_access_agrees_with_the_slot() {
        use BaseType as B;
        use Causality as C;
        use Variability as V;
        let types = [B::Real, B::Integer, B::Boolean, B::String, B::Enumeration];
        let causalities = [
            C::Parameter,
            C::CalculatedParameter,
            C::Input,
            C::Output,
            C::Local,
            C::Independent,
        ];
        let variabilities = [
            V::Constant,
            V::Fixed,
            V::Tunable,
            V::Discrete,
            V::Continuous,
        ];
        let mut checked = 0;
        for t in types {
            for c in causalities {
                for v in variabilities {
                    for bounded in [false, true] {
                        let mut s = slot(t, c, v);
                        if bounded {
                            s.max = Some(1.0);
                        }
                        let a = Access::of(&s);
                        for family in [B::Real, B::Integer, B::Boolean, B::String] {
                            let same_family = match t {
                                B::Enumeration => family == B::Integer,
                                other => other == family,
                            };
                            assert_eq!(a.is(family), same_family, "{t:?} as {family:?}");
                            for phase in Phase::ALL {
                                let expected =
                                    same_family && !bounded && set_forbidden(&s, phase).is_none();
                                assert_eq!(
                                    a.freely_settable(family, phase),
                                    expected,
                                    "{t:?} {c:?} {v:?} bounded={bounded} as {family:?} in {phase}"
                                );
                                checked += 1;
                            }
                        }
                    }
                }
            }
        }
        assert_eq!(checked, 5 * 6 * 5 * 2 * 4 * 9);
        for family in types {
            assert!(!Access::UNDECLARED.is(family));
            for phase in Phase::ALL {
                assert!(!Access::UNDECLARED.freely_settable(family, phase));
            }
        }
    }
}
