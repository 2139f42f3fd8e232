//! A second opinion: fmpy's validator (the one `fmpy validate` runs) must agree with
//! [`ModelDescription::validate`] on the rich description (no problems) and on broken variants
//! that both check (problems). Needs a Python with fmpy, found like the XSD test's
//! (`PYTHON`, `$VIRTUAL_ENV/bin/python`, `python3`, `python`); fails when there is none.
mod common;

use common::python::{python_with, run};
use common::{rich, unknown};
use model_description::*;

const FMPY_VALIDATE: &str = "
import sys
from fmpy import read_model_description
for path in sys.argv[1:]:
    try:
        read_model_description(path, validate=True, validate_variable_names=True, validate_model_structure=True)
        print('OK')
    except Exception as e:
        problems = getattr(e, 'problems', None) or [str(e)]
        print('PROBLEMS ' + ' | '.join(str(p).replace('\\n', ' ') for p in problems))
";

fn var<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut ScalarVariable {
    md.model_variables
        .iter_mut()
        .find(|v| v.name == name)
        .unwrap()
}

fn real_attrs<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut RealAttributes {
    match &mut var(md, name).kind {
        VariableKind::Real(r) => r,
        _ => panic!("{name} is not Real"),
    }
}

fn variants() -> Vec<(&'static str, ModelDescription)> {
    let mut v: Vec<(&'static str, ModelDescription)> = Vec::new();
    let mut md = rich();
    var(&mut md, "e_int").name = "k".into();
    v.push(("duplicate name", md));
    let mut md = rich();
    real_attrs(&mut md, "u").start = None;
    v.push(("input without start", md));
    let mut md = rich();
    var(&mut md, "label").variability = Variability::Discrete;
    v.push(("parameter that is discrete", md));
    let mut md = rich();
    md.model_structure.outputs.pop();
    v.push(("an output missing from Outputs", md));
    let mut md = rich();
    md.model_structure.initial_unknowns.remove(1);
    v.push(("an initial unknown missing", md));
    let mut md = rich();
    real_attrs(&mut md, "y").start = Some(1.0);
    v.push(("calculated output with start", md));
    let mut md = rich();
    var(&mut md, "e_int").variability = Variability::Continuous;
    v.push(("continuous Integer", md));
    let mut md = rich();
    real_attrs(&mut md, "y").unit = Some("km".into());
    v.push(("undefined unit", md));
    let mut md = rich();
    var(&mut md, "e_int").name = "e int".into();
    v.push(("illegal structured name", md));
    let mut md = rich();
    md.model_structure.derivatives.push(unknown(5, None, None));
    v.push(("Derivatives entry without derivative attribute", md));
    let mut md = rich();
    md.model_structure.outputs[0].dependencies_kind = Some(vec![DependencyKind::Dependent]);
    v.push(("dependenciesKind length", md));
    let mut md = rich();
    real_attrs(&mut md, "u").declared_type = Some("Nope".into());
    v.push(("undefined declaredType", md));
    v
}

#[test]
fn fmpy_and_we_agree() {
    let python = python_with("fmpy").unwrap_or_else(|| {
        panic!("no Python with fmpy (set PYTHON, activate a venv, or put one on PATH; pip install fmpy)")
    });
    let mut cases = vec![("rich (valid)", rich())];
    cases.extend(variants());
    let dir = std::env::temp_dir();
    let paths: Vec<String> = (0..cases.len())
        .map(|i| {
            dir.join(format!(
                "model-description-fmpy-{}-{i}.xml",
                std::process::id()
            ))
            .display()
            .to_string()
        })
        .collect();
    for ((_, md), path) in cases.iter().zip(&paths) {
        std::fs::write(path, md.to_xml()).unwrap();
    }
    let mut args = vec!["-c", FMPY_VALIDATE];
    args.extend(paths.iter().map(String::as_str));
    let (ok, out) = run(&python, &args, None).expect("python runs");
    for path in &paths {
        let _ = std::fs::remove_file(path);
    }
    assert!(ok, "{out}");
    let verdicts: Vec<&str> = out
        .lines()
        .filter(|l| l.starts_with("OK") || l.starts_with("PROBLEMS"))
        .collect();
    assert_eq!(verdicts.len(), cases.len(), "{out}");
    for ((what, md), fmpy) in cases.iter().zip(verdicts) {
        let ours = md.validate();
        if *what == "rich (valid)" {
            assert_eq!(fmpy, "OK", "fmpy finds problems in the rich description");
            assert!(ours.is_ok(), "{ours:?}");
        } else {
            assert!(fmpy.starts_with("PROBLEMS"), "{what}: fmpy accepts it");
            assert!(ours.is_err(), "{what}: we accept it, fmpy says {fmpy}");
        }
    }
}
