//! The FMI 3.0 modelDescription of AuvController against its FMI 2.0 one (the same interface, element by element:
//! `fmi3::testing::check_description`), and the binary's instantiationToken against the description's.

#[test]
fn the_fmi3_description_states_the_fmi2_interface_as_arrays() {
    fmi3::testing::check_description(
        &fmu_controller::model_description(),
        &fmu_controller::model_description_fmi3(),
    );
}

#[test]
fn the_binary_expects_the_description_token() {
    let md = fmu_controller::model_description_fmi3();
    let interface = fmi3::interface::<fmu_controller::AuvController>().unwrap();
    assert_eq!(interface.token(), md.instantiation_token);
    let xml = md.to_xml();
    assert!(xml.contains(r#"hasEventMode="false""#), "{xml}");
    assert!(
        xml.contains(r#"canGetAndSetFMUState="true""#)
            && xml.contains(r#"canSerializeFMUState="true""#)
    );
    assert!(xml.contains(r#"canHandleVariableCommunicationStepSize="true""#));
}
