//! What the importer refuses, one small hand-written SSD per rule of `ssp::import`: a connection to
//! the system's own connector, kinds that are not an output and an input, a transformation other
//! than the identity, connectors with different units. Each refusal names the file, the line (found
//! in the SSD text by the test itself), the element, the attribute and the problem. And what it
//! accepts: the same units, suppressUnitConversion="true", the identity transformation, a connection
//! written input-first.
//!
//! The components' FMUs are ZIPs with a modelDescription.xml only: the importer reads the model
//! description and never opens a binary.

use std::io::Write;
use std::path::{Path, PathBuf};

use ssp::import::{import, Options};
use ssp::SspError;

/// Input `u` and output `y` (Real), parameter `k`.
const MODEL_DESCRIPTION: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Gain" guid="{3a1e3d2c-0000-4000-8000-000000000001}">
  <CoSimulation modelIdentifier="gain"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="1"/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies="1"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

/// Two components `a` and `b` of the gain FMU, each with its `u` and `y`: both `y` in `unit_a`, both
/// `u` in `unit_b` ("" = no unit), and the given connections.
fn ssd(unit_a: &str, unit_b: &str, connections: &str) -> String {
    let real = |unit: &str| {
        if unit.is_empty() {
            "<ssc:Real/>".to_string()
        } else {
            format!("<ssc:Real unit=\"{unit}\"/>")
        }
    };
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0" name="Refusals">
  <ssd:System name="root">
    <ssd:Connectors>
      <ssd:Connector name="w" kind="input"><ssc:Real/></ssd:Connector>
    </ssd:Connectors>
    <ssd:Elements>
      <ssd:Component name="a" source="resources/gain.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input">{ua}</ssd:Connector>
          <ssd:Connector name="y" kind="output">{ya}</ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="b" source="resources/gain.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input">{ub}</ssd:Connector>
          <ssd:Connector name="y" kind="output">{yb}</ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
{connections}
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"#,
        ua = real(unit_b),
        ya = real(unit_a),
        ub = real(unit_b),
        yb = real(unit_a),
    )
}

/// Writes `text` as `dir/SystemStructure.ssd` with `resources/gain.fmu` beside it.
fn write_system(dir: &Path, text: &str) -> PathBuf {
    let resources = dir.join("resources");
    std::fs::create_dir_all(&resources).unwrap();
    let file = std::fs::File::create(resources.join("gain.fmu")).unwrap();
    let mut zip = zip::ZipWriter::new(file);
    zip.start_file(
        "modelDescription.xml",
        zip::write::SimpleFileOptions::default(),
    )
    .unwrap();
    zip.write_all(MODEL_DESCRIPTION.as_bytes()).unwrap();
    zip.finish().unwrap();
    let path = dir.join("SystemStructure.ssd");
    std::fs::write(&path, text).unwrap();
    path
}

/// The 1-based line of `text` that contains `needle` (exactly one does).
fn line_of(text: &str, needle: &str) -> usize {
    let lines: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains(needle))
        .map(|(i, _)| i + 1)
        .collect();
    assert_eq!(lines.len(), 1, "`{needle}` on lines {lines:?}");
    lines[0]
}

/// Imports an SSD that must be refused.
fn refused(text: &str) -> (PathBuf, SspError) {
    let dir = tempfile::tempdir().unwrap();
    let path = write_system(dir.path(), text);
    match import(&path, &Options::default()) {
        Ok(imported) => panic!(
            "imported, expected a refusal: {:?}",
            imported.scenario.file.connections
        ),
        Err(e) => (path, e),
    }
}

/// Imports an SSD that must be accepted; returns its connections.
fn accepted(text: &str) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    let path = write_system(dir.path(), text);
    let imported = import(&path, &Options::default()).unwrap_or_else(|e| panic!("{e}"));
    imported.scenario.file.connections
}

/// The SSD of `ssd(units, connections)` is refused at its (one) connection's line.
fn assert_refused(
    units: (&str, &str),
    connections: &str,
    element: &str,
    attribute: &str,
    message: &str,
) {
    let text = ssd(units.0, units.1, connections);
    assert_error(
        refused(&text),
        line_of(&text, "<ssd:Connection "),
        element,
        attribute,
        message,
    );
}

/// The error's file, line, element, attribute and message, and its one-line display.
fn assert_error(
    (path, e): (PathBuf, SspError),
    line: usize,
    element: &str,
    attribute: &str,
    message: &str,
) {
    assert_eq!(e.file, path);
    assert_eq!(e.line, line, "{e}");
    assert_eq!(e.element, element, "{e}");
    assert_eq!(e.attribute.as_deref(), Some(attribute), "{e}");
    assert_eq!(e.message, message, "{e}");
    assert_eq!(
        e.to_string(),
        format!(
            "{}:{line}: {element} attribute `{attribute}`: {message}",
            path.display()
        )
    );
}

#[test]
fn a_connection_to_the_systems_own_connector_is_refused() {
    assert_refused(
        ("", ""),
        r#"      <ssd:Connection startConnector="w" endElement="a" endConnector="u"/>"#,
        "<ssd:Connection w -> a.u>",
        "startElement",
        "a connection to the system's own connector: this master runs closed systems (connect the components directly)",
    );
    // The same at the end of a connection.
    assert_refused(
        ("", ""),
        r#"      <ssd:Connection startElement="a" startConnector="y" endConnector="w"/>"#,
        "<ssd:Connection a.y -> w>",
        "endElement",
        "a connection to the system's own connector: this master runs closed systems (connect the components directly)",
    );
}

#[test]
fn an_output_connected_to_an_output_or_an_input_to_an_input_is_refused() {
    assert_refused(
        ("", ""),
        r#"      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="y"/>"#,
        "<ssd:Connection a.y -> b.y>",
        "startConnector",
        "connects an `output` connector to an `output` one; this master connects an output to an input",
    );
    assert_refused(
        ("", ""),
        r#"      <ssd:Connection startElement="a" startConnector="u" endElement="b" endConnector="u"/>"#,
        "<ssd:Connection a.u -> b.u>",
        "startConnector",
        "connects an `input` connector to an `input` one; this master connects an output to an input",
    );
}

#[test]
fn a_transformation_other_than_the_identity_is_refused() {
    assert_refused(
        ("", ""),
        r#"      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u">
        <ssc:LinearTransformation factor="2" offset="0.5"/>
      </ssd:Connection>"#,
        "<ssd:Connection a.y -> b.u>",
        "startConnector",
        "a LinearTransformation (factor 2, offset 0.5) on the connection: this master passes values unchanged and does not apply transformations",
    );
    // An offset alone is not the identity either.
    assert_refused(
        ("", ""),
        r#"      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u">
        <ssc:LinearTransformation offset="1"/>
      </ssd:Connection>"#,
        "<ssd:Connection a.y -> b.u>",
        "startConnector",
        "a LinearTransformation (factor 1, offset 1) on the connection: this master passes values unchanged and does not apply transformations",
    );
    assert_refused(
        ("", ""),
        r#"      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u">
        <ssc:IntegerMappingTransformation><ssc:MapEntry source="1" target="2"/></ssc:IntegerMappingTransformation>
      </ssd:Connection>"#,
        "<ssd:Connection a.y -> b.u>",
        "startConnector",
        "a IntegerMappingTransformation on the connection: this master passes values unchanged and does not apply transformations",
    );
}

#[test]
fn the_identity_transformation_and_an_input_first_connection_are_accepted() {
    // factor 1, offset 0 (the defaults) passes values unchanged; start = the input, end = the output:
    // SSP 1.0 gives a connection no direction, the data flows from the output.
    let text = ssd(
        "",
        "",
        r#"      <ssd:Connection startElement="b" startConnector="u" endElement="a" endConnector="y">
        <ssc:LinearTransformation factor="1" offset="0"/>
      </ssd:Connection>
      <ssd:Connection startElement="b" startConnector="y" endElement="a" endConnector="u"/>"#,
    );
    assert_eq!(accepted(&text), ["a.y -> b.u", "b.y -> a.u"]);
}

#[test]
fn connectors_with_different_units_are_refused() {
    assert_refused(
        ("m", "km"),
        r#"      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>"#,
        "<ssd:Connection a.y -> b.u>",
        "startConnector",
        "connects unit `m` to unit `km`: this master does not convert units (set suppressUnitConversion=\"true\" if the values are meant as they are)",
    );
    // Written input-first: the units are still named in data-flow order.
    assert_refused(
        ("m", "km"),
        r#"      <ssd:Connection startElement="b" startConnector="u" endElement="a" endConnector="y"/>"#,
        "<ssd:Connection b.u -> a.y>",
        "startConnector",
        "connects unit `m` to unit `km`: this master does not convert units (set suppressUnitConversion=\"true\" if the values are meant as they are)",
    );
}

#[test]
fn different_units_with_suppress_unit_conversion_and_equal_units_are_accepted() {
    let text = ssd(
        "m",
        "km",
        r#"      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u" suppressUnitConversion="true"/>"#,
    );
    assert_eq!(accepted(&text), ["a.y -> b.u"]);
    let text = ssd(
        "m",
        "m",
        r#"      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>"#,
    );
    assert_eq!(accepted(&text), ["a.y -> b.u"]);
    // A connector without a unit converts nothing either.
    let text = ssd(
        "m",
        "",
        r#"      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>"#,
    );
    assert_eq!(accepted(&text), ["a.y -> b.u"]);
}
