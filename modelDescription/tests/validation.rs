//! Every validation rule, each with an example that breaks it (starting from the valid rich
//! description, indices: 1 time, 2 u, 3 x, 4 der(x), 5 y, 6 k, 7 k2, 8 n, 9 on, 10 label, 11 mode,
//! 12 flag_out, 13 x_alias, 14 c, 15 e_int).
mod common;

use std::collections::BTreeSet;

use common::{real, rich, unknown};
use model_description::*;

fn var<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut ScalarVariable {
    md.model_variables
        .iter_mut()
        .find(|v| v.name == name)
        .unwrap()
}

fn real_attrs<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut RealAttributes {
    match &mut var(md, name).kind {
        VariableKind::Real(r) => r,
        _ => panic!("{name} is not Real"),
    }
}

/// The violations, asserting that their rules are exactly `rules`.
fn expect(md: &ModelDescription, rules: &[Rule]) -> Vec<String> {
    let violations = md.validate().expect_err("must be invalid");
    let found: BTreeSet<String> = violations.iter().map(|v| format!("{:?}", v.rule)).collect();
    let wanted: BTreeSet<String> = rules.iter().map(|r| format!("{r:?}")).collect();
    assert_eq!(found, wanted, "{violations:#?}");
    violations.into_iter().map(|v| v.message).collect()
}

fn expect_one(md: &ModelDescription, rule: Rule) -> String {
    let mut messages = expect(md, &[rule]);
    assert_eq!(messages.len(), 1, "{messages:#?}");
    messages.remove(0)
}

#[test]
fn the_base_is_valid() {
    rich().validate().unwrap();
}

#[test]
fn fmi_version() {
    let mut md = rich();
    md.fmi_version = "3.0".into();
    assert_eq!(
        expect_one(&md, Rule::FmiVersion),
        "fmiVersion is '3.0', must be '2.0'"
    );
}

#[test]
fn no_interface_type() {
    let mut md = rich();
    md.model_exchange = None;
    md.co_simulation = None;
    expect_one(&md, Rule::NoInterfaceType);
}

#[test]
fn model_identifier_is_a_c_identifier() {
    let mut md = rich();
    md.co_simulation.as_mut().unwrap().model_identifier = "My Model".into();
    md.model_exchange.as_mut().unwrap().model_identifier = "1abc".into();
    let m = expect(&md, &[Rule::ModelIdentifier]);
    assert_eq!(m.len(), 2);
    assert!(
        m[1].contains("CoSimulation modelIdentifier 'My Model'"),
        "{m:?}"
    );
}

#[test]
fn serializing_needs_get_and_set() {
    let mut md = rich();
    md.co_simulation.as_mut().unwrap().can_get_and_set_fmu_state = false;
    assert_eq!(
        expect_one(&md, Rule::Capabilities),
        "CoSimulation: canSerializeFMUstate is true, so canGetAndSetFMUstate must be true as well"
    );
}

#[test]
fn xml_characters() {
    let mut md = rich();
    var(&mut md, "y").description = Some("bell \u{7}".into());
    let m = expect_one(&md, Rule::XmlCharacters);
    assert!(m.contains("variable 'y' (index 5): description"), "{m}");
}

#[test]
fn normalized_strings() {
    let mut md = rich();
    md.unit_definitions[1].name = "m\n".into();
    real_attrs(&mut md, "y").unit = Some("m\n".into());
    md.type_definitions[0].name = "Angle\t".into();
    real_attrs(&mut md, "u").declared_type = Some("Angle\t".into());
    let m = expect(&md, &[Rule::NormalizedString]);
    assert_eq!(m.len(), 4, "{m:#?}");
    assert!(
        m.iter()
            .any(|m| m
                .starts_with("variable 'y' (index 5): unit \"m\\n\" contains a tab or line break")),
        "{m:#?}"
    );
}

#[test]
fn generation_date_and_time() {
    let mut md = rich();
    md.generation_date_and_time = Some("13.12.2026 12:00".into());
    assert!(expect_one(&md, Rule::DateTime).contains("'13.12.2026 12:00' is not an xs:dateTime"));
}

#[test]
fn duplicate_unit_and_display_unit() {
    let mut md = rich();
    md.unit_definitions.push(Unit {
        name: "m".into(),
        base_unit: None,
        display_units: vec![],
    });
    expect_one(&md, Rule::DuplicateUnit);
    let mut md = rich();
    let deg = md.unit_definitions[0].display_units[0].clone();
    md.unit_definitions[0].display_units.push(deg);
    assert_eq!(
        expect_one(&md, Rule::DuplicateDisplayUnit),
        "Unit 'rad': DisplayUnit 'deg' is defined more than once"
    );
}

#[test]
fn unit_conversion() {
    let mut md = rich();
    md.unit_definitions[0].display_units[0].factor = 0.0;
    md.unit_definitions[1].base_unit.as_mut().unwrap().offset = f64::NAN;
    assert_eq!(expect(&md, &[Rule::UnitConversion]).len(), 2);
}

#[test]
fn undefined_units() {
    let mut md = rich();
    real_attrs(&mut md, "y").unit = Some("km".into());
    assert_eq!(
        expect_one(&md, Rule::UndefinedUnit),
        "variable 'y' (index 5): unit 'km' is not defined in UnitDefinitions"
    );
    let mut md = rich();
    let SimpleTypeKind::Real { display_unit, .. } = &mut md.type_definitions[0].kind else {
        panic!()
    };
    *display_unit = Some("grad".into());
    // u declares its own displayUnit deg; the type's grad is wrong on its own.
    assert_eq!(
        expect_one(&md, Rule::UndefinedUnit),
        "SimpleType 'Angle': displayUnit 'grad' is not a DisplayUnit of unit 'rad'"
    );
    let mut md = rich();
    real_attrs(&mut md, "k").display_unit = Some("deg".into());
    assert!(expect_one(&md, Rule::UndefinedUnit).contains("displayUnit 'deg' without a unit"));
}

#[test]
fn type_names() {
    let mut md = rich();
    let angle = md.type_definitions[0].clone();
    md.type_definitions.push(angle);
    expect_one(&md, Rule::DuplicateTypeName);
    let mut md = rich();
    md.type_definitions.push(SimpleType {
        name: "y".into(),
        description: None,
        kind: SimpleTypeKind::Boolean,
    });
    assert_eq!(
        expect_one(&md, Rule::TypeNameIsVariableName),
        "SimpleType 'y' has the name of a ScalarVariable"
    );
}

#[test]
fn enumeration_items() {
    let mut md = rich();
    md.type_definitions.push(SimpleType {
        name: "Empty".into(),
        description: None,
        kind: SimpleTypeKind::Enumeration {
            quantity: None,
            items: vec![],
        },
    });
    expect_one(&md, Rule::EnumerationItems);
    let mut md = rich();
    let SimpleTypeKind::Enumeration { items, .. } = &mut md.type_definitions[4].kind else {
        panic!()
    };
    items.push(EnumerationItem {
        name: "BSTSMC".into(),
        value: 1,
        description: None,
    });
    assert_eq!(
        expect(&md, &[Rule::EnumerationItems]).len(),
        2,
        "name and value both repeat"
    );
}

#[test]
fn ranges() {
    let mut md = rich();
    let u = real_attrs(&mut md, "u");
    u.min = Some(1.0);
    u.max = Some(-1.0);
    let m = expect(&md, &[Rule::Range]);
    assert!(m[0].contains("min 1 > max -1"), "{m:?}");
    // The declared type's max applies when the variable has none: n = 3 > Count's max 2.
    let mut md = rich();
    let VariableKind::Integer(n) = &mut var(&mut md, "n").kind else {
        panic!()
    };
    n.max = None;
    let SimpleTypeKind::Integer { max, .. } = &mut md.type_definitions[1].kind else {
        panic!()
    };
    *max = Some(2);
    assert_eq!(
        expect_one(&md, Rule::Range),
        "variable 'n' (index 8): start 3 is outside [min 0, max 2]"
    );
}

#[test]
fn duplicate_log_category() {
    let mut md = rich();
    md.log_categories.push(LogCategory {
        name: "logAll".into(),
        description: None,
    });
    expect_one(&md, Rule::DuplicateLogCategory);
}

#[test]
fn default_experiment() {
    let mut md = rich();
    let de = md.default_experiment.as_mut().unwrap();
    de.start_time = Some(10.0);
    de.stop_time = Some(1.0);
    de.tolerance = Some(0.0);
    de.step_size = Some(f64::INFINITY);
    assert_eq!(expect(&md, &[Rule::DefaultExperiment]).len(), 3);
}

#[test]
fn no_variables() {
    let mut md = rich();
    md.model_variables.clear();
    md.model_structure = ModelStructure::default();
    expect_one(&md, Rule::NoVariables);
}

#[test]
fn duplicate_name() {
    let mut md = rich();
    var(&mut md, "e_int").name = "k".into();
    assert_eq!(
        expect_one(&md, Rule::DuplicateName),
        "variable 'k' (index 15): the name is already used by index 6"
    );
}

#[test]
fn variable_names_follow_the_convention() {
    let mut md = rich();
    var(&mut md, "e_int").name = "e int".into();
    assert!(expect_one(&md, Rule::VariableName).contains("structured"));
    let mut md = rich();
    md.variable_naming_convention = VariableNamingConvention::Flat;
    var(&mut md, "e_int").name = "e int".into(); // fine when flat
    md.validate().unwrap();
    var(&mut md, "e int").name = "e\tint".into();
    assert!(expect_one(&md, Rule::VariableName).contains("flat"));
}

#[test]
fn value_reference_conflicts_only_within_one_api_type() {
    // The rich description already shares value reference 0 between Real, Integer, Boolean and
    // String variables, and 2 between x and its alias x_alias: all legal.
    let mut md = rich();
    real_attrs(&mut md, "x_alias").unit = Some("m".into());
    let m = expect_one(&md, Rule::ValueReferenceConflict);
    assert_eq!(
        m,
        "variable 'x' (index 3) and variable 'x_alias' (index 13) share Real value reference 2, so they are \
         aliases of one value, but differ: unit (none) vs m"
    );
    let mut md = rich();
    var(&mut md, "x_alias").variability = Variability::Discrete;
    assert!(expect_one(&md, Rule::ValueReferenceConflict)
        .contains("variability continuous vs discrete"));
    let mut md = rich();
    var(&mut md, "x_alias").initial = Some(Initial::Exact);
    real_attrs(&mut md, "x_alias").start = Some(2.0);
    assert!(expect_one(&md, Rule::ValueReferenceConflict).contains("start 1e-300 vs 2.0"));
    // Integer and Enumeration share the fmi2GetInteger space: mode (Enumeration, vr 1) and an
    // Integer with vr 1 are aliases, and here they disagree on the start value.
    let mut md = rich();
    md.model_variables.push(ScalarVariable {
        name: "mode_int".into(),
        value_reference: 1,
        description: None,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableKind::Integer(IntegerAttributes {
            start: Some(5),
            ..Default::default()
        }),
    });
    assert!(
        expect_one(&md, Rule::ValueReferenceConflict).contains("share Integer value reference 1")
    );
    // A consistent alias is fine.
    let VariableKind::Integer(i) = &mut md.model_variables.last_mut().unwrap().kind else {
        panic!()
    };
    i.start = Some(2);
    md.validate().unwrap();
}

#[test]
fn causality_variability_table() {
    for (name, c, v) in [
        ("label", Causality::Parameter, Variability::Discrete),
        ("k2", Causality::CalculatedParameter, Variability::Discrete),
        ("c", Causality::Output, Variability::Fixed),
        ("time", Causality::Independent, Variability::Discrete),
    ] {
        let mut md = rich();
        let x = var(&mut md, name);
        x.causality = c;
        x.variability = v;
        x.initial = None;
        let m = expect_one(&md, Rule::CausalityVariability);
        assert!(
            m.contains(&format!(
                "causality {c} with variability {v} is not allowed"
            )),
            "{m}"
        );
    }
    // input × constant: (a) in the standard's footnotes.
    let mut md = rich();
    var(&mut md, "u").variability = Variability::Constant;
    assert!(expect_one(&md, Rule::CausalityVariability)
        .contains("whereas a constant always has its value"));
}

#[test]
fn only_real_can_be_continuous() {
    let mut md = rich();
    var(&mut md, "e_int").variability = Variability::Continuous;
    assert_eq!(
        expect_one(&md, Rule::ContinuousNotReal),
        "variable 'e_int' (index 15): a Integer variable cannot be continuous (only Real can)"
    );
}

#[test]
fn initial_per_combination() {
    let mut md = rich();
    var(&mut md, "n").initial = Some(Initial::Approx);
    assert_eq!(
        expect_one(&md, Rule::Initial),
        "variable 'n' (index 8): initial approx is not allowed for causality parameter with variability tunable (allowed: exact)"
    );
    let mut md = rich();
    var(&mut md, "u").initial = Some(Initial::Exact);
    assert!(expect_one(&md, Rule::Initial).contains("initial must not be given"));
    let mut md = rich();
    var(&mut md, "k2").initial = Some(Initial::Exact);
    // k2 would then also need a start value and stop being an initial unknown... the table is what
    // this test is about; the consequences are reported too.
    let m = expect(&md, &[Rule::Initial, Rule::StartMissing]);
    assert!(m[0].contains("(allowed: approx, calculated)"), "{m:?}");
}

#[test]
fn start_required() {
    let mut md = rich();
    real_attrs(&mut md, "u").start = None;
    assert_eq!(
        expect_one(&md, Rule::StartMissing),
        "variable 'u' (index 2): a start value is required (causality is input)"
    );
    let mut md = rich();
    real_attrs(&mut md, "k").start = None;
    assert_eq!(
        expect_one(&md, Rule::StartMissing),
        "variable 'k' (index 6): a start value is required (initial is exact)"
    );
    // Default initial of a constant output is exact.
    let mut md = rich();
    var(&mut md, "c").initial = None;
    real_attrs(&mut md, "c").start = None;
    expect_one(&md, Rule::StartMissing);
}

#[test]
fn start_forbidden() {
    let mut md = rich();
    real_attrs(&mut md, "y").start = Some(1.0);
    assert_eq!(
        expect_one(&md, Rule::StartForbidden),
        "variable 'y' (index 5): a start value is not allowed (initial is calculated)"
    );
    let mut md = rich();
    real_attrs(&mut md, "time").start = Some(0.0);
    assert!(expect_one(&md, Rule::StartForbidden).contains("causality is independent"));
}

#[test]
fn independent_variable() {
    let mut md = rich();
    md.model_variables.push(real(
        "t2",
        100,
        Causality::Independent,
        Variability::Continuous,
        RealAttributes::default(),
    ));
    assert!(expect_one(&md, Rule::Independent)
        .contains("a second independent variable (the first is variable 'time' (index 1))"));
    let mut md = rich();
    md.model_variables[0].kind = VariableKind::Integer(IntegerAttributes::default());
    md.model_variables[0].value_reference = 500; // not to alias the Integer n
    expect(&md, &[Rule::Independent, Rule::ContinuousNotReal]);
}

#[test]
fn declared_type() {
    let mut md = rich();
    real_attrs(&mut md, "u").declared_type = Some("Nope".into());
    assert_eq!(
        expect_one(&md, Rule::DeclaredType),
        "variable 'u' (index 2): declaredType 'Nope' is not defined in TypeDefinitions"
    );
    let mut md = rich();
    let VariableKind::Integer(n) = &mut var(&mut md, "n").kind else {
        panic!()
    };
    n.declared_type = Some("Angle".into());
    assert!(expect_one(&md, Rule::DeclaredType)
        .contains("declaredType 'Angle' is a Real type, but the variable is Integer"));
}

#[test]
fn enumeration_start_is_an_item() {
    let mut md = rich();
    let VariableKind::Enumeration(e) = &mut var(&mut md, "mode").kind else {
        panic!()
    };
    e.start = Some(3);
    e.max = None;
    assert_eq!(
        expect_one(&md, Rule::EnumerationStart),
        "variable 'mode' (index 11): start 3 is not a value of enumeration 'Mode' (1, 2)"
    );
}

#[test]
fn derivative_attribute() {
    // Without Model Exchange, so an extra derivative need not be listed in Derivatives.
    let base = || {
        let mut md = rich();
        md.model_exchange = None;
        md
    };
    let with = |d: u32, variability: Variability| {
        let mut md = base();
        md.model_variables.push(ScalarVariable {
            initial: None,
            ..real(
                "der(z)",
                200,
                Causality::Local,
                variability,
                RealAttributes {
                    derivative: Some(d),
                    ..Default::default()
                },
            )
        });
        md
    };
    assert!(
        expect_one(&with(99, Variability::Continuous), Rule::Derivative)
            .contains("derivative 99 is not a ScalarVariable index (1..=16)")
    );
    assert!(
        expect_one(&with(16, Variability::Continuous), Rule::Derivative)
            .contains("refers to the variable itself")
    );
    assert!(
        expect_one(&with(15, Variability::Continuous), Rule::Derivative)
            .contains("'e_int', which is not a continuous Real")
    );
    assert!(
        expect_one(&with(5, Variability::Discrete), Rule::Derivative)
            .contains("a state derivative must be continuous")
    );
    with(5, Variability::Continuous).validate().unwrap();
}

#[test]
fn input_only_attribute() {
    let mut md = rich();
    var(&mut md, "y").can_handle_multiple_set_per_time_instant = Some(true);
    expect_one(&md, Rule::InputOnlyAttribute);
}

#[test]
fn reinit_only_for_states() {
    let mut md = rich();
    real_attrs(&mut md, "y").reinit = Some(true);
    assert_eq!(
        expect_one(&md, Rule::Reinit),
        "variable 'y' (index 5): reinit is only for continuous-time states"
    );
}

#[test]
fn structure_indices() {
    let mut md = rich();
    md.model_structure.outputs.push(unknown(99, None, None));
    assert_eq!(
        expect_one(&md, Rule::StructureIndex),
        "ModelStructure/Outputs Unknown #4 (index 99): index is not a ScalarVariable index (1..=15)"
    );
    let mut md = rich();
    md.model_structure.outputs[0].dependencies = Some(vec![0, 2]);
    assert!(expect_one(&md, Rule::StructureIndex)
        .contains("dependency 0 is not a ScalarVariable index"));
}

#[test]
fn outputs_exactly_the_outputs() {
    let mut md = rich();
    md.model_structure.outputs.pop(); // c
    assert_eq!(
        expect_one(&md, Rule::Outputs),
        "variable 'c' (index 14) has causality output but is not listed in ModelStructure/Outputs"
    );
    let mut md = rich();
    md.model_structure.outputs.push(unknown(3, Some(&[]), None));
    assert!(expect_one(&md, Rule::Outputs)
        .contains("lists variable 'x' (index 3), whose causality is local"));
    let mut md = rich();
    md.model_structure
        .outputs
        .push(unknown(14, Some(&[]), None));
    assert!(expect_one(&md, Rule::Outputs).contains("listed more than once"));
}

#[test]
fn derivatives_list() {
    let mut md = rich();
    md.model_structure.derivatives.push(unknown(5, None, None));
    assert!(expect_one(&md, Rule::Derivatives)
        .contains("lists variable 'y' (index 5), which has no derivative attribute"));
    // Model Exchange must expose every state derivative. Dropping der(x) from Derivatives also
    // makes x a non-state, so y's dependency on x and der(x)'s InitialUnknowns entry go wrong too.
    let mut md = rich();
    md.model_structure.derivatives.clear();
    let m = expect(
        &md,
        &[
            Rule::Derivatives,
            Rule::DependencyKnown,
            Rule::InitialUnknowns,
        ],
    );
    assert!(m.iter().any(|m| m.contains("variable 'der(x)' (index 4) is a state derivative but not listed")), "{m:#?}");
}

#[test]
fn initial_unknowns_complete_ordered_and_exact() {
    let mut md = rich();
    md.model_structure.initial_unknowns.remove(1); // y
    assert_eq!(
        expect_one(&md, Rule::InitialUnknowns),
        "variable 'y' (index 5) must be listed in ModelStructure/InitialUnknowns (an output with initial approx or calculated, initial calculated)"
    );
    let mut md = rich();
    md.model_structure.initial_unknowns.remove(2); // k2
    assert!(expect_one(&md, Rule::InitialUnknowns).contains(
        "'k2' (index 7) must be listed in ModelStructure/InitialUnknowns (a calculatedParameter"
    ));
    let mut md = rich();
    md.model_structure.initial_unknowns.remove(0); // der(x)
    assert!(
        expect_one(&md, Rule::InitialUnknowns).contains("(a state derivative, initial calculated)")
    );
    let mut md = rich();
    md.model_structure
        .initial_unknowns
        .insert(2, unknown(6, None, None)); // k: a parameter, initial exact
    assert!(expect_one(&md, Rule::InitialUnknowns)
        .contains("lists variable 'k' (index 6), which is not an initial unknown"));
    let mut md = rich();
    md.model_structure.initial_unknowns.swap(0, 1);
    assert_eq!(
        expect_one(&md, Rule::InitialUnknowns),
        "ModelStructure/InitialUnknowns must be ordered by ascending ScalarVariable index"
    );
    // A state with initial approx is an initial unknown as well.
    let mut md = rich();
    // (x then also stops being a known for der(x) and y during initialization.)
    var(&mut md, "x").initial = Some(Initial::Approx);
    let m = expect(&md, &[Rule::InitialUnknowns, Rule::DependencyKnown]);
    assert!(m.iter().any(|m| m.contains(
        "'x' (index 3) must be listed in ModelStructure/InitialUnknowns (a continuous state, initial approx)"
    )));
}

#[test]
fn co_simulation_only_initial_unknowns() {
    // A co-simulation FMU without Derivatives: outputs with initial calculated are the initial unknowns.
    let mut md = rich();
    md.model_exchange = None;
    md.model_structure.derivatives.clear();
    // Without Derivatives x is no state: y may not depend on it at communication points.
    md.model_structure.outputs[0] = unknown(5, Some(&[2]), None);
    md.model_structure.initial_unknowns.remove(0); // der(x) is no longer an exposed derivative
    md.validate().unwrap_or_else(|v| panic!("{v:#?}"));
    md.model_structure.initial_unknowns.clear();
    let m = expect(&md, &[Rule::InitialUnknowns]);
    assert_eq!(m.len(), 2, "y and k2: {m:#?}");
}

#[test]
fn dependency_order() {
    let mut md = rich();
    md.model_structure.outputs[0].dependencies = Some(vec![3, 2]);
    assert!(expect_one(&md, Rule::DependencyOrder).contains("ascending order without duplicates"));
    let mut md = rich();
    md.model_structure.initial_unknowns[0].dependencies = Some(vec![2, 2, 3]);
    expect_one(&md, Rule::DependencyOrder);
}

#[test]
fn dependencies_kind() {
    let mut md = rich();
    md.model_structure.outputs[0].dependencies = None;
    assert!(
        expect_one(&md, Rule::DependenciesKind).contains("dependenciesKind without dependencies")
    );
    let mut md = rich();
    md.model_structure.outputs[0].dependencies_kind = Some(vec![DependencyKind::Dependent]);
    assert!(expect_one(&md, Rule::DependenciesKind)
        .contains("2 dependencies but 1 dependenciesKind entries"));
    let mut md = rich();
    md.model_structure.initial_unknowns[1].dependencies_kind =
        Some(vec![DependencyKind::Fixed, DependencyKind::Dependent]);
    assert!(expect_one(&md, Rule::DependenciesKind)
        .contains("dependenciesKind fixed is not allowed in InitialUnknowns"));
    let mut md = rich();
    md.model_structure.outputs[1].dependencies_kind = Some(vec![DependencyKind::Constant]); // flag_out is Boolean
    assert!(expect_one(&md, Rule::DependenciesKind).contains("is only for Real variables"));
}

#[test]
fn dependencies_on_knowns_only() {
    // At communication points a parameter is not a known (FMI 2.0 §2.2.8).
    let mut md = rich();
    md.model_structure.outputs[0] = unknown(5, Some(&[2, 3, 6]), None);
    assert_eq!(
        expect_one(&md, Rule::DependencyKnown),
        "ModelStructure/Outputs Unknown #1 (index 5): depends on variable 'k' (index 6) (causality parameter), which is not a known here; \
         the knowns are inputs, continuous states (of listed Derivatives) and the independent variable"
    );
    // In initialization, a calculated parameter is an unknown, not a known.
    let mut md = rich();
    md.model_structure.initial_unknowns[1] = unknown(5, Some(&[2, 3, 7]), None);
    assert!(expect_one(&md, Rule::DependencyKnown).contains("variables with initial exact"));
    // ... whereas an exact parameter is a known of InitialUnknowns.
    let mut md = rich();
    md.model_structure.initial_unknowns[1] = unknown(5, Some(&[2, 3, 6]), None);
    md.validate().unwrap();
}

#[test]
fn all_violations_are_reported_not_just_the_first() {
    let mut md = rich();
    md.fmi_version = "1.0".into();
    real_attrs(&mut md, "u").start = None;
    md.model_structure.outputs.pop();
    expect(&md, &[Rule::FmiVersion, Rule::StartMissing, Rule::Outputs]);
}
