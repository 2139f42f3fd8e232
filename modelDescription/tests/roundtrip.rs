//! Writer -> reader round trips: a hand-built description with every feature, edge-case reals,
//! and randomised descriptions.
mod common;

use model_description::*;
use rand::prelude::*;

#[test]
fn rich_description_round_trips_exactly() {
    let md = common::rich();
    let xml = md.to_xml();
    let back = ModelDescription::from_xml(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
    assert_eq!(back, md);
    // PartialEq has -0.0 == 0.0: check the sign bit survived as well.
    let VariableKind::Real(k) = &back.model_variables[5].kind else {
        panic!("k is Real")
    };
    assert!(k.start.unwrap().is_sign_negative());
    // Writing again gives the identical text.
    assert_eq!(back.to_xml(), xml);
}

#[test]
fn rich_description_is_valid() {
    common::rich()
        .validate()
        .unwrap_or_else(|v| panic!("{v:#?}"));
}

#[test]
fn writer_emits_declaration_and_xsd_order() {
    let xml = common::rich().to_xml();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription "));
    let order = [
        "<ModelExchange",
        "<CoSimulation",
        "<UnitDefinitions>",
        "<TypeDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment",
        "<ModelVariables>",
        "<ModelStructure>",
        "<Outputs>",
        "<Derivatives>",
        "<InitialUnknowns>",
    ];
    let positions: Vec<usize> = order
        .iter()
        .map(|tag| xml.find(tag).unwrap_or_else(|| panic!("{tag}")))
        .collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{positions:?}");
    // Indented, one element per line.
    assert!(xml.contains("\n  <ModelVariables>\n    <ScalarVariable name=\"time\""));
    // Space-separated lists.
    assert!(xml.contains(
        r#"<Unknown index="5" dependencies="2 3" dependenciesKind="dependent constant"/>"#
    ));
    assert!(xml.contains(r#"<Unknown index="14" dependencies="" dependenciesKind=""/>"#));
    assert!(xml.contains(r#"<Unknown index="7"/>"#));
    // Escaping, including the whitespace an XML parser would otherwise normalise away.
    assert!(xml.contains(r#"description="gain &amp; &lt;offset&gt; &quot;quoted&quot; 'single'&#10;second line&#9;and a tab""#));
    // Absent attributes are omitted, not written empty: the only empty values are the two empty
    // lists of Unknown 14.
    assert_eq!(xml.matches("=\"\"").count(), 2);
}

/// Values chosen because naive formatting loses them (independent of the formatter: each is
/// compared by bit pattern after the trip).
#[test]
fn reals_round_trip_bit_exactly() {
    let values = [
        0.1,
        -0.0,
        0.0,
        1e-300,
        -1e300,
        5e-324, // smallest subnormal
        f64::MIN_POSITIVE,
        f64::MAX,
        f64::MIN,
        f64::EPSILON,
        1.0 / 3.0,
        123456789.12345679,
        1e16,
        1e15 + 0.3,
        f64::INFINITY,
        f64::NEG_INFINITY,
        57.29577951308232,
    ];
    for x in values {
        let mut md = common::rich();
        md.default_experiment.as_mut().unwrap().tolerance = Some(x);
        let back = ModelDescription::from_xml(&md.to_xml()).unwrap();
        let y = back.default_experiment.unwrap().tolerance.unwrap();
        assert_eq!(y.to_bits(), x.to_bits(), "{x:e} came back as {y:e}");
    }
    let mut md = common::rich();
    md.default_experiment.as_mut().unwrap().tolerance = Some(f64::NAN);
    let xml = md.to_xml();
    assert!(xml.contains(r#"tolerance="NaN""#));
    assert!(ModelDescription::from_xml(&xml)
        .unwrap()
        .default_experiment
        .unwrap()
        .tolerance
        .unwrap()
        .is_nan());
}

// ---- randomised round trip ----

fn pick<T: Clone>(rng: &mut StdRng, items: &[T]) -> T {
    items[rng.random_range(0..items.len())].clone()
}

/// Any XML-representable string, with a bias towards the characters that need escaping.
fn string(rng: &mut StdRng) -> String {
    let special = [
        '&', '<', '>', '"', '\'', '\n', '\t', '\r', ' ', 'ü', '✓', '𝄞', ';', '#', '=',
    ];
    let len = rng.random_range(0..12);
    (0..len)
        .map(|_| {
            if rng.random_bool(0.4) {
                pick(rng, &special)
            } else {
                rng.random_range(b'!'..=b'~') as char
            }
        })
        .collect()
}

fn opt<T>(rng: &mut StdRng, f: impl FnOnce(&mut StdRng) -> T) -> Option<T> {
    if rng.random_bool(0.5) {
        Some(f(rng))
    } else {
        None
    }
}

/// Any non-NaN f64, drawn from all bit patterns (so subnormals, huge and tiny exponents, ±0, ±INF).
fn real(rng: &mut StdRng) -> f64 {
    loop {
        let x = f64::from_bits(rng.random::<u64>());
        if !x.is_nan() {
            return if rng.random_bool(0.2) {
                pick(rng, &[0.0, -0.0, 0.1, 1.0, f64::INFINITY])
            } else {
                x
            };
        }
    }
}

fn int(rng: &mut StdRng) -> i32 {
    if rng.random_bool(0.3) {
        pick(rng, &[i32::MIN, i32::MAX, 0, -1])
    } else {
        rng.random()
    }
}

fn random_kind(rng: &mut StdRng) -> VariableKind {
    match rng.random_range(0..5) {
        0 => VariableKind::Real(RealAttributes {
            declared_type: opt(rng, string),
            quantity: opt(rng, string),
            unit: opt(rng, string),
            display_unit: opt(rng, string),
            relative_quantity: opt(rng, |r| r.random()),
            min: opt(rng, real),
            max: opt(rng, real),
            nominal: opt(rng, real),
            unbounded: opt(rng, |r| r.random()),
            start: opt(rng, real),
            derivative: opt(rng, |r| r.random()),
            reinit: opt(rng, |r| r.random()),
        }),
        1 => VariableKind::Integer(IntegerAttributes {
            declared_type: opt(rng, string),
            quantity: opt(rng, string),
            min: opt(rng, int),
            max: opt(rng, int),
            start: opt(rng, int),
        }),
        2 => VariableKind::Boolean {
            declared_type: opt(rng, string),
            start: opt(rng, |r| r.random()),
        },
        3 => VariableKind::String {
            declared_type: opt(rng, string),
            start: opt(rng, string),
        },
        _ => VariableKind::Enumeration(EnumerationAttributes {
            declared_type: string(rng),
            quantity: opt(rng, string),
            min: opt(rng, int),
            max: opt(rng, int),
            start: opt(rng, int),
        }),
    }
}

fn random_simple_type(rng: &mut StdRng) -> SimpleType {
    let kind = match rng.random_range(0..5) {
        0 => SimpleTypeKind::Real {
            quantity: opt(rng, string),
            unit: opt(rng, string),
            display_unit: opt(rng, string),
            relative_quantity: opt(rng, |r| r.random()),
            min: opt(rng, real),
            max: opt(rng, real),
            nominal: opt(rng, real),
            unbounded: opt(rng, |r| r.random()),
        },
        1 => SimpleTypeKind::Integer {
            quantity: opt(rng, string),
            min: opt(rng, int),
            max: opt(rng, int),
        },
        2 => SimpleTypeKind::Boolean,
        3 => SimpleTypeKind::String,
        _ => SimpleTypeKind::Enumeration {
            quantity: opt(rng, string),
            items: (0..rng.random_range(0..4))
                .map(|_| EnumerationItem {
                    name: string(rng),
                    value: int(rng),
                    description: opt(rng, string),
                })
                .collect(),
        },
    };
    SimpleType {
        name: string(rng),
        description: opt(rng, string),
        kind,
    }
}

fn random_unknown(rng: &mut StdRng) -> Unknown {
    let n = rng.random_range(0..5);
    Unknown {
        index: rng.random(),
        dependencies: opt(rng, |r| (0..n).map(|_| r.random()).collect()),
        dependencies_kind: opt(rng, |r| {
            (0..r.random_range(0..5))
                .map(|_| pick(r, DependencyKind::ALL))
                .collect()
        }),
    }
}

fn random_description(rng: &mut StdRng) -> ModelDescription {
    let b = |r: &mut StdRng| r.random_bool(0.5);
    ModelDescription {
        fmi_version: "2.0".into(),
        model_name: string(rng),
        guid: string(rng),
        description: opt(rng, string),
        author: opt(rng, string),
        version: opt(rng, string),
        copyright: opt(rng, string),
        license: opt(rng, string),
        generation_tool: opt(rng, string),
        generation_date_and_time: opt(rng, string),
        variable_naming_convention: pick(
            rng,
            &[
                VariableNamingConvention::Flat,
                VariableNamingConvention::Structured,
            ],
        ),
        number_of_event_indicators: opt(rng, |r| r.random()),
        model_exchange: opt(rng, |r| ModelExchange {
            model_identifier: string(r),
            needs_execution_tool: b(r),
            completed_integrator_step_not_needed: b(r),
            can_be_instantiated_only_once_per_process: b(r),
            can_not_use_memory_management_functions: b(r),
            can_get_and_set_fmu_state: b(r),
            can_serialize_fmu_state: b(r),
            provides_directional_derivative: b(r),
        }),
        co_simulation: opt(rng, |r| CoSimulation {
            model_identifier: string(r),
            needs_execution_tool: b(r),
            can_handle_variable_communication_step_size: b(r),
            can_interpolate_inputs: b(r),
            max_output_derivative_order: if b(r) { 0 } else { r.random() },
            can_run_asynchronuously: b(r),
            can_be_instantiated_only_once_per_process: b(r),
            can_not_use_memory_management_functions: b(r),
            can_get_and_set_fmu_state: b(r),
            can_serialize_fmu_state: b(r),
            provides_directional_derivative: b(r),
        }),
        unit_definitions: (0..rng.random_range(0..4))
            .map(|_| Unit {
                name: string(rng),
                base_unit: opt(rng, |r| BaseUnit {
                    kg: int(r),
                    m: int(r),
                    s: int(r),
                    a: int(r),
                    k: int(r),
                    mol: int(r),
                    cd: int(r),
                    rad: int(r),
                    factor: real(r),
                    offset: real(r),
                }),
                display_units: (0..rng.random_range(0..3))
                    .map(|_| DisplayUnit {
                        name: string(rng),
                        factor: real(rng),
                        offset: real(rng),
                    })
                    .collect(),
            })
            .collect(),
        type_definitions: (0..rng.random_range(0..5))
            .map(|_| random_simple_type(rng))
            .collect(),
        log_categories: (0..rng.random_range(0..3))
            .map(|_| LogCategory {
                name: string(rng),
                description: opt(rng, string),
            })
            .collect(),
        default_experiment: opt(rng, |r| DefaultExperiment {
            start_time: opt(r, real),
            stop_time: opt(r, real),
            tolerance: opt(r, real),
            step_size: opt(r, real),
        }),
        model_variables: (0..rng.random_range(0..12))
            .map(|_| ScalarVariable {
                name: string(rng),
                value_reference: rng.random(),
                description: opt(rng, string),
                causality: pick(rng, Causality::ALL),
                variability: pick(rng, Variability::ALL),
                initial: opt(rng, |r| pick(r, Initial::ALL)),
                can_handle_multiple_set_per_time_instant: opt(rng, |r| r.random()),
                kind: random_kind(rng),
            })
            .collect(),
        model_structure: ModelStructure {
            outputs: (0..rng.random_range(0..4))
                .map(|_| random_unknown(rng))
                .collect(),
            derivatives: (0..rng.random_range(0..3))
                .map(|_| random_unknown(rng))
                .collect(),
            initial_unknowns: (0..rng.random_range(0..4))
                .map(|_| random_unknown(rng))
                .collect(),
        },
    }
}

/// Bit-exact comparison of every real (PartialEq treats -0.0 == 0.0): compare the Debug output,
/// which prints the sign of zero.
fn same(a: &ModelDescription, b: &ModelDescription) -> bool {
    a == b && format!("{a:?}") == format!("{b:?}")
}

#[test]
fn random_descriptions_round_trip() {
    const CASES: u64 = 2000;
    for seed in 0..CASES {
        let mut rng = StdRng::seed_from_u64(seed);
        let md = random_description(&mut rng);
        let xml = md.to_xml();
        let back =
            ModelDescription::from_xml(&xml).unwrap_or_else(|e| panic!("seed {seed}: {e}\n{xml}"));
        assert!(
            same(&md, &back),
            "seed {seed}:\n{md:#?}\n!=\n{back:#?}\n{xml}"
        );
    }
}
