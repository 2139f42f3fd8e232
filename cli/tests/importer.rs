//! `fmu-master` as an importer of FMUs it did not make (docs/src/importing.md): FirstOrder
//! (tests/fixtures/first_order.c, compiled here) with descriptions that bend FMI 2.0's rules, that
//! end the simulation themselves, that are Model Exchange only; inputs from a file; `simulate`.
mod common;

use std::path::{Path, PathBuf};

use common::*;

/// FirstOrder with `xml` as its description and the library built with `defines`.
fn fmu_with(dir: &Path, name: &str, xml: &str, defines: &[&str]) -> PathBuf {
    let build = dir.join(format!("build-{name}"));
    std::fs::create_dir_all(&build).unwrap();
    let library = compile_first_order(&build, defines);
    first_order_fmu_with(dir, name, xml, &library)
}

fn stderr(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// y(t) of FirstOrder with u held: k u + (y0 − k u) exp(−t / T).
fn first_order(k: f64, u: f64, y0: f64, time_constant: f64, t: f64) -> f64 {
    k * u + (y0 - k * u) * (-t / time_constant).exp()
}

/// The step that passes END_AT integrates to it and returns fmi2Discard with fmi2Terminated: the
/// run ends there, exit 0, the row at the last successful time recorded, every unit terminated.
#[test]
fn an_fmu_that_ends_itself_ends_the_run_at_its_last_successful_time() {
    let dir = tempfile::tempdir().unwrap();
    fmu_with(dir.path(), "ends", &first_order_xml(), &["END_AT=1.05"]);
    let output = fmu_master(
        &[
            "simulate",
            "ends.fmu",
            "--stop-time",
            "3",
            "--step",
            "0.1",
            "--set",
            "u=2",
            "--set",
            "k=1.5",
            "--set",
            "y0=1",
            "--output",
            "out.csv",
        ],
        dir.path(),
    );
    let err = stderr(&output);
    assert!(output.status.success(), "{err}");
    assert!(
        err.contains("unit `first_order` ended the simulation itself at t = 1.05 s (its fmi2DoStep from t = 1 s returned fmi2Discard"),
        "{err}"
    );
    let (header, rows) = read_csv(&dir.path().join("out.csv"));
    assert_eq!(header, ["time", "y", "ku", "steps"]);
    // 0, 0.1, …, 1.0 and then 1.05.
    assert_eq!(rows.len(), 12, "{rows:?}");
    let last = &rows[11];
    assert_eq!(last[0], 1.05);
    let expected = first_order(1.5, 2.0, 1.0, 1.0, 1.05);
    assert!(
        (last[1] - expected).abs() < 1e-12,
        "{} vs {expected}",
        last[1]
    );
    assert_eq!(last[3], 11.0, "ten full steps and the shortened one");
}

/// Ended exactly on a grid point: the step from there refuses at once; no row is repeated.
#[test]
fn an_fmu_that_ends_on_a_grid_point_leaves_no_repeated_row() {
    let dir = tempfile::tempdir().unwrap();
    fmu_with(dir.path(), "ends", &first_order_xml(), &["END_AT=0.5"]);
    let output = fmu_master(
        &[
            "simulate",
            "ends.fmu",
            "--stop-time",
            "3",
            "--step",
            "0.25",
            "--output",
            "out.csv",
        ],
        dir.path(),
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let (_, rows) = read_csv(&dir.path().join("out.csv"));
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(times, [0.0, 0.25, 0.5]);
}

/// fmi2Discard without fmi2Terminated stays an error, reported at the communication point the step
/// started from (0 + 7 · 0.1 printed as 0.7, not 0.7000000000000001), the rows so far kept.
#[test]
fn a_discard_without_termination_is_an_error_at_the_communication_point() {
    let dir = tempfile::tempdir().unwrap();
    fmu_with(
        dir.path(),
        "discards",
        &first_order_xml(),
        &["DISCARD_AT=0.65"],
    );
    let output = fmu_master(
        &[
            "simulate",
            "discards.fmu",
            "--stop-time",
            "2",
            "--step",
            "0.1",
            "--output",
            "out.csv",
        ],
        dir.path(),
    );
    let err = stderr(&output);
    assert!(!output.status.success(), "{err}");
    assert!(
        err.contains("error: the run stopped: unit `first_order` at t = 0.7 s: fmi2DoStep returned fmi2Discard: cannot step from t = 0.7"),
        "{err}"
    );
    let (_, rows) = read_csv(&dir.path().join("out.csv"));
    assert_eq!(rows.len(), 8, "rows 0 … 0.7 kept");
}

/// FirstOrder's description with three rules broken that do not stop a co-simulation: an output
/// missing from InitialUnknowns (as pythonfmu writes), an output depending on a parameter
/// (DependencyKnown, as the Reference FMUs' BouncingBall), a dependenciesKind on an Integer.
fn bent_xml() -> String {
    let xml = first_order_xml();
    let bent = xml
        .replace(
            "      <Unknown index=\"8\" dependencies=\"\"/>\n    </InitialUnknowns>",
            "    </InitialUnknowns>",
        )
        .replace(
            "<Outputs>\n      <Unknown index=\"2\" dependencies=\"\"/>\n      <Unknown index=\"6\" dependencies=\"1\"/>",
            "<Outputs>\n      <Unknown index=\"2\" dependencies=\"\"/>\n      <Unknown index=\"6\" dependencies=\"1 3\"/>",
        );
    assert_ne!(
        bent, xml,
        "the fixture's ModelStructure changed: update bent_xml"
    );
    bent
}

#[test]
fn rules_that_do_not_stop_a_cosimulation_are_warnings_and_strict_refuses_them() {
    let dir = tempfile::tempdir().unwrap();
    fmu_with(dir.path(), "bent", &bent_xml(), &[]);
    let output = fmu_master(
        &[
            "simulate",
            "bent.fmu",
            "--stop-time",
            "1",
            "--output",
            "out.csv",
        ],
        dir.path(),
    );
    let err = stderr(&output);
    assert!(output.status.success(), "{err}");
    for rule in ["InitialUnknowns", "DependencyKnown"] {
        let lines: Vec<&str> = err
            .lines()
            .filter(|l| l.contains(&format!("FMI 2.0 rule {rule}:")))
            .collect();
        assert_eq!(lines.len(), 1, "each broken rule once: {err}");
        assert!(
            lines[0].starts_with("warning: unit `first_order` ("),
            "{err}"
        );
    }
    assert!(err.contains("variable 'steps' (index 8)"), "{err}");
    assert!(err.contains("variable 'k' (index 3)"), "{err}");

    let output = fmu_master(
        &["simulate", "bent.fmu", "--stop-time", "1", "--strict"],
        dir.path(),
    );
    let err = stderr(&output);
    assert!(!output.status.success(), "{err}");
    assert!(err.contains("(refused: strict)"), "{err}");
    assert!(err.contains("rule InitialUnknowns:"), "{err}");

    // The scenario key does what --strict does.
    std::fs::write(
        dir.path().join("strict.toml"),
        "strict = true\nstop_time = 1.0\nstep = 0.1\n[units.a]\nfmu = \"bent.fmu\"\n",
    )
    .unwrap();
    let output = fmu_master(&["run", "strict.toml", "--out", "o"], dir.path());
    assert!(!output.status.success());
    assert!(
        stderr(&output).contains("(refused: strict)"),
        "{}",
        stderr(&output)
    );

    // info always shows the description, and every broken rule with what run does about it.
    let output = fmu_master(&["info", "bent.fmu"], dir.path());
    let out = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(out.contains("model        FirstOrder"), "{out}");
    assert!(
        out.contains("FMI 2.0 rules this model description breaks (2):"),
        "{out}"
    );
    assert!(
        out.contains("  - rule InitialUnknowns (warning: run loads it, --strict refuses it): "),
        "{out}"
    );
}

/// Two variables of one name: which one a scenario means is undecidable, so it is refused (and
/// `info` still shows the description).
#[test]
fn rules_a_cosimulation_cannot_run_with_refuse_the_fmu() {
    let dir = tempfile::tempdir().unwrap();
    let xml = first_order_xml().replace("name=\"ku\"", "name=\"y\"");
    fmu_with(dir.path(), "twice", &xml, &[]);
    let output = fmu_master(&["simulate", "twice.fmu", "--stop-time", "1"], dir.path());
    let err = stderr(&output);
    assert!(!output.status.success(), "{err}");
    assert!(
        err.contains("breaks 1 rule of FMI 2.0 that a co-simulation cannot run with:\n  - rule DuplicateName: "),
        "{err}"
    );
    let output = fmu_master(&["info", "twice.fmu"], dir.path());
    let out = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        out.contains("rule DuplicateName (refused: a co-simulation cannot run with it)"),
        "{out}"
    );
}

#[test]
fn a_model_exchange_only_fmu_is_refused_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let xml = first_order_xml().replace(
        "<CoSimulation modelIdentifier=\"first_order\" canHandleVariableCommunicationStepSize=\"true\"/>",
        "<ModelExchange modelIdentifier=\"first_order\"/>",
    );
    assert!(xml.contains("<ModelExchange"));
    fmu_with(dir.path(), "me", &xml, &[]);
    let output = fmu_master(&["simulate", "me.fmu"], dir.path());
    let err = stderr(&output);
    assert!(!output.status.success(), "{err}");
    assert!(
        err.contains("has no co-simulation interface (modelDescription.xml has no <CoSimulation> element: it is a Model Exchange-only FMU"),
        "{err}"
    );
    assert!(
        err.contains("fmu-master is a co-simulation master"),
        "{err}"
    );
    let output = fmu_master(&["info", "me.fmu"], dir.path());
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(String::from_utf8_lossy(&output.stdout).contains("no co-simulation interface"));
}

/// u from a file, linear between rows, a step at the repeated time 1: ku = k u at every row (direct
/// feedthrough, the inputs of t_k set before the outputs of t_k are read), against values worked
/// here from the rows.
#[test]
fn inputs_from_a_file_are_interpolated_and_set_before_the_outputs_are_read() {
    let dir = tempfile::tempdir().unwrap();
    fmu_with(dir.path(), "fo", &first_order_xml(), &[]);
    std::fs::write(dir.path().join("in.csv"), "time,u\n0,0\n1,4\n1,-2\n2,-2\n").unwrap();
    let output = fmu_master(
        &[
            "simulate",
            "fo.fmu",
            "--stop-time",
            "2.5",
            "--step",
            "0.25",
            "--input",
            "in.csv",
            "--set",
            "k=3",
            "--output",
            "out.csv",
        ],
        dir.path(),
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let (header, rows) = read_csv(&dir.path().join("out.csv"));
    assert_eq!(header[2], "ku");
    let u = |t: f64| -> f64 {
        if t < 1.0 {
            4.0 * t
        } else {
            -2.0
        }
    };
    for row in &rows {
        assert_eq!(row[2], 3.0 * u(row[0]), "t = {}", row[0]);
    }
    assert_eq!(rows.len(), 11);

    // The same file through a scenario's `input` key and through `run --input`.
    std::fs::write(
        dir.path().join("s.toml"),
        "stop_time = 2.5\nstep = 0.25\nrecord = [\"a.ku\"]\n[units.a]\nfmu = \"fo.fmu\"\ninput = \"in.csv\"\n[units.a.parameters]\nk = 3\n",
    )
    .unwrap();
    let output = fmu_master(&["run", "s.toml", "--out", "o1"], dir.path());
    assert!(output.status.success(), "{}", stderr(&output));
    let (_, by_key) = read_csv(&dir.path().join("o1/results.csv"));
    std::fs::write(
        dir.path().join("t.toml"),
        "stop_time = 2.5\nstep = 0.25\nrecord = [\"a.ku\"]\n[units.a]\nfmu = \"fo.fmu\"\n[units.a.parameters]\nk = 3\n",
    )
    .unwrap();
    let output = fmu_master(
        &["run", "t.toml", "--out", "o2", "--input", "a=in.csv"],
        dir.path(),
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let (_, by_flag) = read_csv(&dir.path().join("o2/results.csv"));
    let column: Vec<f64> = rows.iter().map(|r| r[2]).collect();
    assert_eq!(by_key.iter().map(|r| r[1]).collect::<Vec<_>>(), column);
    assert_eq!(by_flag, by_key);
}

#[test]
fn bad_input_files_name_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    fmu_with(dir.path(), "fo", &first_order_xml(), &[]);
    for (text, expected) in [
        (
            "time,u,y\n0,1,2\n",
            "in.csv: line 1, column 3: `y` is an output, not an input",
        ),
        (
            "time,u\n0,1\n2,1\n1,1\n",
            "in.csv: line 4, column 1: time 1 is before the previous row's 2",
        ),
        (
            "time,u\n0,1\n1,x\n",
            "in.csv: line 3, column 2: `x` is not a finite number (column `u`)",
        ),
        (
            "time,v\n0,1\n",
            "in.csv: line 1, column 2: `v` is no variable of the FMU",
        ),
    ] {
        std::fs::write(dir.path().join("in.csv"), text).unwrap();
        let output = fmu_master(&["simulate", "fo.fmu", "--input", "in.csv"], dir.path());
        let err = stderr(&output);
        assert!(!output.status.success(), "{text}: {err}");
        assert!(err.contains(expected), "{text}: {err}");
    }
}

/// Without `record`, every output of every unit is recorded (in variable order), and it says so.
#[test]
fn a_scenario_without_record_records_every_output() {
    let dir = tempfile::tempdir().unwrap();
    fmu_with(dir.path(), "fo", &first_order_xml(), &[]);
    std::fs::write(
        dir.path().join("s.toml"),
        "stop_time = 0.5\nstep = 0.1\nconnections = [\"a.y -> b.u\"]\n[units.a]\nfmu = \"fo.fmu\"\n[units.b]\nfmu = \"fo.fmu\"\n",
    )
    .unwrap();
    let output = fmu_master(&["run", "s.toml", "--out", "o"], dir.path());
    let err = stderr(&output);
    assert!(output.status.success(), "{err}");
    assert!(
        err.contains("no `record`: recording every output of every unit (6 columns)"),
        "{err}"
    );
    let (header, rows) = read_csv(&dir.path().join("o/results.csv"));
    assert_eq!(
        header,
        ["time", "a.y", "a.ku", "a.steps", "b.y", "b.ku", "b.steps"]
    );
    assert_eq!(rows.len(), 6);
}
