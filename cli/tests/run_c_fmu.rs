//! `fmu-master run` on an FMU the project did not make: FirstOrder, written in C against the official
//! FMI 2.0 headers (tests/fixtures/first_order.c), compiled and zipped here.
mod common;

use common::*;

/// T dy/dt = k u - y with u held constant: y(t) = k u + (y0 - k u) exp(-t / T) (the FMU steps with the
/// exact zero-order-hold solution, so the samples equal the analytic solution to rounding).
#[test]
fn single_unit_matches_the_analytic_solution() {
    let dir = tempfile::tempdir().unwrap();
    first_order_fmu(dir.path());
    std::fs::write(
        dir.path().join("scenario.toml"),
        r#"
stop_time = 3.0
step = 0.01
record = ["plant.y", "plant.u", "plant.ku", "plant.steps"]

[units.plant]
fmu = "first_order.fmu"
logging = true

[units.plant.parameters]
k = 1.5
T = 0.7
y0 = 1

[units.plant.start]
u = 2.0
"#,
    )
    .unwrap();
    let output = fmu_master(&["run", "scenario.toml", "--out", "out"], dir.path());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "run failed: {stderr}");
    // The variadic logger expanded %s and %g.
    assert!(
        stderr.contains("[plant] instance `plant` fmi2OK [logEvents]: instantiated plant, resources at file:///"),
        "{stderr}"
    );
    assert!(stderr.contains(", k = 1\n"), "{stderr}");
    // The unconnected input is a warning.
    assert!(
        stderr.contains("input not connected, kept at its start value: u"),
        "{stderr}"
    );

    let (header, rows) = read_csv(&dir.path().join("out/results.csv"));
    assert_eq!(
        header,
        ["time", "plant.y", "plant.u", "plant.ku", "plant.steps"]
    );
    assert_eq!(rows.len(), 301);
    let (k, u, t_const, y0) = (1.5, 2.0, 0.7, 1.0);
    for (i, row) in rows.iter().enumerate() {
        let t = row[0];
        assert!((t - i as f64 * 0.01).abs() < 1e-12);
        let expected = k * u + (y0 - k * u) * (-t / t_const).exp();
        assert!(
            (row[1] - expected).abs() < 1e-12,
            "y({t}) = {} but analytic {expected}",
            row[1]
        );
        assert_eq!(row[2], u);
        assert_eq!(row[3], k * u);
        assert_eq!(row[4], i as f64, "one doStep per communication interval");
    }
}

/// a.y -> b.u: b sees a's output sampled at each communication point and held over the step (design.md
/// §4), so b follows the recursion b_{n+1} = k u_n + (b_n - k u_n) exp(-h/T) with u_n = a(t_n)
/// computed analytically: a second derivation of what the master must produce.
#[test]
fn chained_units_follow_the_sampled_data_convention() {
    let dir = tempfile::tempdir().unwrap();
    first_order_fmu(dir.path());
    std::fs::write(
        dir.path().join("chain.toml"),
        r#"
stop_time = 2.0
step = 0.05
connections = ["a.y -> b.u"]
record = ["a.y", "b.u", "b.y", "b.ku"]

[units.a]
fmu = "first_order.fmu"
parameters = { T = 0.5, y0 = 0.0 }
start = { u = 1.0 }

[units.b]
fmu = "first_order.fmu"
parameters = { k = 2.0, T = 0.3 }
"#,
    )
    .unwrap();
    let output = fmu_master(&["run", "chain.toml", "--out", "chain"], dir.path());
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (header, rows) = read_csv(&dir.path().join("chain/results.csv"));
    assert_eq!(header, ["time", "a.y", "b.u", "b.y", "b.ku"]);
    let h: f64 = 0.05;
    let mut b = 0.0;
    for (n, row) in rows.iter().enumerate() {
        let t = n as f64 * h;
        let a = 1.0 - (-t / 0.5).exp();
        assert!((row[1] - a).abs() < 1e-12);
        assert_eq!(
            row[2], row[1],
            "the input equals the output it is connected to"
        );
        assert!(
            (row[3] - b).abs() < 1e-12,
            "b.y({t}) = {} but recursion gives {b}",
            row[3]
        );
        assert!(
            (row[4] - 2.0 * row[1]).abs() < 1e-15,
            "feedthrough output read after its input was set"
        );
        b = 2.0 * a + (b - 2.0 * a) * (-h / 0.3f64).exp();
    }
}

/// A doStep that returns fmi2Error stops the run with unit, time and the FMU's message, and the rows up
/// to that point stay in the CSV.
#[test]
fn a_failing_step_stops_the_run_and_keeps_the_rows() {
    let dir = tempfile::tempdir().unwrap();
    first_order_fmu(dir.path());
    std::fs::write(
        dir.path().join("fail.toml"),
        r#"
stop_time = 1.0
step = 0.1
record = ["plant.y"]
[units.plant]
fmu = "first_order.fmu"
parameters = { fail_at = 0.45 }
start = { u = 1.0 }
"#,
    )
    .unwrap();
    let output = fmu_master(&["run", "fail.toml", "--out", "fail"], dir.path());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        stderr.contains(
            "unit `plant` at t = 0.5 s: fmi2DoStep returned fmi2Error: fail_at reached at t = 0.5"
        ),
        "{stderr}"
    );
    let (_, rows) = read_csv(&dir.path().join("fail/results.csv"));
    // Rows for t = 0.0 … 0.5 were written (the 0.5 row before the failing step).
    assert_eq!(rows.len(), 6);
    assert!((rows[5][0] - 0.5).abs() < 1e-12);
}

/// Two units fed back through outputs without feedthrough is no algebraic loop; through the feedthrough
/// output `ku` it is, and the error names the loop.
#[test]
fn algebraic_loops_through_feedthrough_are_refused_with_the_cycle() {
    let dir = tempfile::tempdir().unwrap();
    first_order_fmu(dir.path());
    let scenario = |connections: &str| {
        format!(
            "stop_time = 1.0\nstep = 0.1\nconnections = {connections}\nrecord = [\"a.y\"]\n\
             [units.a]\nfmu = \"first_order.fmu\"\n[units.b]\nfmu = \"first_order.fmu\"\n"
        )
    };
    std::fs::write(
        dir.path().join("feedback.toml"),
        scenario(r#"["a.y -> b.u", "b.y -> a.u"]"#),
    )
    .unwrap();
    let output = fmu_master(&["run", "feedback.toml", "--out", "feedback"], dir.path());
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );

    std::fs::write(
        dir.path().join("loop.toml"),
        scenario(r#"["a.ku -> b.u", "b.ku -> a.u"]"#),
    )
    .unwrap();
    let output = fmu_master(&["run", "loop.toml", "--out", "loop"], dir.path());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        stderr.contains("loop.toml: algebraic loop through direct feedthrough: "),
        "{stderr}"
    );
    let cycle_a = "a.ku -> b.u => b.ku -> a.u => a.ku";
    let cycle_b = "b.ku -> a.u => a.ku -> b.u => b.ku";
    assert!(
        stderr.contains(cycle_a) || stderr.contains(cycle_b),
        "{stderr}"
    );
}

/// `info` prints the variable table and capabilities.
#[test]
fn info_prints_variables_and_capabilities() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = first_order_fmu(dir.path());
    let output = fmu_master(&["info", fmu.to_str().unwrap()], dir.path());
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("model        FirstOrder"), "{text}");
    assert!(
        text.contains("canHandleVariableCommunicationStepSize   yes"),
        "{text}"
    );
    let row = text
        .lines()
        .find(|l| l.starts_with("T "))
        .expect("a row for T");
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(
        &cells[..7],
        ["T", "3", "parameter", "fixed", "Real", "s", "1.0"]
    );
    assert!(text.contains("ku                       u"), "{text}");
}

/// Simulations on several threads at once (no global state in the master): each gets its own
/// parameters and must match its own analytic solution.
#[test]
fn simulations_run_side_by_side_on_threads() {
    use cosim::recorder::MemoryRecorder;
    use cosim::scenario::Overrides;
    use cosim::simulation::{self, Simulation};

    let dir = tempfile::tempdir().unwrap();
    first_order_fmu(dir.path());
    let handles: Vec<_> = (1..=4)
        .map(|n| {
            let path = dir.path().join(format!("thread{n}.toml"));
            std::fs::write(
                &path,
                format!(
                    "stop_time = 2.0\nstep = 0.01\nrecord = [\"p.y\"]\n[units.p]\nfmu = \"first_order.fmu\"\n\
                     parameters = {{ k = {n}.0, T = 0.5 }}\nstart = {{ u = 1.0 }}\n"
                ),
            )
            .unwrap();
            std::thread::spawn(move || {
                let mut simulation = Simulation::new(simulation::load(&path, Overrides::default()).unwrap()).unwrap();
                let mut recording = MemoryRecorder::with_capacity(201);
                simulation.run(&mut recording, None).unwrap();
                (n, recording)
            })
        })
        .collect();
    for handle in handles {
        let (n, recording) = handle.join().unwrap();
        let y = recording.column("p.y").unwrap();
        assert_eq!(y.len(), 201);
        for (t, y) in recording.time.iter().zip(y) {
            let expected = n as f64 * (1.0 - (-t / 0.5f64).exp());
            assert!(
                (y - expected).abs() < 1e-12,
                "thread {n}: y({t}) = {y} vs {expected}"
            );
        }
    }
}

/// Runs FirstOrder to 1 s with doStep failing from t = 0.45 (so at t = 0.5) with `fail_status` (3 =
/// fmi2Error, 4 = fmi2Fatal): the master's output, the rows it kept, and the FMU's own record of the
/// calls (`FIRST_ORDER_CALL_LOG`: the line of the failure, then the name of every entry point the
/// master called on the instance after it).
fn run_until_failure(fail_status: i32) -> (std::process::Output, usize, Vec<String>) {
    let dir = tempfile::tempdir().unwrap();
    first_order_fmu(dir.path());
    std::fs::write(
        dir.path().join("fail.toml"),
        format!(
            "stop_time = 1.0\nstep = 0.1\nrecord = [\"plant.y\"]\n[units.plant]\nfmu = \"first_order.fmu\"\n\
             parameters = {{ fail_at = 0.45, fail_status = {fail_status} }}\nstart = {{ u = 1.0 }}\n"
        ),
    )
    .unwrap();
    let calls = dir.path().join("calls.txt");
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_fmu-master"))
        .args(["run", "fail.toml", "--out", "fail"])
        .env("FIRST_ORDER_CALL_LOG", &calls)
        .current_dir(dir.path())
        .output()
        .unwrap();
    let (_, rows) = read_csv(&dir.path().join("fail/results.csv"));
    let calls = std::fs::read_to_string(&calls)
        .unwrap_or_else(|e| panic!("the FMU wrote no call log: {e}"))
        .lines()
        .map(str::to_owned)
        .collect();
    (output, rows.len(), calls)
}

/// FMI 2.0 §2.1.3: after fmi2Fatal "it is not possible to call any other function for any of the FMU
/// instances" — not fmi2Terminate, not fmi2FreeInstance. The run fails naming fmi2Fatal and keeps its
/// rows, and the FMU counts no call after its doStep returned it.
#[test]
fn after_fmi2fatal_the_master_calls_nothing_more() {
    let (output, rows, calls) = run_until_failure(4);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(
            "unit `plant` at t = 0.5 s: fmi2DoStep returned fmi2Fatal: fail_at reached at t = 0.5"
        ),
        "{stderr}"
    );
    assert_eq!(rows, 6, "the rows of t = 0 … 0.5 stay");
    assert_eq!(calls[0], "failed with fmi2Fatal at t = 0.5");
    let after = &calls[1..];
    assert_eq!(after.len(), 0, "called after fmi2Fatal: {after:?}");
}

/// FMI 2.0 §2.1.3 (as of 2.0.5, fmi2Reset included): after fmi2Error the instance may only be freed,
/// reset, or have its FMU state restored (fmi2SetFMUstate and the other state functions) or its
/// debug logging set. The master, which does not retry, frees it: exactly one fmi2FreeInstance, and
/// no fmi2Terminate, no fmi2GetReal of the final values.
#[test]
fn after_fmi2error_the_master_only_frees_the_instance() {
    const ALLOWED: [&str; 9] = [
        "fmi2FreeInstance",
        "fmi2Reset",
        "fmi2SetDebugLogging",
        "fmi2GetFMUstate",
        "fmi2SetFMUstate",
        "fmi2FreeFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SerializeFMUstate",
        "fmi2DeSerializeFMUstate",
    ];
    let (output, rows, calls) = run_until_failure(3);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(
            "unit `plant` at t = 0.5 s: fmi2DoStep returned fmi2Error: fail_at reached at t = 0.5"
        ),
        "{stderr}"
    );
    assert_eq!(rows, 6);
    assert_eq!(calls[0], "failed with fmi2Error at t = 0.5");
    let after = &calls[1..];
    for call in after {
        assert!(
            ALLOWED.contains(&call.as_str()),
            "{call} after fmi2Error: {after:?}"
        );
    }
    assert_eq!(after, ["fmi2FreeInstance"]);
}
