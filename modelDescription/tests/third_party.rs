//! Reading files written by other tools: attribute order, comments, annotations, entities,
//! defaults, and the ModelStructure's "dependencies absent" vs "empty".
use model_description::*;

const THIRD_PARTY: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<!-- written by hand in the style of Dymola / OpenModelica exports -->
<?some-tool processing instruction?>
<fmiModelDescription
  xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
  xsi:noNamespaceSchemaLocation="fmi2ModelDescription.xsd"
  guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}"
  modelName="Vendor.Model &amp; Co"
  generationTool="SomeTool 1.2"
  fmiVersion="2.0"
  numberOfEventIndicators="2"
  description="line one&#10;line two &#x2713; &lt;ok&gt;">
  <CoSimulation canGetAndSetFMUstate="1" modelIdentifier="Vendor_Model" canHandleVariableCommunicationStepSize="true"
      maxOutputDerivativeOrder=" 1 " canSerializeFMUstate="0">
    <SourceFiles>
      <File name="all.c"/>
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit offset="0" name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="K"><BaseUnit K="1"/><DisplayUnit name="degC" offset="-273.15"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Modelica.Blocks.Types.Init">
      <Enumeration>
        <Item name="NoInit" value="1" description="No initialization"/>
        <Item value="2" name="SteadyState"/>
        <Item name="InitialState" value="3"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Angle"><Real unit="rad" displayUnit="deg" quantity="Angle"/></SimpleType>
  </TypeDefinitions>
  <LogCategories><Category name="logAll"/></LogCategories>
  <DefaultExperiment stopTime="10" startTime="0.0" tolerance="1E-4"/>
  <VendorAnnotations>
    <Tool name="SomeTool"><Settings><![CDATA[ <not parsed> & raw ]]><Nested a="b"/></Settings></Tool>
  </VendorAnnotations>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable causality="input" name="u" valueReference="16777216" description="an &quot;input&quot;">
      <Real start="1.5e0" declaredType="Angle"/>
      <Annotations><Tool name="SomeTool"><Data x="1"/></Tool></Annotations>
    </ScalarVariable>
    <!-- index 2: defaults: causality local, variability continuous -->
    <ScalarVariable name="x" valueReference="1" initial="exact"><Real start="-2"/></ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="der(x)" valueReference="2"><Real derivative="2"/></ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable valueReference="3" variability="continuous" name="y" causality="output"><Real/></ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="init" valueReference="0" causality="parameter" variability="fixed">
      <Enumeration declaredType="Modelica.Blocks.Types.Init" start="3"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="n" valueReference="1" causality="parameter" variability="tunable"><Integer start=" -7 " max="10"/></ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="b" valueReference="0" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="s" valueReference="0" causality="parameter" variability="fixed"><String start="tab&#9;and	literal tab"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="1
          2" dependenciesKind="dependent   constant"/>
      <Unknown index="7"/>
    </Outputs>
    <Derivatives><Unknown index="3" dependencies=""/></Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="4"/>
      <Unknown index="7" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

#[test]
fn reads_a_third_party_file() {
    let md = ModelDescription::from_xml(THIRD_PARTY).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(md.model_name, "Vendor.Model & Co");
    assert_eq!(md.guid, "{8c4e810f-3df3-4a00-8276-176fa3c9f000}");
    assert_eq!(
        md.description.as_deref(),
        Some("line one\nline two \u{2713} <ok>")
    );
    assert_eq!(md.generation_tool.as_deref(), Some("SomeTool 1.2"));
    assert_eq!(md.number_of_event_indicators, Some(2));
    assert_eq!(
        md.variable_naming_convention,
        VariableNamingConvention::Flat
    );
    assert_eq!(md.model_exchange, None);

    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "Vendor_Model");
    assert!(cs.can_get_and_set_fmu_state && cs.can_handle_variable_communication_step_size);
    assert!(!cs.can_serialize_fmu_state && !cs.needs_execution_tool && !cs.can_interpolate_inputs);
    assert_eq!(cs.max_output_derivative_order, 1);

    assert_eq!(md.unit_definitions.len(), 2);
    assert_eq!(
        md.unit_definitions[0].base_unit,
        Some(BaseUnit {
            rad: 1,
            ..Default::default()
        })
    );
    assert_eq!(
        md.unit_definitions[1].display_units,
        vec![DisplayUnit {
            name: "degC".into(),
            factor: 1.0,
            offset: -273.15
        }]
    );

    let SimpleTypeKind::Enumeration { items, .. } = &md.type_definitions[0].kind else {
        panic!("enumeration")
    };
    let names: Vec<(&str, i32)> = items.iter().map(|i| (i.name.as_str(), i.value)).collect();
    assert_eq!(
        names,
        [("NoInit", 1), ("SteadyState", 2), ("InitialState", 3)]
    );
    assert_eq!(items[0].description.as_deref(), Some("No initialization"));
    assert_eq!(
        md.log_categories,
        vec![LogCategory {
            name: "logAll".into(),
            description: None
        }]
    );
    assert_eq!(
        md.default_experiment,
        Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(10.0),
            tolerance: Some(1e-4),
            step_size: None
        })
    );

    let v = &md.model_variables;
    assert_eq!(v.len(), 8);
    assert_eq!(
        (v[0].name.as_str(), v[0].value_reference, v[0].causality),
        ("u", 16777216, Causality::Input)
    );
    assert_eq!(v[0].description.as_deref(), Some("an \"input\""));
    let VariableKind::Real(u) = &v[0].kind else {
        panic!("u is Real")
    };
    assert_eq!(
        (u.start, u.declared_type.as_deref()),
        (Some(1.5), Some("Angle"))
    );
    assert_eq!(
        (v[1].causality, v[1].variability, v[1].initial),
        (
            Causality::Local,
            Variability::Continuous,
            Some(Initial::Exact)
        )
    );
    assert!(matches!(&v[2].kind, VariableKind::Real(r) if r.derivative == Some(2)));
    assert!(
        matches!(&v[4].kind, VariableKind::Enumeration(e) if e.start == Some(3) && e.declared_type == "Modelica.Blocks.Types.Init")
    );
    assert!(
        matches!(&v[5].kind, VariableKind::Integer(i) if i.start == Some(-7) && i.max == Some(10))
    );
    assert!(matches!(
        &v[6].kind,
        VariableKind::Boolean {
            start: None,
            declared_type: None
        }
    ));
    // A literal tab in an attribute is normalised to a space (XML 1.0 §3.3.3); &#9; stays a tab.
    assert!(
        matches!(&v[7].kind, VariableKind::String { start: Some(s), .. } if s == "tab\tand literal tab")
    );

    let ms = &md.model_structure;
    assert_eq!(ms.outputs[0].dependencies, Some(vec![1, 2]));
    assert_eq!(
        ms.outputs[0].dependencies_kind,
        Some(vec![DependencyKind::Dependent, DependencyKind::Constant])
    );
    // Absent: depends on all knowns. Empty: depends on none.
    assert_eq!(ms.outputs[1].dependencies, None);
    assert!(ms.outputs[1].depends_on_all_knowns());
    assert_eq!(ms.derivatives[0].dependencies, Some(vec![]));
    assert!(!ms.derivatives[0].depends_on_all_knowns());
    assert_eq!(
        ms.initial_unknowns
            .iter()
            .map(|u| u.index)
            .collect::<Vec<_>>(),
        [3, 4, 7]
    );

    // And the file is valid FMI 2.0 as far as the standard's rules go.
    md.validate().unwrap_or_else(|v| panic!("{v:#?}"));
}

#[test]
fn lookups_on_a_third_party_file() {
    let md = ModelDescription::from_xml(THIRD_PARTY).unwrap();
    let (index, y) = md.variable_by_name("y").unwrap();
    assert_eq!((index, y.value_reference), (4, 3));
    assert_eq!(md.variable_by_index(4).map(|v| v.name.as_str()), Some("y"));
    assert!(md.variable_by_index(0).is_none() && md.variable_by_index(9).is_none());
    assert!(md.variable_by_name("nope").is_none());
    assert_eq!(md.output_unknown("y").map(|u| u.index), Some(4));
    assert!(md.output_unknown("x").is_none(), "x is not an output");
    // y depends on u (input) and x (a state): its direct feedthrough is u alone.
    assert_eq!(md.direct_feedthrough_inputs("y"), Some(vec![1]));
    // b's dependencies are absent: all inputs.
    assert_eq!(md.direct_feedthrough_inputs("b"), Some(vec![1]));
    assert_eq!(md.direct_feedthrough_inputs("u"), None);
    // Units through the declared type.
    let (_, u) = md.variable_by_name("u").unwrap();
    assert_eq!(
        (md.unit_of(u), md.display_unit_of(u)),
        (Some("rad"), Some("deg"))
    );
    assert_eq!(md.unit_of(y), None);
    // Base types and effective initial (FMI 2.0 §2.2.7 defaults).
    let base: Vec<BaseType> = md.model_variables.iter().map(|v| v.base_type()).collect();
    use BaseType::*;
    assert_eq!(
        base,
        [
            Real,
            Real,
            Real,
            Real,
            Enumeration,
            Integer,
            Boolean,
            String
        ]
    );
    let initial: Vec<Option<Initial>> = md
        .model_variables
        .iter()
        .map(|v| v.effective_initial())
        .collect();
    use Initial::*;
    assert_eq!(
        initial,
        [
            None,
            Some(Exact),
            Some(Calculated),
            Some(Calculated),
            Some(Exact),
            Some(Exact),
            Some(Calculated),
            Some(Exact)
        ]
    );
    assert_eq!(Enumeration.api_type(), Integer);
    let inputs: Vec<u32> = md
        .variables_with_causality(Causality::Input)
        .map(|(i, _)| i)
        .collect();
    assert_eq!(inputs, [1]);
}

#[test]
fn crlf_line_endings_read_the_same() {
    let crlf = THIRD_PARTY.replace('\n', "\r\n");
    let a = ModelDescription::from_xml(THIRD_PARTY).unwrap();
    let b = ModelDescription::from_xml(&crlf).unwrap();
    assert_eq!(a, b);
}

#[test]
fn a_third_party_file_survives_our_round_trip() {
    let md = ModelDescription::from_xml(THIRD_PARTY).unwrap();
    assert_eq!(ModelDescription::from_xml(&md.to_xml()).unwrap(), md);
}

#[test]
fn a_utf8_byte_order_mark_is_accepted() {
    let with_bom = format!("\u{feff}{THIRD_PARTY}");
    assert_eq!(
        ModelDescription::from_xml(&with_bom).unwrap(),
        ModelDescription::from_xml(THIRD_PARTY).unwrap()
    );
}

#[test]
fn an_fmi2_reference_fmu_style_file_without_optional_sections() {
    // The minimum: no units, types, categories, experiment; ModelStructure with only Outputs.
    let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Feedthrough" guid="{1}">
  <CoSimulation modelIdentifier="Feedthrough"/>
  <ModelVariables>
    <ScalarVariable name="in" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="out" valueReference="1" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="1"/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies="1"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#;
    let md = ModelDescription::from_xml(xml).unwrap();
    assert!(
        md.unit_definitions.is_empty()
            && md.type_definitions.is_empty()
            && md.default_experiment.is_none()
    );
    assert_eq!(md.direct_feedthrough_inputs("out"), Some(vec![1]));
    md.validate().unwrap_or_else(|v| panic!("{v:#?}"));
}

#[test]
fn lookup_by_value_reference_per_api_type() {
    let md = ModelDescription::from_xml(THIRD_PARTY).unwrap();
    let names = |t: BaseType, vr: u32| -> Vec<&str> {
        md.variables_with_value_reference(t, vr)
            .map(|(_, v)| v.name.as_str())
            .collect()
    };
    assert_eq!(names(BaseType::Real, 1), ["x"]);
    // Integer and Enumeration share fmi2GetInteger's value references.
    assert_eq!(names(BaseType::Integer, 0), ["init"]);
    assert_eq!(names(BaseType::Enumeration, 1), ["n"]);
    assert_eq!(names(BaseType::Boolean, 0), ["b"]);
    assert!(names(BaseType::String, 1).is_empty());
}

#[test]
fn bytes_utf8_bom_utf16_and_bad_bytes() {
    let plain = ModelDescription::from_xml(THIRD_PARTY).unwrap();
    assert_eq!(
        ModelDescription::from_xml_bytes(THIRD_PARTY.as_bytes()).unwrap(),
        plain
    );
    let mut bom = vec![0xEF, 0xBB, 0xBF];
    bom.extend_from_slice(THIRD_PARTY.as_bytes());
    assert_eq!(ModelDescription::from_xml_bytes(&bom).unwrap(), plain);

    let utf16: Vec<u8> = [0xFF, 0xFE]
        .into_iter()
        .chain(THIRD_PARTY.encode_utf16().flat_map(u16::to_le_bytes))
        .collect();
    let err = ModelDescription::from_xml_bytes(&utf16).unwrap_err();
    assert_eq!((err.line, err.column), (1, 1));
    assert!(err.message.contains("UTF-16"), "{}", err.message);

    // A Latin-1 'é' (0xE9) in u's description: reported where it stands.
    let latin1 = THIRD_PARTY.replacen("an &quot;input&quot;", "an \u{0}", 1);
    let mut bytes = latin1.into_bytes();
    let zero = bytes.iter().position(|&b| b == 0).unwrap();
    bytes[zero] = 0xE9;
    let err = ModelDescription::from_xml_bytes(&bytes).unwrap_err();
    assert!(
        err.message.contains("invalid UTF-8 (byte 0xE9)"),
        "{}",
        err.message
    );
    let line = THIRD_PARTY
        .lines()
        .position(|l| l.contains("an &quot;input&quot;"))
        .unwrap()
        + 1;
    let column = THIRD_PARTY
        .lines()
        .nth(line - 1)
        .unwrap()
        .find("&quot;input")
        .unwrap()
        + 1;
    assert_eq!((err.line, err.column), (line, column));

    let declared = THIRD_PARTY.replacen("encoding=\"UTF-8\"", "encoding='ISO-8859-1'", 1);
    let err = ModelDescription::from_xml_bytes(declared.as_bytes()).unwrap_err();
    assert_eq!((err.line, err.column), (1, 31));
    assert!(
        err.message.contains("encoding 'ISO-8859-1'"),
        "{}",
        err.message
    );
}
