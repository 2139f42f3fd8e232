//! The modelDescription of AuvPlant matches design.md §4 and the `auv` defaults.

use fmu_plant::model_description;
use model_description::{Causality, Variability};

fn names(md: &model_description::ModelDescription, causality: Causality) -> Vec<String> {
    md.model_variables
        .iter()
        .filter(|v| v.causality == causality)
        .map(|v| v.name.clone())
        .collect()
}

#[test]
fn interface_is_design_section_4() {
    let md = model_description();
    assert_eq!(md.model_name, "AuvPlant");
    let inputs = names(&md, Causality::Input);
    assert_eq!(
        inputs,
        (1..=8)
            .map(|i| format!("thruster_cmd[{i}]"))
            .collect::<Vec<_>>()
    );
    let outputs = names(&md, Causality::Output);
    let mut expected = Vec::new();
    for (n, k) in [("eta", 6), ("nu", 6), ("thrust", 8), ("tau", 6)] {
        expected.extend((1..=k).map(|i| format!("{n}[{i}]")));
    }
    assert_eq!(outputs, expected);
    let params = names(&md, Causality::Parameter);
    for name in [
        "mass",
        "weight",
        "buoyancy",
        "r_g[3]",
        "r_b[1]",
        "inertia[2]",
        "added_mass[6]",
        "linear_damping[1]",
        "quadratic_damping[3]",
        "thruster_position[8,3]",
        "thruster_direction[1,1]",
        "thrust_max",
        "thrust_min",
        "fault_thruster",
        "fault_time",
        "fault_effectiveness",
        "current_speed",
        "current_direction",
        "disturbance_bias[1]",
        "disturbance_amplitude[6]",
        "disturbance_frequency[4]",
        "eta0[6]",
        "nu0[1]",
        "max_step",
    ] {
        assert!(params.iter().any(|p| p == name), "missing parameter {name}");
    }
    assert_eq!(
        params.len(),
        3 + 3 + 3 + 3 + 18 + 48 + 2 + 3 + 2 + 18 + 12 + 1
    );
    for v in &md.model_variables {
        assert!(
            v.description.as_deref().is_some_and(|d| !d.is_empty()),
            "{} lacks a description",
            v.name
        );
        if v.causality == Causality::Parameter {
            assert_eq!(v.variability, Variability::Fixed, "{}", v.name);
        }
    }
    std::fs::write(
        std::env::temp_dir().join("AuvPlant_modelDescription.xml"),
        md.to_xml(),
    )
    .unwrap();
}
