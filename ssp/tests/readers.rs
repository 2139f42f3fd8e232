//! The SSD, SSV and SSM readers: what they take from other tools' files, what they ignore, and the
//! file, line, element and attribute of every problem they report. Written documents read back to
//! the same values (f64 to the bit).

use std::path::Path;

use ssp::ssd::{ConnectorKind, ConnectorType, SystemElement, SystemStructureDescription};
use ssp::ssm::{ParameterMapping, Transformation};
use ssp::ssv::{Parameter, ParameterSet, ParameterValue};

const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<!-- prefixes other than the usual ones: matching is by namespace -->
<d:SystemStructureDescription xmlns:d="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:c="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:v="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:x="urn:some-tool" version="1.0" name="Demo" generationTool="hand">
  <d:System name="Root">
    <d:Elements>
      <d:Component name="gain" source="resources/gain.fmu">
        <d:Connectors>
          <d:Connector name="u" kind="input"><c:Real unit="m"/><d:ConnectorGeometry x="0" y="0.5"/></d:Connector>
          <d:Connector name="k" kind="parameter"><c:Integer/></d:Connector>
        </d:Connectors>
        <d:ElementGeometry x1="0" y1="0" x2="1" y2="1"/>
        <d:ParameterBindings>
          <d:ParameterBinding prefix="gain.">
            <d:ParameterValues>
              <v:ParameterSet version="1.0" name="inline">
                <v:Parameters><v:Parameter name="k"><v:Integer value="-3"/></v:Parameter></v:Parameters>
              </v:ParameterSet>
            </d:ParameterValues>
          </d:ParameterBinding>
        </d:ParameterBindings>
      </d:Component>
      <d:Component name="table" type="text/csv" source="resources/t.csv"/>
    </d:Elements>
    <d:Connections>
      <d:Connection startElement="table" startConnector="y" endElement="gain" endConnector="u"
          suppressUnitConversion="true">
        <c:LinearTransformation factor="2" offset="0.5"/>
      </d:Connection>
    </d:Connections>
    <d:GraphicalElements><d:Note x1="0" y1="0" x2="1" y2="1" text="ignored"/></d:GraphicalElements>
    <d:Annotations><c:Annotation type="com.example"><x:Stuff a="1"/></c:Annotation></d:Annotations>
  </d:System>
  <d:DefaultExperiment startTime="0" stopTime="2.5"/>
</d:SystemStructureDescription>
"#;

#[test]
fn another_tools_ssd_reads() {
    let ssd = SystemStructureDescription::from_xml(Path::new("demo.ssd"), SSD).unwrap();
    assert_eq!(
        (ssd.name.as_str(), ssd.system.name.as_str()),
        ("Demo", "Root")
    );
    let SystemElement::Component(gain) = &ssd.system.elements[0] else {
        panic!("a component")
    };
    assert_eq!(gain.component_type, ssp::ssd::FMU_TYPE, "the default type");
    assert_eq!(gain.connectors[0].kind, ConnectorKind::Input);
    assert_eq!(
        gain.connectors[0].connector_type,
        Some(ConnectorType::Real {
            unit: Some("m".into())
        })
    );
    let binding = &gain.parameter_bindings[0];
    assert_eq!(binding.prefix, "gain.");
    assert_eq!(
        binding.values.as_ref().unwrap().parameters[0].value,
        ParameterValue::Integer(-3)
    );
    let SystemElement::Component(table) = &ssd.system.elements[1] else {
        panic!("a component")
    };
    assert_eq!(table.component_type, "text/csv");
    let connection = &ssd.system.connections[0];
    assert!(connection.suppress_unit_conversion);
    assert_eq!(
        connection.transformation,
        Some(Transformation::Linear {
            factor: 2.0,
            offset: 0.5
        })
    );
    assert_eq!(ssd.system.annotations[0].annotation_type, "com.example");
    assert_eq!(ssd.system.annotations[0].content[0].name, "Stuff");
    let experiment = ssd.default_experiment.as_ref().unwrap();
    assert_eq!(
        (experiment.start_time, experiment.stop_time),
        (Some(0.0), Some(2.5))
    );
}

#[test]
fn written_ssd_reads_back_the_same() {
    let ssd = SystemStructureDescription::from_xml(Path::new("demo.ssd"), SSD).unwrap();
    let again =
        SystemStructureDescription::from_xml(Path::new("again.ssd"), &ssd.to_xml()).unwrap();
    // Line numbers differ between the two texts; compare what they say.
    let strip = |mut s: SystemStructureDescription| {
        s.system.line = 0;
        for e in &mut s.system.elements {
            if let SystemElement::Component(c) = e {
                c.line = 0;
                c.connectors.iter_mut().for_each(|x| x.line = 0);
                for b in &mut c.parameter_bindings {
                    b.line = 0;
                    if let Some(v) = &mut b.values {
                        v.parameters.iter_mut().for_each(|p| p.line = 0);
                    }
                }
            }
        }
        s.system.connections.iter_mut().for_each(|c| c.line = 0);
        for a in &mut s.system.annotations {
            for c in &mut a.content {
                (c.line, c.column) = (0, 0);
            }
        }
        s
    };
    assert_eq!(strip(again), strip(ssd));
}

fn error_of(text: &str) -> String {
    SystemStructureDescription::from_xml(Path::new("sys.ssd"), text)
        .unwrap_err()
        .to_string()
}

#[test]
fn ssd_errors_name_file_line_element_and_attribute() {
    let e = error_of(&SSD.replace(r#"kind="parameter""#, r#"kind="knob""#));
    assert!(
        e.starts_with("sys.ssd:12:11:")
            && e.contains(r#"<d:Connector name="k"> attribute `kind`"#)
            && e.contains("`knob` is not a connector kind"),
        "{e}"
    );
    let e = error_of(&SSD.replace(r#"stopTime="2.5""#, r#"stopTime="soon""#));
    assert!(
        e.contains("<d:DefaultExperiment> attribute `stopTime`")
            && e.contains("`soon` is not an xs:double"),
        "{e}"
    );
    let e = error_of(&SSD.replace(r#" startConnector="y""#, ""));
    assert!(
        e.contains("attribute `startConnector`: required attribute missing"),
        "{e}"
    );
    let e = error_of(&SSD.replace(
        r#"version="1.0" name="Demo""#,
        r#"version="2.0" name="Demo""#,
    ));
    assert!(e.contains("`2.0` is not supported"), "{e}");
    let e = error_of(&SSD.replace("<v:Integer value=\"-3\"/>", "<v:Integer value=\"1.5\"/>"));
    assert!(
        e.contains("<v:Integer> attribute `value`: `1.5` is not a 32-bit xs:int"),
        "{e}"
    );
    let e = error_of(&SSD.replace("</d:Elements>", ""));
    assert!(
        e.starts_with("sys.ssd:") && e.contains("XML syntax error"),
        "{e}"
    );
    let e = error_of("<fmiModelDescription/>");
    assert!(e.contains("expected <SystemStructureDescription>"), "{e}");
}

#[test]
fn parameter_sets_and_mappings_round_trip() {
    let set = ParameterSet {
        name: "run".into(),
        parameters: vec![
            Parameter {
                name: "plant.x[1]".into(),
                value: ParameterValue::Real {
                    value: 0.1 + 0.2,
                    unit: Some("m".into()),
                },
                line: 0,
            },
            Parameter {
                name: "a&b<\"c\">".into(),
                value: ParameterValue::String("line\nbreak & <tag>".into()),
                line: 0,
            },
            Parameter {
                name: "flag".into(),
                value: ParameterValue::Boolean(false),
                line: 0,
            },
            Parameter {
                name: "mode".into(),
                value: ParameterValue::Enumeration("Fast".into()),
                line: 0,
            },
        ],
    };
    let mut back = ParameterSet::from_xml(Path::new("run.ssv"), &set.to_xml()).unwrap();
    back.parameters.iter_mut().for_each(|p| p.line = 0);
    assert_eq!(back, set);
    let ParameterValue::Real { value, .. } = back.parameters[0].value else {
        unreachable!()
    };
    assert_eq!(value.to_bits(), (0.1f64 + 0.2).to_bits());

    let mapping = ParameterMapping {
        entries: vec![ssp::ssm::MappingEntry {
            source: "Kind".into(),
            target: "controller".into(),
            transformation: Some(Transformation::Linear {
                factor: 0.5,
                offset: -1.0,
            }),
            line: 0,
        }],
    };
    let mut back = ParameterMapping::from_xml(Path::new("m.ssm"), &mapping.to_xml()).unwrap();
    back.entries.iter_mut().for_each(|e| e.line = 0);
    assert_eq!(back, mapping);
}

#[test]
fn ssv_errors_name_the_parameter() {
    let text = r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="s">
  <ssv:Parameters>
    <ssv:Parameter name="k"><ssv:Boolean value="yes"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>"#;
    let e = ParameterSet::from_xml(Path::new("p.ssv"), text)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("p.ssv:3:")
            && e.contains("<ssv:Boolean> attribute `value`: `yes` is not an xs:boolean"),
        "{e}"
    );
    let e = ParameterSet::from_xml(
        Path::new("p.ssv"),
        &text.replace("<ssv:Boolean value=\"yes\"/>", ""),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains(r#"<ssv:Parameter name="k">: no value"#), "{e}");
}
