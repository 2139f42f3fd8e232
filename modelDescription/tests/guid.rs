//! interface_guid: a known value computed by an independent implementation, and its properties.
mod common;

use model_description::*;

const FEEDTHROUGH: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Feedthrough" guid="{0}">
  <CoSimulation modelIdentifier="Feedthrough"/>
  <UnitDefinitions><Unit name="m"/><Unit name="rad"/></UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle"><Real unit="rad"/></SimpleType>
    <SimpleType name="Mode"><Enumeration><Item name="A" value="1"/><Item name="B" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="in" valueReference="0" causality="input" description="ignored"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="out" valueReference="1" causality="output"><Real declaredType="Angle"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="0" causality="parameter" variability="fixed"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <ScalarVariable name="ünï" valueReference="2" variability="discrete"><Boolean/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2" dependencies="1"/></Outputs></ModelStructure>
</fmiModelDescription>
"#;

/// Expected value from a separate Python implementation of the documented canonical encoding
/// (length-prefixed fields, SHA-256, first 16 bytes, UUID version 8 / RFC variant bits):
///
/// ```text
/// python3 - <<'PY'
/// import hashlib
/// def f(s): b = s.encode(); return str(len(b)).encode() + b":" + b
/// fields = ["auv-fmu interface v1", "2.0", "Feedthrough", "4",
///   "in", "0", "Real", "input", "continuous", "", "m",
///   "out", "1", "Real", "output", "continuous", "Angle", "rad",
///   "mode", "0", "Enumeration", "parameter", "fixed", "Mode", "", "2", "A", "1", "B", "2",
///   "ünï", "2", "Boolean", "local", "discrete", "", ""]
/// d = bytearray(hashlib.sha256(b"".join(f(x) for x in fields)).digest()[:16])
/// d[6] = (d[6] & 0x0f) | 0x80; d[8] = (d[8] & 0x3f) | 0x80
/// h = d.hex(); print("{%s-%s-%s-%s-%s}" % (h[:8], h[8:12], h[12:16], h[16:20], h[20:]))
/// PY
/// ```
const FEEDTHROUGH_GUID: &str = "{956cef82-5d06-803a-9e8d-38e626d42b7a}";

fn feedthrough() -> ModelDescription {
    ModelDescription::from_xml(FEEDTHROUGH).unwrap()
}

#[test]
fn matches_the_independent_implementation() {
    assert_eq!(interface_guid(&feedthrough()), FEEDTHROUGH_GUID);
}

#[test]
fn has_the_guid_form() {
    let g = interface_guid(&common::rich());
    let groups: Vec<&str> = g
        .trim_start_matches('{')
        .trim_end_matches('}')
        .split('-')
        .collect();
    assert!(g.starts_with('{') && g.ends_with('}'), "{g}");
    assert_eq!(
        groups.iter().map(|s| s.len()).collect::<Vec<_>>(),
        [8, 4, 4, 4, 12]
    );
    assert!(groups.iter().all(|s| s
        .chars()
        .all(|c| c.is_ascii_hexdigit() && !c.is_ascii_uppercase())));
    assert!(groups[2].starts_with('8'), "version 8: {g}");
    assert!("89ab".contains(&groups[3][..1]), "RFC variant: {g}");
}

#[test]
fn unchanged_by_what_is_not_interface() {
    let base = interface_guid(&common::rich());
    let mut md = common::rich();
    md.description = Some("other".into());
    md.guid = "{whatever}".into();
    md.model_variables[4].description = Some("a new description".into());
    let VariableKind::Real(k) = &mut md.model_variables[5].kind else {
        panic!()
    };
    k.start = Some(123.0);
    k.max = Some(1e9);
    md.default_experiment = None;
    md.co_simulation.as_mut().unwrap().can_interpolate_inputs = true;
    md.model_structure.initial_unknowns.clear();
    assert_eq!(interface_guid(&md), base);
    // And it survives the XML round trip (the GUID of a file read back is the same).
    assert_eq!(
        interface_guid(&ModelDescription::from_xml(&md.to_xml()).unwrap()),
        base
    );
}

#[test]
fn changes_with_the_interface() {
    let base = interface_guid(&common::rich());
    let mut changed: Vec<(&str, ModelDescription)> = Vec::new();
    let mut md = common::rich();
    md.model_variables.push(common::real(
        "extra",
        99,
        Causality::Output,
        Variability::Continuous,
        Default::default(),
    ));
    changed.push(("variable added", md));
    let mut md = common::rich();
    md.model_variables.pop();
    changed.push(("variable removed", md));
    let mut md = common::rich();
    md.model_variables[4].name = "y2".into();
    changed.push(("variable renamed", md));
    let mut md = common::rich();
    md.model_variables[4].value_reference = 40;
    changed.push(("value reference", md));
    let mut md = common::rich();
    md.model_variables[4].causality = Causality::Local;
    changed.push(("causality", md));
    let mut md = common::rich();
    md.model_variables[5].variability = Variability::Tunable;
    changed.push(("variability", md));
    let mut md = common::rich();
    let VariableKind::Real(y) = &mut md.model_variables[4].kind else {
        panic!()
    };
    y.unit = Some("rad".into());
    changed.push(("unit", md));
    let mut md = common::rich();
    let SimpleTypeKind::Enumeration { items, .. } = &mut md.type_definitions[4].kind else {
        panic!()
    };
    items[1].value = 3;
    changed.push(("enumeration item value", md));
    let mut md = common::rich();
    md.model_variables[8].kind = VariableKind::Integer(IntegerAttributes {
        start: Some(1),
        ..Default::default()
    });
    changed.push(("base type", md));
    let mut md = common::rich();
    md.model_variables.swap(4, 5);
    changed.push(("order", md));
    let mut md = common::rich();
    md.model_name = "Other".into();
    changed.push(("model name", md));
    let mut guids = std::collections::BTreeSet::from([base.clone()]);
    for (what, md) in &changed {
        let g = interface_guid(md);
        assert_ne!(g, base, "{what} must change the GUID");
        assert!(guids.insert(g), "{what} collides with another change");
    }
}

#[test]
fn the_unit_of_the_declared_type_counts() {
    // u (declaredType Angle, unit rad) without its own unit inherits Angle's: same effective unit,
    // same GUID; then changing Angle's unit changes u's and the GUID.
    let mut md = common::rich();
    let base = interface_guid(&md);
    let VariableKind::Real(u) = &mut md.model_variables[1].kind else {
        panic!()
    };
    u.unit = None;
    assert_eq!(interface_guid(&md), base);
    let SimpleTypeKind::Real { unit, .. } = &mut md.type_definitions[0].kind else {
        panic!()
    };
    *unit = Some("m".into());
    assert_ne!(interface_guid(&md), base);
}

#[test]
fn field_boundaries_cannot_be_imitated() {
    // "ab" + "c" and "a" + "bc" as name/unit must not hash alike (length-prefixed fields).
    let mut a = feedthrough();
    let mut b = feedthrough();
    a.model_variables[0].name = "ab".into();
    b.model_variables[0].name = "a".into();
    let (VariableKind::Real(ra), VariableKind::Real(rb)) = (
        &mut a.model_variables[0].kind,
        &mut b.model_variables[0].kind,
    ) else {
        panic!()
    };
    ra.declared_type = Some("c".into());
    rb.declared_type = Some("bc".into());
    assert_ne!(interface_guid(&a), interface_guid(&b));
}
