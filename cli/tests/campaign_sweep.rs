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

/// What a factor value does to a FirstOrder run of 0.5 s at h = 0.1 s with u = 1 (decided here from
/// the FMU's equations and model description, not from the sweep): refused when the master sets it
/// (NaN, ±inf, T below its declared min 0), the FMU's error at initialisation (T = 0), the FMU's error
/// in the doStep at t (fail_at ≤ t), a first step that overflows (y0 = v, k = −v with |v| = 1e308:
/// y0 − k·u = ±inf, so y(0.1) = ±inf), or nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Effect {
    Refused,
    InitFails,
    FailsAt(f64),
    Diverges,
    Good,
}

/// The 25 × 20 × 20 = 10 000 runs of `bad_values_are_error_or_diverged_and_no_row_is_lost`: per
/// factor, ordinary values then bad ones.
fn bad_value_factors() -> [(&'static str, Vec<(f64, Effect)>); 3] {
    use Effect::*;
    let good = |values: &[f64]| values.iter().map(|&v| (v, Good)).collect::<Vec<_>>();
    let non_finite = [
        (f64::NAN, Refused),
        (f64::INFINITY, Refused),
        (f64::NEG_INFINITY, Refused),
    ];
    let mut t = good(&[
        0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 16.0, 20.0, 25.0,
        30.0, 40.0, 50.0, 100.0,
    ]);
    t.extend([(0.0, InitFails), (-1.0, Refused)]);
    t.extend(non_finite);
    let mut v = good(&[
        0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, -1.0, -2.0, -3.0, 0.25, 4.0, 5.0, 0.1, -0.5,
    ]);
    v.extend([(1e308, Diverges), (-1e308, Diverges)]);
    v.extend(non_finite);
    // The last doStep starts at t = 0.4 s: fail_at above it is never reached.
    let mut fail_at = good(&[
        1e300, 1e6, 1000.0, 100.0, 10.0, 5.0, 2.0, 1.0, 0.75, 0.6, 0.55, 0.51, 1e9, 1e12, 50.0,
    ]);
    // The first communication point at or after fail_at: 0.3 s, and 0 s.
    fail_at.extend([(0.25, FailsAt(0.3)), (0.0, FailsAt(0.0))]);
    fail_at.extend(non_finite);
    [("fo.T", t), ("extreme", v), ("fo.fail_at", fail_at)]
}

/// A TOML float, NaN and the infinities as TOML spells them.
fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:?}")
    }
}

/// Issue 23, item 5: a campaign of 10^4 runs whose factors reach NaN, ±inf, a value below the declared
/// minimum, a value the FMU refuses, failures and values that make a run overflow, beside ordinary
/// values. Every run has its row, once; each bad-valued run is `error` or `diverged` as its values
/// say; each other run is `ok` with finite metrics and the exact solution. The sweep stops after
/// 4000 runs and is resumed (the NaN values read back from runs.csv are the plan's).
#[test]
fn bad_values_are_error_or_diverged_and_no_row_is_lost() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::first_order_fmu(dir.path());
    // y0 = 1 and k = −1 in the base: the factor `extreme` scales both (y0 = v, k = −v).
    std::fs::write(
        dir.path().join("base.toml"),
        format!(
            "stop_time = 2.0\nstep = 0.1\nrecord = [\"fo.y\"]\n[units.fo]\nfmu = \"{}\"\n[units.fo.parameters]\ny0 = 1.0\nk = -1.0\n[units.fo.start]\nu = 1.0\n",
            fmu.display()
        ),
    )
    .unwrap();
    let factors = bad_value_factors();
    let mut text = String::from(
        "base = \"base.toml\"\nstop_time = 0.5\nmetrics = \"signals\"\nsignals = [\"fo.y\"]\nplan = \"factorial\"\n",
    );
    for (name, values) in &factors {
        let list: Vec<String> = values.iter().map(|(v, _)| toml_float(*v)).collect();
        let target = if *name == "extreme" {
            "name = \"extreme\"\ntarget = [\"fo.y0\", \"fo.k\"]\nscale = true".to_owned()
        } else {
            format!("target = \"{name}\"")
        };
        text.push_str(&format!(
            "[[factors]]\n{target}\nvalues = [{}]\n",
            list.join(", ")
        ));
    }
    let campaign = dir.path().join("bad.toml");
    std::fs::write(&campaign, text).unwrap();
    let out = dir.path().join("out");
    let c = campaign.to_str().unwrap();
    let o = out.to_str().unwrap();
    ok(&sweep(
        &[c, "--out", o, "--jobs", "2", "--limit", "4000"],
        dir.path(),
    ));
    assert_eq!(rows(&out.join("runs.csv")).len(), 1 + 4000);
    ok(&sweep(
        &[c, "--out", o, "--jobs", "2", "--resume"],
        dir.path(),
    ));

    let table = rows(&out.join("runs.csv"));
    let header = &table[0];
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let sizes = factors.each_ref().map(|(_, values)| values.len());
    let total = sizes.iter().product::<usize>();
    assert_eq!(total, 10_000);
    assert_eq!(table.len(), 1 + total, "one row per run");
    let mut seen = vec![false; total];
    let mut counts = std::collections::BTreeMap::new();
    for row in &table[1..] {
        let id: usize = row[column("run")].parse().unwrap();
        assert!(!seen[id], "run {id} has two rows");
        seen[id] = true;
        // Factorial, the last factor fastest.
        let at = [
            id / (sizes[1] * sizes[2]),
            id / sizes[2] % sizes[1],
            id % sizes[2],
        ];
        let chosen: Vec<(f64, Effect)> = (0..3).map(|f| factors[f].1[at[f]]).collect();
        for (f, (value, _)) in chosen.iter().enumerate() {
            let written: f64 = row[column(factors[f].0)].parse().unwrap();
            assert!(
                written == *value || (written.is_nan() && value.is_nan()),
                "run {id}: {} = {written}, the plan says {value}",
                factors[f].0
            );
        }
        let effects: Vec<Effect> = chosen.iter().map(|c| c.1).collect();
        let status = row[column("status")].as_str();
        let message = &row[column("message")];
        let fails_at = effects.iter().find_map(|e| match e {
            Effect::FailsAt(t) => Some(*t),
            _ => None,
        });
        let expected = if effects.contains(&Effect::Refused) {
            assert!(
                message.contains("a Real value must be a finite number")
                    || message.contains("is outside the range of `T`: [0, inf]"),
                "run {id}: {message}"
            );
            "error"
        } else if effects.contains(&Effect::InitFails) {
            assert!(message.contains("must be positive"), "run {id}: {message}");
            "error"
        } else if effects.contains(&Effect::Diverges) && fails_at != Some(0.0) {
            // Diverged at the first step (0.1 s), before any failure at 0.3 s.
            assert_eq!(row[column("time")], "0.1", "run {id}");
            assert!(
                message.contains("fo.y is not finite"),
                "run {id}: {message}"
            );
            "diverged"
        } else if let Some(t) = fails_at {
            let time: f64 = row[column("time")].parse().unwrap();
            assert!(
                (time - t).abs() < 1e-9,
                "run {id}: failed at {time}, not {t}"
            );
            assert!(message.contains("fail_at reached"), "run {id}: {message}");
            "error"
        } else {
            // y(t) = k + (y0 − k)·e^(−t/T) exactly (zero-order hold, u = 1), y0 = v, k = −v.
            let (t, v) = (chosen[0].0, chosen[1].0);
            let exact = -v + 2.0 * v * (-0.5 / t).exp();
            let metrics = ["fo.y:final", "fo.y:max_abs", "fo.y:mean_abs"]
                .map(|m| row[column(m)].parse::<f64>().unwrap());
            assert!(metrics.iter().all(|m| m.is_finite()), "run {id}: {row:?}");
            assert!(
                (metrics[0] - exact).abs() <= 1e-12 * v.abs().max(1.0),
                "run {id}: y(0.5) = {} vs {exact}",
                metrics[0]
            );
            "ok"
        };
        assert_eq!(status, expected, "run {id} ({chosen:?}): {row:?}");
        *counts.entry(expected).or_insert(0) += 1;
    }
    assert!(seen.iter().all(|&s| s), "a run has no row");
    // 20 good T × 15 good v × 15 good fail_at; divergence: 20 T × 2 v × 16 fail_at (not 0).
    assert_eq!(counts.get("ok"), Some(&4500));
    assert_eq!(counts.get("diverged"), Some(&640));
    assert_eq!(counts.get("error"), Some(&(total - 4500 - 640)));
}
