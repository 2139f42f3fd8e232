//! The modelDescription of AuvController matches design.md §4, and every parameter reaches the field of the
//! controller configuration its name says.

use auv::control::ControllerConfig;
use fmi2::{Environment, Model};
use fmu_controller::{model_description, AuvController};
use model_description::{Causality, SimpleTypeKind, Variability, VariableKind};

fn names(md: &model_description::ModelDescription, causality: Causality) -> Vec<String> {
    md.model_variables
        .iter()
        .filter(|v| v.causality == causality)
        .map(|v| v.name.clone())
        .collect()
}

fn indexed(list: &[(&str, usize)]) -> Vec<String> {
    list.iter()
        .flat_map(|(n, k)| (1..=*k).map(move |i| format!("{n}[{i}]")))
        .collect()
}

#[test]
fn interface_is_design_section_4() {
    let md = model_description();
    assert_eq!(md.model_name, "AuvController");
    assert_eq!(
        md.co_simulation.as_ref().unwrap().model_identifier,
        "AuvController"
    );
    assert_eq!(
        names(&md, Causality::Input),
        indexed(&[("eta", 6), ("nu", 6)])
    );
    assert_eq!(
        names(&md, Causality::Output),
        indexed(&[
            ("thruster_cmd", 8),
            ("eta_d", 6),
            ("tau_cmd", 6),
            ("sigma", 6),
            ("alpha", 6),
            ("beta", 6)
        ])
    );
    let params = names(&md, Causality::Parameter);
    let mut expected = vec!["controller".to_string(), "trajectory".to_string()];
    expected.extend(indexed(&[
        ("K1", 6),
        ("K2", 6),
        ("K3", 6),
        ("alpha0", 6),
        ("beta0", 6),
        ("epsilon", 6),
        ("lambda", 6),
        ("gamma1", 6),
        ("omega1", 6),
        ("mu", 6),
        ("alpha_min", 6),
    ]));
    expected.extend(["U_d", "w_d", "r_d"].map(String::from));
    expected.extend(indexed(&[("eta_d0", 6)]));
    expected.push("spiral_mapping".to_string());
    expected.extend(["mass", "weight", "buoyancy"].map(String::from));
    expected.extend(indexed(&[("r_g", 3), ("r_b", 3), ("inertia", 3)]));
    expected.extend(indexed(&[
        ("added_mass", 6),
        ("linear_damping", 6),
        ("quadratic_damping", 6),
    ]));
    for m in ["thruster_position", "thruster_direction"] {
        expected.extend((1..=8).flat_map(|i| (1..=3).map(move |j| format!("{m}[{i},{j}]"))));
    }
    expected.extend(
        [
            "thrust_max",
            "thrust_min",
            "current_speed",
            "current_direction",
        ]
        .map(String::from),
    );
    assert_eq!(params, expected);
    // The nominal model's names are exactly the plant's (so a scenario can copy them).
    let plant = fmu_plant_parameter_names();
    for name in params.iter().skip(2 + 66 + 3 + 6 + 1) {
        assert!(plant.contains(name), "{name} is not a plant parameter name");
    }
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
        std::env::temp_dir().join("AuvController_modelDescription.xml"),
        md.to_xml(),
    )
    .unwrap();
}

/// The plant's parameter names, from design.md §4 (typed in independently of either crate).
fn fmu_plant_parameter_names() -> Vec<String> {
    let mut n: Vec<String> = [
        "mass",
        "weight",
        "buoyancy",
        "thrust_max",
        "thrust_min",
        "current_speed",
        "current_direction",
    ]
    .map(String::from)
    .to_vec();
    n.extend(indexed(&[
        ("r_g", 3),
        ("r_b", 3),
        ("inertia", 3),
        ("added_mass", 6),
        ("linear_damping", 6),
        ("quadratic_damping", 6),
    ]));
    for m in ["thruster_position", "thruster_direction"] {
        n.extend((1..=8).flat_map(|i| (1..=3).map(move |j| format!("{m}[{i},{j}]"))));
    }
    n
}

/// ModelStructure: thruster_cmd, tau_cmd and sigma depend on all of eta and nu; eta_d, alpha and beta on no
/// input (time and state only). Enumerations are declared in TypeDefinitions with the design's items.
#[test]
fn model_structure_and_enumerations() {
    let md = model_description();
    let index_of = |name: &str| {
        md.model_variables
            .iter()
            .position(|v| v.name == name)
            .unwrap() as u32
            + 1
    };
    let inputs: Vec<u32> = (1..=6)
        .map(|i| index_of(&format!("eta[{i}]")))
        .chain((1..=6).map(|i| index_of(&format!("nu[{i}]"))))
        .collect();
    for u in &md.model_structure.outputs {
        let name = &md.model_variables[u.index as usize - 1].name;
        let deps = u
            .dependencies
            .clone()
            .unwrap_or_else(|| panic!("{name}: dependencies omitted"));
        let base = name.split('[').next().unwrap();
        match base {
            "thruster_cmd" | "tau_cmd" | "sigma" => assert_eq!(deps, inputs, "{name}"),
            "eta_d" | "alpha" | "beta" => assert!(deps.is_empty(), "{name}: {deps:?}"),
            other => panic!("unexpected output {other}"),
        }
    }
    assert_eq!(md.model_structure.outputs.len(), 38);
    let items = |type_name: &str| match &md
        .type_definitions
        .iter()
        .find(|t| t.name == type_name)
        .unwrap()
        .kind
    {
        SimpleTypeKind::Enumeration { items, .. } => items
            .iter()
            .map(|i| (i.name.clone(), i.value))
            .collect::<Vec<_>>(),
        _ => panic!("{type_name} is not an enumeration"),
    };
    assert_eq!(
        items("ControllerType"),
        vec![("BSTSMC".into(), 1), ("ABSTSMC".into(), 2)]
    );
    assert_eq!(
        items("TrajectoryType"),
        vec![("spiral".into(), 1), ("hold".into(), 2)]
    );
    assert_eq!(
        items("SpiralMappingType"),
        vec![("reflect_z".into(), 1), ("rotate_x".into(), 2)]
    );
    for (name, ty) in [
        ("controller", "ControllerType"),
        ("trajectory", "TrajectoryType"),
        ("spiral_mapping", "SpiralMappingType"),
    ] {
        let v = md.model_variables.iter().find(|v| v.name == name).unwrap();
        match &v.kind {
            VariableKind::Enumeration(e) => {
                assert_eq!(e.declared_type, ty);
                assert_eq!(e.start, Some(1));
            }
            _ => panic!("{name} is not an enumeration"),
        }
    }
}

/// Every Real parameter, set through the model with a distinct value, lands in the configuration field its
/// name says (a mapping parsed from the names, independent of the value-reference table), and its start value
/// is the library default.
#[test]
fn every_parameter_reaches_its_configuration_field() {
    let md = model_description();
    let defaults = AuvController::instantiate(&Environment {
        instance_name: "t".into(),
        resource_dir: None,
    })
    .unwrap();
    let mut m = AuvController::instantiate(&Environment {
        instance_name: "t".into(),
        resource_dir: None,
    })
    .unwrap();
    let reals: Vec<_> = md
        .model_variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter && matches!(v.kind, VariableKind::Real(_)))
        .collect();
    for (k, v) in reals.iter().enumerate() {
        let VariableKind::Real(r) = &v.kind else {
            unreachable!()
        };
        assert_eq!(
            r.start,
            Some(defaults.get_real(v.value_reference)),
            "{} start",
            v.name
        );
        assert_eq!(
            field(&defaults.config(), &v.name),
            r.start.unwrap(),
            "{} default",
            v.name
        );
        m.set_real(v.value_reference, 1000.0 + k as f64).unwrap();
    }
    let config = m.config();
    for (k, v) in reals.iter().enumerate() {
        assert_eq!(field(&config, &v.name), 1000.0 + k as f64, "{}", v.name);
        assert_eq!(
            m.get_real(v.value_reference),
            1000.0 + k as f64,
            "{}",
            v.name
        );
    }
}

/// The configuration field a parameter name denotes.
fn field(c: &ControllerConfig, name: &str) -> f64 {
    let (base, idx) = match name.split_once('[') {
        Some((b, rest)) => {
            let inner = rest.trim_end_matches(']');
            let parts: Vec<usize> = inner
                .split(',')
                .map(|x| x.parse::<usize>().unwrap() - 1)
                .collect();
            (b, parts)
        }
        None => (name, vec![]),
    };
    let i = idx.first().copied().unwrap_or(0);
    let a = &c.adaptation;
    let p = &c.nominal;
    let spiral = match c.trajectory {
        auv::reference::Trajectory::Spiral(s) => s,
        auv::reference::Trajectory::Hold(_) => panic!("spiral expected"),
    };
    match base {
        "K1" => c.gains.k1[i],
        "K2" => c.gains.k2[i],
        "K3" => c.gains.k3[i],
        "alpha0" => c.alpha0[i],
        // 0 = eq. (17) from alpha0, epsilon, lambda: the library's `None`.
        "beta0" => c.beta0.map_or(0.0, |b| b[i]),
        "epsilon" => a.epsilon[i],
        "lambda" => a.lambda[i],
        "gamma1" => a.gamma1[i],
        "omega1" => a.omega1[i],
        "mu" => a.mu[i],
        "alpha_min" => a.alpha_min[i],
        "U_d" => spiral.u_d,
        "w_d" => spiral.w_d,
        "r_d" => spiral.r_d,
        "eta_d0" => spiral.eta0[i],
        "mass" => p.mass,
        "weight" => p.weight,
        "buoyancy" => p.buoyancy,
        "r_g" => p.r_g[i],
        "r_b" => p.r_b[i],
        "inertia" => p.inertia[i],
        "added_mass" => p.added_mass[i],
        "linear_damping" => p.linear_damping[i],
        "quadratic_damping" => p.quadratic_damping[i],
        "thruster_position" => p.thrusters[i].position[idx[1]],
        "thruster_direction" => p.thrusters[i].direction[idx[1]],
        "thrust_max" => p.thrust_max,
        "thrust_min" => p.thrust_min,
        "current_speed" => c.current.speed,
        "current_direction" => c.current.direction,
        other => panic!("unknown parameter {other}"),
    }
}
