//! The declared interface of a unit that is not an FMU of this process (a HILP peer, a DCP slave, a
//! ROS 2 node): its signals as written in a scenario, and the FMI 2.0 model description the master
//! validates and schedules it by, so that unknown variables, causality and type mismatches, double
//! connections and algebraic loops are caught by the same code as for an FMU.

use model_description::{
    Causality, CoSimulation, ModelDescription, ModelStructure, RealAttributes, ScalarVariable,
    Unknown, Variability, VariableKind, VariableNamingConvention,
};

/// Expands a declared signal: `"name"`, `"name[3]"`, or `"name[a..b]"` (= `name[a]` … `name[b]`).
pub fn expand_signal(text: &str) -> Result<Vec<String>, String> {
    let text = text.trim();
    if text.is_empty() || text.contains(char::is_whitespace) {
        return Err(format!(
            "`{text}` is not a variable name (empty or with white space)"
        ));
    }
    if let Some((base, range)) = text
        .strip_suffix(']')
        .and_then(|inner| inner.rsplit_once('['))
        .and_then(|(base, list)| list.split_once("..").map(|r| (base, r)))
    {
        let parse = |s: &str| s.trim().parse::<u32>().ok();
        return match (base.is_empty(), parse(range.0), parse(range.1)) {
            (false, Some(a), Some(b)) if a >= 1 && a <= b && b - a < 100_000 => {
                Ok((a..=b).map(|i| format!("{base}[{i}]")).collect())
            }
            _ => Err(format!(
                "`{text}`: a range is written name[a..b] with 1 ≤ a ≤ b (e.g. eta[1..6])"
            )),
        };
    }
    Ok(vec![text.to_owned()])
}

/// Parameter names for one `[units.NAME.parameters]` entry: a number is one parameter, an array of
/// numbers a family `name[1]…`, nested arrays a 2-D family `name[i,j]` (row-major), as for FMUs.
pub fn parameter_names(name: &str, value: &toml::Value) -> Vec<String> {
    fn shape(value: &toml::Value, out: &mut Vec<usize>) {
        if let Some(items) = value.as_array() {
            out.push(items.len());
            if let Some(first) = items.first() {
                shape(first, out);
            }
        }
    }
    let mut extents = Vec::new();
    shape(value, &mut extents);
    if extents.is_empty() || extents.contains(&0) {
        return vec![name.to_owned()];
    }
    let total: usize = extents.iter().product();
    (0..total)
        .map(|flat| {
            let mut rest = flat;
            let mut indices = vec![0; extents.len()];
            for d in (0..extents.len()).rev() {
                indices[d] = rest % extents[d] + 1;
                rest /= extents[d];
            }
            let list: Vec<String> = indices.iter().map(|i| i.to_string()).collect();
            format!("{name}[{}]", list.join(","))
        })
        .collect()
}

/// Builds the model description of a declared interface of Real signals: parameters (value references
/// 0..P), inputs (P..P+I), outputs (P+I..); with `feedthrough` every output depends on every input in
/// its ModelStructure, otherwise on none.
pub fn interface_model(
    unit: &str,
    parameters: &[String],
    inputs: &[String],
    outputs: &[String],
    feedthrough: bool,
) -> ModelDescription {
    let variable = |name: &String, vr: usize, causality: Causality| ScalarVariable {
        name: name.clone(),
        value_reference: vr as u32,
        description: None,
        causality,
        variability: if causality == Causality::Parameter {
            Variability::Fixed
        } else {
            Variability::Continuous
        },
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableKind::Real(RealAttributes {
            start: (causality != Causality::Output).then_some(0.0),
            ..RealAttributes::default()
        }),
    };
    let mut model_variables = Vec::new();
    for (list, causality) in [
        (parameters, Causality::Parameter),
        (inputs, Causality::Input),
        (outputs, Causality::Output),
    ] {
        for name in list {
            let vr = model_variables.len();
            model_variables.push(variable(name, vr, causality));
        }
    }
    let first_input = parameters.len() + 1; // 1-based
    let input_indices: Vec<u32> = (first_input..first_input + inputs.len())
        .map(|i| i as u32)
        .collect();
    let first_output = first_input + inputs.len();
    let outputs_structure: Vec<Unknown> = (first_output..first_output + outputs.len())
        .map(|index| Unknown {
            index: index as u32,
            dependencies: Some(if feedthrough {
                input_indices.clone()
            } else {
                Vec::new()
            }),
            dependencies_kind: None,
        })
        .collect();
    unit_model_description(
        unit,
        format!("remote unit {unit}"),
        String::new(),
        "declared interface of a remote unit".into(),
        model_variables,
        outputs_structure,
    )
}

/// The model description the master schedules a remote (HILP, DCP, ROS 2) unit by: co-simulation, its
/// variables, and its outputs (as outputs and initial unknowns) with their dependencies on inputs.
pub fn unit_model_description(
    unit: &str,
    model_name: String,
    guid: String,
    description: String,
    model_variables: Vec<ScalarVariable>,
    outputs: Vec<Unknown>,
) -> ModelDescription {
    ModelDescription {
        fmi_version: "2.0".into(),
        model_name,
        guid,
        description: Some(description),
        author: None,
        version: None,
        copyright: None,
        license: None,
        generation_tool: None,
        generation_date_and_time: None,
        variable_naming_convention: VariableNamingConvention::Structured,
        number_of_event_indicators: None,
        model_exchange: None,
        co_simulation: Some(CoSimulation {
            model_identifier: unit.to_owned(),
            can_handle_variable_communication_step_size: true,
            ..CoSimulation::default()
        }),
        unit_definitions: Vec::new(),
        type_definitions: Vec::new(),
        log_categories: Vec::new(),
        default_experiment: None,
        model_variables,
        model_structure: ModelStructure {
            initial_unknowns: outputs.clone(),
            outputs,
            derivatives: Vec::new(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_expand() {
        assert_eq!(expand_signal("depth").unwrap(), ["depth"]);
        assert_eq!(expand_signal("eta[3]").unwrap(), ["eta[3]"]);
        assert_eq!(
            expand_signal("eta[2..4]").unwrap(),
            ["eta[2]", "eta[3]", "eta[4]"]
        );
        assert!(expand_signal("eta[0..3]").is_err());
        assert!(expand_signal("eta[4..3]").is_err());
        assert!(expand_signal("[1..3]").is_err());
        assert!(expand_signal("a b").is_err());
        assert!(expand_signal("").is_err());
    }

    #[test]
    fn parameter_families_expand_row_major() {
        let value: toml::Value = toml::from_str("v = [[1, 2, 3], [4, 5, 6]]").unwrap();
        assert_eq!(
            parameter_names("p", &value["v"]),
            ["p[1,1]", "p[1,2]", "p[1,3]", "p[2,1]", "p[2,2]", "p[2,3]"]
        );
        let value: toml::Value = toml::from_str("v = 2.5").unwrap();
        assert_eq!(parameter_names("k", &value["v"]), ["k"]);
    }

    #[test]
    fn the_interface_model_is_valid_fmi() {
        let names = |list: &[&str]| list.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        for feedthrough in [false, true] {
            let model = interface_model(
                "c",
                &names(&["k"]),
                &names(&["u[1]", "u[2]"]),
                &names(&["y"]),
                feedthrough,
            );
            if let Err(violations) = model.validate() {
                panic!("{violations:?}");
            }
            let dependencies = model.model_structure.outputs[0].dependencies.clone();
            assert_eq!(
                dependencies,
                Some(if feedthrough { vec![2, 3] } else { vec![] })
            );
        }
    }
}
