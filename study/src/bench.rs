//! `fmu-master bench`: the paper's closed loop through the FMUs (the master's hot loop) against the same
//! loop calling `auv` directly ([`crate::direct`]), in one process, interleaved, fastest of N runs each.
//!
//! Timed: initialisation and stepping of one 180 s run (FMU unpacking and dlopen are not: they happen
//! once per process, not per run). The FMI path records nothing, like the direct loop, so the ratio is
//! the cost of the FMI layer alone; a third line shows the FMI path recording the scenario's columns to
//! memory, as `paper` does; a fourth the FMI path with the call log on (`run --log-fmi-calls`), every
//! line formatted and dropped: what the log costs when it is on (off, it is one `Option` test per call).
//! A fifth line runs the FMI path through the FMI 3.0 archives of the same FMUs (`AuvPlant-fmi3.fmu`,
//! `AuvController-fmi3.fmu`: the same binaries through their `fmi3*` functions, arrays moved whole), so the
//! two interfaces' costs stand side by side in one run.

use std::path::Path;
use std::time::{Duration, Instant};

use crate::direct::DirectLoop;
use cosim::fmu::CallLog;
use cosim::recorder::{MemoryRecorder, NoRecorder, Recorder};
use cosim::scenario::{Overrides, Scenario};
use cosim::simulation::{self, Simulation};

/// The timed part of an FMI path: `simulation` run with `recorder`.
type Timed = fn(Simulation, &mut dyn Recorder) -> anyhow::Result<(Duration, usize)>;

fn time_fmi(
    scenario: &Scenario,
    recorder: &mut dyn Recorder,
    timed: Timed,
) -> anyhow::Result<(Duration, usize)> {
    time_fmi_logged(scenario, recorder, None, timed)
}

fn time_fmi_logged(
    scenario: &Scenario,
    recorder: &mut dyn Recorder,
    call_log: Option<CallLog>,
    timed: Timed,
) -> anyhow::Result<(Duration, usize)> {
    let loaded = simulation::load_scenario(scenario.clone(), Overrides::default())?;
    let simulation = Simulation::with_call_log(loaded, call_log)?;
    timed(simulation, recorder)
}

/// The timed run of `simulation`; `variant` (the bench line's name, kept opaque to the optimiser) makes
/// the bodies of the functions below differ, which identical code folding would otherwise merge into
/// one symbol that no profiler could tell apart.
#[inline(always)]
fn timed_run(
    variant: &'static str,
    mut simulation: Simulation,
    recorder: &mut dyn Recorder,
) -> anyhow::Result<(Duration, usize)> {
    std::hint::black_box(variant);
    let started = Instant::now();
    let summary = simulation.run(recorder, None)?;
    Ok((started.elapsed(), summary.steps))
}

/// The timed part of the FMI 2.0 path, recording nothing: the line "FMI" (a function of its own, so
/// that profilers can select it: `valgrind --tool=callgrind --toggle-collect='*timed_fmi2_run*'`).
#[inline(never)]
fn timed_fmi2_run(
    simulation: Simulation,
    recorder: &mut dyn Recorder,
) -> anyhow::Result<(Duration, usize)> {
    timed_run("FMI", simulation, recorder)
}

/// The timed part of the FMI 3.0 path (`--toggle-collect='*timed_fmi3_run*'`).
#[inline(never)]
fn timed_fmi3_run(
    simulation: Simulation,
    recorder: &mut dyn Recorder,
) -> anyhow::Result<(Duration, usize)> {
    timed_run("FMI 3.0", simulation, recorder)
}

/// The timed part of the FMI 2.0 path recording or logging (`--toggle-collect='*timed_fmi_run*'`).
#[inline(never)]
fn timed_fmi_run(
    simulation: Simulation,
    recorder: &mut dyn Recorder,
) -> anyhow::Result<(Duration, usize)> {
    timed_run("FMI + recording, FMI + call log", simulation, recorder)
}

fn time_direct(scenario: &Scenario) -> anyhow::Result<(Duration, usize)> {
    timed_direct_run(DirectLoop::from_scenario(scenario)?)
}

/// The timed part of the direct loop (`--toggle-collect='*timed_direct_run*'`).
#[inline(never)]
fn timed_direct_run(mut direct: DirectLoop) -> anyhow::Result<(Duration, usize)> {
    let started = Instant::now();
    let mut samples = 0usize;
    direct.run(|_| samples += 1)?;
    let elapsed = started.elapsed();
    std::hint::black_box(samples);
    Ok((elapsed, direct.steps))
}

/// `scenario` with every unit's `X.fmu` replaced by the FMI 3.0 archive `X-fmi3.fmu` beside it.
fn through_fmi3(scenario: &Scenario) -> Scenario {
    let mut fmi3 = scenario.clone();
    for unit in fmi3.file.units.values_mut() {
        if let Some(stem) = unit.fmu.file_stem().and_then(|s| s.to_str()) {
            let name = format!("{stem}-fmi3.fmu");
            unit.fmu.set_file_name(name);
        }
    }
    fmi3
}

/// `fmu-master bench`.
pub fn run(scenarios: &Path, runs: usize) -> anyhow::Result<()> {
    let runs = runs.max(1);
    println!(
        "{:<20} {:>10} {:>12} {:>14} {:>10}",
        "loop", "steps", "ms per run", "steps per s", "vs direct"
    );
    for file in ["paper-bstsmc.toml", "paper-abstsmc.toml"] {
        let scenario = Scenario::load(&scenarios.join(file))?;
        let mut quiet = scenario.clone();
        quiet.file.record.clear();
        let quiet3 = through_fmi3(&quiet);
        let (mut fmi, mut direct, mut recording) = (Duration::MAX, Duration::MAX, Duration::MAX);
        let (mut logged, mut fmi3) = (Duration::MAX, Duration::MAX);
        let mut steps = 0;
        for _ in 0..runs {
            let (d, n) = time_direct(&scenario)?;
            direct = direct.min(d);
            steps = n;
            let (f, _) = time_fmi(&quiet, &mut NoRecorder, timed_fmi2_run)?;
            fmi = fmi.min(f);
            let mut memory = MemoryRecorder::with_capacity(steps + 1);
            let (r, _) = time_fmi(&scenario, &mut memory, timed_fmi_run)?;
            recording = recording.min(r);
            let discard = CallLog::new(|line| {
                std::hint::black_box(line);
            });
            let (l, _) = time_fmi_logged(&quiet, &mut NoRecorder, Some(discard), timed_fmi_run)?;
            logged = logged.min(l);
            let (f3, _) = time_fmi(&quiet3, &mut NoRecorder, timed_fmi3_run)?;
            fmi3 = fmi3.min(f3);
        }
        let rate = |d: Duration| steps as f64 / d.as_secs_f64();
        println!("{file}:");
        for (name, d) in [
            ("direct auv", direct),
            ("FMI", fmi),
            ("FMI + recording", recording),
            ("FMI + call log", logged),
            ("FMI 3.0", fmi3),
        ] {
            println!(
                "  {:<18} {:>10} {:>12.2} {:>14.0} {:>9.3}×",
                name,
                steps,
                d.as_secs_f64() * 1e3,
                rate(d),
                d.as_secs_f64() / direct.as_secs_f64()
            );
        }
        println!(
            "  FMI overhead over direct calls: {:+.1} % (fastest of {runs} runs each)",
            (fmi.as_secs_f64() / direct.as_secs_f64() - 1.0) * 100.0
        );
        println!(
            "  call log on (every line formatted, then dropped): {:.3}× the FMI path",
            logged.as_secs_f64() / fmi.as_secs_f64()
        );
        println!(
            "  FMI 3.0 (the -fmi3.fmu archives, same binaries): {:.3}× the FMI 2.0 path",
            fmi3.as_secs_f64() / fmi.as_secs_f64()
        );
    }
    Ok(())
}

/// `fmu-master bench-sweep`: the cost of a campaign's runs. (1) One worker in this thread runs the
/// first `runs` runs twice each, alternated: as the campaign runs them (values written, scenario
/// resolved, instances reset, parameters set, the metrics accumulated while stepping, the row) and as
/// bare stepping (initialisation and doSteps with nothing observing). The difference of the two is the
/// campaign's per-run overhead. (2) The same runs as a sweep with 1 and with 2 workers (best of two
/// each, alternated): the throughput ratio.
pub fn sweep(file: &Path, runs: usize) -> anyhow::Result<()> {
    use campaign::{Campaign, SweepOptions, Worker};
    use std::sync::Arc;
    let campaign = Arc::new(Campaign::load(file)?);
    let metrics = crate::campaign::metrics_for(&campaign)?;
    let specs: Vec<_> = campaign.runs().into_iter().take(runs.max(1)).collect();
    let loading = Instant::now();
    let mut worker = Worker::new(Arc::clone(&campaign), Arc::clone(&metrics))?;
    let loading = loading.elapsed();
    let (mut wall, mut bare, mut setup, mut observed, mut computing) = (
        Duration::ZERO,
        Duration::ZERO,
        Duration::ZERO,
        Duration::ZERO,
        Duration::ZERO,
    );
    // Per run, the overhead (as the campaign runs it − bare stepping) and the bare stepping, for the
    // medians: a run preempted on a busy machine moves a mean, not a median. The order within a
    // pair alternates, so that neither side always runs on caches the other warmed.
    let (mut differences, mut steppings) = (Vec::new(), Vec::new());
    for (k, spec) in specs.iter().enumerate() {
        let campaign_run = |worker: &mut Worker| {
            let started = Instant::now();
            let row = worker.run(spec);
            std::hint::black_box(worker.format_row(&row));
            started.elapsed()
        };
        let bare_run = |worker: &mut Worker| {
            worker
                .step_only(spec)
                .map_err(|status| anyhow::anyhow!("run {}: {status:?}", spec.id))
        };
        let (this_wall, this_bare, timing) = if k % 2 == 0 {
            let w = campaign_run(&mut worker);
            let timing = worker.last_timing();
            (w, bare_run(&mut worker)?, timing)
        } else {
            let b = bare_run(&mut worker)?;
            let w = campaign_run(&mut worker);
            (w, b, worker.last_timing())
        };
        wall += this_wall;
        bare += this_bare;
        setup += timing.setup;
        observed += timing.stepping;
        computing += timing.metrics;
        differences.push(this_wall.as_secs_f64() - this_bare.as_secs_f64());
        steppings.push(this_bare.as_secs_f64());
    }
    drop(worker);
    let n = specs.len() as f64;
    let ms = |d: Duration| d.as_secs_f64() * 1e3 / n;
    let overhead = wall.saturating_sub(bare);
    println!(
        "campaign {}: {} runs, each to {}",
        file.display(),
        specs.len(),
        campaign
            .stop_time
            .map_or("the base scenario's stop time".to_owned(), |t| format!(
                "{t} s"
            ))
    );
    println!(
        "  worker start-up (unzip + dlopen, once per worker): {:.1} ms",
        loading.as_secs_f64() * 1e3
    );
    println!(
        "  per run: {:.2} ms as the campaign runs it, {:.2} ms bare stepping (same runs, alternated): {:.3} ms overhead = {:.3} setup (fmi2Reset, parameters) + {:.3} accumulating the metrics while stepping + {:.3} final metrics + the rest (the row)",
        ms(wall),
        ms(bare),
        ms(overhead),
        ms(setup),
        ms(observed.saturating_sub(bare)),
        ms(computing)
    );
    let median = |values: &mut Vec<f64>| {
        values.sort_by(f64::total_cmp);
        campaign::stats::quantile_sorted(values, 0.5)
    };
    let (difference, stepping) = (median(&mut differences), median(&mut steppings));
    println!(
        "  per-run overhead: {:.2} % of the stepping time in the means, {:.2} % in the medians ({:.3} ms of {:.2} ms; target ≤ 5 %)",
        overhead.as_secs_f64() / bare.as_secs_f64() * 100.0,
        difference / stepping * 100.0,
        difference * 1e3,
        stepping * 1e3
    );
    let scratch = tempfile::tempdir()?;
    let mut best = [f64::INFINITY; 2];
    for round in 0..4 {
        let jobs = 1 + round % 2;
        let out = scratch.path().join(format!("r{round}"));
        let options = SweepOptions {
            out,
            jobs,
            resume: false,
            progress: false,
            limit: Some(specs.len()),
        };
        let report = campaign::sweep(Arc::clone(&campaign), Arc::clone(&metrics), &options)?;
        best[jobs - 1] = best[jobs - 1].min(report.wall.as_secs_f64());
    }
    println!(
        "  sweep of {} runs: 1 worker {:.2} s ({:.1} runs/s), 2 workers {:.2} s ({:.1} runs/s): 2 workers = {:.2}× one (target ≥ 1.8×; {} cores here)",
        specs.len(),
        best[0],
        n / best[0],
        best[1],
        n / best[1],
        best[0] / best[1],
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    );
    Ok(())
}
