//! Writer -> reader round trips.
mod common;

use model_description::*;

#[test]
fn rich_description_round_trips_exactly() {
    let md = common::rich();
    let xml = md.to_xml();
    let back = ModelDescription::from_xml(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
    assert_eq!(back, md);
    // -0.0 == 0.0 for PartialEq: check the sign bit survived as well.
    let VariableKind::Real(k) = &back.model_variables[5].kind else {
        panic!()
    };
    assert!(k.start.unwrap().is_sign_negative());
    // And writing again gives the identical text.
    assert_eq!(back.to_xml(), xml);
}

#[test]
fn rich_description_is_valid() {
    common::rich().validate().unwrap_or_else(|v| panic!("{v:#?}"));
}
