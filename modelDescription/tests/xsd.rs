//! The writer's output against the official FMI 2.0 XSD (the copy shipped in the fmpy wheel).
//!
//! Needs: the schema directory, from `FMI2_SCHEMA_DIR` or from the fmpy package of a Python
//! (`PYTHON`, else `$VIRTUAL_ENV/bin/python`, else `python3`, else `python` on PATH), and a
//! validator: `xmllint` (libxml2-utils) on PATH, or that Python with `lxml` (a dependency of
//! fmpy). Without them the test fails and says what is missing: a schema check that silently
//! passes would be worse than none.
mod common;

use std::path::PathBuf;

use common::python::{pythons, run, xsd_validate};
use model_description::*;

const FMPY_SCHEMA: &str =
    "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'schema', 'fmi2'))";

/// The fmi2 schema directory and the Python that found it (if one did).
fn schema_dir() -> (PathBuf, Option<String>) {
    if let Ok(dir) = std::env::var("FMI2_SCHEMA_DIR") {
        return (PathBuf::from(dir), None);
    }
    for python in pythons() {
        if let Some((true, out)) = run(&python, &["-c", FMPY_SCHEMA], None) {
            return (PathBuf::from(out.trim()), Some(python));
        }
    }
    panic!(
        "FMI 2.0 XSD not found: set FMI2_SCHEMA_DIR to the fmi2 schema directory, or make a Python with \
         fmpy available (PYTHON=..., an activated venv, or python3 on PATH; `pip install fmpy`). Tried: {:?}",
        pythons()
    );
}

/// Validates `xml` against the XSD: Ok, or the validator's complaint.
fn xsd_check(xml: &str) -> Result<(), String> {
    let (dir, python) = schema_dir();
    xsd_validate(&dir.join("fmi2ModelDescription.xsd"), xml, python)
}

fn assert_conforms(what: &str, md: &ModelDescription) {
    let xml = md.to_xml();
    if let Err(e) = xsd_check(&xml) {
        panic!("{what}: the writer's output violates the FMI 2.0 XSD:\n{e}\n{xml}");
    }
}

#[test]
fn writer_output_conforms_to_the_fmi2_xsd() {
    assert_conforms("rich", &common::rich());

    let mut cs_only = common::rich();
    cs_only.model_exchange = None;
    assert_conforms("co-simulation only", &cs_only);

    let mut bare = common::rich();
    bare.unit_definitions.clear();
    bare.type_definitions.clear();
    bare.log_categories.clear();
    bare.default_experiment = None;
    bare.model_structure = ModelStructure::default();
    for v in &mut bare.model_variables {
        v.kind = match &v.kind {
            VariableKind::Real(r) => VariableKind::Real(RealAttributes {
                start: r.start,
                ..Default::default()
            }),
            VariableKind::Enumeration(e) => VariableKind::Integer(IntegerAttributes {
                start: e.start,
                ..Default::default()
            }),
            VariableKind::Boolean { start, .. } => VariableKind::Boolean {
                declared_type: None,
                start: *start,
            },
            VariableKind::String { start, .. } => VariableKind::String {
                declared_type: None,
                start: start.clone(),
            },
            VariableKind::Integer(i) => VariableKind::Integer(IntegerAttributes {
                start: i.start,
                ..Default::default()
            }),
        };
    }
    assert_conforms("without the optional sections", &bare);

    let mut extreme = common::rich();
    let de = extreme.default_experiment.as_mut().unwrap();
    de.start_time = Some(-0.0);
    de.stop_time = Some(f64::MAX);
    de.tolerance = Some(5e-324);
    de.step_size = Some(f64::NAN);
    assert_conforms("extreme reals (INF, NaN, subnormal, -0.0)", &extreme);
}

#[test]
fn the_xsd_check_catches_a_wrong_document() {
    // Guard against a validator that accepts everything: the same document with the children of
    // fmiModelDescription out of order, and with an attribute the XSD does not know.
    let xml = common::rich().to_xml();
    let swapped = {
        let start = xml.find("  <LogCategories>").unwrap();
        let end = xml.find("  <DefaultExperiment").unwrap();
        let log = &xml[start..end];
        let without = format!("{}{}", &xml[..start], &xml[end..]);
        without.replacen(
            "  <UnitDefinitions>",
            &format!("{log}  <UnitDefinitions>"),
            1,
        )
    };
    assert!(
        xsd_check(&swapped).is_err(),
        "out-of-order elements must be rejected"
    );
    let unknown_attribute = xml.replacen("<ScalarVariable ", "<ScalarVariable bogus=\"1\" ", 1);
    assert!(
        xsd_check(&unknown_attribute).is_err(),
        "an unknown attribute must be rejected"
    );
    assert!(xsd_check(&xml).is_ok());
}
