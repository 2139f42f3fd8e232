//! Parameter overrides given from Python (`{"plant.current_speed": 0.2, "controller.omega1": [...]}`):
//! converted to the TOML values a scenario file would hold and written into the scenario's
//! `[units.NAME.parameters]` tables, so the scenario's own validation (variable exists, is a
//! parameter, type, range, family shape) applies to them unchanged.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};

use cosim::scenario::{Scenario, ScenarioError};
use cosim::simulation::SimulationError;

/// One override: `unit.variable` (a family base name or one element `name[i]`) and its value.
pub struct Override {
    pub key: String,
    pub value: toml::Value,
}

/// Reads a dict of overrides; keys must be strings, values numbers, booleans, strings or (nested)
/// sequences of them (numpy arrays included).
pub fn from_dict(dict: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<Override>> {
    let Some(dict) = dict else {
        return Ok(Vec::new());
    };
    let mut overrides = Vec::with_capacity(dict.len());
    for (key, value) in dict.iter() {
        let key: String = key.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "overrides: keys are `unit.variable` strings, got {}",
                type_name(&key)
            ))
        })?;
        let value = to_toml(&value)
            .map_err(|what| PyTypeError::new_err(format!("overrides[{key:?}]: {what}")))?;
        overrides.push(Override { key, value });
    }
    Ok(overrides)
}

fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "an object".into())
}

/// A Python value as the TOML value a scenario file would give.
fn to_toml(value: &Bound<'_, PyAny>) -> Result<toml::Value, String> {
    // bool before int: Python's bool is an int.
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(
            value.is_truthy().map_err(|e| e.to_string())?,
        ));
    }
    if value.is_instance_of::<PyInt>() {
        return value
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| "an integer outside the 64-bit range".into());
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(
            value.extract::<f64>().map_err(|e| e.to_string())?,
        ));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(
            value.extract::<String>().map_err(|e| e.to_string())?,
        ));
    }
    // numpy arrays and scalars: their Python equivalents (lists, int, float, bool).
    if value.hasattr("tolist").unwrap_or(false) {
        let plain = value.call_method0("tolist").map_err(|e| e.to_string())?;
        if !plain.hasattr("tolist").unwrap_or(true) {
            return to_toml(&plain);
        }
    }
    if let Ok(items) = value.try_iter() {
        let mut array = Vec::new();
        for item in items {
            let item = item.map_err(|e| e.to_string())?;
            array.push(to_toml(&item)?);
        }
        return Ok(toml::Value::Array(array));
    }
    Err(format!(
        "expected a number, a bool, a string or a sequence of them, got {}",
        type_name(value)
    ))
}

/// Writes the overrides into the scenario's parameter tables. A family override replaces the
/// scenario's own element entries of that family; an element override (`name[i]`) sorts after the
/// family's entry, so it is applied after it and wins.
pub fn apply(scenario: &mut Scenario, overrides: Vec<Override>) -> Result<(), ScenarioError> {
    for Override { key, value } in overrides {
        let error = |message: String| ScenarioError {
            file: scenario.path.clone(),
            key: format!("overrides[{key:?}]"),
            message,
        };
        let Some((unit, variable)) = key.split_once('.') else {
            return Err(error("not of the form unit.variable".into()));
        };
        let names: Vec<&str> = scenario.file.units.keys().map(String::as_str).collect();
        let listing = names.join(", ");
        let Some(table) = scenario.file.units.get_mut(unit) else {
            return Err(error(format!("unknown unit `{unit}` (units: {listing})")));
        };
        if variable.is_empty() {
            return Err(error("no variable name after the unit".into()));
        }
        let parameters = &mut table.parameters;
        if !variable.contains('[') {
            let element_prefix = format!("{variable}[");
            parameters.retain(|name, _| !name.starts_with(&element_prefix));
        }
        parameters.insert(variable.to_owned(), value);
    }
    Ok(())
}

/// An error of the scenario's validation about a value an override set is reported under the
/// override's name (`overrides["plant.x"]`), not under the scenario key it was written to.
pub fn name_override(error: SimulationError, keys: &[String]) -> SimulationError {
    let SimulationError::Scenario(mut error) = error else {
        return error;
    };
    if let Some(rest) = error.key.strip_prefix("units.") {
        if let Some((unit, variable)) = rest.split_once(".parameters.") {
            let key = format!("{unit}.{variable}");
            if keys.contains(&key) {
                error.key = format!("overrides[{key:?}]");
            }
        }
    }
    SimulationError::Scenario(error)
}
