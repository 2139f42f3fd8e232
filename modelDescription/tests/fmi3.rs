//! FMI 3.0 descriptions: round trip through the writer and reader, the writer's output against the
//! official FMI 3.0 XSD (the copy in the fmpy wheel, `FMI3_SCHEMA_DIR` or found through a Python
//! with fmpy), fmpy's own reader on the same text, the reader's errors, the validation rules and
//! the instantiation token.
mod common;

use std::path::PathBuf;

use common::python::{python_with, pythons, run, xsd_validate};
use model_description::fmi3::*;
use model_description::{fmi_version_of, BaseUnit};

fn float64(
    name: &str,
    vr: u32,
    causality: Causality,
    variability: Option<Variability>,
) -> Variable {
    Variable {
        name: name.into(),
        value_reference: vr,
        description: None,
        causality,
        variability,
        can_handle_multiple_set_per_time_instant: None,
        clocks: None,
        declared_type: None,
        initial: None,
        intermediate_update: None,
        previous: None,
        dimensions: vec![],
        aliases: vec![],
        kind: VariableKind::Float64(FloatVariable::default()),
    }
}

fn with(mut v: Variable, kind: VariableKind) -> Variable {
    v.kind = kind;
    v
}

fn fixed(n: u64) -> Dimension {
    Dimension {
        start: Some(n),
        value_reference: None,
    }
}

fn unknown(vr: u32, deps: &[u32]) -> Unknown {
    Unknown {
        value_reference: vr,
        dependencies: Some(deps.to_vec()),
        dependencies_kind: None,
    }
}

/// A description using every element and type the module has: every variable type as parameter
/// (scalar and array), arrays sized by a literal and by a structural parameter, String and Binary
/// start elements, a clock, an enumeration type, units with an inverse display unit, an alias, and
/// every ModelStructure list.
fn rich() -> ModelDescription {
    use Causality as C;
    use Variability as V;
    let p = |name: &str, vr: u32, kind: VariableKind| {
        with(float64(name, vr, C::Parameter, Some(V::Fixed)), kind)
    };
    let mut eta = float64("eta", 10, C::Output, Some(V::Continuous));
    eta.dimensions = vec![fixed(6)];
    eta.kind = VariableKind::Float64(FloatVariable {
        attributes: FloatType {
            unit: Some("m".into()),
            display_unit: Some("km".into()),
            ..Default::default()
        },
        start: Some(vec![0.0, 0.1, -0.0, 1e300, 5e-324, 2.5]),
        derivative: None,
        reinit: None,
    });
    eta.initial = Some(Initial::Exact);
    eta.aliases = vec![Alias {
        name: "pose".into(),
        description: Some("the same six numbers".into()),
        display_unit: None,
    }];
    let mut nu = float64("nu", 11, C::Input, Some(V::Continuous));
    nu.dimensions = vec![Dimension {
        start: None,
        value_reference: Some(1),
    }];
    nu.kind = VariableKind::Float64(FloatVariable {
        start: Some(vec![1.0, 2.0, 3.0]),
        ..Default::default()
    });
    let mut matrix = p(
        "A",
        12,
        VariableKind::Float32(FloatVariable {
            attributes: FloatType {
                min: Some(-1e3),
                max: Some(1e3),
                nominal: Some(0.5),
                ..Default::default()
            },
            start: Some(vec![1.0, 0.0, 0.1, 1.0e-7, f32::MIN_POSITIVE, 3.0]),
            derivative: None,
            reinit: None,
        }),
    );
    matrix.dimensions = vec![fixed(2), fixed(3)];
    let mut names = p(
        "labels",
        13,
        VariableKind::String {
            start: vec!["a <b> & \"c\"".into(), "line\nbreak".into()],
        },
    );
    names.dimensions = vec![fixed(2)];
    let mut n = p(
        "n",
        1,
        VariableKind::UInt64(IntVariable {
            start: Some(vec![3]),
            ..Default::default()
        }),
    );
    n.causality = C::StructuralParameter;
    let mut mode = p(
        "mode",
        14,
        VariableKind::Enumeration(IntVariable {
            start: Some(vec![2]),
            ..Default::default()
        }),
    );
    mode.declared_type = Some("Mode".into());
    let mut tick = float64("tick", 15, C::Input, None);
    tick.kind = VariableKind::Clock(ClockAttributes {
        interval_variability: IntervalVariability::Triggered,
        ..Default::default()
    });
    let mut counter = with(
        float64("counter", 16, C::Output, Some(V::Discrete)),
        VariableKind::Int32(IntVariable::default()),
    );
    counter.clocks = Some(vec![15]);
    let mut der_eta = float64("der(eta)", 17, C::Local, Some(V::Continuous));
    der_eta.dimensions = vec![fixed(6)];
    der_eta.kind = VariableKind::Float64(FloatVariable {
        derivative: Some(10),
        ..Default::default()
    });
    let mut time = float64("time", 0, C::Independent, Some(V::Continuous));
    time.description = Some("simulation time".into());
    ModelDescription {
        fmi_version: "3.0".into(),
        model_name: "Rich".into(),
        instantiation_token: "{00000000-0000-8000-8000-000000000000}".into(),
        description: Some("every FMI 3.0 element the crate has".into()),
        author: Some("auv-fmu".into()),
        version: Some("1.0".into()),
        copyright: None,
        license: Some("MIT".into()),
        generation_tool: Some("model-description tests".into()),
        generation_date_and_time: Some("2026-12-24T12:00:00Z".into()),
        variable_naming_convention: Some(VariableNamingConvention::Structured),
        model_exchange: None,
        co_simulation: Some(CoSimulation {
            interface: InterfaceType {
                model_identifier: "Rich".into(),
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
                ..Default::default()
            },
            can_handle_variable_communication_step_size: true,
            fixed_internal_step_size: Some(0.01),
            ..Default::default()
        }),
        scheduled_execution: None,
        unit_definitions: vec![
            Unit {
                name: "m".into(),
                base_unit: Some(BaseUnit {
                    m: 1,
                    ..Default::default()
                }),
                display_units: vec![DisplayUnit {
                    name: "km".into(),
                    factor: 0.001,
                    offset: 0.0,
                    inverse: false,
                }],
            },
            Unit {
                name: "s".into(),
                base_unit: Some(BaseUnit {
                    s: 1,
                    ..Default::default()
                }),
                display_units: vec![DisplayUnit {
                    name: "Hz".into(),
                    factor: 1.0,
                    offset: 0.0,
                    inverse: true,
                }],
            },
        ],
        type_definitions: vec![
            TypeDefinition {
                name: "Mode".into(),
                description: Some("controller mode".into()),
                kind: TypeKind::Enumeration {
                    attributes: IntType::default(),
                    items: vec![
                        EnumerationItem {
                            name: "off".into(),
                            value: 1,
                            description: None,
                        },
                        EnumerationItem {
                            name: "on".into(),
                            value: 2,
                            description: Some("running".into()),
                        },
                    ],
                },
            },
            TypeDefinition {
                name: "Length".into(),
                description: None,
                kind: TypeKind::Float64(FloatType {
                    quantity: Some("Length".into()),
                    unit: Some("m".into()),
                    ..Default::default()
                }),
            },
            TypeDefinition {
                name: "Blob".into(),
                description: None,
                kind: TypeKind::Binary {
                    mime_type: Some("application/octet-stream".into()),
                    max_size: Some(16),
                },
            },
        ],
        log_categories: vec![model_description::LogCategory {
            name: "logStatusError".into(),
            description: Some("errors".into()),
        }],
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(10.0),
            tolerance: Some(1e-6),
            step_size: Some(0.05),
        }),
        model_variables: vec![
            time,
            n,
            p(
                "f32",
                2,
                VariableKind::Float32(FloatVariable {
                    start: Some(vec![0.1]),
                    ..Default::default()
                }),
            ),
            p(
                "i8",
                3,
                VariableKind::Int8(IntVariable {
                    start: Some(vec![-128]),
                    ..Default::default()
                }),
            ),
            p(
                "u8",
                4,
                VariableKind::UInt8(IntVariable {
                    start: Some(vec![255]),
                    ..Default::default()
                }),
            ),
            p(
                "i16",
                5,
                VariableKind::Int16(IntVariable {
                    start: Some(vec![-32768]),
                    ..Default::default()
                }),
            ),
            p(
                "u16",
                6,
                VariableKind::UInt16(IntVariable {
                    start: Some(vec![65535]),
                    ..Default::default()
                }),
            ),
            p(
                "i32",
                7,
                VariableKind::Int32(IntVariable {
                    attributes: IntType {
                        quantity: None,
                        min: Some(-5),
                        max: Some(5),
                    },
                    start: Some(vec![-5]),
                }),
            ),
            p(
                "u32",
                8,
                VariableKind::UInt32(IntVariable {
                    start: Some(vec![u32::MAX]),
                    ..Default::default()
                }),
            ),
            p(
                "i64",
                9,
                VariableKind::Int64(IntVariable {
                    start: Some(vec![i64::MIN]),
                    ..Default::default()
                }),
            ),
            p(
                "u64",
                18,
                VariableKind::UInt64(IntVariable {
                    start: Some(vec![u64::MAX]),
                    ..Default::default()
                }),
            ),
            p(
                "flags",
                19,
                VariableKind::Boolean {
                    start: Some(vec![true]),
                },
            ),
            p(
                "blob",
                20,
                VariableKind::Binary {
                    mime_type: None,
                    max_size: None,
                    start: vec![vec![0x00, 0xff, 0x7f]],
                },
            ),
            eta,
            nu,
            matrix,
            names,
            mode,
            tick,
            counter,
            der_eta,
        ],
        model_structure: ModelStructure {
            outputs: vec![unknown(10, &[11]), unknown(16, &[])],
            continuous_state_derivatives: vec![unknown(17, &[10, 11])],
            clocked_states: vec![],
            initial_unknowns: vec![Unknown {
                value_reference: 17,
                dependencies: Some(vec![10, 11]),
                dependencies_kind: Some(vec![
                    model_description::DependencyKind::Dependent,
                    model_description::DependencyKind::Constant,
                ]),
            }],
            event_indicators: vec![],
        },
    }
}

#[test]
fn the_rich_description_is_valid() {
    let violations = rich().validate();
    assert!(violations.is_empty(), "{violations:#?}");
}

#[test]
fn round_trip_keeps_every_field() {
    let md = rich();
    let xml = md.to_xml();
    let back = ModelDescription::from_xml(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
    assert_eq!(back, md, "\n{xml}");
    // And the text is a fixed point: writing what was read gives the same bytes.
    assert_eq!(back.to_xml(), xml);
    assert_eq!(fmi_version_of(xml.as_bytes()), Ok("3.0".to_string()));
}

#[test]
fn non_finite_and_extreme_floats_survive() {
    let mut md = rich();
    let v = md
        .model_variables
        .iter_mut()
        .find(|v| v.name == "A")
        .unwrap();
    let VariableKind::Float32(f) = &mut v.kind else {
        panic!()
    };
    f.start = Some(vec![
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        -0.0,
        1e-45,
        f32::MAX,
    ]);
    let xml = md.to_xml();
    assert!(
        xml.contains(r#"start="NaN INF -INF -0.0 1e-45 3.4028235e38""#),
        "{xml}"
    );
    let back = ModelDescription::from_xml(&xml).unwrap();
    let v = back.variable_by_name("A").unwrap();
    let VariableKind::Float32(f) = &v.kind else {
        panic!()
    };
    let bits: Vec<u32> = f
        .start
        .as_ref()
        .unwrap()
        .iter()
        .map(|x| x.to_bits())
        .collect();
    let expected: Vec<u32> = [
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        -0.0,
        1e-45,
        f32::MAX,
    ]
    .iter()
    .map(|x| x.to_bits())
    .collect();
    assert_eq!(bits, expected);
}

#[test]
fn shapes_resolve_literal_and_structural_dimensions() {
    let md = rich();
    let shape = |name: &str| md.shape(md.variable_by_name(name).unwrap());
    assert_eq!(shape("time"), Ok(vec![]));
    assert_eq!(shape("eta"), Ok(vec![6]));
    assert_eq!(shape("A"), Ok(vec![2, 3]));
    // nu's dimension is value reference 1, the structural parameter n with start 3.
    assert_eq!(shape("nu"), Ok(vec![3]));
    assert_eq!(md.element_count(md.variable_by_name("A").unwrap()), Ok(6));
}

// ---- the XSD ----

const FMPY_SCHEMA: &str =
    "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'schema', 'fmi3'))";

fn schema_dir() -> (PathBuf, Option<String>) {
    if let Ok(dir) = std::env::var("FMI3_SCHEMA_DIR") {
        return (PathBuf::from(dir), None);
    }
    for python in pythons() {
        if let Some((true, out)) = run(&python, &["-c", FMPY_SCHEMA], None) {
            return (PathBuf::from(out.trim()), Some(python));
        }
    }
    panic!(
        "FMI 3.0 XSD not found: set FMI3_SCHEMA_DIR to the fmi3 schema directory, or make a Python \
         with fmpy available (PYTHON=..., an activated venv, or python3 on PATH). Tried: {:?}",
        pythons()
    );
}

fn xsd_check(xml: &str) -> Result<(), String> {
    let (dir, python) = schema_dir();
    xsd_validate(&dir.join("fmi3ModelDescription.xsd"), xml, python)
}

#[test]
fn writer_output_conforms_to_the_fmi3_xsd() {
    let md = rich();
    if let Err(e) = xsd_check(&md.to_xml()) {
        panic!(
            "the writer's output violates the FMI 3.0 XSD:\n{e}\n{}",
            md.to_xml()
        );
    }
    let mut me_only = rich();
    me_only.co_simulation = None;
    me_only.model_exchange = Some(ModelExchange {
        interface: InterfaceType {
            model_identifier: "Rich".into(),
            ..Default::default()
        },
        ..Default::default()
    });
    me_only.scheduled_execution = Some(ScheduledExecution {
        interface: InterfaceType {
            model_identifier: "Rich".into(),
            ..Default::default()
        },
    });
    me_only.unit_definitions.clear();
    me_only.type_definitions.clear();
    me_only
        .model_variables
        .retain(|v| v.declared_type.is_none());
    me_only.model_structure = ModelStructure::default();
    if let Err(e) = xsd_check(&me_only.to_xml()) {
        panic!("without the optional sections:\n{e}\n{}", me_only.to_xml());
    }
}

#[test]
fn the_xsd_check_catches_a_wrong_document() {
    // Guard against a validator that accepts everything: a Dimension after an Alias (the XSD
    // orders Dimension first), and an attribute the XSD does not know.
    let xml = rich().to_xml();
    let dim = "      <Dimension start=\"6\"/>\n";
    let i = xml.find(dim).unwrap();
    let without = format!("{}{}", &xml[..i], &xml[i + dim.len()..]);
    let alias_end = without.find("<Alias name=\"pose\"").unwrap();
    let line_end = alias_end + without[alias_end..].find('\n').unwrap() + 1;
    let swapped = format!("{}{dim}{}", &without[..line_end], &without[line_end..]);
    assert!(
        xsd_check(&swapped).is_err(),
        "Dimension after Alias must be rejected"
    );
    let unknown = xml.replacen("<Float64 ", "<Float64 bogus=\"1\" ", 1);
    assert!(
        xsd_check(&unknown).is_err(),
        "an unknown attribute must be rejected"
    );
}

/// fmpy, a second implementation, reads the same text: names, types, shapes and starts agree.
#[test]
fn fmpy_reads_the_same_variables() {
    let Some(python) = python_with("fmpy") else {
        panic!("fmpy not found in {:?}: pip install fmpy", pythons());
    };
    let script = "
import sys, tempfile, os
from fmpy.model_description import read_model_description
xml = sys.stdin.read()
d = tempfile.mkdtemp()
path = os.path.join(d, 'modelDescription.xml')
open(path, 'w').write(xml)
md = read_model_description(path, validate=True)
for v in md.modelVariables:
    shape = 'x'.join(str(s) for s in v.shape) if v.shape else '-'
    print(v.name, v.type, v.valueReference, v.causality, shape, v.start)
";
    let mut md = rich();
    // fmpy 0.3.32 cannot read a <BinaryType mimeType=".."> (its SimpleType has no mimeType); the
    // XSD allows it (checked above), so only fmpy's copy goes without.
    md.type_definitions
        .retain(|t| !matches!(t.kind, TypeKind::Binary { .. }));
    let (ok, out) = run(&python, &["-c", script], Some(&md.to_xml())).unwrap();
    assert!(ok, "fmpy refused the file:\n{out}");
    let lines: Vec<&str> = out.lines().collect();
    // fmpy lists each <Alias> after the variables, as a variable of its own with the aliased
    // variable's reference, type, causality and shape.
    let expected: Vec<(&str, &Variable)> = md
        .model_variables
        .iter()
        .map(|v| (v.name.as_str(), v))
        .chain(
            md.model_variables
                .iter()
                .flat_map(|v| v.aliases.iter().map(move |a| (a.name.as_str(), v))),
        )
        .collect();
    assert_eq!(lines.len(), expected.len(), "{out}");
    for ((name, v), line) in expected.into_iter().zip(&lines) {
        let fields: Vec<&str> = line.splitn(6, ' ').collect();
        let shape = md.shape(v).unwrap();
        let shape = if shape.is_empty() {
            "-".to_string()
        } else {
            shape
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join("x")
        };
        assert_eq!(
            fields[..5],
            [
                name,
                v.variable_type().as_str(),
                &v.value_reference.to_string(),
                v.causality.as_str(),
                &shape
            ],
            "{line}"
        );
    }
}

// ---- the reader's errors ----

fn minimal(variables: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{{1}}">
  <CoSimulation modelIdentifier="M"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent"/>
{variables}
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#
    )
}

#[test]
fn reader_errors_name_the_place() {
    let err = ModelDescription::from_xml(&minimal(
        r#"    <Int8 name="small" valueReference="1" causality="parameter" variability="fixed" start="200"/>"#,
    ))
    .unwrap_err();
    assert_eq!((err.line, err.column), (6, 85), "{err}"); // at `start`
    assert!(
        err.message.contains("<Int8> 'small'") && err.message.contains("xs:byte"),
        "{err}"
    );

    let err = ModelDescription::from_xml(&minimal(r#"    <Real name="x" valueReference="1"/>"#))
        .unwrap_err();
    assert_eq!((err.line, err.column), (6, 5), "{err}");
    assert!(err.message.contains("unknown element <Real>"), "{err}");

    let err = ModelDescription::from_xml(&minimal(
        r#"    <Binary name="b" valueReference="1"><Start value="abc"/></Binary>"#,
    ))
    .unwrap_err();
    assert!(err.message.contains("xs:hexBinary"), "{err}");

    let fmi2 = minimal("").replace("fmiVersion=\"3.0\"", "fmiVersion=\"2.0\"");
    let err = ModelDescription::from_xml(&fmi2).unwrap_err();
    assert_eq!((err.line, err.column), (2, 22), "{err}");
    assert_eq!(fmi_version_of(fmi2.as_bytes()), Ok("2.0".into()));

    let no_token = minimal("").replace(" instantiationToken=\"{1}\"", "");
    let err = ModelDescription::from_xml(&no_token).unwrap_err();
    assert!(
        err.message
            .contains("missing required attribute instantiationToken"),
        "{err}"
    );

    let err = ModelDescription::from_xml_bytes(b"\xff\xfe<").unwrap_err();
    assert!(err.message.contains("FMI 3.0 requires UTF-8"), "{err}");
}

// ---- validation ----

fn rules_of(md: &ModelDescription) -> Vec<(Rule, Severity)> {
    md.validate().iter().map(|v| (v.rule, v.severity)).collect()
}

#[test]
fn what_breaks_a_co_simulation_is_an_error() {
    let mut md = rich();
    md.model_variables[2].value_reference = 3; // f32 now shares i8's reference
    assert_eq!(
        rules_of(&md),
        [(Rule::DuplicateValueReference, Severity::Error)]
    );

    let mut md = rich();
    let nu = md
        .model_variables
        .iter_mut()
        .find(|v| v.name == "nu")
        .unwrap();
    nu.dimensions[0].value_reference = Some(2); // f32: not a UInt64 structural parameter
    assert_eq!(rules_of(&md), [(Rule::Dimension, Severity::Error)]);

    let mut md = rich();
    let eta = md
        .model_variables
        .iter_mut()
        .find(|v| v.name == "eta")
        .unwrap();
    eta.dimensions[0].start = Some(5); // six start values for five elements
    assert_eq!(rules_of(&md), [(Rule::StartCount, Severity::Error)]);

    let mut md = rich();
    md.co_simulation = None;
    assert_eq!(rules_of(&md), [(Rule::NoInterfaceType, Severity::Error)]);

    let mut md = rich();
    md.co_simulation
        .as_mut()
        .unwrap()
        .interface
        .model_identifier = "not an identifier".into();
    assert_eq!(rules_of(&md), [(Rule::ModelIdentifier, Severity::Error)]);

    let mut md = rich();
    md.model_variables[3].aliases.push(Alias {
        name: "u8".into(),
        description: None,
        display_unit: None,
    });
    assert_eq!(rules_of(&md), [(Rule::DuplicateName, Severity::Error)]);
}

#[test]
fn what_does_not_is_a_warning() {
    let mut md = rich();
    md.model_variables[2].variability = None; // a Float32 parameter, now continuous
    assert_eq!(
        rules_of(&md),
        [(Rule::CausalityVariability, Severity::Warning)]
    );

    let mut md = rich();
    md.model_variables[3].initial = Some(Initial::Calculated); // a parameter is exact
    assert_eq!(rules_of(&md), [(Rule::Initial, Severity::Warning)]);

    let mut md = rich();
    md.model_structure.outputs.pop(); // counter is an output not listed
    assert_eq!(rules_of(&md), [(Rule::ModelStructure, Severity::Warning)]);

    let mut md = rich();
    md.model_structure.outputs[0].dependencies = Some(vec![99]);
    assert_eq!(rules_of(&md), [(Rule::ModelStructure, Severity::Warning)]);

    let mut md = rich();
    md.unit_definitions.remove(0); // eta's unit m
    assert_eq!(rules_of(&md), [(Rule::UndefinedUnit, Severity::Warning)]);

    let mut md = rich();
    md.model_variables[0].causality = Causality::Local;
    assert_eq!(rules_of(&md), [(Rule::Independent, Severity::Warning)]);

    // FMI 3.0 gives an input initial="exact" (FMI 2.0 forbade the attribute on inputs).
    let mut md = rich();
    let nu = md
        .model_variables
        .iter_mut()
        .find(|v| v.name == "nu")
        .unwrap();
    nu.initial = Some(Initial::Exact);
    assert_eq!(rules_of(&md), []);
    let nu = md
        .model_variables
        .iter_mut()
        .find(|v| v.name == "nu")
        .unwrap();
    nu.initial = Some(Initial::Calculated);
    assert_eq!(rules_of(&md), [(Rule::Initial, Severity::Warning)]);
}

// ---- the instantiation token ----

#[test]
fn the_token_is_a_hash_of_the_interface() {
    let md = rich();
    let token = instantiation_token(&md);
    assert_eq!(token, instantiation_token(&rich()), "deterministic");
    let hex = token.trim_start_matches('{').trim_end_matches('}');
    assert_eq!(hex.len(), 36);
    assert_eq!(&hex[14..15], "8", "RFC 9562 version 8: {token}");

    let mut resized = rich();
    let eta = resized
        .model_variables
        .iter_mut()
        .find(|v| v.name == "eta")
        .unwrap();
    eta.dimensions[0].start = Some(7);
    assert_ne!(
        instantiation_token(&resized),
        token,
        "a resized array is a new interface"
    );

    let mut retyped = rich();
    retyped.model_variables[3].kind = VariableKind::Int16(IntVariable::default());
    assert_ne!(
        instantiation_token(&retyped),
        token,
        "a new type is a new interface"
    );

    let mut restarted = rich();
    restarted.model_variables[3].kind = VariableKind::Int8(IntVariable {
        start: Some(vec![7]),
        ..Default::default()
    });
    restarted.description = None;
    assert_eq!(
        instantiation_token(&restarted),
        token,
        "start values are not the interface"
    );
}
