//! A model description that uses every element and attribute the types have, and is valid
//! FMI 2.0 (XSD and the standard's rules), shared by the integration tests.
#![allow(dead_code)]

pub mod python;

use model_description::*;

pub fn real(
    name: &str,
    vr: u32,
    c: Causality,
    v: Variability,
    attrs: RealAttributes,
) -> ScalarVariable {
    ScalarVariable {
        name: name.into(),
        value_reference: vr,
        description: None,
        causality: c,
        variability: v,
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableKind::Real(attrs),
    }
}

pub fn unknown(index: u32, deps: Option<&[u32]>, kinds: Option<&[DependencyKind]>) -> Unknown {
    Unknown {
        index,
        dependencies: deps.map(<[u32]>::to_vec),
        dependencies_kind: kinds.map(<[DependencyKind]>::to_vec),
    }
}

/// Indices (1-based): 1 time, 2 u, 3 x, 4 der(x), 5 y, 6 k, 7 k2, 8 n, 9 on, 10 label, 11 mode,
/// 12 flag_out, 13 x_alias, 14 c, 15 e_int.
pub fn rich() -> ModelDescription {
    use Causality::*;
    use DependencyKind as D;
    use Variability::*;
    let mut vars = vec![
        real(
            "time",
            0,
            Independent,
            Continuous,
            RealAttributes {
                unit: Some("s".into()),
                ..Default::default()
            },
        ),
        ScalarVariable {
            description: Some("steering input".into()),
            can_handle_multiple_set_per_time_instant: Some(false),
            ..real(
                "u",
                1,
                Input,
                Continuous,
                RealAttributes {
                    declared_type: Some("Angle".into()),
                    quantity: Some("Angle".into()),
                    unit: Some("rad".into()),
                    display_unit: Some("deg".into()),
                    relative_quantity: Some(false),
                    min: Some(-1e300),
                    max: Some(f64::INFINITY),
                    nominal: Some(0.1),
                    unbounded: Some(false),
                    start: Some(0.1),
                    derivative: None,
                    reinit: None,
                },
            )
        },
        ScalarVariable {
            initial: Some(Initial::Exact),
            ..real(
                "x",
                2,
                Local,
                Continuous,
                RealAttributes {
                    start: Some(1e-300),
                    reinit: Some(true),
                    ..Default::default()
                },
            )
        },
        ScalarVariable {
            initial: Some(Initial::Calculated),
            ..real(
                "der(x)",
                3,
                Local,
                Continuous,
                RealAttributes {
                    derivative: Some(3),
                    ..Default::default()
                },
            )
        },
        real(
            "y",
            4,
            Output,
            Continuous,
            RealAttributes {
                unit: Some("m".into()),
                ..Default::default()
            },
        ),
        ScalarVariable {
            description: Some("gain & <offset> \"quoted\" 'single'\nsecond line\tand a tab".into()),
            ..real(
                "k",
                5,
                Parameter,
                Fixed,
                RealAttributes {
                    start: Some(-0.0),
                    min: Some(f64::NEG_INFINITY),
                    ..Default::default()
                },
            )
        },
        ScalarVariable {
            initial: Some(Initial::Calculated),
            ..real(
                "k2",
                6,
                CalculatedParameter,
                Fixed,
                RealAttributes::default(),
            )
        },
        ScalarVariable {
            name: "n".into(),
            value_reference: 0,
            description: None,
            causality: Parameter,
            variability: Tunable,
            initial: Some(Initial::Exact),
            can_handle_multiple_set_per_time_instant: None,
            kind: VariableKind::Integer(IntegerAttributes {
                declared_type: Some("Count".into()),
                quantity: Some("Count".into()),
                min: Some(0),
                max: Some(i32::MAX),
                start: Some(3),
            }),
        },
        ScalarVariable {
            name: "on".into(),
            value_reference: 0,
            description: None,
            causality: Input,
            variability: Discrete,
            initial: None,
            can_handle_multiple_set_per_time_instant: None,
            kind: VariableKind::Boolean {
                declared_type: Some("Switch".into()),
                start: Some(true),
            },
        },
        ScalarVariable {
            name: "label".into(),
            value_reference: 0,
            description: Some("ünïcödé ✓".into()),
            causality: Parameter,
            variability: Fixed,
            initial: None,
            can_handle_multiple_set_per_time_instant: None,
            kind: VariableKind::String {
                declared_type: Some("Text".into()),
                start: Some("a & b <c> \"q\" 'x' ünï\ncode".into()),
            },
        },
        ScalarVariable {
            name: "mode".into(),
            value_reference: 1,
            description: None,
            causality: Parameter,
            variability: Fixed,
            initial: None,
            can_handle_multiple_set_per_time_instant: None,
            kind: VariableKind::Enumeration(EnumerationAttributes {
                declared_type: "Mode".into(),
                quantity: Some("Mode".into()),
                min: Some(1),
                max: Some(2),
                start: Some(2),
            }),
        },
        ScalarVariable {
            name: "flag_out".into(),
            value_reference: 1,
            description: None,
            causality: Output,
            variability: Discrete,
            initial: Some(Initial::Exact),
            can_handle_multiple_set_per_time_instant: None,
            kind: VariableKind::Boolean {
                declared_type: None,
                start: Some(false),
            },
        },
        // An alias of x (same value reference, same base type).
        real("x_alias", 2, Local, Continuous, RealAttributes::default()),
        ScalarVariable {
            initial: Some(Initial::Exact),
            ..real(
                "c",
                7,
                Output,
                Constant,
                RealAttributes {
                    start: Some(42.0),
                    ..Default::default()
                },
            )
        },
        ScalarVariable {
            name: "e_int".into(),
            value_reference: 2,
            description: None,
            causality: Local,
            variability: Discrete,
            initial: Some(Initial::Calculated),
            can_handle_multiple_set_per_time_instant: None,
            kind: VariableKind::Integer(IntegerAttributes::default()),
        },
    ];
    vars[0].description = Some("independent variable".into());

    ModelDescription {
        fmi_version: "2.0".into(),
        model_name: "Rich & <Model>".into(),
        guid: "{12345678-9abc-def0-1234-56789abcdef0}".into(),
        description: Some("every feature".into()),
        author: Some("auv-fmu".into()),
        version: Some("0.1.0".into()),
        copyright: Some("(c) nobody".into()),
        license: Some("MIT OR Apache-2.0".into()),
        generation_tool: Some("model-description tests".into()),
        generation_date_and_time: Some("2026-01-01T00:00:00Z".into()),
        variable_naming_convention: VariableNamingConvention::Structured,
        number_of_event_indicators: Some(0),
        model_exchange: Some(ModelExchange {
            model_identifier: "Rich".into(),
            needs_execution_tool: false,
            completed_integrator_step_not_needed: true,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
        }),
        co_simulation: Some(CoSimulation {
            model_identifier: "Rich".into(),
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
        }),
        unit_definitions: vec![
            Unit {
                name: "rad".into(),
                base_unit: Some(BaseUnit {
                    rad: 1,
                    ..Default::default()
                }),
                display_units: vec![DisplayUnit {
                    name: "deg".into(),
                    factor: 57.29577951308232,
                    offset: 0.0,
                }],
            },
            Unit {
                name: "m".into(),
                base_unit: Some(BaseUnit {
                    m: 1,
                    ..Default::default()
                }),
                display_units: vec![],
            },
            Unit {
                name: "s".into(),
                base_unit: Some(BaseUnit {
                    s: 1,
                    ..Default::default()
                }),
                display_units: vec![DisplayUnit {
                    name: "h".into(),
                    factor: 1.0 / 3600.0,
                    offset: 0.0,
                }],
            },
            Unit {
                name: "degC".into(),
                base_unit: Some(BaseUnit {
                    k: 1,
                    factor: 1.0,
                    offset: 273.15,
                    ..Default::default()
                }),
                display_units: vec![DisplayUnit {
                    name: "degF".into(),
                    factor: 1.8,
                    offset: 32.0,
                }],
            },
            Unit {
                name: "N".into(),
                base_unit: Some(BaseUnit {
                    kg: 1,
                    m: 1,
                    s: -2,
                    ..Default::default()
                }),
                display_units: vec![],
            },
            Unit {
                name: "odd".into(),
                base_unit: Some(BaseUnit {
                    a: 1,
                    mol: -1,
                    cd: 2,
                    factor: 1e-300,
                    ..Default::default()
                }),
                display_units: vec![],
            },
            Unit {
                name: "1".into(),
                base_unit: None,
                display_units: vec![],
            },
        ],
        type_definitions: vec![
            SimpleType {
                name: "Angle".into(),
                description: Some("an angle".into()),
                kind: SimpleTypeKind::Real {
                    quantity: Some("Angle".into()),
                    unit: Some("rad".into()),
                    display_unit: Some("deg".into()),
                    relative_quantity: Some(false),
                    min: Some(-7.0),
                    max: Some(7.0),
                    nominal: Some(1.0),
                    unbounded: Some(false),
                },
            },
            SimpleType {
                name: "Count".into(),
                description: None,
                kind: SimpleTypeKind::Integer {
                    quantity: None,
                    min: Some(0),
                    max: Some(100),
                },
            },
            SimpleType {
                name: "Switch".into(),
                description: None,
                kind: SimpleTypeKind::Boolean,
            },
            SimpleType {
                name: "Text".into(),
                description: None,
                kind: SimpleTypeKind::String,
            },
            SimpleType {
                name: "Mode".into(),
                description: Some("controller".into()),
                kind: SimpleTypeKind::Enumeration {
                    quantity: None,
                    items: vec![
                        EnumerationItem {
                            name: "BSTSMC".into(),
                            value: 1,
                            description: Some("conventional".into()),
                        },
                        EnumerationItem {
                            name: "ABSTSMC".into(),
                            value: 2,
                            description: None,
                        },
                    ],
                },
            },
        ],
        log_categories: vec![
            LogCategory {
                name: "logStatusError".into(),
                description: Some("errors".into()),
            },
            LogCategory {
                name: "logAll".into(),
                description: None,
            },
        ],
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(180.0),
            tolerance: Some(1e-6),
            step_size: Some(0.01),
        }),
        model_variables: vars,
        model_structure: ModelStructure {
            outputs: vec![
                unknown(5, Some(&[2, 3]), Some(&[D::Dependent, D::Constant])),
                unknown(12, Some(&[9]), Some(&[D::Dependent])),
                unknown(14, Some(&[]), Some(&[])),
            ],
            derivatives: vec![unknown(4, Some(&[2, 3]), Some(&[D::Fixed, D::Tunable]))],
            initial_unknowns: vec![
                unknown(4, Some(&[2, 3, 6]), None),
                unknown(5, Some(&[2, 3]), Some(&[D::Dependent, D::Dependent])),
                unknown(7, None, None),
            ],
        },
    }
}
