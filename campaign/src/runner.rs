//! The parallel runner behind `fmu-master sweep`: `jobs` threads, each with its own [`Worker`] (FMUs
//! loaded once per thread), pulling the next run from a shared counter; the main thread appends every
//! finished row to `runs.csv` at once (flushed: a kill loses at most the runs in flight) and to
//! `timing.csv`, and drives the progress bar. When all runs are done both files are rewritten sorted
//! by run id (to a temporary file, then renamed), so the final `runs.csv` is the same bytes whatever
//! the number of workers, the order they finished in, or how many times the campaign was resumed.

// 4 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc};
use std::time::{Duration, Instant};

use crate::file::{Campaign, CampaignError};
use crate::metrics::Metrics;
use crate::plan::RunSpec;
use crate::results::{self, RunRow, Status};
use crate::worker::Worker;

/// How to run a sweep.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// The output directory (runs.csv, timing.csv).
    pub out: PathBuf,
    /// Worker threads (at least 1).
    pub jobs: usize,
    /// Continue from the rows of an existing runs.csv (else an existing one is an error).
    pub resume: bool,
    /// Show a progress bar with ETA on stderr.
    pub progress: bool,
    /// Stop after this many new runs (tests of `--resume`; the rows so far are kept).
    pub limit: Option<usize>,
}

/// What a sweep did.
#[derive(Debug, Clone)]
pub struct SweepReport {
    /// All rows of runs.csv, by run id.
    pub rows: Vec<RunRow>,
    pub metric_names: Vec<String>,
    /// Runs done by this call (the rest came from the resumed file).
    pub ran: usize,
    pub resumed: usize,
    /// Wall time of this call.
    pub wall: Duration,
    /// Sum of the runs' wall times in this call (÷ wall = effective parallelism).
    pub run_time: Duration,
    pub jobs: usize,
}

impl SweepReport {
    pub fn count(&self, status: &str) -> usize {
        self.rows
            .iter()
            .filter(|r| r.status.name() == status)
            .count()
    }

    /// Runs per second of wall time in this call.
    pub fn throughput(&self) -> f64 {
        self.ran as f64 / self.wall.as_secs_f64()
    }
}

fn io_error(path: &Path, what: &str, e: std::io::Error) -> CampaignError {
    CampaignError::new(path, "", format!("{what}: {e}"))
}

/// Writes `text` to `path` through a temporary file and a rename (never a half-written file).
fn replace_file(path: &Path, text: &str) -> Result<(), CampaignError> {
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, text).map_err(|e| io_error(&tmp, "writing", e))?;
    std::fs::rename(&tmp, path).map_err(|e| io_error(path, "replacing", e))
}

/// Runs (or continues) a campaign; see the module documentation.
pub fn sweep(
    campaign: Arc<Campaign>,
    metrics: Arc<dyn Metrics>,
    options: &SweepOptions,
) -> Result<SweepReport, CampaignError> {
    let started = Instant::now();
    let jobs = options.jobs.max(1);
    // One worker first: it validates the base scenario and the targets before any thread starts.
    let probe = Worker::new(Arc::clone(&campaign), Arc::clone(&metrics))?;
    let names = probe.metric_names().to_vec();
    let header = probe.header();
    let labels = campaign.arm_labels();
    std::fs::create_dir_all(&options.out).map_err(|e| io_error(&options.out, "creating", e))?;
    let runs_path = options.out.join("runs.csv");
    let timing_path = options.out.join("timing.csv");
    let all = campaign.runs();

    let mut rows: Vec<RunRow> = Vec::new();
    let mut timing_text = String::from("run,worker,wall_s\n");
    if runs_path.exists() {
        if !options.resume {
            return Err(CampaignError::new(
                &runs_path,
                "",
                "exists: pass --resume to continue that campaign, or choose another --out",
            ));
        }
        let text =
            std::fs::read_to_string(&runs_path).map_err(|e| io_error(&runs_path, "reading", e))?;
        let mut seen = BTreeSet::new();
        for row in results::parse_rows(&campaign, &names, &runs_path, &text)? {
            if row.id >= all.len() {
                return Err(CampaignError::new(
                    &runs_path,
                    "",
                    format!(
                        "run {} is not a run of this campaign ({} runs)",
                        row.id,
                        all.len()
                    ),
                ));
            }
            if !same_values(&all[row.id].values, &row.values) || all[row.id].paired != row.paired {
                return Err(CampaignError::new(
                    &runs_path,
                    "",
                    format!(
                        "run {}: its factor values are not this campaign's (another seed or plan?)",
                        row.id
                    ),
                ));
            }
            if seen.insert(row.id) {
                rows.push(row);
            }
        }
        if let Ok(old) = std::fs::read_to_string(&timing_path) {
            for line in old.lines().skip(1) {
                let id = line.split(',').next().and_then(|f| f.parse::<usize>().ok());
                if id.is_some_and(|id| seen.contains(&id)) {
                    timing_text.push_str(line);
                    timing_text.push('\n');
                }
            }
        }
    }
    // The file as it stands: header and the complete rows (a cut-off last line goes).
    let mut text = header.clone();
    for row in &rows {
        text.push_str(&results::format_row(row, &labels));
    }
    replace_file(&runs_path, &text)?;
    replace_file(&timing_path, &timing_text)?;
    let resumed = rows.len();
    let done: BTreeSet<usize> = rows.iter().map(|r| r.id).collect();
    let mut pending: Vec<RunSpec> = all
        .iter()
        .filter(|r| !done.contains(&r.id))
        .cloned()
        .collect();
    if let Some(limit) = options.limit {
        pending.truncate(limit);
    }

    let open = |path: &Path| {
        std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| io_error(path, "opening", e))
    };
    let mut runs_file = open(&runs_path)?;
    let mut timing_file = open(&timing_path)?;
    let bar = options.progress.then(|| {
        let bar = indicatif::ProgressBar::new(pending.len() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs  {per_sec}  elapsed {elapsed}  ETA {eta}  {msg}",
        ) {
            bar.set_style(style);
        }
        bar
    });

    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let (sender, receiver) = mpsc::channel::<Result<(RunRow, usize), CampaignError>>();
    let mut probe = Some(probe);
    let mut failure = None;
    let mut run_time = Duration::ZERO;
    let mut problems = 0usize;
    let ran = std::thread::scope(|scope| {
        for w in 0..jobs.min(pending.len()) {
            let sender = sender.clone();
            let (next, stop, pending) = (&next, &stop, &pending);
            let (campaign, metrics) = (Arc::clone(&campaign), Arc::clone(&metrics));
            let first = if w == 0 { probe.take() } else { None };
            scope.spawn(move || {
                let mut worker = match first {
                    Some(worker) => worker,
                    None => match Worker::new(campaign, metrics) {
                        Ok(worker) => worker,
                        Err(e) => {
                            let _ = sender.send(Err(e));
                            return;
                        }
                    },
                };
                while !stop.load(Ordering::Relaxed) {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(spec) = pending.get(i) else { break };
                    let row = worker.run(spec);
                    if sender.send(Ok((row, w))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(sender);
        let mut ran = 0usize;
        for message in receiver {
            match message {
                Ok((row, w)) => {
                    let line = results::format_row(&row, &labels);
                    let timing = format!("{},{w},{}\n", row.id, row.wall_time);
                    if let Err(e) = runs_file
                        .write_all(line.as_bytes())
                        .and_then(|()| timing_file.write_all(timing.as_bytes()))
                    {
                        failure = Some(io_error(&runs_path, "appending", e));
                        stop.store(true, Ordering::Relaxed);
                        continue;
                    }
                    timing_text.push_str(&timing);
                    run_time += Duration::from_secs_f64(row.wall_time);
                    if !matches!(row.status, Status::Ok) {
                        problems += 1;
                    }
                    rows.push(row);
                    ran += 1;
                    if let Some(bar) = &bar {
                        bar.inc(1);
                        if problems > 0 {
                            bar.set_message(format!("{problems} not ok"));
                        }
                    }
                }
                Err(e) => {
                    failure.get_or_insert(e);
                    stop.store(true, Ordering::Relaxed);
                }
            }
        }
        ran
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    if let Some(e) = failure {
        return Err(e);
    }
    rows.sort_by_key(|r| r.id);
    replace_file(&runs_path, &results::format_file(&campaign, &names, &rows))?;
    let mut timing_lines: Vec<&str> = timing_text.lines().skip(1).collect();
    timing_lines.sort_by_key(|l| l.split(',').next().and_then(|f| f.parse::<usize>().ok()));
    replace_file(
        &timing_path,
        &format!(
            "run,worker,wall_s\n{}",
            timing_lines
                .iter()
                .map(|l| format!("{l}\n"))
                .collect::<String>()
        ),
    )?;
    Ok(SweepReport {
        rows,
        metric_names: names,
        ran,
        resumed,
        wall: started.elapsed(),
        run_time,
        jobs,
    })
}

/// Whether a resumed row's factor values are the plan's: equal, or both NaN (a listed `nan` reads
/// back from runs.csv as a NaN, which `==` would call different).
fn same_values(plan: &[f64], row: &[f64]) -> bool {
    plan.len() == row.len()
        && plan
            .iter()
            .zip(row)
            .all(|(a, b)| a == b || (a.is_nan() && b.is_nan()))
}
