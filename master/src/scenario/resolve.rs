//! Validating a scenario against the units' model descriptions, and resolving every name to value
//! references once (the simulation's hot loop then never looks a name up).

// 30 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::collections::{HashMap, HashSet};
use std::path::PathBuf;

use model_description::{Causality, ModelDescription, SimpleTypeKind, Variability, VariableKind};

use super::{Scenario, ScenarioError};
use crate::input::{InputTable, InputVariable, Interpolation, SignalType};
use crate::variables::{Selection, VariableTable};

/// The base type a value travels as (FMI 2.0 enumerations travel as fmi2Integer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ValueKind {
    Real,
    Integer,
    Boolean,
}

/// One variable of one unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Port {
    /// Position of the unit in [`Resolved::units`].
    pub unit: usize,
    /// Index into the unit's `model_variables`.
    pub variable: usize,
    pub value_reference: u32,
    pub kind: ValueKind,
    /// `unit.variable`, as in the CSV header.
    pub label: String,
}

/// An output wired to an input.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub from: Port,
    pub to: Port,
}

#[derive(Debug, Clone, PartialEq)]
pub enum SettingValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// A value set before initialisation (a parameter, or an input's start value).
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    pub value_reference: u32,
    /// `unit.variable`, for messages.
    pub label: String,
    pub value: SettingValue,
}

/// One unit, resolved.
#[derive(Debug, Clone)]
pub struct UnitPlan {
    pub name: String,
    pub instance: String,
    pub fmu: PathBuf,
    pub logging: bool,
    /// Categories for fmi2SetDebugLogging (checked against `<LogCategories>`); empty = all.
    pub log_categories: Vec<String>,
    pub settings: Vec<Setting>,
    /// The file driving some of the unit's inputs (`input = "…"`), read and checked.
    pub input: Option<InputTable>,
}

/// A recorded String variable: read with fmi2GetString at every row, written quoted (RFC 4180).
#[derive(Debug, Clone, PartialEq)]
pub struct TextPort {
    /// The position among all recorded columns (after `time`).
    pub column: usize,
    pub unit: usize,
    pub value_reference: u32,
    /// `unit.variable`, as in the CSV header.
    pub label: String,
}

/// A validated scenario: times, units, connections and recorded variables, all by value reference.
#[derive(Debug, Clone)]
pub struct Resolved {
    pub start_time: f64,
    pub stop_time: f64,
    pub step: f64,
    pub tolerance: Option<f64>,
    pub exchange: super::Exchange,
    pub units: Vec<UnitPlan>,
    pub connections: Vec<Connection>,
    /// The recorded numeric variables (Real, Integer, Enumeration, Boolean), in column order.
    pub record: Vec<Port>,
    /// The recorded String variables, each with its place among the columns.
    pub record_text: Vec<TextPort>,
    /// Things worth telling the user that do not stop the run (unconnected inputs).
    pub warnings: Vec<String>,
}

/// Command-line overrides of the scenario's times.
#[derive(Debug, Clone, Copy, Default)]
pub struct Overrides {
    pub stop_time: Option<f64>,
    pub step: Option<f64>,
    pub exchange: Option<super::Exchange>,
}

fn kind_of(variable: &VariableKind) -> Option<ValueKind> {
    match variable {
        VariableKind::Real(_) => Some(ValueKind::Real),
        VariableKind::Integer(_) | VariableKind::Enumeration(_) => Some(ValueKind::Integer),
        VariableKind::Boolean { .. } => Some(ValueKind::Boolean),
        VariableKind::String { .. } => None,
    }
}

fn type_name(variable: &VariableKind) -> &'static str {
    match variable {
        VariableKind::Real(_) => "Real",
        VariableKind::Integer(_) => "Integer",
        VariableKind::Enumeration(_) => "Enumeration",
        VariableKind::Boolean { .. } => "Boolean",
        VariableKind::String { .. } => "String",
    }
}

/// "a float", "an integer", "an array".
fn with_article(word: &str) -> String {
    let article = if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    };
    format!("{article} {word}")
}

fn causality_name(causality: Causality) -> &'static str {
    match causality {
        Causality::Parameter => "a parameter",
        Causality::CalculatedParameter => "a calculated parameter",
        Causality::Input => "an input",
        Causality::Output => "an output",
        Causality::Local => "a local variable",
        Causality::Independent => "the independent variable",
    }
}

/// Resolves `scenario` against the model descriptions of its units (in the order of
/// `scenario.file.units`).
pub fn resolve(
    scenario: &Scenario,
    models: &[&ModelDescription],
    overrides: Overrides,
) -> Result<Resolved, ScenarioError> {
    let file = &scenario.file;
    assert_eq!(
        models.len(),
        file.units.len(),
        "one model description per unit"
    );
    let unit_names: Vec<&str> = file.units.keys().map(String::as_str).collect();
    let unit_index: HashMap<&str, usize> = unit_names
        .iter()
        .enumerate()
        .map(|(i, n)| (*n, i))
        .collect();
    let tables: Vec<VariableTable> = models.iter().map(|m| VariableTable::new(m)).collect();

    // ---- times ----
    let start_time = file.start_time.unwrap_or(0.0);
    let stop_time = overrides.stop_time.or(file.stop_time).ok_or_else(|| {
        scenario.error(
            "stop_time",
            "missing: set it in the scenario or pass --stop-time",
        )
    })?;
    let step = overrides
        .step
        .or(file.step)
        .ok_or_else(|| scenario.error("step", "missing: set it in the scenario or pass --step"))?;
    if !start_time.is_finite() {
        return Err(scenario.error("start_time", "must be a finite number"));
    }
    if !(stop_time.is_finite() && stop_time > start_time) {
        return Err(scenario.error(
            "stop_time",
            format!("must be a finite number above start_time = {start_time}"),
        ));
    }
    if !(step.is_finite() && step > 0.0) {
        return Err(scenario.error("step", "must be a positive number"));
    }
    if let Some(tolerance) = file.tolerance {
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(scenario.error("tolerance", "must be a positive number"));
        }
    }
    let steps = (stop_time - start_time) / step;
    let whole = (steps - steps.round()).abs() <= 1e-9 * steps.max(1.0);
    if !whole {
        if let Some(i) = models.iter().position(|m| {
            !m.co_simulation
                .as_ref()
                .is_some_and(|cs| cs.can_handle_variable_communication_step_size)
        }) {
            return Err(scenario.error(
                "step",
                format!(
                    "(stop_time − start_time) / step = {steps} is not a whole number, so the last step would be \
                     shorter, but unit `{}` cannot handle a variable communication step size",
                    unit_names[i]
                ),
            ));
        }
    }

    // ---- units and their settings ----
    let mut units = Vec::with_capacity(models.len());
    let mut seen_fmus: HashMap<PathBuf, &str> = HashMap::new();
    for (u, (name, unit)) in file.units.iter().enumerate() {
        let table = &tables[u];
        let fmu = scenario.fmu_path(unit);
        let once = models[u]
            .co_simulation
            .as_ref()
            .is_some_and(|cs| cs.can_be_instantiated_only_once_per_process);
        let canonical = fmu.canonicalize().unwrap_or_else(|_| fmu.clone());
        if let Some(other) = seen_fmus.insert(canonical, name) {
            if once {
                return Err(scenario.error(
                    format!("units.{name}.fmu"),
                    format!("the FMU can be instantiated only once per process, and unit `{other}` uses it already"),
                ));
            }
        }
        for (c, category) in unit.log_categories.iter().enumerate() {
            let known = &models[u].log_categories;
            if !known.iter().any(|k| &k.name == category) {
                let names: Vec<&str> = known.iter().map(|k| k.name.as_str()).collect();
                return Err(scenario.error(
                    format!("units.{name}.log_categories[{c}]"),
                    format!(
                        "`{category}` is not a log category of the FMU (it declares: {})",
                        names.join(", ")
                    ),
                ));
            }
        }
        let mut settings = Vec::new();
        for (section, entries, wanted) in [
            ("parameters", &unit.parameters, Causality::Parameter),
            ("start", &unit.start, Causality::Input),
        ] {
            for (variable_name, value) in entries {
                let key = format!("units.{name}.{section}.{variable_name}");
                let selection = select(scenario, table, name, variable_name, &key)?;
                for (index, element) in pair_values(scenario, table, &selection, value, &key)? {
                    let variable = table.variable(index);
                    check_settable(scenario, variable, wanted, name, &key)?;
                    let value = convert(scenario, table, variable, element, &key)?;
                    settings.push(Setting {
                        value_reference: variable.value_reference,
                        label: format!("{name}.{}", variable.name),
                        value,
                    });
                }
            }
        }
        let input = match &unit.input {
            Some(file) => Some(
                InputTable::read(&scenario.relative_path(file), |column| {
                    input_variable(table, column)
                })
                .map_err(|e| scenario.error(format!("units.{name}.input"), e.to_string()))?,
            ),
            None => None,
        };
        units.push(UnitPlan {
            name: name.clone(),
            instance: unit.instance.clone().unwrap_or_else(|| name.clone()),
            fmu,
            logging: unit.logging || !unit.log_categories.is_empty(),
            log_categories: unit.log_categories.clone(),
            settings,
            input,
        });
    }

    let port = |u: usize, index: usize| {
        let variable = tables[u].variable(index);
        Port {
            unit: u,
            variable: index,
            value_reference: variable.value_reference,
            kind: kind_of(&variable.kind).unwrap_or(ValueKind::Real),
            label: format!("{}.{}", unit_names[u], variable.name),
        }
    };
    let reference = |text: &str, key: &str| -> Result<(usize, Selection), ScenarioError> {
        let (unit, variable) = text.trim().split_once('.').ok_or_else(|| {
            scenario.error(
                key,
                format!("`{}` is not of the form unit.variable", text.trim()),
            )
        })?;
        let &u = unit_index.get(unit).ok_or_else(|| {
            scenario.error(
                key,
                format!("unknown unit `{unit}` (units: {})", unit_names.join(", ")),
            )
        })?;
        Ok((u, select(scenario, &tables[u], unit, variable, key)?))
    };

    // ---- connections ----
    let mut connections = Vec::new();
    let mut fed_by: HashMap<(usize, usize), String> = HashMap::new();
    for (c, text) in file.connections.iter().enumerate() {
        let key = format!("connections[{c}] (`{text}`)");
        let (from_text, to_text) = text
            .split_once("->")
            .ok_or_else(|| scenario.error(&key, "expected `unit.variable -> unit.variable`"))?;
        let (from_unit, from) = reference(from_text, &key)?;
        let (to_unit, to) = reference(to_text, &key)?;
        let pairs: Vec<(usize, usize)> = match (&from, &to) {
            (Selection::Scalar(a), Selection::Scalar(b)) => vec![(*a, *b)],
            (Selection::Family { members: a, .. }, Selection::Family { members: b, .. }) => {
                let indices_a: Vec<&Vec<u32>> = a.iter().map(|(i, _)| i).collect();
                let indices_b: Vec<&Vec<u32>> = b.iter().map(|(i, _)| i).collect();
                if indices_a != indices_b {
                    return Err(scenario.error(
                        &key,
                        format!(
                            "the families differ in size or indices: `{}` has {} elements, `{}` has {}",
                            from_text.trim(),
                            a.len(),
                            to_text.trim(),
                            b.len()
                        ),
                    ));
                }
                a.iter().zip(b).map(|((_, x), (_, y))| (*x, *y)).collect()
            }
            _ => {
                return Err(scenario.error(
                    &key,
                    "one side is a family (name[i]) and the other a single variable; connect elements one by one",
                ))
            }
        };
        for (a, b) in pairs {
            let (source, target) = (tables[from_unit].variable(a), tables[to_unit].variable(b));
            let (source_label, target_label) = (
                format!("{}.{}", unit_names[from_unit], source.name),
                format!("{}.{}", unit_names[to_unit], target.name),
            );
            if source.causality != Causality::Output {
                return Err(scenario.error(
                    &key,
                    format!(
                        "`{source_label}` is {}; a connection's source must be an output",
                        causality_name(source.causality)
                    ),
                ));
            }
            if target.causality != Causality::Input {
                return Err(scenario.error(
                    &key,
                    format!(
                        "`{target_label}` is {}; a connection's target must be an input",
                        causality_name(target.causality)
                    ),
                ));
            }
            let (source_kind, target_kind) = (kind_of(&source.kind), kind_of(&target.kind));
            if source_kind.is_none() || target_kind.is_none() {
                return Err(
                    scenario.error(&key, "String variables cannot be connected by this master")
                );
            }
            if source_kind != target_kind {
                return Err(scenario.error(
                    &key,
                    format!(
                        "type mismatch: `{source_label}` is {}, `{target_label}` is {}",
                        type_name(&source.kind),
                        type_name(&target.kind)
                    ),
                ));
            }
            if from_unit == to_unit && a == b {
                return Err(scenario.error(&key, "a variable cannot feed itself"));
            }
            if let Some(previous) = fed_by.insert((to_unit, b), key.clone()) {
                return Err(scenario.error(
                    &key,
                    format!("input `{target_label}` is already connected by {previous}"),
                ));
            }
            connections.push(Connection {
                from: port(from_unit, a),
                to: port(to_unit, b),
            });
        }
    }

    // ---- inputs driven from files ----
    let mut from_file: HashSet<(usize, usize)> = HashSet::new();
    for (u, plan) in units.iter().enumerate() {
        for signal in plan.input.iter().flat_map(|t| &t.signals) {
            let index = tables[u]
                .index_of(&signal.name)
                .expect("checked by input_variable");
            if let Some(connection) = fed_by.get(&(u, index)) {
                return Err(scenario.error(
                    format!("units.{}.input", plan.name),
                    format!(
                        "`{}` is driven by the input file {} and also connected by {connection}; an input has one source",
                        signal.name,
                        plan.input.as_ref().map_or(String::new(), |t| t.path.display().to_string())
                    ),
                ));
            }
            from_file.insert((u, index));
        }
    }

    // ---- recorded variables ----
    let mut record = Vec::new();
    let mut record_text = Vec::new();
    let mut recorded: HashMap<(usize, usize), usize> = HashMap::new();
    let mut wanted: Vec<(String, usize, Vec<usize>)> = Vec::new();
    for (r, text) in file.record.iter().enumerate() {
        let key = format!("record[{r}] (`{text}`)");
        let (u, selection) = reference(text, &key)?;
        wanted.push((key, u, selection.indices()));
    }
    let mut warnings = Vec::new();
    if file.record.is_empty() {
        // As fmpy does: every output (here of every unit), in variable order.
        for (u, table) in tables.iter().enumerate() {
            let outputs: Vec<usize> = table
                .model
                .model_variables
                .iter()
                .enumerate()
                .filter(|(_, v)| v.causality == Causality::Output)
                .map(|(i, _)| i)
                .collect();
            wanted.push((
                format!("unit `{}` (all outputs)", unit_names[u]),
                u,
                outputs,
            ));
        }
        let count: usize = wanted.iter().map(|(_, _, indices)| indices.len()).sum();
        warnings.push(format!(
            "{}: no `record`: recording every output of every unit ({count} column{})",
            scenario.path.display(),
            if count == 1 { "" } else { "s" }
        ));
    }
    for (r, (key, u, indices)) in wanted.into_iter().enumerate() {
        for index in indices {
            let variable = tables[u].variable(index);
            if let Some(first) = recorded.insert((u, index), r) {
                return Err(scenario.error(
                    &key,
                    format!(
                        "`{}.{}` is already recorded by record[{first}]",
                        unit_names[u], variable.name
                    ),
                ));
            }
            if kind_of(&variable.kind).is_none() {
                record_text.push(TextPort {
                    column: record.len() + record_text.len(),
                    unit: u,
                    value_reference: variable.value_reference,
                    label: format!("{}.{}", unit_names[u], variable.name),
                });
            } else {
                record.push(port(u, index));
            }
        }
    }

    // ---- warnings ----
    for (u, table) in tables.iter().enumerate() {
        let open: Vec<&str> = table
            .model
            .model_variables
            .iter()
            .enumerate()
            .filter(|(i, v)| {
                v.causality == Causality::Input
                    && !fed_by.contains_key(&(u, *i))
                    && !from_file.contains(&(u, *i))
            })
            .map(|(_, v)| v.name.as_str())
            .collect();
        if !open.is_empty() {
            warnings.push(format!(
                "{}: unit `{}`: input{} not connected, kept at {} start value: {}",
                scenario.path.display(),
                unit_names[u],
                if open.len() == 1 { "" } else { "s" },
                if open.len() == 1 { "its" } else { "their" },
                open.join(", ")
            ));
        }
    }

    Ok(Resolved {
        start_time,
        stop_time,
        step,
        tolerance: file.tolerance,
        exchange: overrides.exchange.or(file.exchange).unwrap_or_default(),
        units,
        connections,
        record,
        record_text,
        warnings,
    })
}

/// What an input file's column `name` drives in `table`'s FMU, or why it cannot drive anything.
fn input_variable(table: &VariableTable, name: &str) -> Result<InputVariable, String> {
    let index = table.index_of(name).ok_or_else(|| {
        let similar = table.similar(name);
        format!(
            "`{name}` is no variable of the FMU{}",
            if similar.is_empty() {
                String::new()
            } else {
                format!(" (similar: {})", similar.join(", "))
            }
        )
    })?;
    let variable = table.variable(index);
    if variable.causality != Causality::Input {
        return Err(format!(
            "`{name}` is {}, not an input; an input file drives inputs only",
            causality_name(variable.causality)
        ));
    }
    let signal_type = match &variable.kind {
        VariableKind::Real(_) => SignalType::Real,
        VariableKind::Integer(_) | VariableKind::Enumeration(_) => SignalType::Integer,
        VariableKind::Boolean { .. } => SignalType::Boolean,
        VariableKind::String { .. } => SignalType::String,
    };
    let interpolation =
        if signal_type == SignalType::Real && variable.variability == Variability::Continuous {
            Interpolation::Linear
        } else {
            Interpolation::Hold
        };
    Ok(InputVariable {
        value_reference: variable.value_reference,
        signal_type,
        interpolation,
    })
}

fn select(
    scenario: &Scenario,
    table: &VariableTable,
    unit: &str,
    name: &str,
    key: &str,
) -> Result<Selection, ScenarioError> {
    table.select(name).ok_or_else(|| {
        let similar = table.similar(name);
        let hint = if similar.is_empty() {
            String::new()
        } else {
            format!(" (similar: {})", similar.join(", "))
        };
        scenario.error(key, format!("unit `{unit}` has no variable `{name}`{hint}"))
    })
}

/// Pairs a TOML value with the variables it sets: a scalar with one variable; an array (nested for a
/// 2-D family) with a family's elements in index order.
fn pair_values<'v>(
    scenario: &Scenario,
    table: &VariableTable,
    selection: &Selection,
    value: &'v toml::Value,
    key: &str,
) -> Result<Vec<(usize, &'v toml::Value)>, ScenarioError> {
    match selection {
        Selection::Scalar(index) => {
            if value.is_array() {
                return Err(scenario.error(
                    key,
                    format!(
                        "`{}` is a single variable; give one value, not an array",
                        table.variable(*index).name
                    ),
                ));
            }
            Ok(vec![(*index, value)])
        }
        Selection::Family { base, members } => {
            let dimensions = members[0].0.len();
            if members
                .iter()
                .any(|(indices, _)| indices.len() != dimensions)
            {
                return Err(scenario.error(
                    key,
                    format!("`{base}` mixes elements of different dimensions; set them one by one"),
                ));
            }
            // Extents per dimension: the distinct indices at each position.
            let extents: Vec<usize> = (0..dimensions)
                .map(|d| {
                    let mut at: Vec<u32> = members.iter().map(|(indices, _)| indices[d]).collect();
                    at.sort();
                    at.dedup();
                    at.len()
                })
                .collect();
            let shape = extents
                .iter()
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
                .join("×");
            let expected = || {
                format!(
                    "`{base}` is a family of {} elements ({}[…], shape {shape}); give {}",
                    members.len(),
                    base,
                    if dimensions == 1 {
                        format!("an array of {} values", members.len())
                    } else {
                        format!("nested arrays of shape {shape}")
                    }
                )
            };
            if extents.iter().product::<usize>() != members.len() {
                return Err(scenario.error(
                    key,
                    format!("`{base}` is not a full grid of elements; set them one by one"),
                ));
            }
            let mut flat = Vec::with_capacity(members.len());
            flatten(value, &extents, &mut flat).map_err(|_| scenario.error(key, expected()))?;
            Ok(members.iter().map(|(_, index)| *index).zip(flat).collect())
        }
    }
}

/// Row-major flattening of nested arrays with exactly the given extents.
fn flatten<'v>(
    value: &'v toml::Value,
    extents: &[usize],
    out: &mut Vec<&'v toml::Value>,
) -> Result<(), ()> {
    match (extents.split_first(), value.as_array()) {
        (None, None) => {
            out.push(value);
            Ok(())
        }
        (Some((&extent, rest)), Some(items)) if items.len() == extent => {
            items.iter().try_for_each(|item| flatten(item, rest, out))
        }
        _ => Err(()),
    }
}

fn check_settable(
    scenario: &Scenario,
    variable: &model_description::ScalarVariable,
    wanted: Causality,
    unit: &str,
    key: &str,
) -> Result<(), ScenarioError> {
    let name = &variable.name;
    if variable.variability == Variability::Constant {
        return Err(scenario.error(key, format!("`{name}` is a constant; it cannot be set")));
    }
    match (wanted, variable.causality) {
        (Causality::Parameter, Causality::Parameter) | (Causality::Input, Causality::Input) => Ok(()),
        (Causality::Parameter, Causality::Input) => Err(scenario.error(
            key,
            format!("`{name}` is an input, not a parameter: give its start value under [units.{unit}.start]"),
        )),
        (Causality::Input, Causality::Parameter) => Err(scenario.error(
            key,
            format!("`{name}` is a parameter, not an input: set it under [units.{unit}.parameters]"),
        )),
        (_, causality @ (Causality::Output | Causality::CalculatedParameter)) => Err(scenario.error(
            key,
            format!("`{name}` is {} (computed by the FMU); it cannot be set", causality_name(causality)),
        )),
        (_, causality) => Err(scenario.error(key, format!("`{name}` is {}; it cannot be set", causality_name(causality)))),
    }
}

/// Converts a TOML value to the variable's type, checking min/max (the variable's own, else its
/// declared type's).
fn convert(
    scenario: &Scenario,
    table: &VariableTable,
    variable: &model_description::ScalarVariable,
    value: &toml::Value,
    key: &str,
) -> Result<SettingValue, ScenarioError> {
    setting_value(table.model, variable, value).map_err(|message| scenario.error(key, message))
}

/// `value` as a setting of `variable` (one of `model`'s): converted to the variable's type and
/// checked against its min/max (the variable's own, else its declared type's), or why not. What
/// [`resolve`] does with each value a scenario sets, for a caller that changes a resolved
/// scenario's settings in place (a campaign worker, once per run).
pub fn setting_value(
    model: &ModelDescription,
    variable: &model_description::ScalarVariable,
    value: &toml::Value,
) -> Result<SettingValue, String> {
    let name = &variable.name;
    let wrong = |expected: &str| {
        format!(
            "wrong type for `{name}` ({}): expected {expected}, got {}",
            type_name(&variable.kind),
            with_article(value.type_str())
        )
    };
    let declared = |declared_type: &Option<String>| {
        declared_type
            .as_ref()
            .and_then(|t| model.type_definitions.iter().find(|d| &d.name == t))
            .map(|d| &d.kind)
    };
    match &variable.kind {
        VariableKind::Real(attributes) => {
            let number = match value {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) if i.unsigned_abs() <= (1u64 << 53) => *i as f64,
                _ => return Err(wrong("a number")),
            };
            let (type_min, type_max) = match declared(&attributes.declared_type) {
                Some(SimpleTypeKind::Real { min, max, .. }) => (*min, *max),
                _ => (None, None),
            };
            // NaN and ±inf are no values an FMU can compute with (a declared range without a bound
            // on that side would let ±inf through): refused, not passed on.
            if !number.is_finite() {
                return Err(format!(
                    "{number} for `{name}`: a Real value must be a finite number"
                ));
            }
            let (min, max) = (attributes.min.or(type_min), attributes.max.or(type_max));
            if min.is_some_and(|m| number < m) || max.is_some_and(|m| number > m) {
                return Err(format!(
                    "{number} is outside the range of `{name}`: [{}, {}]",
                    min.map_or("-inf".into(), |m| m.to_string()),
                    max.map_or("inf".into(), |m| m.to_string())
                ));
            }
            Ok(SettingValue::Real(number))
        }
        VariableKind::Integer(attributes) => {
            let toml::Value::Integer(i) = value else {
                return Err(wrong("an integer"));
            };
            let number =
                i32::try_from(*i).map_err(|_| format!("{i} does not fit a 32-bit fmi2Integer"))?;
            let (type_min, type_max) = match declared(&attributes.declared_type) {
                Some(SimpleTypeKind::Integer { min, max, .. }) => (*min, *max),
                _ => (None, None),
            };
            let (min, max) = (attributes.min.or(type_min), attributes.max.or(type_max));
            if min.is_some_and(|m| number < m) || max.is_some_and(|m| number > m) {
                return Err(format!(
                    "{number} is outside the range of `{name}`: [{}, {}]",
                    min.map_or("-inf".into(), |m| m.to_string()),
                    max.map_or("inf".into(), |m| m.to_string())
                ));
            }
            Ok(SettingValue::Integer(number))
        }
        VariableKind::Enumeration(attributes) => {
            let items = match declared(&Some(attributes.declared_type.clone())) {
                Some(SimpleTypeKind::Enumeration { items, .. }) => items.clone(),
                _ => Vec::new(),
            };
            let listing = || {
                items
                    .iter()
                    .map(|i| format!("{} = {}", i.value, i.name))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let number = match value {
                toml::Value::Integer(i) => {
                    let number = i32::try_from(*i)
                        .map_err(|_| format!("{i} does not fit a 32-bit fmi2Integer"))?;
                    if !items.is_empty() && !items.iter().any(|item| item.value == number) {
                        return Err(format!(
                            "{number} is not an item of `{name}` ({}: {})",
                            attributes.declared_type,
                            listing()
                        ));
                    }
                    number
                }
                toml::Value::String(text) => items
                    .iter()
                    .find(|item| &item.name == text)
                    .map(|item| item.value)
                    .ok_or_else(|| {
                        format!(
                            "`{text}` is not an item of `{name}` ({}: {})",
                            attributes.declared_type,
                            listing()
                        )
                    })?,
                _ => return Err(wrong("an integer or an item name")),
            };
            Ok(SettingValue::Integer(number))
        }
        VariableKind::Boolean { .. } => match value {
            toml::Value::Boolean(b) => Ok(SettingValue::Boolean(*b)),
            _ => Err(wrong("true or false")),
        },
        VariableKind::String { .. } => match value {
            toml::Value::String(s) => Ok(SettingValue::String(s.clone())),
            _ => Err(wrong("a string")),
        },
    }
}
