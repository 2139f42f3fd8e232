//! A worker: the base scenario's FMUs loaded once (unpacked and opened), then one run after the other.
//! FMI 2.0 and FMI 3.0 units alike. The first run instantiates the units (`fmi2Instantiate`,
//! `fmi3InstantiateCoSimulation` from the loaded library); each later run resets the same instances
//! (`fmi2Reset`, `fmi3Reset`; `instances = "instantiate"` in the campaign file makes fresh ones
//! instead). The first run's factor values are written into the scenario's parameter
//! tables and the scenario is resolved by the master (names, types, min/max); later runs change the
//! factor elements' settings of that resolved scenario in place, each value converted and checked as
//! the resolution does (`cosim::scenario::setting_value`), so that a run costs neither a resolution
//! nor a schedule; with `instances = "instantiate"` every run is resolved anew (the path the other is
//! tested against). Either way a bad value is that run's error and not the campaign's. The metric
//! provider's accumulator sees the communication points in blocks as the master reaches them: nothing
//! is recorded.
//!
//! A worker is single-threaded (`&mut self`); a sweep runs one per thread. Instances of the same FMU
//! in several workers are independent (FMI 2.0 allows many instances per process; ours keep no global
//! state).

// 1 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::collections::BTreeMap;
use std::io;
use std::panic::AssertUnwindSafe;
use std::sync::Arc;
use std::time::{Duration, Instant};

use cosim::fmu3::{load_any, AnyFmu};
use cosim::recorder::{NoRecorder, Recorder};
use cosim::scenario::{self, Overrides, Resolved, Scenario};
use cosim::simulation::{Simulation, SimulationError};
use cosim::variables::{Selection, VariableTable};
use model_description::{ModelDescription, VariableKind};

use crate::file::{Campaign, CampaignError, Instances, Target};
use crate::metrics::{Accumulator, MetricError, Metrics, BLOCK};
use crate::plan::RunSpec;
use crate::results::{self, RunRow, Status};
use crate::units::Units;

/// The type a parameter is set as.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Real,
    Integer,
    Boolean,
}

/// One scalar parameter a factor sets: the key in `[units.UNIT.parameters]` and its base value.
#[derive(Debug, Clone)]
struct Element {
    unit: String,
    key: String,
    kind: Kind,
    base: Option<f64>,
    /// The unit's position in the scenario and the variable's in its model description.
    unit_index: usize,
    variable: usize,
}

/// A run's resolved scenario, made once and then changed in place per run: the factor elements'
/// settings are the only thing that differs between runs, so a run converts and checks just those
/// values (as [`scenario::resolve`] does) instead of resolving the whole scenario again.
struct Template {
    resolved: Resolved,
    /// Per factor, per element, the element's setting in `resolved.units[unit].settings`; then the
    /// paired elements'.
    factors: Vec<Vec<usize>>,
    paired: Vec<usize>,
}

/// Where the time of one run went (for the benchmark, which measures the stepping alone side by side
/// with [`Worker::step_only`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunTiming {
    /// Writing the values, resolving the scenario, fmi2Reset (or fmi2Instantiate), setting parameters.
    pub setup: Duration,
    /// Initialisation and stepping to the stop time, the accumulator seeing every communication point.
    pub stepping: Duration,
    /// The accumulator's final values.
    pub metrics: Duration,
}

/// Loads a campaign's FMUs once and runs its samples.
pub struct Worker {
    campaign: Arc<Campaign>,
    metrics: Arc<dyn Metrics>,
    names: Vec<String>,
    labels: Vec<String>,
    /// The base scenario, recording what the metrics need, with targeted families written element by
    /// element.
    scenario: Scenario,
    fmus: Vec<AnyFmu>,
    overrides: Overrides,
    /// Per factor, the elements it sets.
    factors: Vec<Vec<Element>>,
    paired: Vec<Element>,
    /// The last run's simulation, whose instances the next run resets (when it ended without a
    /// failed call and the campaign asks for reset).
    previous: Option<Simulation>,
    /// An FMU refused fmi2Reset once: every run instantiates.
    reset_refused: bool,
    /// The first resolved run, which later runs change in place (with `instances = "reset"`).
    template: Option<Template>,
    timing: RunTiming,
    /// An SSP base's unpacked archive (the scenario's paths point into it).
    _imported: Option<ssp::import::Imported>,
}

/// The simulation's recorder in a campaign run: the samples go to the metric provider's accumulator
/// in blocks of [`BLOCK`] rows; a non-finite value or the accumulator's verdict stops the run. The
/// earliest of these wins: a block is handed over (and its values checked) when it is full and when
/// the run ends, for whatever reason, so a run that fails after it diverged is called diverged, at
/// the time it diverged.
struct Observer<'a> {
    accumulator: &'a mut dyn Accumulator,
    stopped: Option<Stop>,
    /// The pending block: its times and its rows, one after the other.
    times: Vec<f64>,
    rows: Vec<f64>,
    width: usize,
}

/// Why an [`Observer`] stopped a run.
enum Stop {
    /// A value was not finite: the time and the column (named after the run, from the simulation).
    NonFinite { time: f64, column: usize },
    /// The accumulator's verdict.
    Metrics(MetricError),
}

impl<'a> Observer<'a> {
    fn new(accumulator: &'a mut dyn Accumulator, width: usize) -> Self {
        Observer {
            accumulator,
            stopped: None,
            times: Vec::with_capacity(BLOCK),
            rows: Vec::with_capacity(BLOCK * width),
            width,
        }
    }

    /// Hands the pending block to the accumulator, up to its first non-finite value.
    fn flush(&mut self) -> io::Result<()> {
        if self.times.is_empty() || self.stopped.is_some() {
            return Ok(());
        }
        // A sum of finite values is finite unless it overflows, and a sum with an infinite or NaN
        // term is not: eight running sums (vector registers) clear a finite block at one addition
        // a value; the values are searched only when the sum is not finite.
        let mut sums = [0.0f64; 8];
        let mut chunks = self.rows.chunks_exact(8);
        for chunk in &mut chunks {
            for (sum, v) in sums.iter_mut().zip(chunk) {
                *sum += v;
            }
        }
        let total = sums.iter().sum::<f64>() + chunks.remainder().iter().sum::<f64>();
        let first_non_finite = if total.is_finite() {
            None
        } else {
            self.rows.iter().position(|v| !v.is_finite())
        };
        let rows = match first_non_finite {
            None => self.times.len(),
            Some(at) => {
                self.stopped = Some(Stop::NonFinite {
                    time: self.times[at / self.width],
                    column: at % self.width,
                });
                at / self.width
            }
        };
        if let Err(verdict) = self
            .accumulator
            .block(&self.times[..rows], &self.rows[..rows * self.width])
        {
            // Earlier than any non-finite value of this block.
            self.stopped = Some(Stop::Metrics(verdict));
        }
        self.times.clear();
        self.rows.clear();
        match self.stopped {
            Some(_) => Err(io::Error::other("the metrics stopped the run")),
            None => Ok(()),
        }
    }
}

impl Recorder for Observer<'_> {
    fn begin(&mut self, _columns: &[String]) -> io::Result<()> {
        Ok(())
    }

    #[inline]
    fn sample(&mut self, time: f64, values: &[f64]) -> io::Result<()> {
        debug_assert_eq!(values.len(), self.width);
        self.times.push(time);
        self.rows.extend_from_slice(values);
        if self.times.len() == BLOCK {
            self.flush()?;
        }
        Ok(())
    }

    fn finish(&mut self) -> io::Result<()> {
        self.flush()
    }
}

/// A metric provider's error as the row's status.
fn metric_status(error: MetricError) -> Status {
    match error {
        MetricError::Diverged { time, message } => Status::Diverged { time, message },
        MetricError::Failed(message) => Status::Error {
            unit: None,
            time: None,
            message: format!("metrics: {message}"),
        },
    }
}

fn kind_of(kind: &VariableKind) -> Option<(Kind, Option<f64>)> {
    match kind {
        VariableKind::Real(r) => Some((Kind::Real, r.start)),
        VariableKind::Integer(i) => Some((Kind::Integer, i.start.map(f64::from))),
        VariableKind::Enumeration(e) => Some((Kind::Integer, e.start.map(f64::from))),
        VariableKind::Boolean { start, .. } => {
            Some((Kind::Boolean, start.map(|b| f64::from(u8::from(b)))))
        }
        VariableKind::String { .. } => None,
    }
}

fn toml_number(value: &toml::Value) -> Option<f64> {
    match value {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(f) => Some(*f),
        toml::Value::Boolean(b) => Some(f64::from(u8::from(*b))),
        _ => None,
    }
}

/// The leaves of a (nested) array, row-major.
fn flatten(value: &toml::Value, out: &mut Vec<toml::Value>) {
    match value {
        toml::Value::Array(items) => items.iter().for_each(|v| flatten(v, out)),
        other => out.push(other.clone()),
    }
}

impl Worker {
    /// Loads the base scenario and its FMUs and checks every factor's target against them. Errors name
    /// the campaign file and key (or the base scenario's).
    pub fn new(
        campaign: Arc<Campaign>,
        metrics: Arc<dyn Metrics>,
    ) -> Result<Worker, CampaignError> {
        let (mut scenario, imported) = if ssp::import::is_system(&campaign.base) {
            let options = ssp::import::Options {
                parameter_set: campaign.parameter_set.clone(),
            };
            let imported = ssp::import::import(&campaign.base, &options)
                .map_err(|e| campaign.error("base", e.to_string()))?;
            (imported.scenario.clone(), Some(imported))
        } else {
            let scenario = Scenario::load(&campaign.base)
                .map_err(|e| campaign.error("base", e.to_string()))?;
            (scenario, None)
        };
        scenario.file.record = metrics.record();
        let mut fmus = Vec::with_capacity(scenario.file.units.len());
        for (name, unit) in &scenario.file.units {
            if let Some(kind) = Scenario::kind_of(unit) {
                return Err(campaign.error(
                    "base",
                    format!("unit `{name}` is remote ({kind}): a campaign runs FMUs only"),
                ));
            }
            // As `fmu-master run` loads it: either FMI version, as strictly as the scenario says.
            let fmu = load_any(&scenario.fmu_path(unit), &scenario.load_options())
                .map_err(|e| campaign.error("base", format!("unit `{name}`: {e}")))?;
            fmus.push(fmu);
        }
        let overrides = Overrides {
            stop_time: campaign.stop_time,
            step: campaign.step,
            ..Default::default()
        };
        let unit_names: Vec<String> = scenario.file.units.keys().cloned().collect();
        let mut elements = |targets: &[Target], key: &str| -> Result<Vec<Element>, CampaignError> {
            let mut out = Vec::new();
            for (t, target) in targets.iter().enumerate() {
                let key = if targets.len() == 1 {
                    key.to_owned()
                } else {
                    format!("{key}[{t}]")
                };
                let u = unit_names
                    .iter()
                    .position(|n| *n == target.unit)
                    .ok_or_else(|| {
                        campaign.error(
                            &key,
                            format!(
                                "the base scenario has no unit `{}` (units: {})",
                                target.unit,
                                unit_names.join(", ")
                            ),
                        )
                    })?;
                out.extend(explode(
                    &campaign,
                    &mut scenario,
                    fmus[u].model_description(),
                    target,
                    &key,
                    u,
                )?);
            }
            Ok(out)
        };
        let factors = campaign
            .factors
            .iter()
            .enumerate()
            .map(|(f, factor)| elements(&factor.targets, &format!("factors[{f}].target")))
            .collect::<Result<Vec<_>, _>>()?;
        let paired = match &campaign.paired {
            Some(p) => elements(&p.targets, "paired.target")?,
            None => Vec::new(),
        };
        for (f, factor) in campaign.factors.iter().enumerate() {
            if factor.scale {
                if let Some(e) = factors[f].iter().find(|e| e.base.is_none()) {
                    return Err(campaign.error(
                        format!("factors[{f}].scale"),
                        format!("`{}.{}` has no base value to scale (neither in the base scenario nor a start in the FMU)", e.unit, e.key),
                    ));
                }
            }
        }
        // The base scenario as it is must be valid: a problem there is the campaign's, not a run's.
        let models: Vec<&ModelDescription> = fmus.iter().map(AnyFmu::model_description).collect();
        scenario::resolve(&scenario, &models, overrides)
            .map_err(|e| campaign.error("base", e.to_string()))?;
        let names = metrics.names();
        let labels = campaign.arm_labels();
        Ok(Worker {
            campaign,
            metrics,
            names,
            labels,
            scenario,
            fmus,
            overrides,
            factors,
            paired,
            previous: None,
            reset_refused: false,
            template: None,
            timing: RunTiming::default(),
            _imported: imported,
        })
    }

    pub fn campaign(&self) -> &Campaign {
        &self.campaign
    }

    /// The metric columns of runs.csv.
    pub fn metric_names(&self) -> &[String] {
        &self.names
    }

    /// The header line of runs.csv.
    pub fn header(&self) -> String {
        results::header(&self.campaign, &self.names)
    }

    /// One row of runs.csv.
    pub fn format_row(&self, row: &RunRow) -> String {
        results::format_row(row, &self.labels)
    }

    /// Where the time of the last run went.
    pub fn last_timing(&self) -> RunTiming {
        self.timing
    }

    /// The metric columns' units (the provider's) and the factors' (the FMUs' model descriptions).
    pub fn units(&self) -> Units {
        let models: Vec<(&str, &ModelDescription)> = (self.scenario.file.units.keys())
            .map(String::as_str)
            .zip(self.fmus.iter().map(AnyFmu::model_description))
            .collect();
        Units::new(&*self.metrics, &self.names, &self.campaign, &models)
    }

    /// Runs one sample under one arm. Never fails: what went wrong is the row's status.
    pub fn run(&mut self, spec: &RunSpec) -> RunRow {
        let started = Instant::now();
        self.timing = RunTiming::default();
        let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| self.try_run(spec)))
            .unwrap_or_else(|panic| {
                let message = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                Err(Status::Error {
                    unit: None,
                    time: None,
                    message: format!("panic: {message}"),
                })
            });
        let (status, metrics) = match outcome {
            Ok(values) => (Status::Ok, values),
            Err(status) => (status, vec![f64::NAN; self.names.len()]),
        };
        RunRow {
            id: spec.id,
            sample: spec.sample,
            arm: spec.arm,
            values: spec.values.clone(),
            paired: spec.paired,
            status,
            metrics,
            wall_time: started.elapsed().as_secs_f64(),
        }
    }

    fn try_run(&mut self, spec: &RunSpec) -> Result<Vec<f64>, Status> {
        let started = Instant::now();
        let mut simulation = self.prepare(spec)?;
        self.timing.setup = started.elapsed();
        let stepping = Instant::now();
        let mut accumulator = self
            .metrics
            .accumulator(
                simulation.columns(),
                simulation.start_time(),
                simulation.end_time(),
            )
            .map_err(metric_status)?;
        let mut observer = Observer::new(accumulator.as_mut(), simulation.columns().len());
        let outcome = simulation.run(&mut observer, None);
        let stopped = observer.stopped.take();
        self.timing.stepping = stepping.elapsed();
        if let Some(stop) = stopped {
            let verdict = match stop {
                Stop::NonFinite { time, column } => MetricError::Diverged {
                    time: Some(time),
                    message: format!("{} is not finite", simulation.columns()[column]),
                },
                Stop::Metrics(verdict) => verdict,
            };
            // The units are sound when it was the metrics that stopped the run (between steps), not
            // a failed call after the samples that diverged: reusable.
            if matches!(outcome, Ok(_) | Err(SimulationError::Record(_))) {
                self.keep(simulation);
            }
            return Err(metric_status(verdict));
        }
        outcome.map_err(run_error)?;
        self.keep(simulation);
        let computing = Instant::now();
        let values = accumulator.finish().map_err(metric_status)?;
        self.timing.metrics = computing.elapsed();
        if values.len() != self.names.len() {
            return Err(Status::Error {
                unit: None,
                time: None,
                message: format!(
                    "metrics: the provider gave {} values for {} names",
                    values.len(),
                    self.names.len()
                ),
            });
        }
        Ok(values)
    }

    /// The run's simulation, instantiated and parameterised, not yet initialised: the last run's
    /// instances reset when there are any to reuse, else fresh ones.
    fn prepare(&mut self, spec: &RunSpec) -> Result<Simulation, Status> {
        if self.campaign.instances == Instances::Instantiate {
            // Each run from scratch: resolved and instantiated anew (the reference the reset path
            // is tested against).
            let resolved = self.resolve(spec)?;
            return Simulation::from_fmus(&self.scenario.path, &self.fmus, resolved)
                .map_err(run_error);
        }
        let Some(mut template) = self.template.take() else {
            // The first run resolves the whole scenario; its result is the template of the others.
            let resolved = self.resolve(spec)?;
            let template = self.template_of(&resolved);
            let simulation = Simulation::from_fmus(&self.scenario.path, &self.fmus, resolved);
            self.template = Some(template);
            return simulation.map_err(run_error);
        };
        let patched = self.patch(&mut template, spec);
        let outcome = patched.and_then(|()| match self.previous.take() {
            Some(mut simulation) => {
                match simulation.reset(&self.scenario.path, &template.resolved.units) {
                    Ok(()) => Ok(simulation),
                    // An FMU that cannot reset (fmi2Reset and fmi3Reset are optional in practice:
                    // some return an error) gets fresh instances from now on; the run itself goes
                    // on. (A value the FMU refuses after a good reset is this run's error, below.)
                    Err(SimulationError::ResetRefused(_)) => {
                        self.reset_refused = true;
                        self.instantiate(&template)
                    }
                    Err(other) => Err(run_error(other)),
                }
            }
            None => self.instantiate(&template),
        });
        self.template = Some(template);
        outcome
    }

    /// Keeps a finished run's simulation for the next run to reset, if the campaign reuses instances.
    fn keep(&mut self, simulation: Simulation) {
        if self.campaign.instances == Instances::Reset && !self.reset_refused {
            self.previous = Some(simulation);
        }
    }

    /// Fresh instances with the template's settings.
    fn instantiate(&self, template: &Template) -> Result<Simulation, Status> {
        Simulation::from_fmus(&self.scenario.path, &self.fmus, template.resolved.clone())
            .map_err(run_error)
    }

    /// Where each factor element's setting is in a resolved run (every element has one: a run sets
    /// them all).
    fn template_of(&self, resolved: &Resolved) -> Template {
        let position = |element: &Element| {
            let label = format!("{}.{}", element.unit, element.key);
            resolved.units[element.unit_index]
                .settings
                .iter()
                .position(|s| s.label == label)
                .expect("a resolved run sets every factor element")
        };
        Template {
            factors: self
                .factors
                .iter()
                .map(|elements| elements.iter().map(position).collect())
                .collect(),
            paired: self.paired.iter().map(position).collect(),
            resolved: resolved.clone(),
        }
    }

    /// The run's values written into the template's settings, each converted and checked as
    /// [`scenario::resolve`] does (the same errors).
    fn patch(&self, template: &mut Template, spec: &RunSpec) -> Result<(), Status> {
        let mut write = |element: &Element, at: usize, value: f64, factor: &str| {
            let value = toml_value(element, value, factor)?;
            let model = self.fmus[element.unit_index].model_description();
            let variable = &model.model_variables[element.variable];
            let setting = &mut template.resolved.units[element.unit_index].settings[at];
            setting.value =
                scenario::setting_value(model, variable, &value).map_err(|message| {
                    Status::Error {
                        unit: Some(element.unit.clone()),
                        time: None,
                        message: format!(
                            "units.{}.parameters.{}: {message}",
                            element.unit, element.key
                        ),
                    }
                })?;
            Ok(())
        };
        for (f, elements) in self.factors.iter().enumerate() {
            let factor = &self.campaign.factors[f];
            for (element, &at) in elements.iter().zip(&template.factors[f]) {
                write(element, at, self.value_of(element, f, spec), &factor.name)?;
            }
        }
        if let (Some(value), Some(paired)) = (spec.paired, &self.campaign.paired) {
            for (element, &at) in self.paired.iter().zip(&template.paired) {
                write(element, at, value, &paired.name)?;
            }
        }
        Ok(())
    }

    /// Factor `f`'s value for `element` in the run: the sample's value, or the base value times it.
    fn value_of(&self, element: &Element, f: usize, spec: &RunSpec) -> f64 {
        if self.campaign.factors[f].scale {
            element.base.unwrap_or(f64::NAN) * spec.values[f]
        } else {
            spec.values[f]
        }
    }

    /// The base scenario with the run's values, resolved against the FMUs.
    fn resolve(&self, spec: &RunSpec) -> Result<Resolved, Status> {
        let mut scenario = self.scenario.clone();
        for (f, elements) in self.factors.iter().enumerate() {
            let factor = &self.campaign.factors[f];
            for element in elements {
                set(
                    &mut scenario,
                    element,
                    self.value_of(element, f, spec),
                    &factor.name,
                )?;
            }
        }
        if let (Some(value), Some(paired)) = (spec.paired, &self.campaign.paired) {
            for element in &self.paired {
                set(&mut scenario, element, value, &paired.name)?;
            }
        }
        let models: Vec<&ModelDescription> =
            self.fmus.iter().map(AnyFmu::model_description).collect();
        scenario::resolve(&scenario, &models, self.overrides).map_err(|e| {
            let unit = e
                .key
                .strip_prefix("units.")
                .and_then(|k| k.split('.').next())
                .map(str::to_owned);
            Status::Error {
                unit,
                time: None,
                message: format!("{}: {}", e.key, e.message),
            }
        })
    }

    /// The stepping time of `spec`'s run alone: the same preparation, then initialisation and stepping
    /// with nothing observing the signals (for the benchmark: a run's time minus this is the
    /// campaign's per-run overhead).
    pub fn step_only(&mut self, spec: &RunSpec) -> Result<Duration, Status> {
        let mut simulation = self.prepare(spec)?;
        let stepping = Instant::now();
        let outcome = simulation.run(&mut NoRecorder, None);
        let elapsed = stepping.elapsed();
        outcome.map_err(run_error)?;
        self.keep(simulation);
        Ok(elapsed)
    }
}

/// A failed run's status: the unit and time where the master says it stopped.
fn run_error(error: SimulationError) -> Status {
    match error {
        SimulationError::Call(e) => Status::Error {
            unit: Some(e.unit.clone()),
            time: Some(e.time),
            message: e.to_string(),
        },
        SimulationError::Fmu { unit, error, .. } => Status::Error {
            unit: Some(unit),
            time: None,
            message: error.to_string(),
        },
        SimulationError::Scenario(e) => Status::Error {
            unit: None,
            time: None,
            message: format!("{}: {}", e.key, e.message),
        },
        other => Status::Error {
            unit: None,
            time: None,
            message: other.to_string(),
        },
    }
}

/// One element's value as the TOML value of the parameter's type (what a scenario file would say).
fn toml_value(element: &Element, value: f64, factor: &str) -> Result<toml::Value, Status> {
    let bad = |message: String| Status::Error {
        unit: Some(element.unit.clone()),
        time: None,
        message: format!("factor `{factor}`: {message}"),
    };
    Ok(match element.kind {
        Kind::Real => toml::Value::Float(value),
        Kind::Integer | Kind::Boolean => {
            if value.fract() != 0.0 || !value.is_finite() || value.abs() > f64::from(i32::MAX) {
                return Err(bad(format!(
                    "{value} for `{}`, which is an integer parameter",
                    element.key
                )));
            }
            if element.kind == Kind::Boolean {
                toml::Value::Boolean(value != 0.0)
            } else {
                toml::Value::Integer(value as i64)
            }
        }
    })
}

/// Writes one element's value into the scenario (as the parameter's type).
fn set(scenario: &mut Scenario, element: &Element, value: f64, factor: &str) -> Result<(), Status> {
    let value = toml_value(element, value, factor)?;
    let unit = scenario
        .file
        .units
        .get_mut(&element.unit)
        .expect("checked when the worker was made");
    unit.parameters.insert(element.key.clone(), value);
    Ok(())
}

/// The scalar elements of a target; a family the base scenario sets as an array is rewritten element
/// by element (same values), so that a factor can replace single elements.
fn explode(
    campaign: &Campaign,
    scenario: &mut Scenario,
    model: &ModelDescription,
    target: &Target,
    key: &str,
    unit_index: usize,
) -> Result<Vec<Element>, CampaignError> {
    let table = VariableTable::new(model);
    let selection = table.select(&target.variable).ok_or_else(|| {
        let similar = table.similar(&target.variable);
        campaign.error(
            key,
            format!(
                "unit `{}` has no variable `{}`{}",
                target.unit,
                target.variable,
                if similar.is_empty() {
                    String::new()
                } else {
                    format!(" (did you mean {}?)", similar.join(", "))
                }
            ),
        )
    })?;
    let parameters: &mut BTreeMap<String, toml::Value> = &mut scenario
        .file
        .units
        .get_mut(&target.unit)
        .expect("the unit exists")
        .parameters;
    // The family this element belongs to, if the scenario sets it as a whole.
    let family = match &selection {
        Selection::Family { base, .. } => Some(base.clone()),
        Selection::Scalar(_) => {
            cosim::variables::split_indexed_name(&target.variable).map(|(base, _)| base.to_owned())
        }
    };
    if let Some(base) = family.filter(|b| parameters.get(b).is_some_and(toml::Value::is_array)) {
        if let Some(Selection::Family { members, .. }) = table.select(&base) {
            let mut leaves = Vec::new();
            flatten(&parameters[&base], &mut leaves);
            if leaves.len() != members.len() {
                return Err(campaign.error(
                    key,
                    format!(
                        "the base scenario sets `{}.{base}` with {} values for {} elements",
                        target.unit,
                        leaves.len(),
                        members.len()
                    ),
                ));
            }
            parameters.remove(&base);
            for ((_, index), leaf) in members.iter().zip(leaves) {
                parameters.insert(table.variable(*index).name.clone(), leaf);
            }
        }
    }
    selection
        .indices()
        .into_iter()
        .map(|index| {
            let variable = table.variable(index);
            let (kind, start) = kind_of(&variable.kind).ok_or_else(|| {
                campaign.error(
                    key,
                    format!(
                        "`{}.{}` is a String: a factor sets numbers",
                        target.unit, variable.name
                    ),
                )
            })?;
            let base = parameters
                .get(&variable.name)
                .and_then(toml_number)
                .or(start);
            Ok(Element {
                unit: target.unit.clone(),
                key: variable.name.clone(),
                kind,
                base,
                unit_index,
                variable: index,
            })
        })
        .collect()
}
