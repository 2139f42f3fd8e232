//! `fmu-master sweep` end to end: failing runs recorded exactly, bad campaign files named, `--resume`
//! after a kill, and the same runs.csv bytes for `--jobs 1` and `--jobs 2`.
//!
//! The C FirstOrder FMU (tests/fixtures/first_order.c, compiled against the official headers) gives
//! failures on demand (`fail_at`: doStep fails from that time on; T = 0: initialisation fails); the
//! AUV FMUs (`cargo run --release -p packaging`, as ./run-tests does) give the real campaign.
mod common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_owned()
}

/// A FirstOrder unit `fo` driven by u = 1 for 2 s, and a campaign over it (`campaign` is appended to
/// the common head).
fn first_order_campaign(dir: &Path, campaign: &str) -> PathBuf {
    let fmu = common::first_order_fmu(dir);
    std::fs::write(
        dir.join("base.toml"),
        format!(
            "stop_time = 2.0\nstep = 0.1\nrecord = [\"fo.y\"]\n[units.fo]\nfmu = \"{}\"\n[units.fo.start]\nu = 1.0\n",
            fmu.display()
        ),
    )
    .unwrap();
    let path = dir.join("campaign.toml");
    std::fs::write(
        &path,
        format!("base = \"base.toml\"\nmetrics = \"signals\"\nsignals = [\"fo.y\"]\n{campaign}"),
    )
    .unwrap();
    path
}

fn sweep(args: &[&str], cwd: &Path) -> std::process::Output {
    let mut all = vec!["sweep"];
    all.extend_from_slice(args);
    common::fmu_master(&all, cwd)
}

/// The campaign `text` written to `dir/NAME.toml` and swept on one worker into `dir/NAME`: its
/// runs.csv.
fn sweep_text(dir: &Path, name: &str, text: &str) -> Vec<u8> {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    let out = dir.join(name);
    ok(&sweep(
        &[
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "1",
        ],
        dir,
    ));
    std::fs::read(out.join("runs.csv")).unwrap()
}

fn ok(output: &std::process::Output) {
    assert!(
        output.status.success(),
        "fmu-master failed:\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

/// The fields of a runs.csv, RFC 4180 quoting undone (a second reader: the crate's own is not used).
fn rows(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|line| {
            let (mut fields, mut field, mut quoted, mut last) =
                (Vec::new(), String::new(), false, ' ');
            for c in line.chars() {
                match c {
                    '"' if quoted => quoted = false,
                    '"' => {
                        if last == '"' {
                            field.push('"');
                        }
                        quoted = true;
                    }
                    ',' if !quoted => fields.push(std::mem::take(&mut field)),
                    c => field.push(c),
                }
                last = c;
            }
            fields.push(field);
            fields
        })
        .collect()
}

#[test]
fn failing_runs_are_recorded_and_the_campaign_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let campaign = first_order_campaign(
        dir.path(),
        r#"plan = "factorial"
[[factors]]
target = "fo.fail_at"
values = [1e300, 0.5, 1e300, 1.25]
[paired]
name = "T"
target = "fo.T"
values = [1.0, 0.0]
labels = ["healthy", "broken"]
"#,
    );
    let out = dir.path().join("out");
    let output = sweep(
        &[
            campaign.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "2",
        ],
        dir.path(),
    );
    ok(&output);
    let table = rows(&out.join("runs.csv"));
    let header = &table[0];
    assert_eq!(
        header[..9],
        [
            "run",
            "sample",
            "fo.fail_at",
            "T",
            "arm",
            "status",
            "unit",
            "time",
            "message"
        ]
    );
    assert_eq!(table.len(), 1 + 8);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    for (id, row) in table[1..].iter().enumerate() {
        assert_eq!(row[0], id.to_string());
        let fail_at: f64 = row[column("fo.fail_at")].parse().unwrap();
        let broken = id % 2 == 1;
        let status = &row[column("status")];
        if broken {
            // T = 0: the FMU refuses to initialise.
            assert_eq!(status, "error", "run {id}: {row:?}");
            assert_eq!(row[column("unit")], "fo");
            assert!(
                row[column("message")].contains("must be positive"),
                "{row:?}"
            );
        } else if fail_at < 2.0 {
            // doStep fails at the first communication point at or after fail_at.
            assert_eq!(status, "error", "run {id}: {row:?}");
            assert_eq!(row[column("unit")], "fo");
            let time: f64 = row[column("time")].parse().unwrap();
            assert!(
                time >= fail_at - 1e-9 && time < fail_at + 0.1,
                "{time} vs {fail_at}"
            );
            assert!(
                row[column("message")].contains("fail_at reached"),
                "{row:?}"
            );
            assert!(row[column("fo.y:final")].is_empty());
        } else {
            assert_eq!(status, "ok", "run {id}: {row:?}");
            // T dx/dt = u − x from 0 with T = 1: y(2) = 1 − e^(−2), to the solver's accuracy.
            let y: f64 = row[column("fo.y:final")].parse().unwrap();
            assert!((y - (1.0 - (-2.0f64).exp())).abs() < 0.02, "y(2) = {y}");
        }
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("| healthy | 4 | 2 | 2 | 0 |"), "{summary}");
    assert!(summary.contains("| broken | 4 | 0 | 4 | 0 |"), "{summary}");
}

#[test]
fn bad_campaign_files_name_the_file_and_the_key() {
    let dir = tempfile::tempdir().unwrap();
    for (body, key, words) in [
        (
            "plan = \"factorial\"\n[[factors]]\ntarget = \"fo.nope\"\nvalues = [1]\n",
            "factors[0].target",
            "no variable `nope`",
        ),
        (
            "plan = \"factorial\"\n[[factors]]\ntarget = \"other.k\"\nvalues = [1]\n",
            "factors[0].target",
            "no unit `other`",
        ),
        (
            "plan = \"lhs\"\n[[factors]]\ntarget = \"fo.k\"\nuniform = [0, 1]\n",
            "samples",
            "missing",
        ),
        (
            "plan = \"factorial\"\n[[factors]]\ntarget = \"fo.k\"\nuniform = [0, 1]\n",
            "factors[0].levels",
            "missing",
        ),
        (
            "plan = \"sobol\"\nsamples = 4\n[[factors]]\ntarget = \"fo.k\"\nlog_uniform = [-1, 1]\n",
            "factors[0].log_uniform",
            "0 < min",
        ),
        (
            "plan = \"factorial\"\n[paired]\ntarget = \"fo.k\"\nvalues = [1, 2]\nlabels = [\"a\"]\n",
            "paired.labels",
            "1 labels for 2 values",
        ),
        ("plan = \"grid\"\n", "plan", "not a plan"),
    ] {
        let campaign = first_order_campaign(dir.path(), body);
        let output = sweep(
            &[
                campaign.to_str().unwrap(),
                "--out",
                dir.path().join("out").to_str().unwrap(),
            ],
            dir.path(),
        );
        assert!(!output.status.success(), "{body}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            stderr.contains(&format!("{}: {key}: ", campaign.display())) && stderr.contains(words),
            "{body}\n→ {stderr}"
        );
        assert!(!dir.path().join("out/runs.csv").exists(), "{body}");
    }
}

fn require_fmus() {
    for name in ["AuvPlant.fmu", "AuvController.fmu"] {
        let path = workspace().join("target/fmu").join(name);
        assert!(
            path.is_file(),
            "{} is missing: package the FMUs first with `cargo run --release -p packaging` (./run-tests does)",
            path.display()
        );
    }
}

/// A small robustness campaign over the AUV FMUs: `samples` LHS samples × 2 controllers of 60 s.
fn auv_campaign(dir: &Path, samples: usize) -> PathBuf {
    require_fmus();
    let base = workspace().join("scenarios/paper-abstsmc.toml");
    let path = dir.join("auv.toml");
    std::fs::write(
        &path,
        format!(
            r#"base = "{}"
stop_time = 60.0
plan = "lhs"
samples = {samples}
seed = 5
metrics = "auv"
[[factors]]
target = "plant.current_speed"
uniform = [0.0, 0.3]
[[factors]]
target = "plant.fault_thruster"
values = [0, 1, 2, 3, 4, 5, 6, 7, 8]
[[factors]]
target = "plant.disturbance_amplitude"
uniform = [0.0, 2.0]
scale = true
[paired]
target = "controller.controller"
values = [1, 2]
labels = ["BSTSMC", "ABSTSMC"]
"#,
            base.display()
        ),
    )
    .unwrap();
    path
}

#[test]
fn jobs_and_resume_give_the_same_rows_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let campaign = auv_campaign(dir.path(), 60);
    let c = campaign.to_str().unwrap();
    let one = dir.path().join("one");
    ok(&sweep(
        &[c, "--out", one.to_str().unwrap(), "--jobs", "1"],
        dir.path(),
    ));
    let two = dir.path().join("two");
    ok(&sweep(
        &[c, "--out", two.to_str().unwrap(), "--jobs", "2"],
        dir.path(),
    ));
    let reference = std::fs::read(one.join("runs.csv")).unwrap();
    assert_eq!(reference, std::fs::read(two.join("runs.csv")).unwrap());
    let text = String::from_utf8(reference.clone()).unwrap();
    assert_eq!(text.lines().count(), 1 + 120);
    assert!(text.lines().skip(1).all(|l| l.contains(",ok,")), "{text}");

    // Killed mid-run (SIGKILL: no chance to tidy up), then resumed with another number of workers.
    let killed = dir.path().join("killed");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_fmu-master"))
        .args(["sweep", c, "--out", killed.to_str().unwrap(), "--jobs", "2"])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let runs = killed.join("runs.csv");
    let started = Instant::now();
    loop {
        let lines = std::fs::read_to_string(&runs).map_or(0, |t| t.lines().count());
        if lines >= 6 {
            break;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no rows appeared"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let partial = std::fs::read_to_string(&runs).unwrap();
    let done = partial.lines().count() - 1;
    assert!(
        done < 120,
        "the campaign finished before the kill ({done} rows): nothing tested"
    );
    // Without --resume an existing campaign is not overwritten.
    let refused = sweep(&[c, "--out", killed.to_str().unwrap()], dir.path());
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--resume"));
    assert_eq!(std::fs::read_to_string(&runs).unwrap(), partial);
    let resumed = sweep(
        &[
            c,
            "--out",
            killed.to_str().unwrap(),
            "--jobs",
            "1",
            "--resume",
        ],
        dir.path(),
    );
    ok(&resumed);
    assert!(
        String::from_utf8_lossy(&resumed.stderr).contains("rows resumed"),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert_eq!(std::fs::read(&runs).unwrap(), reference);

    // --limit stops early; --resume completes it to the same bytes.
    let limited = dir.path().join("limited");
    let l = limited.to_str().unwrap();
    ok(&sweep(&[c, "--out", l, "--limit", "7"], dir.path()));
    assert_eq!(rows(&limited.join("runs.csv")).len(), 1 + 7);
    ok(&sweep(
        &[c, "--out", l, "--resume", "--jobs", "2"],
        dir.path(),
    ));
    assert_eq!(std::fs::read(limited.join("runs.csv")).unwrap(), reference);
    for name in [
        "summary.md",
        "summary.json",
        "distributions.png",
        "paired.png",
    ] {
        assert!(limited.join(name).is_file(), "{name}");
    }
}

/// The instances a worker resets between runs (the default) give the rows fresh instances give: the
/// FMUs' fmi2Reset leaves nothing of the last run behind. And an SSP base (the packaged closed loop,
/// with the ABSTSMC parameter set bound) gives the rows of the TOML scenario it was exported from.
#[test]
fn reset_instances_and_an_ssp_base_give_the_same_rows() {
    let dir = tempfile::tempdir().unwrap();
    let campaign = auv_campaign(dir.path(), 8);
    let text = std::fs::read_to_string(&campaign).unwrap();
    let run = |name: &str, text: String| sweep_text(dir.path(), name, &text);
    let reset = run("reset", text.clone());
    let fresh = run(
        "fresh",
        text.replacen("plan = ", "instances = \"instantiate\"\nplan = ", 1),
    );
    assert_eq!(reset, fresh);
    let ssp = workspace().join("target/ssp/AuvClosedLoop.ssp");
    assert!(
        ssp.is_file(),
        "{} is missing: run `cargo run --release -p packaging`",
        ssp.display()
    );
    let base = workspace().join("scenarios/paper-abstsmc.toml");
    let from_ssp = run(
        "ssp",
        text.replace(
            &format!("base = \"{}\"", base.display()),
            &format!(
                "base = \"{}\"\nparameter_set = \"resources/paper-abstsmc.ssv\"",
                ssp.display()
            ),
        ),
    );
    let rows = String::from_utf8(from_ssp.clone()).unwrap();
    assert_eq!(rows.lines().count(), 1 + 16, "{rows}");
    assert!(rows.lines().skip(1).all(|l| l.contains(",ok,")), "{rows}");
    assert_eq!(from_ssp, reset);
}

/// A factor value outside the variable's range is that run's error, with the message a scenario
/// file with that value gets, whether the worker resolves each run anew (`instances =
/// "instantiate"`) or changes the first run's resolved settings in place (the default); the first
/// run failing that way leaves nothing behind. The other runs are the first-order step response
/// y(2) = k (1 − e^(−2/T)).
#[test]
fn out_of_range_values_are_errors_on_either_path() {
    let dir = tempfile::tempdir().unwrap();
    let campaign = first_order_campaign(
        dir.path(),
        r#"plan = "factorial"
[[factors]]
target = "fo.T"
values = [-0.5, 1.0, -1.0, 2.0]
[[factors]]
target = "fo.k"
values = [1.0, 3.0]
"#,
    );
    let text = std::fs::read_to_string(&campaign).unwrap();
    let run = |name: &str, text: String| sweep_text(dir.path(), name, &text);
    let patched = run("patched", text.clone());
    let resolved = run(
        "resolved",
        text.replacen("plan = ", "instances = \"instantiate\"\nplan = ", 1),
    );
    assert_eq!(patched, resolved);
    let table = rows(&dir.path().join("patched/runs.csv"));
    let header = &table[0];
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(table.len(), 1 + 8);
    let mut errors = 0;
    for row in &table[1..] {
        let t: f64 = row[column("fo.T")].parse().unwrap();
        let k: f64 = row[column("fo.k")].parse().unwrap();
        if t < 0.0 {
            errors += 1;
            assert_eq!(row[column("status")], "error", "{row:?}");
            assert_eq!(row[column("unit")], "fo");
            assert_eq!(
                row[column("message")],
                format!("units.fo.parameters.T: {t} is outside the range of `T`: [0, inf]")
            );
        } else {
            assert_eq!(row[column("status")], "ok", "{row:?}");
            let y: f64 = row[column("fo.y:final")].parse().unwrap();
            let exact = k * (1.0 - (-2.0 / t).exp());
            assert!(
                (y - exact).abs() < 0.02 * k,
                "T = {t}, k = {k}: y(2) = {y} vs {exact}"
            );
        }
    }
    assert_eq!(errors, 4);
}

/// The earliest event decides a run's status: with k = 1e308 and y(0) = −1e308 the first step
/// overflows (y = k + (y0 − k)·e^(−h/T), y0 − k = −∞, so y = −∞ at t = 0.1 s) and the FMU fails
/// later (fail_at = 0.5 s); the metrics see the samples in blocks, after the failure, and the row
/// still says the run diverged at 0.1 s. With k = 1 the same failure is the run's error.
#[test]
fn a_run_that_fails_after_it_diverged_is_diverged_when_it_diverged() {
    let dir = tempfile::tempdir().unwrap();
    let campaign = first_order_campaign(
        dir.path(),
        r#"plan = "factorial"
[[factors]]
target = "fo.k"
values = [1.0, 1e308]
[[factors]]
target = "fo.y0"
values = [-1e308]
[[factors]]
target = "fo.fail_at"
values = [0.5]
"#,
    );
    let out = dir.path().join("out");
    ok(&sweep(
        &[campaign.to_str().unwrap(), "--out", out.to_str().unwrap()],
        dir.path(),
    ));
    let table = rows(&out.join("runs.csv"));
    let header = &table[0];
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(table.len(), 1 + 2);
    for row in &table[1..] {
        let time: f64 = row[column("time")].parse().unwrap();
        let k: f64 = row[column("fo.k")].parse().unwrap();
        if k == 1e308 {
            assert_eq!(row[column("status")], "diverged", "{row:?}");
            assert!((time - 0.1).abs() < 1e-12, "{row:?}");
            assert_eq!(row[column("message")], "fo.y is not finite");
        } else {
            assert_eq!(row[column("status")], "error", "{row:?}");
            assert!((time - 0.5).abs() < 1e-9, "{row:?}");
            assert!(
                row[column("message")].contains("fail_at reached"),
                "{row:?}"
            );
        }
    }
}
