//! Finding a Python with fmpy (for the XSD and for fmpy's own validation) and running it.
#![allow(dead_code)]

use std::io::Write;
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
