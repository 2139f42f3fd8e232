//! Hardware-in-the-loop in lockstep: a unit served over loopback UDP by `fmu-master serve` gives the
//! same results, bit for bit, as the same unit in process — for a feedthrough unit (a controller) and
//! for a unit without feedthrough (a plant). The units are FirstOrder (tests/fixtures/first_order.c,
//! compiled against the official headers): `y` is its state, `ku = k u` its feedthrough output.
mod common;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::*;

/// A `fmu-master serve FMU --bind 127.0.0.1:0 --once` child and the address it printed.
pub struct Served {
    child: Child,
    pub address: String,
}

impl Served {
    pub fn start(fmu: &Path) -> Served {
        let mut child = Command::new(env!("CARGO_BIN_EXE_fmu-master"))
            .arg("serve")
            .arg(fmu)
            .args(["--bind", "127.0.0.1:0", "--once"])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("fmu-master serve starts");
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let address = line
            .trim()
            .strip_prefix("listening on ")
            .unwrap_or_else(|| panic!("serve printed {line:?}"))
            .to_owned();
        Served { child, address }
    }

    /// Waits (bounded) for the server to exit after its session, and returns its stderr.
    pub fn finish(mut self) -> String {
        let deadline = Instant::now() + Duration::from_secs(20);
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                let mut stderr = String::new();
                std::io::Read::read_to_string(self.child.stderr.as_mut().unwrap(), &mut stderr)
                    .unwrap();
                assert!(status.success(), "serve failed: {stderr}");
                return stderr;
            }
            assert!(
                Instant::now() < deadline,
                "serve --once did not exit after TERMINATE"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        if self.child.try_wait().ok().flatten().is_none() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

const TIMES: &str = "stop_time = 2.0\nstep = 0.01\n";

/// The closed loop plant.y -> controller.u, controller.ku -> plant.u: plant k = 1, T = 0.5, y0 = 1;
/// controller k = -0.8, T = 0.3 (its state y follows u with a lag; ku = -0.8 u is its feedthrough).
const CONNECTIONS: &str = r#"
connections = ["plant.y -> controller.u", "controller.ku -> plant.u"]
record = ["plant.y", "controller.y", "controller.ku"]
"#;

const PLANT_FMU: &str = r#"
[units.plant]
fmu = "first_order.fmu"
[units.plant.parameters]
k = 1.0
T = 0.5
y0 = 1.0
"#;

const CONTROLLER_FMU: &str = r#"
[units.controller]
fmu = "first_order.fmu"
[units.controller.parameters]
k = -0.8
T = 0.3
y0 = 0.25
"#;

fn run_scenario(dir: &Path, name: &str, text: &str) -> String {
    std::fs::write(dir.join(format!("{name}.toml")), text).unwrap();
    let output = fmu_master(&["run", &format!("{name}.toml"), "--out", name], dir);
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(output.status.success(), "{name}: {stderr}");
    stderr
}

fn csv(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name).join("results.csv")).unwrap()
}

#[test]
fn a_served_feedthrough_controller_matches_the_in_process_run_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = first_order_fmu(dir.path());
    run_scenario(
        dir.path(),
        "local",
        &format!("{TIMES}{CONNECTIONS}{PLANT_FMU}{CONTROLLER_FMU}"),
    );
    let served = Served::start(&fmu);
    let remote_controller = format!(
        r#"
[units.controller]
[units.controller.parameters]
k = -0.8
T = 0.3
y0 = 0.25
[units.controller.udp]
peer = "{}"
inputs = ["u"]
outputs = ["y", "ku"]
feedthrough = true
timeout = 5000
"#,
        served.address
    );
    let stderr = run_scenario(
        dir.path(),
        "remote",
        &format!("{TIMES}{CONNECTIONS}{PLANT_FMU}{remote_controller}"),
    );
    let local = csv(dir.path(), "local");
    assert_eq!(local.lines().count(), 202);
    assert_eq!(local, csv(dir.path(), "remote"), "the CSVs differ");
    // INIT, one request per step, the stop-time evaluation, TERMINATE; nothing lost or rejected.
    assert!(
        stderr.contains("link `controller`")
            && stderr.contains(": 203 requests, 203 replies, 0 retransmitted, 0 lost (0 held), 0 stale/duplicate discarded, 0 rejected"),
        "{stderr}"
    );
    let serve_log = served.finish();
    assert!(serve_log.contains("201 steps"), "{serve_log}");
    assert!(serve_log.contains("mode 1"), "{serve_log}");
}

#[test]
fn a_served_plant_matches_the_in_process_run_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = first_order_fmu(dir.path());
    // The plant's `ku` depends on its input: a plant without feedthrough exposes its state only.
    let record = "record = [\"plant.y\", \"controller.y\", \"controller.ku\"]\n";
    let connections = "connections = [\"plant.y -> controller.u\", \"controller.ku -> plant.u\"]\n";
    run_scenario(
        dir.path(),
        "local",
        &format!("{TIMES}{connections}{record}{PLANT_FMU}{CONTROLLER_FMU}"),
    );
    let served = Served::start(&fmu);
    let remote_plant = format!(
        r#"
[units.plant]
[units.plant.parameters]
k = 1.0
T = 0.5
y0 = 1.0
[units.plant.udp]
peer = "{}"
inputs = ["u"]
outputs = ["y"]
timeout = 5000
"#,
        served.address
    );
    let stderr = run_scenario(
        dir.path(),
        "remote",
        &format!("{TIMES}{connections}{record}{remote_plant}{CONTROLLER_FMU}"),
    );
    let local = csv(dir.path(), "local");
    assert_eq!(local.lines().count(), 202);
    assert_eq!(local, csv(dir.path(), "remote"), "the CSVs differ");
    // INIT, one request per step, TERMINATE.
    assert!(
        stderr.contains(": 202 requests, 202 replies, 0 retransmitted, 0 lost"),
        "{stderr}"
    );
    let serve_log = served.finish();
    assert!(serve_log.contains("200 steps"), "{serve_log}");
    assert!(serve_log.contains("mode 0"), "{serve_log}");
}

/// The declared interface is validated like an FMU's: unknown variables, causality (a remote input
/// as a connection source), and feedthrough loops are errors before anything is sent.
#[test]
fn remote_units_are_validated_like_fmus() {
    let dir = tempfile::tempdir().unwrap();
    first_order_fmu(dir.path());
    let remote = |connections: &str, udp_extra: &str| {
        format!(
            "{TIMES}connections = [{connections}]\n{PLANT_FMU}[units.controller]\n[units.controller.udp]\npeer = \"127.0.0.1:9\"\ninputs = [\"u\"]\noutputs = [\"ku\"]\n{udp_extra}"
        )
    };
    let fails = |name: &str, text: String, needle: &str| {
        std::fs::write(dir.path().join(format!("{name}.toml")), text).unwrap();
        let output = fmu_master(&["run", &format!("{name}.toml")], dir.path());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "{name} should fail");
        assert!(stderr.contains(needle), "{name}: {stderr}");
    };
    fails(
        "unknown",
        remote("\"plant.y -> controller.v\"", ""),
        "unit `controller` has no variable `v`",
    );
    fails(
        "causality",
        remote("\"controller.u -> plant.u\"", ""),
        "`controller.u` is an input; a connection's source must be an output",
    );
    // Feedthrough both ways: plant.ku depends on plant.u in FirstOrder's ModelStructure.
    fails(
        "loop",
        remote(
            "\"plant.ku -> controller.u\", \"controller.ku -> plant.u\"",
            "feedthrough = true\n",
        ),
        "algebraic loop through direct feedthrough",
    );
    fails(
        "range",
        remote("", "inputs = [\"u[3..1]\"]\n").replace("inputs = [\"u\"]\n", ""),
        "a range is written name[a..b]",
    );
    fails(
        "policy",
        remote("", "on_timeout = \"retry\"\n"),
        "unknown variant `retry`",
    );
    fails(
        "twice",
        remote("", "").replace("outputs = [\"ku\"]", "outputs = [\"ku\", \"u\"]"),
        "`u` is declared twice (first by units.controller.udp.inputs[0])",
    );
    fails(
        "port",
        remote("", "").replace("127.0.0.1:9", "127.0.0.1:0"),
        "port 0 is not a peer's port",
    );
    fails(
        "instance",
        remote("", "").replace(
            "[units.controller]\n",
            "[units.controller]\ninstance = \"c\"\n",
        ),
        "a remote unit has no FMU instance name",
    );
    fails(
        "both",
        remote("", "").replace(
            "[units.controller]\n",
            "[units.controller]\nfmu = \"first_order.fmu\"\n",
        ),
        "not both",
    );
}

/// A served FMU that fails (FirstOrder's doStep returns fmi2Error from `fail_at` on) answers ERROR with
/// the FMU's message; the master stops with it, naming the unit, and keeps the CSV rows so far.
#[test]
fn a_failing_served_fmu_stops_the_run_and_the_csv_is_kept() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = first_order_fmu(dir.path());
    let served = Served::start(&fmu);
    let text = format!(
        r#"{TIMES}{CONNECTIONS}{CONTROLLER_FMU}
[units.plant]
[units.plant.parameters]
k = 1.0
T = 0.5
y0 = 1.0
fail_at = 0.5
[units.plant.udp]
peer = "{}"
inputs = ["u"]
outputs = ["y"]
timeout = 5000
"#,
        served.address
    );
    std::fs::write(dir.path().join("failing.toml"), text).unwrap();
    let output = fmu_master(&["run", "failing.toml", "--out", "failing"], dir.path());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        stderr.contains("unit `plant`")
            && stderr.contains(
                "with ERROR: unit `served_FirstOrder` at t = 0.5 s: fmi2DoStep returned fmi2Error"
            )
            && stderr.contains("the rows up to the failure are kept in failing/results.csv"),
        "{stderr}"
    );
    let (_, rows) = read_csv(&dir.path().join("failing/results.csv"));
    assert_eq!(rows.len(), 51, "rows t = 0 … 0.5");
    drop(served);
}

/// `run --realtime` paces the loop, adds `wallclock_lateness` (s, never negative) to the CSV and prints
/// the lateness statistics (their values are the machine's: reported, not asserted).
#[test]
fn a_paced_run_reports_its_lateness() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = first_order_fmu(dir.path());
    let served = Served::start(&fmu);
    let remote_controller = format!(
        "[units.controller]\n[units.controller.parameters]\nk = -0.8\nT = 0.3\n[units.controller.udp]\npeer = \"{}\"\ninputs = [\"u\"]\noutputs = [\"y\", \"ku\"]\nfeedthrough = true\ntimeout = 5000\n",
        served.address
    );
    std::fs::write(
        dir.path().join("paced.toml"),
        format!("stop_time = 0.5\nstep = 0.01\n{CONNECTIONS}{PLANT_FMU}{remote_controller}"),
    )
    .unwrap();
    let started = Instant::now();
    let output = fmu_master(
        &["run", "paced.toml", "--out", "paced", "--realtime"],
        dir.path(),
    );
    let elapsed = started.elapsed();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    // Paced: 0.5 s simulated, about 0.5 s of wall clock (printed; the pacer's release times are tested on
    // a simulated clock in cosim::pacing).
    eprintln!("0.5 s paced run took {elapsed:?}");
    assert!(
        stderr.contains("real time: 51 communication points, lateness mean "),
        "{stderr}"
    );
    assert!(stderr.contains(" deadline miss"), "{stderr}");
    let (header, rows) = read_csv(&dir.path().join("paced/results.csv"));
    assert_eq!(
        header.last().map(String::as_str),
        Some("wallclock_lateness")
    );
    assert_eq!(rows.len(), 51);
    assert!(rows.iter().all(|r| r[r.len() - 1] >= 0.0));
    assert_eq!(
        rows[0][rows[0].len() - 1],
        0.0,
        "the first point defines the clock"
    );
    // The peer saw the whole run, one datagram per message: INIT, a STEP_REQUEST at each of the 50
    // points t = 0 … 0.49 and the evaluation (h = 0) at the stop time (a feedthrough unit), TERMINATE.
    let served = served.finish();
    assert!(
        served.contains("serve: 53 datagrams, 1 sessions, 51 steps, 0 duplicates"),
        "{served}"
    );
}
