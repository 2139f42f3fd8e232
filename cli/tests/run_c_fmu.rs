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
