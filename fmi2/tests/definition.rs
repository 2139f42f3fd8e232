//! The test model's definition yields a valid modelDescription; invalid definitions are rejected
//! with a message naming the variable.

#[path = "../examples/integrator_model/mod.rs"]
mod integrator;

use fmi2::{real, Causality::*, Definition, Table, Variability::*};
use model_description::{Initial, ModelDescription};

#[test]
fn integrator_description_is_valid_and_round_trips() {
    let md = fmi2::describe::<integrator::Integrator>().unwrap();
    md.validate().unwrap();
    let xml = md.to_xml();
    let back = ModelDescription::from_xml(&xml).unwrap();
    assert_eq!(back, md);
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "Integrator");
    assert!(
        cs.can_get_and_set_fmu_state
            && cs.can_serialize_fmu_state
            && cs.can_not_use_memory_management_functions
    );
    assert!(
        cs.can_handle_variable_communication_step_size
            && !cs.can_be_instantiated_only_once_per_process
    );
    // Outputs angle (index 2, no feedthrough), rate_out (5, depends on rate = index 1), steps (10).
    let outs: Vec<(u32, Option<Vec<u32>>)> = md
        .model_structure
        .outputs
        .iter()
        .map(|u| (u.index, u.dependencies.clone()))
        .collect();
    assert_eq!(
        outs,
        vec![(2, Some(vec![])), (5, Some(vec![1])), (10, Some(vec![]))]
    );
    let initial: Vec<u32> = md
        .model_structure
        .initial_unknowns
        .iter()
        .map(|u| u.index)
        .collect();
    assert_eq!(initial, vec![2, 5, 10]);
    let cats: Vec<&str> = md.log_categories.iter().map(|c| c.name.as_str()).collect();
    for c in ["logStatusWarning", "logStatusError", "logAll", "logCalls"] {
        assert!(cats.contains(&c), "{c} missing from {cats:?}");
    }
    assert_eq!(md.guid, model_description::interface_guid(&md));
}

#[test]
fn guid_is_stable_and_tracks_the_interface() {
    let a = fmi2::describe::<integrator::Integrator>().unwrap();
    let b = fmi2::describe::<integrator::Integrator>().unwrap();
    assert_eq!(a.guid, b.guid);
    let mut d = <integrator::Integrator as fmi2::Model>::definition();
    d.variables[0].name = "rate2".into();
    let c = Table::build(d).unwrap();
    assert_ne!(c.guid(), a.guid);
}

fn err(d: Definition) -> String {
    Table::build(d).unwrap_err()
}

#[test]
fn invalid_definitions_are_rejected_with_the_variable_named() {
    let base = || Definition::new("M");
    let e = err(base()
        .variable(real("a", 1, Input, Continuous).start(0.0))
        .variable(real("b", 1, Input, Continuous).start(0.0)));
    assert!(e.contains("'b'") && e.contains("already used"), "{e}");
    let e = err(base().variable(real("a", 1, Input, Continuous)));
    assert!(
        e.contains("'a'") && e.contains("start value is required"),
        "{e}"
    );
    let e = err(base().variable(real("y", 1, Output, Continuous).start(1.0)));
    assert!(e.contains("'y'") && e.contains("not allowed"), "{e}");
    let e = err(base().variable(real("p", 1, Parameter, Continuous).start(1.0)));
    assert!(
        e.contains("'p'") && e.contains("not allowed by FMI 2.0"),
        "{e}"
    );
    let e = err(base().variable(real("a", 1, Input, Continuous).start(0.0).unit("m")));
    assert!(e.contains("unit 'm'"), "{e}");
    let e = err(base().variable(real("a", 1, Input, Continuous).start(5.0).max(1.0)));
    assert!(e.contains("outside"), "{e}");
    let e = err(base().variable(real("y", 1, Output, Continuous).depends_on(&[7])));
    assert!(e.contains("unknown value reference 7"), "{e}");
    let e = err(base().variable(real("y", 1, Output, Continuous).initial(Initial::Exact)));
    assert!(e.contains("start value is required"), "{e}");
    let e = err(Definition::new("not an identifier"));
    assert!(e.contains("C identifier"), "{e}");
}
