//! Every way the reader rejects a file, each with the 1-based line and column of the culprit.
use model_description::*;

const VALID: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
  <CoSimulation modelIdentifier="M"/>
  <UnitDefinitions><Unit name="m"><BaseUnit m="1"/><DisplayUnit name="cm" factor="100"/></Unit></UnitDefinitions>
  <TypeDefinitions><SimpleType name="E"><Enumeration><Item name="a" value="1"/></Enumeration></SimpleType></TypeDefinitions>
  <LogCategories><Category name="logAll"/></LogCategories>
  <DefaultExperiment stopTime="1"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>
"#;

/// Line and column (1-based, in characters) of the first occurrence of `needle` in `xml`, found by
/// a plain text search: an independent account of where the reader must point.
fn position_of(xml: &str, needle: &str) -> (usize, usize) {
    let offset = xml
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} not in the test input"));
    let before = &xml[..offset];
    let line = before.lines().count() + usize::from(before.ends_with('\n') || before.is_empty());
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line.max(1), before[line_start..].chars().count() + 1)
}

/// Replaces `from` (which must occur) by `to` in the valid document, parses, and returns the error.
fn error_for(from: &str, to: &str) -> (String, ParseError) {
    assert!(VALID.contains(from), "{from:?} not in VALID");
    let xml = VALID.replacen(from, to, 1);
    let err = ModelDescription::from_xml(&xml).expect_err("must be rejected");
    (xml, err)
}

/// Asserts the error message contains `message` and points at the first occurrence of `at`.
fn check(from: &str, to: &str, at: &str, message: &str) {
    let (xml, err) = error_for(from, to);
    assert!(
        err.message.contains(message),
        "message {:?} does not contain {message:?}",
        err.message
    );
    assert_eq!(
        (err.line, err.column),
        position_of(&xml, at),
        "position of {at:?} for {:?}",
        err.message
    );
}

#[test]
fn the_valid_base_document_parses() {
    ModelDescription::from_xml(VALID).unwrap();
}

#[test]
fn position_helper_is_right() {
    // Hand-counted: line 9 is the ScalarVariable, its '<' after four spaces.
    assert_eq!(position_of(VALID, "<ScalarVariable"), (9, 5));
    assert_eq!(position_of(VALID, "<?xml"), (1, 1));
}

#[test]
fn value_reference_not_unsigned() {
    let (xml, err) = error_for(r#"valueReference="0""#, r#"valueReference="-1""#);
    assert_eq!(
        err.message,
        "ScalarVariable 'x': valueReference '-1' is not an unsigned integer (xs:unsignedInt)"
    );
    // Hand count: 4 spaces, `<ScalarVariable ` (16), `name="x" ` (9): valueReference starts in column 30.
    assert_eq!((err.line, err.column), (9, 30));
    assert_eq!((err.line, err.column), position_of(&xml, "valueReference"));
    assert_eq!(
        err.to_string(),
        "modelDescription.xml:9:30: ScalarVariable 'x': valueReference '-1' is not an unsigned integer (xs:unsignedInt)"
    );
}

#[test]
fn value_reference_too_large() {
    check(
        r#"valueReference="0""#,
        r#"valueReference="4294967296""#,
        "valueReference",
        "'4294967296' is not an unsigned integer",
    );
}

#[test]
fn missing_guid() {
    check(
        r#" guid="{g}""#,
        "",
        "<fmiModelDescription",
        "fmiModelDescription: missing required attribute guid",
    );
}

#[test]
fn missing_model_name() {
    check(
        r#" modelName="M""#,
        "",
        "<fmiModelDescription",
        "missing required attribute modelName",
    );
}

#[test]
fn missing_fmi_version() {
    check(
        r#"fmiVersion="2.0" "#,
        "",
        "<fmiModelDescription",
        "missing required attribute fmiVersion",
    );
}

#[test]
fn wrong_fmi_version_says_what_was_found() {
    check(
        r#"fmiVersion="2.0""#,
        r#"fmiVersion="3.0""#,
        "fmiVersion",
        "fmiVersion is '3.0'",
    );
    check(
        r#"fmiVersion="2.0""#,
        r#"fmiVersion="1.0""#,
        "fmiVersion",
        "only FMI 2.0",
    );
}

#[test]
fn wrong_root_element() {
    let xml = "<?xml version=\"1.0\"?>\n\n  <fmiModelDescriptio fmiVersion=\"2.0\"/>";
    let err = ModelDescription::from_xml(xml).unwrap_err();
    assert_eq!((err.line, err.column), (3, 3));
    assert!(
        err.message.contains("root element is <fmiModelDescriptio>"),
        "{}",
        err.message
    );
}

#[test]
fn empty_input() {
    let err = ModelDescription::from_xml("").unwrap_err();
    assert_eq!((err.line, err.column), (1, 1));
    assert!(err.message.contains("no root element"));
    let err =
        ModelDescription::from_xml("<?xml version=\"1.0\"?>\n<!-- nothing -->\n").unwrap_err();
    assert_eq!((err.line, err.column), (3, 1));
}

#[test]
fn unknown_naming_convention() {
    check(
        r#"guid="{g}""#,
        r#"guid="{g}" variableNamingConvention="camel""#,
        "variableNamingConvention",
        "unknown variableNamingConvention 'camel'",
    );
}

#[test]
fn number_of_event_indicators_negative() {
    check(
        r#"guid="{g}""#,
        r#"guid="{g}" numberOfEventIndicators="-2""#,
        "numberOfEventIndicators",
        "numberOfEventIndicators '-2' is not an unsigned integer",
    );
}

#[test]
fn missing_model_variables_and_structure() {
    let start = VALID.find("  <ModelVariables>").unwrap();
    let end = VALID.find("  <ModelStructure>").unwrap();
    let xml = format!("{}{}", &VALID[..start], &VALID[end..]);
    let err = ModelDescription::from_xml(&xml).unwrap_err();
    assert_eq!(
        err.message,
        "fmiModelDescription: missing required element <ModelVariables>"
    );
    assert_eq!(
        (err.line, err.column),
        position_of(&xml, "<fmiModelDescription")
    );

    let (xml, err) = error_for(
        r#"<ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>"#,
        "",
    );
    assert_eq!(
        err.message,
        "fmiModelDescription: missing required element <ModelStructure>"
    );
    assert_eq!(
        (err.line, err.column),
        position_of(&xml, "<fmiModelDescription")
    );
}

#[test]
fn duplicate_co_simulation() {
    let (xml, err) = error_for(
        r#"<CoSimulation modelIdentifier="M"/>"#,
        r#"<CoSimulation modelIdentifier="M"/><CoSimulation modelIdentifier="N"/>"#,
    );
    assert!(
        err.message.contains("more than one <CoSimulation>"),
        "{}",
        err.message
    );
    assert_eq!(
        (err.line, err.column),
        position_of(&xml, r#"<CoSimulation modelIdentifier="N""#)
    );
}

#[test]
fn co_simulation_errors() {
    check(
        r#"<CoSimulation modelIdentifier="M"/>"#,
        "<CoSimulation/>",
        "<CoSimulation",
        "CoSimulation: missing required attribute modelIdentifier",
    );
    check(
        r#"modelIdentifier="M"/>"#,
        r#"modelIdentifier="M" canGetAndSetFMUstate="yes"/>"#,
        "canGetAndSetFMUstate",
        "canGetAndSetFMUstate 'yes' is not a boolean",
    );
    check(
        r#"modelIdentifier="M"/>"#,
        r#"modelIdentifier="M" maxOutputDerivativeOrder="1.0"/>"#,
        "maxOutputDerivativeOrder",
        "is not an unsigned integer",
    );
    check(
        r#"<CoSimulation modelIdentifier="M"/>"#,
        r#"<ModelExchange needsExecutionTool="true"/>"#,
        "<ModelExchange",
        "ModelExchange: missing required attribute modelIdentifier",
    );
}

#[test]
fn unit_errors() {
    check(
        r#"<Unit name="m">"#,
        "<Unit>",
        "<Unit>",
        "Unit: missing required attribute name",
    );
    check(
        r#"<BaseUnit m="1"/>"#,
        r#"<BaseUnit m="one"/>"#,
        "m=\"one\"",
        "Unit 'm' BaseUnit: m 'one' is not an integer",
    );
    check(
        r#"factor="100""#,
        r#"factor="1e""#,
        "factor=\"1e\"",
        "Unit 'm' DisplayUnit 'cm': factor '1e' is not a number",
    );
    check(
        r#"<DisplayUnit name="cm" factor="100"/>"#,
        r#"<DisplayUnit factor="100"/>"#,
        "<DisplayUnit",
        "missing required attribute name",
    );
}

#[test]
fn simple_type_errors() {
    check(
        r#"<SimpleType name="E">"#,
        "<SimpleType>",
        "<SimpleType>",
        "SimpleType: missing required attribute name",
    );
    check(
        r#"<Enumeration><Item name="a" value="1"/></Enumeration>"#,
        "",
        "<SimpleType",
        "SimpleType 'E': missing type element (Real, Integer, Boolean, String or Enumeration)",
    );
    check(
        r#"<Enumeration><Item name="a" value="1"/></Enumeration>"#,
        r#"<Real/><Integer/>"#,
        "<Integer/>",
        "SimpleType 'E': more than one type element (<Real> and <Integer>)",
    );
    check(
        r#"<Item name="a" value="1"/>"#,
        r#"<Item name="a"/>"#,
        "<Item",
        "SimpleType 'E' Item 'a': missing required attribute value",
    );
    check(
        r#"value="1"/>"#,
        r#"value="1.5"/>"#,
        "value=\"1.5\"",
        "value '1.5' is not an integer (xs:int)",
    );
}

#[test]
fn category_and_experiment_errors() {
    check(
        r#"<Category name="logAll"/>"#,
        "<Category/>",
        "<Category/>",
        "Category: missing required attribute name",
    );
    // Rust would parse "inf"; xs:double spells it INF.
    check(
        r#"stopTime="1""#,
        r#"stopTime="inf""#,
        "stopTime",
        "DefaultExperiment: stopTime 'inf' is not a number (xs:double)",
    );
}

#[test]
fn scalar_variable_errors() {
    let sv = r#"<ScalarVariable name="x" valueReference="0" causality="output"><Real/></ScalarVariable>"#;
    let with = |s: &str| s.to_string();
    check(
        sv,
        &with(r#"<ScalarVariable valueReference="0"><Real/></ScalarVariable>"#),
        "<ScalarVariable",
        "ScalarVariable: missing required attribute name",
    );
    check(
        sv,
        &with(r#"<ScalarVariable name="x"><Real/></ScalarVariable>"#),
        "<ScalarVariable",
        "ScalarVariable 'x': missing required attribute valueReference",
    );
    check(r#"causality="output""#, r#"causality="foo""#, "causality", "ScalarVariable 'x': unknown causality 'foo' (expected one of parameter, calculatedParameter, input, output, local, independent)");
    check(
        r#"causality="output""#,
        r#"causality="output" variability="Continuous""#,
        "variability",
        "unknown variability 'Continuous'",
    );
    check(
        r#"causality="output""#,
        r#"causality="output" initial="guess""#,
        "initial",
        "unknown initial 'guess' (expected one of exact, approx, calculated)",
    );
    check(
        r#"causality="output""#,
        r#"causality="output" canHandleMultipleSetPerTimeInstant="no""#,
        "canHandle",
        "is not a boolean",
    );
    check(
        "<Real/></ScalarVariable>",
        "</ScalarVariable>",
        "<ScalarVariable",
        "ScalarVariable 'x': missing type element",
    );
    check(
        "<Real/></ScalarVariable>",
        "<Real/><String/></ScalarVariable>",
        "<String/>",
        "more than one type element (<Real> and <String>)",
    );
    check(
        "<Real/>",
        r#"<Real start="1,5"/>"#,
        "start",
        "ScalarVariable 'x' <Real>: start '1,5' is not a number (xs:double)",
    );
    check(
        "<Real/>",
        r#"<Real derivative="first"/>"#,
        "derivative",
        "derivative 'first' is not an unsigned integer",
    );
    check(
        "<Real/>",
        r#"<Real reinit="maybe"/>"#,
        "reinit",
        "reinit 'maybe' is not a boolean",
    );
    check(
        "<Real/>",
        r#"<Integer start="2147483648"/>"#,
        "start",
        "start '2147483648' is not an integer (xs:int)",
    );
    check(
        "<Real/>",
        r#"<Boolean start="TRUE"/>"#,
        "start",
        "start 'TRUE' is not a boolean (true, false, 1 or 0)",
    );
    check(
        "<Real/>",
        r#"<Enumeration start="1"/>"#,
        r#"<Enumeration start"#,
        "ScalarVariable 'x' <Enumeration>: missing required attribute declaredType",
    );
}

#[test]
fn unknown_errors() {
    check(
        r#"<Unknown index="1"/>"#,
        "<Unknown/>",
        "<Unknown/>",
        "ModelStructure Outputs Unknown #1: missing required attribute index",
    );
    check(
        r#"<Unknown index="1"/>"#,
        r#"<Unknown index="x1"/>"#,
        "index",
        "index 'x1' is not an unsigned integer",
    );
    check(r#"<Unknown index="1"/>"#, r#"<Unknown index="1" dependencies="1 two"/>"#, "dependencies", "ModelStructure Outputs Unknown #1 (index 1): dependencies entry 'two' is not an unsigned integer");
    check(r#"<Unknown index="1"/>"#, r#"<Unknown index="1" dependencies="1" dependenciesKind="linear"/>"#, "dependenciesKind", "unknown dependenciesKind 'linear' (expected one of dependent, constant, fixed, tunable, discrete)");
}

#[test]
fn undefined_entity() {
    check(
        r#"modelName="M""#,
        r#"modelName="M &nbsp;""#,
        "modelName",
        "fmiModelDescription: attribute modelName:",
    );
}

#[test]
fn duplicate_attribute() {
    let (xml, err) = error_for(
        r#"name="x" valueReference="0""#,
        r#"name="x" valueReference="0" name="y""#,
    );
    assert_eq!(
        err.message,
        "<ScalarVariable>: malformed attribute: attribute name is given more than once"
    );
    assert_eq!((err.line, err.column), position_of(&xml, r#"name="y""#));
}

#[test]
fn attribute_syntax_errors() {
    check(
        r#"<Unknown index="1"/>"#,
        "<Unknown index=1/>",
        "1/>",
        "<Unknown>: malformed attribute: attribute value must be enclosed in quotes",
    );
    check(
        r#"<Unknown index="1"/>"#,
        r#"<Unknown index "1"/>"#,
        r#"index "1""#,
        "<Unknown>: malformed attribute: attribute index must be followed by `=`",
    );
}

#[test]
fn xml_syntax_errors_have_positions() {
    // A mismatched end tag: reported where the bad end tag is.
    check("</ModelVariables>", "</ModelVariable>", "</ModelVariable>", "XML syntax error: ill-formed document: expected `</ModelVariables>`, but `</ModelVariable>` was found");
    // A value whose quote never closes: the tag never ends either.
    let err = ModelDescription::from_xml("<a attr='1\"/>").unwrap_err();
    assert!(
        err.message.starts_with("XML syntax error"),
        "{}",
        err.message
    );
    assert_eq!((err.line, err.column), (1, 1));
}

#[test]
fn unclosed_root_at_end_of_file() {
    let xml = VALID.replace("</fmiModelDescription>\n", "");
    let err = ModelDescription::from_xml(&xml).unwrap_err();
    assert_eq!(
        err.message,
        "unexpected end of file: <fmiModelDescription> (opened at line 2, column 1) is not closed"
    );
    assert_eq!((err.line, err.column), (xml.lines().count() + 1, 1));
}

#[test]
fn second_root_element() {
    let xml = format!("{VALID}<fmiModelDescription/>");
    let err = ModelDescription::from_xml(&xml).unwrap_err();
    assert_eq!(err.message, "second root element <fmiModelDescription>");
    assert_eq!((err.line, err.column), (VALID.lines().count() + 1, 1));
}

#[test]
fn errors_point_into_crlf_files_correctly() {
    let xml =
        VALID
            .replace('\n', "\r\n")
            .replacen(r#"causality="output""#, r#"causality="foo""#, 1);
    let err = ModelDescription::from_xml(&xml).unwrap_err();
    // Column 30 as above, plus `valueReference="0" ` (19): causality in column 49. CR is not a column.
    assert_eq!((err.line, err.column), (9, 49));
}

#[test]
fn columns_count_characters_not_bytes() {
    let xml = VALID
        .replacen(
            r#"<ScalarVariable name="x""#,
            r#"<ScalarVariable name="ünï" description="✓✓""#,
            1,
        )
        .replacen(r#"causality="output""#, r#"causality="foo""#, 1);
    let err = ModelDescription::from_xml(&xml).unwrap_err();
    assert_eq!(err.line, 9);
    assert_eq!(err.column, position_of(&xml, "causality=\"foo\"").1);
    // Hand count: 4 spaces + `<ScalarVariable ` (16) + `name="ünï" ` (11) + `description="✓✓" ` (17)
    // + `valueReference="0" ` (19) = 67 characters (74 bytes) before causality.
    assert_eq!(err.column, 68);
}
