//! Campaigns from Python: the campaign file ([`Campaign`]), a worker that runs chunks of its runs with
//! the FMUs loaded once ([`Worker`]), the assembly of `runs.csv` from rows that came back in any order,
//! and the local threaded sweep (`sweep`, the same function as `fmu-master sweep`).
//!
//! The Dask path (python/fmu_master/dask.py) sends run ids to workers; each worker process keeps one
//! [`Worker`] per thread for the campaign (created on its first chunk), and the rows come back as
//! runs.csv lines that [`Campaign::assemble`] turns into the file the local sweep writes — by the
//! campaign crate's own parser and formatter, so the bytes are the same.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use pyo3::exceptions::PyIndexError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use campaign::{results, Metrics, RunSpec};

fn to_python(error: campaign::CampaignError) -> PyErr {
    crate::CampaignError::new_err(error.to_string())
}

/// A validated campaign file with its metric provider.
#[pyclass(frozen, module = "fmu_master._native")]
pub struct Campaign {
    campaign: Arc<campaign::Campaign>,
    metrics: Arc<dyn Metrics>,
    names: Vec<String>,
    runs: Arc<Vec<RunSpec>>,
}

#[pymethods]
impl Campaign {
    /// Reads and validates the campaign file at `path`; with `text`, parses that text instead (it
    /// names `path` in errors and resolves the base scenario against `path`'s directory). Raises
    /// CampaignError (a ValueError) naming the file and key.
    #[new]
    #[pyo3(signature = (path, text = None))]
    fn new(path: PathBuf, text: Option<String>) -> PyResult<Self> {
        let campaign = match text {
            Some(text) => campaign::Campaign::parse(&path, &text),
            None => campaign::Campaign::load(&path),
        }
        .map_err(to_python)?;
        let metrics = auv_study::campaign::metrics_for(&campaign).map_err(to_python)?;
        let names = metrics.names();
        let runs = Arc::new(campaign.runs());
        Ok(Campaign {
            campaign: Arc::new(campaign),
            metrics,
            names,
            runs,
        })
    }

    /// The campaign file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.campaign.path.clone()
    }

    /// How many runs (samples × arms).
    #[getter]
    fn run_count(&self) -> usize {
        self.runs.len()
    }

    /// The labels of the paired factor's arms (one "" when there is none).
    #[getter]
    fn arm_labels(&self) -> Vec<String> {
        self.campaign.arm_labels()
    }

    /// The metric columns of runs.csv.
    #[getter]
    fn metric_names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The header line of runs.csv (with its newline).
    fn header(&self) -> String {
        results::header(&self.campaign, &self.names)
    }

    /// The whole runs.csv from rows (runs.csv lines, each with its newline) in any order: header, then
    /// the rows by run id, formatted as the local sweep formats them. A run given twice counts once.
    /// Raises CampaignError for a line that is not a row of this campaign.
    fn assemble(&self, py: Python<'_>, lines: Vec<String>) -> PyResult<String> {
        let campaign = Arc::clone(&self.campaign);
        let names = &self.names;
        py.detach(|| {
            let mut text = results::header(&campaign, names);
            for line in &lines {
                text.push_str(line);
                if !line.ends_with('\n') {
                    text.push('\n');
                }
            }
            let from = std::path::Path::new("<runs.csv lines from the workers>");
            let mut rows = results::parse_rows(&campaign, names, from, &text)?;
            rows.sort_by_key(|r| r.id);
            rows.dedup_by_key(|r| r.id);
            Ok(results::format_file(&campaign, names, &rows))
        })
        .map_err(to_python)
    }

    /// The units of the metric columns and of the factors, `(metrics, factors)`, each `None` where
    /// none is known: the metric provider's, and the `unit` of the variables the factors set in the
    /// FMUs' model descriptions (the FMUs are loaded, nothing is run). On a cluster a worker, which
    /// has the FMUs, computes them for the client's summary.
    #[allow(clippy::type_complexity)]
    fn units(&self, py: Python<'_>) -> PyResult<(Vec<Option<String>>, Vec<Option<String>>)> {
        py.detach(|| {
            let units =
                campaign::Units::load(Arc::clone(&self.campaign), Arc::clone(&self.metrics))?;
            Ok::<_, campaign::CampaignError>((units.metrics, units.factors))
        })
        .map_err(to_python)
    }

    /// Writes summary.md, summary.json and the figures (PNG) of out/runs.csv into `out`, as
    /// `fmu-master sweep` does after its runs, with `units` as [`Campaign::units`] gives them
    /// (without, they are read here, which needs the FMUs where this process runs).
    #[pyo3(signature = (out, units = None))]
    #[allow(clippy::type_complexity)]
    fn write_summary(
        &self,
        py: Python<'_>,
        out: PathBuf,
        units: Option<(Vec<Option<String>>, Vec<Option<String>>)>,
    ) -> PyResult<()> {
        let (campaign, names) = (&self.campaign, &self.names);
        let headline = self.metrics.headline();
        py.detach(|| {
            let units = match units {
                Some((metrics, factors)) => {
                    if metrics.len() != names.len() || factors.len() != campaign.factors.len() {
                        return Err(campaign::CampaignError::new(
                            &campaign.path,
                            "",
                            format!(
                                "units: {} metric and {} factor units for {} metrics and {} factors",
                                metrics.len(),
                                factors.len(),
                                names.len(),
                                campaign.factors.len()
                            ),
                        ));
                    }
                    campaign::Units { metrics, factors }
                }
                None => campaign::Units::load(Arc::clone(campaign), Arc::clone(&self.metrics))?,
            };
            let path = out.join("runs.csv");
            let text = std::fs::read_to_string(&path).map_err(|e| {
                campaign::CampaignError::new(&path, "", format!("cannot read: {e}"))
            })?;
            let rows = results::parse_rows(campaign, names, &path, &text)?;
            campaign::report::write(&out, campaign, names, &rows, &headline, &units).map(|_| ())
        })
        .map_err(to_python)
    }

    /// The rows of an existing runs.csv of this campaign, as (run id, line) pairs — what a resumed
    /// campaign keeps. Raises CampaignError when the file is another campaign's (header, run ids or
    /// factor values differ).
    fn read_rows(&self, py: Python<'_>, path: PathBuf) -> PyResult<Vec<(usize, String)>> {
        let campaign = Arc::clone(&self.campaign);
        let (names, runs) = (&self.names, &self.runs);
        py.detach(|| {
            let text = std::fs::read_to_string(&path).map_err(|e| {
                campaign::CampaignError::new(&path, "", format!("cannot read: {e}"))
            })?;
            let labels = campaign.arm_labels();
            let mut out = Vec::new();
            for row in results::parse_rows(&campaign, names, &path, &text)? {
                let spec = runs.get(row.id).ok_or_else(|| {
                    campaign::CampaignError::new(
                        &path,
                        "",
                        format!(
                            "run {} is not a run of this campaign ({} runs)",
                            row.id,
                            runs.len()
                        ),
                    )
                })?;
                if spec.values != row.values || spec.paired != row.paired {
                    return Err(campaign::CampaignError::new(
                        &path,
                        "",
                        format!(
                            "run {}: its factor values are not this campaign's (another seed or plan?)",
                            row.id
                        ),
                    ));
                }
                out.push((row.id, results::format_row(&row, &labels)));
            }
            Ok(out)
        })
        .map_err(to_python)
    }
}

/// The base scenario's FMUs loaded once; runs chunks of the campaign's runs one after the other. One
/// worker runs one chunk at a time (a second caller waits); a process keeps one per thread.
#[pyclass(frozen, module = "fmu_master._native")]
pub struct Worker {
    worker: Mutex<campaign::Worker>,
    runs: Arc<Vec<RunSpec>>,
}

#[pymethods]
impl Worker {
    /// Loads the campaign's base scenario and FMUs (unpacked and opened once, here) and checks every
    /// factor's target. Raises CampaignError.
    #[new]
    fn new(py: Python<'_>, campaign: &Campaign) -> PyResult<Self> {
        let (spec, metrics) = (
            Arc::clone(&campaign.campaign),
            Arc::clone(&campaign.metrics),
        );
        let worker = py
            .detach(|| campaign::Worker::new(spec, metrics))
            .map_err(to_python)?;
        Ok(Worker {
            worker: Mutex::new(worker),
            runs: Arc::clone(&campaign.runs),
        })
    }

    /// Runs these run ids (GIL released) and returns, per run, `(id, runs.csv line, wall time in s)`.
    /// A failing run is a row with status `error` or `diverged`, never an exception; an id that is not
    /// a run of the campaign raises IndexError before anything runs.
    fn run(&self, py: Python<'_>, ids: Vec<usize>) -> PyResult<Vec<(usize, String, f64)>> {
        if let Some(bad) = ids.iter().find(|&&id| id >= self.runs.len()) {
            return Err(PyIndexError::new_err(format!(
                "run {bad} is not a run of this campaign ({} runs)",
                self.runs.len()
            )));
        }
        let runs = &self.runs;
        let worker = &self.worker;
        Ok(py.detach(|| {
            // A poisoned lock only means an earlier caller panicked outside a run; the worker's runs
            // catch their own panics, so its state is intact.
            let mut worker = worker.lock().unwrap_or_else(|p| p.into_inner());
            ids.iter()
                .map(|&id| {
                    let row = worker.run(&runs[id]);
                    (row.id, worker.format_row(&row), row.wall_time)
                })
                .collect()
        }))
    }
}

/// The local sweep (`fmu-master sweep`): `jobs` threads (default: all cores), each with its own
/// worker; writes out/runs.csv and out/timing.csv; continues from an existing runs.csv with `resume`.
/// Returns `{"runs", "ran", "resumed", "wall_s", "run_time_s", "jobs", "ok", "error", "diverged"}`.
#[pyfunction]
#[pyo3(signature = (campaign, out, *, jobs = None, resume = false, progress = false))]
pub fn sweep<'py>(
    py: Python<'py>,
    campaign: &Campaign,
    out: PathBuf,
    jobs: Option<usize>,
    resume: bool,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let jobs = jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(usize::from)
            .unwrap_or(1)
    });
    let options = campaign::SweepOptions {
        out,
        jobs,
        resume,
        progress,
        limit: None,
    };
    let (spec, metrics) = (
        Arc::clone(&campaign.campaign),
        Arc::clone(&campaign.metrics),
    );
    let report = py
        .detach(|| campaign::sweep(spec, metrics, &options))
        .map_err(to_python)?;
    let dict = PyDict::new(py);
    dict.set_item("runs", report.rows.len())?;
    dict.set_item("ran", report.ran)?;
    dict.set_item("resumed", report.resumed)?;
    dict.set_item("wall_s", report.wall.as_secs_f64())?;
    dict.set_item("run_time_s", report.run_time.as_secs_f64())?;
    dict.set_item("jobs", report.jobs)?;
    for status in ["ok", "error", "diverged"] {
        dict.set_item(status, report.count(status))?;
    }
    Ok(dict)
}
