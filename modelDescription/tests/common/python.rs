//! Finding a Python with fmpy (for the XSD and for fmpy's own validation) and running it.
#![allow(dead_code)]

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

/// Candidates, in order: `PYTHON`, `$VIRTUAL_ENV/bin/python`, `python3`, `python`.
pub fn pythons() -> Vec<String> {
    let mut list = Vec::new();
    if let Ok(p) = std::env::var("PYTHON") {
        list.push(p);
    }
    if let Ok(venv) = std::env::var("VIRTUAL_ENV") {
        list.push(format!("{venv}/bin/python"));
    }
    list.extend(["python3".to_string(), "python".to_string()]);
    list
}

/// Runs `program args` with `stdin`; `None` if it cannot be started. Returns success and
/// stdout+stderr.
pub fn run(program: &str, args: &[&str], stdin: Option<&str>) -> Option<(bool, String)> {
    let mut child = Command::new(program)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .ok()?;
    let mut input = child.stdin.take()?;
    if let Some(text) = stdin {
        input.write_all(text.as_bytes()).ok()?;
    }
    drop(input);
    let out = child.wait_with_output().ok()?;
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    Some((out.status.success(), text))
}

/// The first candidate Python that can import `module`.
pub fn python_with(module: &str) -> Option<String> {
    pythons().into_iter().find(|p| {
        matches!(
            run(p, &["-c", &format!("import {module}")], None),
            Some((true, _))
        )
    })
}

const LXML_VALIDATE: &str = "
import sys
from lxml import etree
schema = etree.XMLSchema(etree.parse(sys.argv[1]))
doc = etree.fromstring(sys.stdin.buffer.read())
if not schema.validate(doc):
    print(schema.error_log)
    sys.exit(1)
";

/// Validates `xml` against the XSD file `xsd` with `xmllint` or, without it, the lxml of a Python
/// (`preferred` first, then [`pythons`]): Ok, or the validator's complaint. Panics saying what to
/// install when there is neither: a schema check that silently passes would be worse than none.
pub fn xsd_validate(xsd: &Path, xml: &str, preferred: Option<String>) -> Result<(), String> {
    assert!(xsd.is_file(), "{} does not exist", xsd.display());
    let xsd = xsd.to_str().expect("UTF-8 path");
    if let Some((ok, out)) = run("xmllint", &["--noout", "--schema", xsd, "-"], Some(xml)) {
        return if ok { Ok(()) } else { Err(out) };
    }
    let candidates: Vec<String> = preferred.into_iter().chain(pythons()).collect();
    for python in &candidates {
        if let Some((true, _)) = run(python, &["-c", "import lxml.etree"], None) {
            let (ok, out) = run(python, &["-c", LXML_VALIDATE, xsd], Some(xml))
                .expect("the Python ran a moment ago");
            return if ok { Ok(()) } else { Err(out) };
        }
    }
    panic!(
        "no XSD validator: install xmllint (apt-get install libxml2-utils) or lxml for one of {candidates:?} \
         (pip install lxml; fmpy depends on it)"
    );
}
