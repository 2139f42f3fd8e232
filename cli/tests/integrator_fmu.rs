//! The master on another FMU it did not write the C of: `Integrator`, the fmi2 export layer's test
//! model (packaged here with the `packaging` library), alone and in a loop with the C FirstOrder FMU;
//! enumeration and string parameters, and its fmi2Warning / fmi2Discard / panic paths.
mod common;
#[path = "../../fmi2/examples/integrator_model/mod.rs"]
#[allow(dead_code)]
mod integrator_model;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use packaging::{package, CargoTarget, FmuSource, Profile, Workspace};

fn integrator() -> &'static PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let source = FmuSource {
            model_identifier: "Integrator".into(),
            package: "fmi2".into(),
            target: CargoTarget::Example("integrator_fmu".into()),
        };
        let description = fmi2::describe::<integrator_model::Integrator>().unwrap();
        package(
            &Workspace::locate().unwrap(),
            &source,
            &description,
            Profile::current(),
        )
        .unwrap()
    })
}

fn scenario(dir: &Path, text: &str) -> std::process::Output {
    std::fs::copy(integrator(), dir.join("Integrator.fmu")).unwrap();
    std::fs::write(dir.join("s.toml"), text).unwrap();
    common::fmu_master(&["run", "s.toml", "--out", "out"], dir)
}

/// angle' = s·gain·rate with the input held: angle(t) = angle0 + s·gain·rate·t exactly per step.
#[test]
fn integrator_with_enumeration_and_string_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let output = scenario(
        dir.path(),
        r#"
stop_time = 1.0
step = 0.1
record = ["int.angle", "int.rate_out", "int.steps"]
[units.int]
fmu = "Integrator.fmu"
parameters = { gain = 2.0, angle0 = 0.5, direction = "reverse", label = "set by the master", frozen = false }
start = { rate = 0.25 }
"#,
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (header, rows) = common::read_csv(&dir.path().join("out/results.csv"));
    assert_eq!(header, ["time", "int.angle", "int.rate_out", "int.steps"]);
    assert_eq!(rows.len(), 11);
    for (k, row) in rows.iter().enumerate() {
        let expected = 0.5 - 2.0 * 0.25 * row[0];
        assert!(
            (row[1] - expected).abs() < 1e-14,
            "angle({}) = {} vs {expected}",
            row[0],
            row[1]
        );
        assert_eq!(row[2], -0.5);
        assert_eq!(row[3], k as f64);
    }
}

/// FirstOrder (C) feeds the Integrator (Rust): angle_{k+1} = angle_k + gain·y(t_k)·h with y analytic.
#[test]
fn a_c_fmu_feeds_a_rust_fmu() {
    let dir = tempfile::tempdir().unwrap();
    common::first_order_fmu(dir.path());
    let output = scenario(
        dir.path(),
        r#"
stop_time = 2.0
step = 0.05
connections = ["source.y -> int.rate"]
record = ["source.y", "int.angle"]
[units.source]
fmu = "first_order.fmu"
parameters = { T = 0.4 }
start = { u = 1.0 }
[units.int]
fmu = "Integrator.fmu"
parameters = { gain = 3.0 }
"#,
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (_, rows) = common::read_csv(&dir.path().join("out/results.csv"));
    let mut angle = 0.0;
    for row in &rows {
        let y = 1.0 - (-row[0] / 0.4f64).exp();
        assert!((row[1] - y).abs() < 1e-12);
        assert!(
            (row[2] - angle).abs() < 1e-12,
            "angle({}) = {} vs {angle}",
            row[0],
            row[2]
        );
        angle += 3.0 * y * 0.05;
    }
}

#[test]
fn warnings_go_on_and_discard_or_panic_stop_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let run = |parameters: &str| {
        scenario(
            dir.path(),
            &format!(
                "stop_time = 0.3\nstep = 0.1\nrecord = [\"int.angle\"]\n[units.int]\nfmu = \"Integrator.fmu\"\n\
                 log_categories = [\"logStatusWarning\", \"logStatusDiscard\"]\n\
                 parameters = {{ {parameters} }}\nstart = {{ rate = 2.0 }}\n"
            ),
        )
    };
    // |gain·rate| = 200 > 100: every step warns, the run finishes.
    let output = run("gain = 100.0");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning: unit `int` at t = 0 s: fmi2DoStep returned fmi2Warning"),
        "{stderr}"
    );
    assert!(stderr.contains("exceeds 100 rad/s"), "{stderr}");
    let (_, rows) = common::read_csv(&dir.path().join("out/results.csv"));
    assert_eq!(rows.len(), 4);

    let output = run("fault = 1");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(stderr.contains("unit `int` at t = 0 s: fmi2DoStep returned fmi2Discard: fmi2DoStep: fault 1: step at t=0 discarded"), "{stderr}");

    let output = run("fault = 3");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        stderr.contains("unit `int` at t = 0 s: fmi2DoStep returned fmi2"),
        "{stderr}"
    );
    assert!(
        stderr.contains("panic"),
        "the FMU's panic message reaches the user: {stderr}"
    );
}

/// `run --log-fmi-calls`: every call the master makes, in order, with its arguments and status, the
/// values of fmi2GetReal as the FMU returned them (the same numbers results.csv records); nothing of it
/// without the flag.
#[test]
fn log_fmi_calls_prints_every_call_with_arguments_and_status() {
    use integrator_model::{ANGLE, GAIN};
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(integrator(), dir.path().join("Integrator.fmu")).unwrap();
    std::fs::write(
        dir.path().join("s.toml"),
        r#"
stop_time = 0.2
step = 0.1
record = ["int.angle"]
[units.int]
fmu = "Integrator.fmu"
parameters = { gain = 2.0, angle0 = 0.5 }
start = { rate = 0.25 }
"#,
    )
    .unwrap();
    let run = |extra: &[&str]| {
        let args = [&["run", "s.toml", "--out", "out"][..], extra].concat();
        let output = common::fmu_master(&args, dir.path());
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        String::from_utf8(output.stderr).unwrap()
    };
    let quiet = run(&[]);
    assert!(!quiet.contains("fmi2DoStep("), "{quiet}");

    let log = run(&["--log-fmi-calls"]);
    let calls: Vec<&str> = log
        .lines()
        .filter(|l| l.starts_with("[int] fmi2"))
        .collect();
    let position = |prefix: &str| {
        calls
            .iter()
            .position(|l| l.starts_with(prefix))
            .unwrap_or_else(|| panic!("no {prefix} in\n{log}"))
    };
    let order = [
        "[int] fmi2Instantiate(instanceName=\"int\", fmuType=fmi2CoSimulation, fmuGUID=\"{",
        "[int] fmi2SetupExperiment(",
        "[int] fmi2EnterInitializationMode() -> fmi2OK",
        "[int] fmi2ExitInitializationMode() -> fmi2OK",
        "[int] fmi2DoStep(currentCommunicationPoint=0, communicationStepSize=0.1, noSetFMUStatePriorToCurrentPoint=fmi2True) -> fmi2OK",
        "[int] fmi2DoStep(currentCommunicationPoint=0.1, communicationStepSize=0.1, noSetFMUStatePriorToCurrentPoint=fmi2True) -> fmi2OK",
        "[int] fmi2Terminate() -> fmi2OK",
        "[int] fmi2FreeInstance()",
    ];
    let positions: Vec<usize> = order.iter().map(|p| position(p)).collect();
    assert!(
        positions.windows(2).all(|w| w[0] < w[1]),
        "{positions:?} in\n{log}"
    );
    assert_eq!(
        calls.iter().filter(|l| l.contains("fmi2DoStep(")).count(),
        2
    );
    // The parameters set before initialization, value reference beside value.
    let pairs = |line: &str| -> Vec<(u32, f64)> {
        let list = |key: &str| -> Vec<String> {
            let from = line.find(key).unwrap() + key.len();
            let to = from + line[from..].find(']').unwrap();
            line[from..to].split(", ").map(str::to_owned).collect()
        };
        let vrs = list("vr=[");
        let values = list("value=[");
        vrs.iter()
            .zip(&values)
            .map(|(r, v)| (r.parse().unwrap(), v.parse().unwrap()))
            .collect()
    };
    let set: Vec<(u32, f64)> = calls[..positions[2]]
        .iter()
        .filter(|l| l.starts_with("[int] fmi2SetReal(") && l.ends_with("-> fmi2OK"))
        .flat_map(|l| pairs(l))
        .collect();
    assert!(set.contains(&(GAIN, 2.0)), "{set:?}");
    assert!(set.contains(&(integrator_model::ANGLE0, 0.5)), "{set:?}");
    // angle(0.1) = 0.5 + 2 · 0.25 · 0.1 = 0.55 (direction forward), read after the first step.
    let read_after_first_step = &calls[positions[4]..positions[5]];
    assert!(
        read_after_first_step
            .iter()
            .any(|l| l.starts_with("[int] fmi2GetReal(")
                && l.contains(&format!("vr=[{ANGLE}"))
                && l.contains("value=[0.55")),
        "{read_after_first_step:?}"
    );
}
