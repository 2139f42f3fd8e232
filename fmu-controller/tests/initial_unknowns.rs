//! ModelStructure/InitialUnknowns of AuvController against what the controller computes at initialization
//! (measured through its C ABI by perturbing each input and parameter,
//! `fmi2::testing::check_initial_unknowns`). The command outputs depend on the inputs eta and nu (the
//! controller has direct feedthrough, at initialization too), the reference eta_d on the trajectory
//! parameters only, so that with the plant's outputs depending on parameters only no master sees an
//! initialization loop.

use fmu_controller::model_description;
use fmu_controller::variables::{ETA, ETA_D0, NU, R_B, R_G, THRUST_MAX, THRUST_MIN};
use model_description::Causality;

#[test]
fn initial_unknowns_declare_what_the_controller_computes() {
    let md = model_description();
    let measured =
        fmi2::testing::check_initial_unknowns(fmi2::api!(fmu_controller), &md, &operating_point());
    let name = |index: u32| md.model_variables[index as usize - 1].name.clone();
    let inputs_of = |index: u32| -> Vec<String> {
        measured[&index]
            .iter()
            .filter(|k| md.model_variables[**k as usize - 1].causality == Causality::Input)
            .map(|k| name(*k))
            .collect()
    };
    for u in &md.model_structure.initial_unknowns {
        let unknown = name(u.index);
        if unknown.starts_with("eta_d[") {
            assert!(
                inputs_of(u.index).is_empty(),
                "{unknown} must not depend on an input"
            );
        }
        if unknown.starts_with("thruster_cmd[") || unknown.starts_with("tau_cmd[") {
            assert!(
                !inputs_of(u.index).is_empty(),
                "{unknown} has direct feedthrough"
            );
        }
    }
}

/// Near the spiral's start, off it in every DOF, moving and turning (the default inputs are zero, where
/// rotations times zero velocities hide dependencies); centres of gravity and buoyancy off every axis (the
/// default's lie on the z axis, which decouples some DOFs); thrust limits wide enough that no command
/// saturates (a saturated command changes with nothing).
fn operating_point() -> Vec<(u32, f64)> {
    let md = model_description();
    let start = |vr: u32| {
        md.model_variables
            .iter()
            .find(|v| v.value_reference == vr)
            .and_then(|v| match &v.kind {
                model_description::VariableKind::Real(r) => r.start,
                _ => None,
            })
            .unwrap()
    };
    let offset = [0.02, -0.015, 0.01, 0.02, -0.025, 0.03];
    let nu = [0.15, 0.04, 0.02, 0.03, -0.02, 0.05];
    let mut point: Vec<(u32, f64)> = (0..6)
        .map(|i| (ETA.first + i, start(ETA_D0.first + i) + offset[i as usize]))
        .collect();
    point.extend((0..6).map(|i| (NU.first + i, nu[i as usize])));
    point.extend([
        (R_G.first, 0.005),
        (R_G.first + 1, -0.004),
        (R_B.first, 0.003),
        (R_B.first + 1, -0.002),
        (THRUST_MAX.first, 500.0),
        (THRUST_MIN.first, -500.0),
    ]);
    point
}
