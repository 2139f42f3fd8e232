//! A campaign whose factors reach NaN, ±inf, out-of-range and diverging values (issue 23, item 5):
//! every such run is recorded as `error` or `diverged`, every other run is `ok` with the value the
//! model gives, and no row is lost. 10 368 runs of two C FirstOrder units (T y' = k u − y, u = 1,
//! two steps of 0.1 s: y(0.2) = k + (y0 − k)·e^(−0.1/T)·e^(−0.1/T)).
//!
//! The specials come from the campaign file's own arithmetic, which is what a user meets: a factorial
//! grid over `uniform = [-1.7e308, 1.7e308]` has the midpoint −1.7e308 + (3.4e308 = inf) · 0.5 = inf,
//! `scale = true` multiplies it by the base value (0 → NaN, −1 → −inf), and `fail_at = −1.7e308`
//! fails the first step.
mod common;

use std::path::Path;

const CAMPAIGN: &str = r#"base = "base.toml"
metrics = "signals"
signals = ["fo1.y", "fo2.y"]
plan = "factorial"
[[factors]]
target = "fo1.y0"
uniform = [-1.7e308, 1.7e308]
levels = 3
scale = true
[[factors]]
target = "fo1.k"
uniform = [-1.7e308, 1.7e308]
levels = 3
scale = true
[[factors]]
target = "fo1.fail_at"
uniform = [-1.7e308, 1.7e308]
levels = 3
[[factors]]
target = "fo1.T"
values = [-1.0, 0.0, 0.5, 1.0]
[[factors]]
target = "fo2.k"
values = [1.0, 1e308]
[[factors]]
target = "fo2.y0"
values = [0.0, -1e308]
[[factors]]
target = "fo2.T"
uniform = [0.5, 2.0]
levels = 24
"#;

/// y(0.2) of the exponential integrator the C FMU steps with (two steps of 0.1 s).
fn y_final(k: f64, y0: f64, t: f64) -> f64 {
    let decay = (-0.1 / t).exp();
    let y1 = k + (y0 - k) * decay;
    k + (y1 - k) * decay
}

#[test]
fn nan_inf_out_of_range_and_diverging_factors_are_each_runs_status() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::first_order_fmu(dir.path());
    std::fs::write(
        dir.path().join("base.toml"),
        format!(
            "stop_time = 0.2\nstep = 0.1\n\
             [units.fo1]\nfmu = \"{0}\"\n[units.fo1.start]\nu = 1.0\n[units.fo1.parameters]\nk = -1.0\n\
             [units.fo2]\nfmu = \"{0}\"\n[units.fo2.start]\nu = 1.0\n",
            fmu.display()
        ),
    )
    .unwrap();
    let campaign = dir.path().join("bad-values.toml");
    std::fs::write(&campaign, CAMPAIGN).unwrap();
    let out = dir.path().join("out");
    let started = std::time::Instant::now();
    let output = common::fmu_master(
        &[
            "sweep",
            campaign.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    let wall = started.elapsed();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
    };
    let number = |row: &[&str], name: &str| -> f64 { row[column(name)].parse().unwrap() };
    let (mut ok, mut error, mut diverged, mut nan, mut inf, mut neg_inf) = (0, 0, 0, 0, 0, 0);
    let mut ids = Vec::new();
    for line in lines {
        // No message of these runs holds a comma or a quote: a plain split is this file's reader.
        let row: Vec<&str> = line.split(',').collect();
        assert_eq!(row.len(), header.len(), "{line}");
        ids.push(row[0].parse::<usize>().unwrap());
        // The values the units got: scaled factors times their base (fo1.y0 = 0, fo1.k = −1).
        let y0 = number(&row, "fo1.y0") * 0.0;
        let k = number(&row, "fo1.k") * -1.0;
        let fail_at = number(&row, "fo1.fail_at");
        let t1 = number(&row, "fo1.T");
        let (k2, y02, t2) = (
            number(&row, "fo2.k"),
            number(&row, "fo2.y0"),
            number(&row, "fo2.T"),
        );
        nan += usize::from(y0.is_nan());
        inf += usize::from(fail_at == f64::INFINITY);
        neg_inf += usize::from(k == f64::NEG_INFINITY);
        let bad = !y0.is_finite() || !k.is_finite() || t1 <= 0.0 || fail_at <= 0.0;
        let overflows = !y_final(k2, y02, t2).is_finite();
        let status = row[column("status")];
        match status {
            "ok" => ok += 1,
            "error" => error += 1,
            "diverged" => diverged += 1,
            other => panic!("status {other}: {line}"),
        }
        if bad {
            assert!(status == "error" || status == "diverged", "{line}");
        } else if overflows {
            assert_eq!(status, "diverged", "{line}");
            assert_eq!(row[column("message")], "fo2.y is not finite", "{line}");
        } else {
            assert_eq!(status, "ok", "{line}");
            for (name, want) in [
                ("fo1.y:final", y_final(k, y0, t1)),
                ("fo2.y:final", y_final(k2, y02, t2)),
            ] {
                let got = number(&row, name);
                assert!(
                    (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                    "{name} = {got}, expected {want}: {line}"
                );
            }
        }
    }
    let runs = 3 * 3 * 3 * 4 * 2 * 2 * 24;
    assert_eq!(ids, (0..runs).collect::<Vec<_>>(), "a row was lost");
    // Every kind of bad value was reached, and so was every status.
    assert!(
        nan > 0 && inf > 0 && neg_inf > 0,
        "{nan} NaN, {inf} inf, {neg_inf} −inf"
    );
    assert!(ok > 0 && error > 0 && diverged > 0);
    for file in ["summary.md", "summary.json", "runs.parquet", "timing.csv"] {
        assert!(Path::new(&out.join(file)).is_file(), "no {file}");
    }
    println!(
        "{runs} runs: {ok} ok, {error} error, {diverged} diverged ({nan} with a NaN, {inf} with +inf, \
         {neg_inf} with −inf factor values) in {:.1} s",
        wall.as_secs_f64()
    );
}
