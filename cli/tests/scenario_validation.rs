//! Scenario validation: every mistake gives an error naming the file and the key; an unconnected input
//! is a warning. The model descriptions are parsed from XML here; no FMU is loaded.
mod common;

use std::path::Path;

use cosim::scenario::{resolve, Overrides, Resolved, Scenario, ScenarioError, SettingValue};
use model_description::ModelDescription;

const VEHICLE: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Vehicle" guid="{0}" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="vehicle"/>
  <TypeDefinitions>
    <SimpleType name="Kind"><Enumeration><Item name="slow" value="1"/><Item name="fast" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="cmd[1]" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="cmd[2]" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="0" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="pos[1]" valueReference="2" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="pos[2]" valueReference="3" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="pos[3]" valueReference="4" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="count" valueReference="1" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="gains[1]" valueReference="5" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="gains[2]" valueReference="6" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="gains[3]" valueReference="7" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="grid[1,1]" valueReference="8" causality="parameter" variability="fixed"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="grid[1,2]" valueReference="9" causality="parameter" variability="fixed"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="grid[2,1]" valueReference="10" causality="parameter" variability="fixed"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="grid[2,2]" valueReference="11" causality="parameter" variability="fixed"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="2" causality="parameter" variability="fixed"><Integer start="1" min="0" max="10"/></ScalarVariable>
    <ScalarVariable name="kind" valueReference="3" causality="parameter" variability="fixed"><Enumeration declaredType="Kind" start="1"/></ScalarVariable>
    <ScalarVariable name="verbose" valueReference="0" causality="parameter" variability="fixed"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed"><String start="x"/></ScalarVariable>
    <ScalarVariable name="mass" valueReference="12" causality="parameter" variability="fixed"><Real start="1" min="0"/></ScalarVariable>
    <ScalarVariable name="g" valueReference="13" causality="local" variability="constant"><Real start="9.81"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/><Unknown index="5" dependencies=""/><Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies=""/><Unknown index="5" dependencies=""/><Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

fn models() -> (ModelDescription, ModelDescription) {
    let vehicle = ModelDescription::from_xml(VEHICLE).expect("the test model description parses");
    vehicle
        .validate()
        .expect("the test model description is valid");
    let first_order = ModelDescription::from_xml(&common::first_order_xml()).unwrap();
    (vehicle, first_order)
}

/// Units whose fmu is "vehicle.fmu" get the Vehicle description, the others FirstOrder.
fn check(text: &str) -> Result<Resolved, ScenarioError> {
    let (vehicle, first_order) = models();
    let scenario = Scenario::parse(Path::new("test.toml"), text)?;
    let models: Vec<&ModelDescription> = scenario
        .file
        .units
        .values()
        .map(|u| {
            if u.fmu == Path::new("vehicle.fmu") {
                &vehicle
            } else {
                &first_order
            }
        })
        .collect();
    resolve(&scenario, &models, Overrides::default())
}

const UNITS: &str = r#"
[units.car]
fmu = "vehicle.fmu"
[units.f]
fmu = "fo.fmu"
"#;

fn scenario(top: &str, extra: &str) -> String {
    format!("stop_time = 1.0\nstep = 0.1\n{top}\n{UNITS}\n{extra}")
}

fn error(top: &str, extra: &str) -> ScenarioError {
    match check(&scenario(top, extra)) {
        Ok(_) => panic!("accepted, but must be refused:\n{}", scenario(top, extra)),
        Err(error) => error,
    }
}

fn assert_error(top: &str, extra: &str, key: &str, message: &str) {
    let error = error(top, extra);
    assert_eq!(error.file, Path::new("test.toml"));
    assert_eq!(error.key, key, "{error}");
    assert!(
        error.message.contains(message),
        "expected `{message}` in: {error}"
    );
}

#[test]
fn a_good_scenario_resolves_to_value_references() {
    let resolved = check(&scenario(
        r#"connections = ["f.y -> car.cmd[2]", "car.pos[1] -> f.u"]
record = ["car.pos", "f.y", "car.count"]"#,
        r#"[units.car.parameters]
gains = [1.5, 2, 3]
grid = [[1, 2], [3, 4]]
n = 7
kind = "fast"
verbose = true
label = "hello"
[units.car.start]
cmd = [0.5, 0.25]
"#,
    ))
    .unwrap();
    let car = &resolved.units[0];
    let by_label: Vec<(&str, u32, &SettingValue)> = car
        .settings
        .iter()
        .map(|s| (s.label.as_str(), s.value_reference, &s.value))
        .collect();
    assert!(by_label.contains(&("car.gains[2]", 6, &SettingValue::Real(2.0))));
    assert!(by_label.contains(&("car.grid[2,1]", 10, &SettingValue::Real(3.0))));
    assert!(by_label.contains(&("car.grid[1,2]", 9, &SettingValue::Real(2.0))));
    assert!(by_label.contains(&("car.n", 2, &SettingValue::Integer(7))));
    assert!(by_label.contains(&("car.kind", 3, &SettingValue::Integer(2))));
    assert!(by_label.contains(&("car.verbose", 0, &SettingValue::Boolean(true))));
    assert!(by_label.contains(&("car.label", 0, &SettingValue::String("hello".into()))));
    assert!(by_label.contains(&("car.cmd[1]", 0, &SettingValue::Real(0.5))));
    assert_eq!(resolved.connections.len(), 2);
    assert_eq!(resolved.connections[0].from.label, "f.y");
    assert_eq!(resolved.connections[0].to.value_reference, 1);
    let columns: Vec<&str> = resolved.record.iter().map(|p| p.label.as_str()).collect();
    assert_eq!(
        columns,
        ["car.pos[1]", "car.pos[2]", "car.pos[3]", "f.y", "car.count"]
    );
    // cmd[1] and mode of car are not connected: one warning for the unit.
    assert_eq!(resolved.warnings.len(), 1, "{:?}", resolved.warnings);
    assert!(resolved.warnings[0]
        .contains("unit `car`: inputs not connected, kept at their start value: cmd[1], mode"));
}

#[test]
fn families_connect_element_by_element() {
    let (vehicle, _) = models();
    let text = "stop_time = 1.0\nstep = 0.1\nconnections = [\"a.pos -> b.pos\"]\n\
                [units.a]\nfmu = \"vehicle.fmu\"\n[units.b]\nfmu = \"vehicle.fmu\"\n";
    let scenario = Scenario::parse(Path::new("test.toml"), text).unwrap();
    let error = resolve(&scenario, &[&vehicle, &vehicle], Overrides::default()).unwrap_err();
    assert!(
        error
            .message
            .contains("`b.pos[1]` is an output; a connection's target must be an input"),
        "{error}"
    );

    assert_error(
        r#"connections = ["car.pos -> car.cmd"]"#,
        "",
        "connections[0] (`car.pos -> car.cmd`)",
        "the families differ in size or indices: `car.pos` has 3 elements, `car.cmd` has 2",
    );
    assert_error(
        r#"connections = ["car.pos -> f.u"]"#,
        "",
        "connections[0] (`car.pos -> f.u`)",
        "one side is a family",
    );
}

#[test]
fn unknown_units_and_variables() {
    assert_error(
        r#"connections = ["boat.y -> f.u"]"#,
        "",
        "connections[0] (`boat.y -> f.u`)",
        "unknown unit `boat` (units: car, f)",
    );
    assert_error(
        r#"connections = ["f.yy -> car.cmd[1]"]"#,
        "",
        "connections[0] (`f.yy -> car.cmd[1]`)",
        "unit `f` has no variable `yy`",
    );
    assert_error(
        r#"connections = ["f.y car.cmd[1]"]"#,
        "",
        "connections[0] (`f.y car.cmd[1]`)",
        "expected `unit.variable -> unit.variable`",
    );
    assert_error(
        r#"record = ["f"]"#,
        "",
        "record[0] (`f`)",
        "is not of the form unit.variable",
    );
    assert_error(
        "",
        "[units.car.parameters]\ngainz = [1, 2, 3]\n",
        "units.car.parameters.gainz",
        "unit `car` has no variable `gainz` (similar: gains)",
    );
}

#[test]
fn causality_and_type_mismatches() {
    assert_error(
        r#"connections = ["f.u -> car.cmd[1]"]"#,
        "",
        "connections[0] (`f.u -> car.cmd[1]`)",
        "`f.u` is an input; a connection's source must be an output",
    );
    assert_error(
        r#"connections = ["f.y -> car.mass"]"#,
        "",
        "connections[0] (`f.y -> car.mass`)",
        "`car.mass` is a parameter; a connection's target must be an input",
    );
    assert_error(
        r#"connections = ["car.count -> f.u"]"#,
        "",
        "connections[0] (`car.count -> f.u`)",
        "type mismatch: `car.count` is Integer, `f.u` is Real",
    );
    assert_error(
        r#"connections = ["f.y -> car.mode"]"#,
        "",
        "connections[0] (`f.y -> car.mode`)",
        "type mismatch: `f.y` is Real, `car.mode` is Integer",
    );
}

#[test]
fn an_input_connected_twice() {
    assert_error(
        r#"connections = ["f.y -> car.cmd[1]", "f.ku -> car.cmd"]"#,
        "",
        "connections[1] (`f.ku -> car.cmd`)",
        "one side is a family",
    );
    assert_error(
        r#"connections = ["f.y -> car.cmd[1]", "f.ku -> car.cmd[1]"]"#,
        "",
        "connections[1] (`f.ku -> car.cmd[1]`)",
        "input `car.cmd[1]` is already connected by connections[0] (`f.y -> car.cmd[1]`)",
    );
}

#[test]
fn values_of_the_wrong_type_or_range() {
    let p = "units.car.parameters";
    assert_error(
        "",
        &format!("[{p}]\nmass = \"heavy\"\n"),
        &format!("{p}.mass"),
        "wrong type for `mass` (Real): expected a number, got a string",
    );
    assert_error(
        "",
        &format!("[{p}]\nn = 2.5\n"),
        &format!("{p}.n"),
        "wrong type for `n` (Integer): expected an integer, got a float",
    );
    assert_error(
        "",
        &format!("[{p}]\nn = 11\n"),
        &format!("{p}.n"),
        "11 is outside the range of `n`: [0, 10]",
    );
    assert_error(
        "",
        &format!("[{p}]\nmass = -1\n"),
        &format!("{p}.mass"),
        "-1 is outside the range of `mass`: [0, inf]",
    );
    assert_error(
        "",
        &format!("[{p}]\nverbose = 1\n"),
        &format!("{p}.verbose"),
        "expected true or false, got an integer",
    );
    assert_error(
        "",
        &format!("[{p}]\nkind = \"medium\"\n"),
        &format!("{p}.kind"),
        "`medium` is not an item of `kind` (Kind: 1 = slow, 2 = fast)",
    );
    assert_error(
        "",
        &format!("[{p}]\nkind = 3\n"),
        &format!("{p}.kind"),
        "3 is not an item of `kind`",
    );
    assert_error(
        "",
        &format!("[{p}]\ngains = [1, 2]\n"),
        &format!("{p}.gains"),
        "`gains` is a family of 3 elements (gains[…], shape 3); give an array of 3 values",
    );
    assert_error(
        "",
        &format!("[{p}]\ngains = 1.0\n"),
        &format!("{p}.gains"),
        "give an array of 3 values",
    );
    assert_error(
        "",
        &format!("[{p}]\ngrid = [1, 2, 3, 4]\n"),
        &format!("{p}.grid"),
        "give nested arrays of shape 2×2",
    );
    assert_error(
        "",
        &format!("[{p}]\nmass = [1]\n"),
        &format!("{p}.mass"),
        "`mass` is a single variable; give one value, not an array",
    );
    assert_error(
        "",
        &format!("[{p}]\ngains = [1, \"x\", 3]\n"),
        &format!("{p}.gains"),
        "wrong type for `gains[2]` (Real)",
    );
}

#[test]
fn only_parameters_and_inputs_can_be_set() {
    assert_error(
        "",
        "[units.car.parameters]\npos = [1, 2, 3]\n",
        "units.car.parameters.pos",
        "`pos[1]` is an output (computed by the FMU); it cannot be set",
    );
    assert_error(
        "",
        "[units.car.start]\npos = [1, 2, 3]\n",
        "units.car.start.pos",
        "`pos[1]` is an output (computed by the FMU); it cannot be set",
    );
    assert_error(
        "",
        "[units.car.parameters]\ncmd = [1, 2]\n",
        "units.car.parameters.cmd",
        "`cmd[1]` is an input, not a parameter: give its start value under [units.car.start]",
    );
    assert_error(
        "",
        "[units.car.start]\nmass = 2\n",
        "units.car.start.mass",
        "`mass` is a parameter, not an input: set it under [units.car.parameters]",
    );
    assert_error(
        "",
        "[units.car.parameters]\ng = 9.8\n",
        "units.car.parameters.g",
        "`g` is a constant; it cannot be set",
    );
}

#[test]
fn times_and_file_syntax() {
    let (vehicle, first_order) = models();
    let parse = |text: &str| Scenario::parse(Path::new("test.toml"), text);
    let error = parse("stop_time = 1\n[units.f]\nfmu = \"fo.fmu\"\nunknown = 3\n").unwrap_err();
    assert!(error.message.contains("unknown field `unknown`"), "{error}");
    let error = parse("stop_time = [\n").unwrap_err();
    assert!(error.to_string().starts_with("test.toml: "), "{error}");

    let run = |text: &str, overrides: Overrides| {
        let scenario = parse(text).unwrap();
        resolve(&scenario, &[&first_order], overrides)
    };
    let unit = "[units.f]\nfmu = \"fo.fmu\"\n";
    let error = run(&format!("step = 0.1\n{unit}"), Overrides::default()).unwrap_err();
    assert_eq!(error.key, "stop_time");
    assert!(error.message.contains("--stop-time"));
    let error = run(
        &format!("stop_time = 1\nstep = -0.1\n{unit}"),
        Overrides::default(),
    )
    .unwrap_err();
    assert_eq!(
        (error.key.as_str(), error.message.as_str()),
        ("step", "must be a positive number")
    );
    let error = run(
        &format!("start_time = 2\nstop_time = 1\nstep = 0.1\n{unit}"),
        Overrides::default(),
    )
    .unwrap_err();
    assert_eq!(error.key, "stop_time");
    let resolved = run(
        &format!("stop_time = 1\nstep = 0.1\n{unit}"),
        Overrides {
            stop_time: Some(4.0),
            step: Some(0.5),
            ..Overrides::default()
        },
    )
    .unwrap();
    assert_eq!((resolved.stop_time, resolved.step), (4.0, 0.5));
    // 1 / 0.3 is not whole: Vehicle cannot shorten its last step.
    let scenario =
        parse("stop_time = 1\nstep = 0.3\n[units.car]\nfmu = \"vehicle.fmu\"\n").unwrap();
    let error = resolve(&scenario, &[&vehicle], Overrides::default()).unwrap_err();
    assert!(
        error
            .message
            .contains("cannot handle a variable communication step size"),
        "{error}"
    );
    let error = parse("stop_time = 1\n[units.\"a.b\"]\nfmu = \"fo.fmu\"\n").unwrap_err();
    assert_eq!(error.key, "units.a.b");
}

#[test]
fn unknown_log_categories() {
    assert_error("", "[units.f.x]\n", "units.f", "unknown field `x`");
    let error = check(
        "stop_time = 1.0\nstep = 0.1\n[units.f]\nfmu = \"fo.fmu\"\nlog_categories = [\"logAll\"]\n",
    )
    .unwrap_err();
    assert_eq!(error.key, "units.f.log_categories[0]");
    assert!(
        error
            .message
            .contains("`logAll` is not a log category of the FMU"),
        "{error}"
    );
}
