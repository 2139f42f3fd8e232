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

/// The layer applies the standard's own tables (model-description's rules): the footnote's reason
/// for a forbidden combination, and the `initial` values §2.2.7 allows per combination (a parameter
/// is exact only, an output may not be given `initial` if it is an input).
#[test]
fn the_rules_are_those_of_section_2_2_7() {
    let base = || Definition::new("M");
    let e = err(base().variable(real("p", 1, Parameter, Continuous).start(1.0)));
    assert!(e.contains("a parameter must be fixed or tunable"), "{e}");
    let e = err(base().variable(
        real("p", 1, Parameter, Fixed)
            .start(1.0)
            .initial(Initial::Approx),
    ));
    assert!(
        e.contains("'p'") && e.contains("initial approx is not allowed"),
        "{e}"
    );
    let e = err(base().variable(
        real("u", 1, Input, Continuous)
            .start(1.0)
            .initial(Initial::Exact),
    ));
    assert!(
        e.contains("initial is not allowed for causality input"),
        "{e}"
    );
    // Case C: an output may be exact (with a start value).
    assert!(Table::build(
        base().variable(
            real("y", 1, Output, Continuous)
                .start(1.0)
                .initial(Initial::Exact)
        )
    )
    .is_ok());
}

/// The GUID a table hashes from its definition (what fmi2Instantiate checks) equals
/// `interface_guid` of the modelDescription made from it (what the packager writes), for every kind
/// of variable the hash treats differently: own and declared-type units (Real only), enumerations
/// with their items, declared types on Integer, Boolean and String.
#[test]
fn table_guid_equals_the_model_description_guid() {
    use fmi2::{boolean, enumeration, integer, string, BaseUnit};
    use model_description::{SimpleType, SimpleTypeKind};
    let real_type = |unit: &str| SimpleType {
        name: "Length".into(),
        description: None,
        kind: SimpleTypeKind::Real {
            quantity: None,
            unit: Some(unit.into()),
            display_unit: None,
            relative_quantity: None,
            min: None,
            max: None,
            nominal: None,
            unbounded: None,
        },
    };
    let length = real_type("m");
    let count = SimpleType {
        name: "Count".into(),
        description: None,
        kind: SimpleTypeKind::Integer {
            quantity: None,
            min: None,
            max: None,
        },
    };
    let d = Definition::new("M")
        .unit(fmi2::unit(
            "m",
            BaseUnit {
                m: 1,
                ..Default::default()
            },
        ))
        .unit(fmi2::unit(
            "s",
            BaseUnit {
                s: 1,
                ..Default::default()
            },
        ))
        .simple_type(length)
        .simple_type(count)
        .simple_type(fmi2::enumeration_type(
            "Mode",
            "a mode",
            &[("off", 0, ""), ("on", 1, "running")],
        ))
        .variable(real("x", 1, Input, Continuous).start(0.0).unit("s"))
        .variable(
            real("y", 2, Input, Continuous)
                .start(0.0)
                .declared_type("Length"),
        )
        .variable(real("z", 3, Output, Continuous))
        .variable(
            integer("n", 4, Parameter, Fixed)
                .start(3)
                .declared_type("Count"),
        )
        .variable(enumeration("mode", 5, "Mode", Parameter, Fixed).start(1))
        .variable(boolean("b", 6, Parameter, Fixed).start(true))
        .variable(string("s", 7, Parameter, Fixed).start("text"));
    let table = Table::build(d).unwrap();
    let md = table.model_description().unwrap();
    assert_eq!(table.guid(), model_description::interface_guid(&md));
    assert_eq!(md.guid, table.guid());
    // And the hash sees the declared type's unit and the items: change either, the GUID changes.
    let mut other = table.definition().clone();
    other.types[0] = real_type("s");
    assert_ne!(Table::build(other).unwrap().guid(), table.guid());
    let mut other = table.definition().clone();
    if let SimpleTypeKind::Enumeration { items, .. } = &mut other.types[2].kind {
        items[0].value = 2; // "off" 0 → 2 (the start, 1, stays an item)
    }
    assert_ne!(Table::build(other).unwrap().guid(), table.guid());
}
