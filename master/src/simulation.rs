//! Running a resolved scenario: instantiate, initialise, then at every communication point propagate
//! (in the [`schedule`] order), record, and `fmi2DoStep` every unit.
//!
//! Timing follows design.md §4: at t_k every unit's outputs are brought up to date with its inputs
//! (feedthrough first), the row for t_k is recorded, then each unit steps over [t_k, t_k + h) with its
//! inputs held. The final row is at the stop time (after a last propagation, without a step).
//!
//! With [`Exchange::Jacobi`] every output is read before any input is set (a one-step delay on each
//! connection) and nothing is exchanged before the first step; see [`Exchange`].
//!
//! The hot loop works on value references and buffers prepared here: no name lookup and no allocation
//! per step, one `fmi2Get*`/`fmi2Set*` call per batch of the schedule.

// 22 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::ops::Range;
use std::path::{Path, PathBuf};

use model_description::ModelDescription;

use crate::fmu::{CallError, CallLog, Fmu, FmuError, Instance};
use crate::fmu3::{AnyFmu, Fmu3};
use crate::input::InputDrive;
use crate::kind::{DeclaredUnit, RunTimes, UnitKinds};
use crate::pacing::{Pacer, PacingReport};
use crate::recorder::Recorder;
use crate::scenario::{
    Exchange, Overrides, Resolved, Scenario, ScenarioError, SettingValue, TextPort, UnitPlan,
    ValueKind,
};
use crate::schedule::{self, AlgebraicLoop, Transfer};
use crate::unit::{Unit, UnitError};

/// Why a run could not start or did not finish.
#[derive(Debug, thiserror::Error)]
pub enum SimulationError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    // The inner errors are part of the message (not `source`), so that error chains do not repeat them.
    #[error("{}: unit `{unit}`: {error}", scenario.display())]
    Fmu {
        scenario: PathBuf,
        unit: String,
        error: Box<FmuError>,
    },
    #[error("{}: {error}", scenario.display())]
    Loop {
        scenario: PathBuf,
        error: AlgebraicLoop,
    },
    #[error("the run stopped: {0}")]
    Call(CallError),
    /// Not a `#[source]`: the message already includes the remote error's (no repetition in chains).
    #[error("the run stopped: {0}")]
    Remote(crate::unit::ExternalError),
    #[error("writing results: {0}")]
    Record(std::io::Error),
    /// A unit's fmi2Reset or fmi3Reset failed ([`Simulation::reset`]): optional in practice, so the
    /// caller may instantiate anew instead.
    #[error("the reset failed: {0}")]
    ResetRefused(UnitError),
}

impl From<CallError> for SimulationError {
    fn from(error: CallError) -> Self {
        SimulationError::Call(error)
    }
}

impl From<std::io::Error> for SimulationError {
    fn from(error: std::io::Error) -> Self {
        SimulationError::Record(error)
    }
}

impl From<UnitError> for SimulationError {
    fn from(error: UnitError) -> Self {
        match error {
            UnitError::Call(e) => SimulationError::Call(e),
            UnitError::Remote(e) => SimulationError::Remote(e),
        }
    }
}

/// A unit as loaded: an FMU, or the declared interface of a unit of another kind.
// One per unit, made once per run: the size does not matter.
#[allow(clippy::large_enum_variant)]
pub enum LoadedUnit {
    Fmu(Fmu),
    /// An FMI 3.0 FMU, seen through its FMI 2.0-shaped view ([`crate::fmu3::View`]).
    Fmi3(Fmu3),
    Declared(Box<dyn DeclaredUnit>),
}

impl LoadedUnit {
    pub fn model_description(&self) -> &ModelDescription {
        match self {
            LoadedUnit::Fmu(fmu) => fmu.model_description(),
            LoadedUnit::Fmi3(fmu) => fmu.model_description(),
            LoadedUnit::Declared(unit) => unit.model_description(),
        }
    }
}

/// The communication grid of a run: points t_k = start + k·step for k < count, then the end time; the
/// last step is shorter when the step does not divide the interval. Whoever steps an FMU outside the
/// simulation loop (a served node) and must give the same bits takes its times from here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPlan {
    pub start: f64,
    pub stop: f64,
    /// Steps to take.
    pub count: usize,
    pub step: f64,
    /// The size of the last step.
    pub last: f64,
}

impl StepPlan {
    pub fn new(start: f64, stop: f64, step: f64) -> StepPlan {
        let exact = (stop - start) / step;
        let rounded = exact.round();
        let (count, last) = if (exact - rounded).abs() <= 1e-9 * exact.max(1.0) {
            (rounded as usize, step)
        } else {
            let full = exact.floor() as usize;
            (full + 1, stop - (start + full as f64 * step))
        };
        StepPlan {
            start,
            stop,
            count,
            step,
            last,
        }
    }

    /// Communication point `k` < `count` and the step that follows it.
    #[inline]
    pub fn point(&self, k: usize) -> (f64, f64) {
        let t = self.start + k as f64 * self.step;
        (
            t,
            if k + 1 == self.count {
                self.last
            } else {
                self.step
            },
        )
    }

    /// The time of the last communication point: the stop time, or the grid's last point when the
    /// steps divide the interval (equal to the stop time to rounding).
    pub fn end_time(&self) -> f64 {
        if self.last == self.step {
            self.start + self.count as f64 * self.step
        } else {
            self.stop
        }
    }
}

/// A scenario loaded with its FMUs (and remote units' interfaces) and validated against them.
pub struct Loaded {
    pub scenario: Scenario,
    /// In the order of the scenario's units (= `resolved.units`).
    pub units: Vec<LoadedUnit>,
    pub resolved: Resolved,
}

/// Reads `path`, loads every unit's FMU and validates the scenario against them (FMU units only).
pub fn load(path: &Path, overrides: Overrides) -> Result<Loaded, SimulationError> {
    load_scenario(Scenario::load(path)?, overrides)
}

/// [`load`] with units of the given kinds too.
pub fn load_with(
    path: &Path,
    overrides: Overrides,
    kinds: &UnitKinds,
) -> Result<Loaded, SimulationError> {
    load_scenario_with(Scenario::load(path)?, overrides, kinds)
}

/// Loads every unit's FMU of a parsed scenario and validates the scenario against them (FMU units
/// only).
pub fn load_scenario(scenario: Scenario, overrides: Overrides) -> Result<Loaded, SimulationError> {
    load_scenario_with(scenario, overrides, &UnitKinds::new())
}

/// Loads every unit's FMU of a parsed scenario (or declares a unit of one of `kinds` from its table)
/// and validates the scenario against them.
pub fn load_scenario_with(
    scenario: Scenario,
    overrides: Overrides,
    kinds: &UnitKinds,
) -> Result<Loaded, SimulationError> {
    let mut units = Vec::with_capacity(scenario.file.units.len());
    for (name, unit) in &scenario.file.units {
        if let Some(table) = Scenario::kind_of(unit) {
            let kind = kinds.get(table).ok_or_else(|| {
                scenario.error(
                    format!("units.{name}.{table}"),
                    format!(
                        "`{table}` is not a unit kind this program knows (known: {})",
                        kinds.describe()
                    ),
                )
            })?;
            units.push(LoadedUnit::Declared(kind.declare(&scenario, name, unit)?));
            continue;
        }
        let fmu_path = scenario.fmu_path(unit);
        let fmu = crate::fmu3::load_any(&fmu_path, &scenario.load_options()).map_err(|source| {
            SimulationError::Fmu {
                scenario: scenario.path.clone(),
                unit: name.clone(),
                error: Box::new(source),
            }
        })?;
        units.push(match fmu {
            AnyFmu::Fmi2(fmu) => LoadedUnit::Fmu(fmu),
            AnyFmu::Fmi3(fmu) => LoadedUnit::Fmi3(fmu),
        });
    }
    let models: Vec<_> = units.iter().map(LoadedUnit::model_description).collect();
    let mut resolved = crate::scenario::resolve(&scenario, &models, overrides)?;
    // Each broken rule once, before the scenario's own warnings.
    let rule_warnings = scenario
        .file
        .units
        .keys()
        .zip(&units)
        .flat_map(|(name, unit)| {
            let (path, broken): (&Path, Vec<String>) = match unit {
                LoadedUnit::Fmu(fmu) => (
                    fmu.path(),
                    fmu.warnings()
                        .iter()
                        .map(crate::fmu::describe_violation)
                        .collect(),
                ),
                LoadedUnit::Fmi3(fmu) => (
                    fmu.path(),
                    fmu.warnings()
                        .iter()
                        .map(|v| format!("modelDescription.xml: FMI 3.0 {v}"))
                        .collect(),
                ),
                LoadedUnit::Declared(_) => return Vec::new(),
            };
            broken
                .into_iter()
                .map(|rule| {
                    format!(
                        "unit `{name}` ({}): {rule} (loaded: this rule does not stop a co-simulation; \
                         `strict = true` or --strict refuses it)",
                        path.display()
                    )
                })
                .collect()
        })
        .collect::<Vec<_>>();
    resolved.warnings.splice(0..0, rule_warnings);
    Ok(Loaded {
        scenario,
        units,
        resolved,
    })
}

/// Where a Set takes its values from.
enum Source {
    /// A contiguous run of slots (no copy needed).
    Range(Range<usize>),
    /// Scattered slots, gathered into `buffer` first.
    Gather { slots: Vec<usize>, buffer: Vec<f64> },
}

/// One prepared transfer of the schedule.
enum Step {
    GetReal {
        unit: usize,
        vrs: Vec<u32>,
        slots: Range<usize>,
    },
    SetReal {
        unit: usize,
        vrs: Vec<u32>,
        source: Source,
    },
    GetInteger {
        unit: usize,
        vrs: Vec<u32>,
        slots: Range<usize>,
        buffer: Vec<i32>,
    },
    SetInteger {
        unit: usize,
        vrs: Vec<u32>,
        slots: Vec<usize>,
        buffer: Vec<i32>,
    },
    GetBoolean {
        unit: usize,
        vrs: Vec<u32>,
        slots: Range<usize>,
        buffer: Vec<i32>,
    },
    SetBoolean {
        unit: usize,
        vrs: Vec<u32>,
        slots: Vec<usize>,
        buffer: Vec<i32>,
    },
}

/// A running co-simulation.
pub struct Simulation {
    // Instances before FMUs: an instance is freed before its library is closed (both are also tied by an
    // Arc, this just keeps the order obvious).
    units: Vec<Unit>,
    /// The FMUs the simulation keeps loaded for its instances (only their drop order matters).
    _fmus: Vec<AnyFmu>,
    /// Real-time pacing (`run --realtime`); its lateness is the last CSV column.
    pacer: Option<Pacer>,
    steps: Vec<Step>,
    /// With jacobi exchange the Gets come first: `steps[..gets]` reads every output.
    gets: usize,
    exchange: Exchange,
    values: Vec<f64>,
    record_slots: Vec<usize>,
    row: Vec<f64>,
    /// Recorded String variables (read per row, outside the schedule) and their last values.
    text_ports: Vec<TextPort>,
    texts: Vec<String>,
    /// Units' inputs driven from files: (unit, drive).
    drives: Vec<(usize, InputDrive)>,
    columns: Vec<String>,
    start_time: f64,
    stop_time: f64,
    step: f64,
    tolerance: Option<f64>,
    initialized: bool,
}

/// The CSV column of a paced run: how late each communication point started, s.
pub const WALLCLOCK_LATENESS: &str = "wallclock_lateness";

/// What a finished run did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub steps: usize,
    pub rows: usize,
    /// The time of the last row: the end time, or when a unit ended the run itself.
    pub stop_time: f64,
    /// The unit (index) that ended the run itself before the stop time (fmi2Discard with
    /// fmi2Terminated, FMI 2.0 §4.2.3), and the communication point of the step it refused.
    pub ended_by: Option<(usize, f64)>,
}

impl Simulation {
    /// Instantiates every unit, applies parameters and start values, plans the propagation.
    pub fn new(loaded: Loaded) -> Result<Simulation, SimulationError> {
        Self::with_call_log(loaded, None)
    }

    /// [`Simulation::new`], every FMI call of its FMU units written to `call_log` (`fmu-master run
    /// --log-fmi-calls`).
    pub fn with_call_log(
        loaded: Loaded,
        call_log: Option<CallLog>,
    ) -> Result<Simulation, SimulationError> {
        let Loaded {
            scenario,
            units: loaded_units,
            resolved,
        } = loaded;
        let models: Vec<_> = loaded_units
            .iter()
            .map(LoadedUnit::model_description)
            .collect();
        let schedule = plan_schedule(&scenario.path, &models, &resolved)?;
        let mut units = Vec::with_capacity(loaded_units.len());
        for (plan, loaded) in resolved.units.iter().zip(&loaded_units) {
            units.push(match loaded {
                LoadedUnit::Fmu(fmu) => instantiate(&scenario.path, fmu, plan, call_log.clone())?,
                LoadedUnit::Fmi3(fmu) => {
                    instantiate_fmi3(&scenario.path, fmu, plan, call_log.clone())?
                }
                LoadedUnit::Declared(unit) => Unit::External(unit.connect(RunTimes {
                    start_time: resolved.start_time,
                    stop_time: resolved.stop_time,
                    step: resolved.step,
                })?),
            });
        }
        let mut simulation = Self::assemble(schedule, resolved, units)?;
        simulation._fmus = loaded_units
            .into_iter()
            .filter_map(|unit| match unit {
                LoadedUnit::Fmu(fmu) => Some(AnyFmu::Fmi2(fmu)),
                LoadedUnit::Fmi3(fmu) => Some(AnyFmu::Fmi3(fmu)),
                LoadedUnit::Declared(_) => None,
            })
            .collect();
        Ok(simulation)
    }

    /// Instantiates a simulation from FMUs loaded once and kept by the caller (one per unit, in the
    /// order of `resolved.units`, FMI 2.0 and FMI 3.0 alike): a campaign worker runs thousands of
    /// simulations from one load, with no unzip or dlopen per run. `resolved` comes from
    /// [`crate::scenario::resolve`] against these FMUs' model descriptions (with the run's parameter
    /// values); `scenario` names the file in errors. Each call makes fresh instances
    /// (fmi2Instantiate, fmi3InstantiateCoSimulation), freed when the simulation is dropped.
    pub fn from_fmus(
        scenario: &Path,
        fmus: &[AnyFmu],
        resolved: Resolved,
    ) -> Result<Simulation, SimulationError> {
        let schedule = plan_for_fmus(scenario, fmus, &resolved)?;
        let units = resolved
            .units
            .iter()
            .zip(fmus)
            .map(|(plan, fmu)| match fmu {
                AnyFmu::Fmi2(fmu) => instantiate(scenario, fmu, plan, None),
                AnyFmu::Fmi3(fmu) => instantiate_fmi3(scenario, fmu, plan, None),
            })
            .collect::<Result<Vec<_>, _>>()?;
        Self::assemble(schedule, resolved, units)
    }

    /// Makes this simulation ready for another run of the same scenario with other settings: its
    /// instances reset (`fmi2Reset`, `fmi3Reset`: back to the state right after instantiation, every
    /// variable at its start value) instead of freed and instantiated anew, their log categories set again
    /// and `units`' settings applied. The schedule, the recorded columns and the times stay, so
    /// `units` must be those of the scenario this simulation was made from, only the settings'
    /// values changed (a campaign worker patches them per run), which is checked as far as the
    /// instances tell (count and names). An instantiation builds the FMU's variable table and model,
    /// a reset only the model; a unit whose reset fails is [`SimulationError::ResetRefused`].
    pub fn reset(&mut self, scenario: &Path, units: &[UnitPlan]) -> Result<(), SimulationError> {
        let same = units.len() == self.units.len()
            && self.units.iter().zip(units).all(|(unit, plan)| match unit {
                Unit::Fmu(instance) => instance.name() == plan.instance,
                Unit::External(unit) => unit.can_reset() && unit.name() == plan.instance,
            });
        if !same {
            return Err(SimulationError::Scenario(crate::scenario::ScenarioError {
                file: scenario.to_owned(),
                key: "units".into(),
                message: "a simulation can be reset for the same FMU units (FMI 2.0 or 3.0) and instance names only"
                    .into(),
            }));
        }
        for (unit, plan) in self.units.iter_mut().zip(units) {
            match unit {
                Unit::Fmu(instance) => {
                    instance
                        .reset()
                        .map_err(|e| SimulationError::ResetRefused(e.into()))?;
                    apply_log_categories(instance, plan)?;
                }
                Unit::External(unit) => unit.reset().map_err(SimulationError::ResetRefused)?,
            }
            apply_settings(unit, &plan.settings)?;
        }
        self.values.fill(0.0);
        self.row.fill(0.0);
        self.initialized = false;
        Ok(())
    }

    /// Applies the settings to instantiated units and prepares the hot loop from the planned schedule.
    fn assemble(
        schedule: schedule::Schedule,
        resolved: Resolved,
        mut units: Vec<Unit>,
    ) -> Result<Simulation, SimulationError> {
        let exchange = resolved.exchange;
        for (unit, plan) in units.iter_mut().zip(&resolved.units) {
            apply_settings(unit, &plan.settings)?;
        }

        let mut steps: Vec<Step> = schedule
            .transfers
            .into_iter()
            .map(|transfer| match transfer {
                Transfer::Get {
                    unit,
                    kind,
                    vrs,
                    first_slot,
                } => {
                    let slots = first_slot..first_slot + vrs.len();
                    match kind {
                        ValueKind::Real => Step::GetReal { unit, vrs, slots },
                        ValueKind::Integer => Step::GetInteger {
                            unit,
                            buffer: vec![0; vrs.len()],
                            vrs,
                            slots,
                        },
                        ValueKind::Boolean => Step::GetBoolean {
                            unit,
                            buffer: vec![0; vrs.len()],
                            vrs,
                            slots,
                        },
                    }
                }
                Transfer::Set {
                    unit,
                    kind,
                    vrs,
                    slots,
                } => match kind {
                    ValueKind::Real => {
                        let contiguous = slots.windows(2).all(|w| w[1] == w[0] + 1);
                        let source = if contiguous && !slots.is_empty() {
                            Source::Range(slots[0]..slots[0] + slots.len())
                        } else {
                            Source::Gather {
                                buffer: vec![0.0; slots.len()],
                                slots,
                            }
                        };
                        Step::SetReal { unit, vrs, source }
                    }
                    ValueKind::Integer => Step::SetInteger {
                        unit,
                        buffer: vec![0; vrs.len()],
                        vrs,
                        slots,
                    },
                    ValueKind::Boolean => Step::SetBoolean {
                        unit,
                        buffer: vec![0; vrs.len()],
                        vrs,
                        slots,
                    },
                },
            })
            .collect();

        let is_get = |s: &Step| {
            matches!(
                s,
                Step::GetReal { .. } | Step::GetInteger { .. } | Step::GetBoolean { .. }
            )
        };
        let gets = match exchange {
            Exchange::Ordered => steps.len(),
            Exchange::Jacobi => {
                // Without dependencies every Get can come first (Sets read only what Gets filled).
                steps.sort_by_key(|s| !is_get(s));
                steps.iter().filter(|s| is_get(s)).count()
            }
        };
        let mut columns: Vec<String> = resolved.record.iter().map(|p| p.label.clone()).collect();
        for text in &resolved.record_text {
            columns.insert(text.column, text.label.clone());
        }
        let drives = resolved
            .units
            .iter()
            .enumerate()
            .filter_map(|(u, plan)| plan.input.clone().map(|t| (u, InputDrive::new(t))))
            .collect();
        Ok(Simulation {
            units,
            _fmus: Vec::new(),
            pacer: None,
            steps,
            gets,
            exchange,
            values: vec![0.0; schedule.slots],
            row: vec![0.0; schedule.record_slots.len()],
            record_slots: schedule.record_slots,
            texts: vec![String::new(); resolved.record_text.len()],
            text_ports: resolved.record_text,
            drives,
            columns,
            start_time: resolved.start_time,
            stop_time: resolved.stop_time,
            step: resolved.step,
            tolerance: resolved.tolerance,
            initialized: false,
        })
    }

    /// Paces the run to the wall clock from now on (`run --realtime`, see
    /// [`crate::pacing`]), spinning the last `spin` before each communication point, and adds
    /// the column `wallclock_lateness` (s) to the recorded ones.
    pub fn set_realtime(&mut self, spin: std::time::Duration) {
        if self.pacer.is_none() {
            let (count, _, _) = self.step_plan();
            self.pacer = Some(Pacer::new(count + 1, spin));
            self.columns.push(WALLCLOCK_LATENESS.to_owned());
            self.row.push(0.0);
        }
    }

    /// The lateness statistics of a paced run.
    pub fn pacing(&self) -> Option<PacingReport> {
        self.pacer.as_ref().map(Pacer::report)
    }

    /// The units, in scenario order (for link statistics of remote units).
    pub fn units(&self) -> &[Unit] {
        &self.units
    }

    /// The recorded column names (`unit.variable`), in CSV order after `time`.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The communication points: `(count of steps, step size, size of the last step)`.
    pub fn step_plan(&self) -> (usize, f64, f64) {
        let plan = StepPlan::new(self.start_time, self.stop_time, self.step);
        (plan.count, plan.step, plan.last)
    }

    /// The time of the last communication point (the last recorded row): the stop time, or the grid's
    /// last point when the steps divide the interval (equal to the stop time to rounding).
    pub fn end_time(&self) -> f64 {
        StepPlan::new(self.start_time, self.stop_time, self.step).end_time()
    }

    /// The time of the first communication point.
    pub fn start_time(&self) -> f64 {
        self.start_time
    }

    /// fmi2SetupExperiment, fmi2EnterInitializationMode, a propagation (so that inputs are consistent
    /// during initialisation), fmi2ExitInitializationMode.
    pub fn initialize(&mut self) -> Result<(), SimulationError> {
        let (start, stop, tolerance) = (self.start_time, self.stop_time, self.tolerance);
        for unit in &mut self.units {
            unit.setup_experiment(tolerance, start, Some(stop))?;
        }
        for unit in &mut self.units {
            unit.enter_initialization_mode()?;
        }
        self.apply_inputs(start)?;
        if self.exchange == Exchange::Ordered {
            self.propagate()?;
        }
        for unit in &mut self.units {
            unit.exit_initialization_mode()?;
        }
        self.initialized = true;
        Ok(())
    }

    /// Runs from the start to the stop time, recording every communication point. The recorder is
    /// finished (flushed) also when the run stops on an error, so the rows so far are kept.
    /// `progress(k, n)` is called now and then with the step reached.
    pub fn run(
        &mut self,
        recorder: &mut dyn Recorder,
        mut progress: Option<&mut dyn FnMut(usize, usize)>,
    ) -> Result<Summary, SimulationError> {
        let outcome = self.run_inner(recorder, &mut progress);
        let finished = recorder.finish();
        let summary = outcome?;
        finished?;
        Ok(summary)
    }

    fn run_inner(
        &mut self,
        recorder: &mut dyn Recorder,
        progress: &mut Option<&mut dyn FnMut(usize, usize)>,
    ) -> Result<Summary, SimulationError> {
        if !self.initialized {
            self.initialize()?;
        }
        recorder.begin(&self.columns)?;
        if !self.text_ports.is_empty() {
            let positions: Vec<usize> = self.text_ports.iter().map(|p| p.column).collect();
            recorder.text_columns(&positions)?;
        }
        let plan = StepPlan::new(self.start_time, self.stop_time, self.step);
        let count = plan.count;
        for k in 0..count {
            let (t, step) = plan.point(k);
            self.communication_point(t, step);
            self.apply_inputs(t)?;
            if k == 0 && self.exchange == Exchange::Jacobi {
                // No exchange before the first step: inputs keep their start values.
                self.propagate_steps(self.gets)?;
            } else {
                self.propagate()?;
            }
            self.record(t, recorder)?;
            for u in 0..self.units.len() {
                if let Err(error) = self.units[u].do_step(t, step) {
                    return match self.units[u].ended_itself(&error) {
                        Some(time) => self.end_early(recorder, k, u, t, time),
                        None => Err(error.into()),
                    };
                }
            }
            // An FMI 3.0 unit that asked to end (terminateSimulation) after a step that succeeded.
            if let Some((u, end)) = (self.units.iter().enumerate())
                .find_map(|(u, unit)| unit.stopped_at().map(|end| (u, end)))
            {
                return self.end_early(recorder, k, u, t, end);
            }
            if k % 1024 == 0 {
                if let Some(report) = progress.as_mut() {
                    report(k, count);
                }
            }
        }
        let end = self.end_time();
        self.communication_point(end, 0.0);
        self.apply_inputs(end)?;
        // No step follows: read (and with ordered exchange, settle) the final values.
        self.propagate_steps(self.gets)?;
        self.record(end, recorder)?;
        if let Some(report) = progress.as_mut() {
            report(count, count);
        }
        for unit in &mut self.units {
            unit.terminate()?;
        }
        Ok(Summary {
            steps: count,
            rows: count + 1,
            stop_time: end,
            ended_by: None,
        })
    }

    /// Unit `u` ended the simulation itself in the step from `t` (point `k`), having reached
    /// `time`: the outputs are read as they are (no input is set: a slave after fmi2Discard takes
    /// no inputs), recorded at `time` unless that is `t` (recorded already), and every unit is
    /// terminated.
    fn end_early(
        &mut self,
        recorder: &mut dyn Recorder,
        k: usize,
        u: usize,
        t: f64,
        time: f64,
    ) -> Result<Summary, SimulationError> {
        let mut rows = k + 1;
        if time > t {
            self.read_outputs()?;
            self.record(time, recorder)?;
            rows += 1;
        }
        for unit in &mut self.units {
            unit.terminate()?;
        }
        Ok(Summary {
            steps: k + 1,
            rows,
            stop_time: time.max(t),
            ended_by: Some((u, t)),
        })
    }

    /// Sets the inputs driven from files to their values at `t`.
    #[inline]
    fn apply_inputs(&mut self, t: f64) -> Result<(), UnitError> {
        for (u, drive) in &mut self.drives {
            drive.apply(&mut self.units[*u], t)?;
        }
        Ok(())
    }

    /// Every Get of the schedule, no Set.
    fn read_outputs(&mut self) -> Result<(), UnitError> {
        let gets: Vec<usize> = (0..self.steps.len())
            .filter(|&i| {
                matches!(
                    self.steps[i],
                    Step::GetReal { .. } | Step::GetInteger { .. } | Step::GetBoolean { .. }
                )
            })
            .collect();
        for i in gets {
            self.run_step(i)?;
        }
        Ok(())
    }

    /// Paces to the wall clock (with `--realtime`) and tells the units which point and step follow.
    #[inline]
    fn communication_point(&mut self, time: f64, step: f64) {
        if let Some(pacer) = &mut self.pacer {
            pacer.wait(time);
        }
        for unit in &mut self.units {
            unit.communication_point(time, step);
        }
    }

    #[inline]
    fn record(&mut self, time: f64, recorder: &mut dyn Recorder) -> Result<(), SimulationError> {
        for (value, &slot) in self.row.iter_mut().zip(&self.record_slots) {
            *value = self.values[slot];
        }
        if let (Some(pacer), Some(cell)) = (&self.pacer, self.row.last_mut()) {
            *cell = pacer.lateness().last().copied().unwrap_or(0.0);
        }
        if self.text_ports.is_empty() {
            recorder.sample(time, &self.row)?;
        } else {
            for (text, port) in self.texts.iter_mut().zip(&self.text_ports) {
                let mut values = self.units[port.unit].get_string(&[port.value_reference])?;
                *text = values.pop().unwrap_or_default();
            }
            recorder.sample_with_text(time, &self.row, &self.texts)?;
        }
        Ok(())
    }

    /// One pass of the schedule.
    #[inline]
    fn propagate(&mut self) -> Result<(), UnitError> {
        self.propagate_steps(self.steps.len())
    }

    /// The first `count` transfers of the schedule.
    #[inline]
    fn propagate_steps(&mut self, count: usize) -> Result<(), UnitError> {
        for i in 0..count {
            self.run_step(i)?;
        }
        Ok(())
    }

    /// Transfer `i` of the schedule.
    #[inline(always)]
    fn run_step(&mut self, i: usize) -> Result<(), UnitError> {
        let values = &mut self.values;
        {
            let step = &mut self.steps[i];
            match step {
                Step::GetReal { unit, vrs, slots } => {
                    self.units[*unit].get_real(vrs, &mut values[slots.clone()])?;
                }
                Step::SetReal { unit, vrs, source } => match source {
                    Source::Range(range) => {
                        self.units[*unit].set_real(vrs, &values[range.clone()])?
                    }
                    Source::Gather { slots, buffer } => {
                        for (b, &s) in buffer.iter_mut().zip(slots.iter()) {
                            *b = values[s];
                        }
                        self.units[*unit].set_real(vrs, buffer)?;
                    }
                },
                Step::GetInteger {
                    unit,
                    vrs,
                    slots,
                    buffer,
                } => {
                    self.units[*unit].get_integer(vrs, buffer)?;
                    for (v, &b) in values[slots.clone()].iter_mut().zip(buffer.iter()) {
                        *v = f64::from(b);
                    }
                }
                Step::SetInteger {
                    unit,
                    vrs,
                    slots,
                    buffer,
                } => {
                    for (b, &s) in buffer.iter_mut().zip(slots.iter()) {
                        *b = values[s] as i32; // exact: the slot holds an fmi2Integer read as f64
                    }
                    self.units[*unit].set_integer(vrs, buffer)?;
                }
                Step::GetBoolean {
                    unit,
                    vrs,
                    slots,
                    buffer,
                } => {
                    self.units[*unit].get_boolean(vrs, buffer)?;
                    for (v, &b) in values[slots.clone()].iter_mut().zip(buffer.iter()) {
                        *v = if b != 0 { 1.0 } else { 0.0 };
                    }
                }
                Step::SetBoolean {
                    unit,
                    vrs,
                    slots,
                    buffer,
                } => {
                    for (b, &s) in buffer.iter_mut().zip(slots.iter()) {
                        *b = i32::from(values[s] != 0.0);
                    }
                    self.units[*unit].set_boolean(vrs, buffer)?;
                }
            }
        }
        Ok(())
    }
}

/// Plans the propagation; refuses an algebraic loop before anything is instantiated. With jacobi
/// exchange no output waits for an input of the same communication point.
fn plan_schedule(
    scenario: &Path,
    models: &[&ModelDescription],
    resolved: &Resolved,
) -> Result<schedule::Schedule, SimulationError> {
    schedule::plan(
        resolved.units.len(),
        &resolved.connections,
        &resolved.record,
        |u, v| match resolved.exchange {
            Exchange::Ordered => schedule::reads(models[u], v),
            Exchange::Jacobi => schedule::Reads::Nothing,
        },
    )
    .map_err(|error| SimulationError::Loop {
        scenario: scenario.to_owned(),
        error,
    })
}

/// [`plan_schedule`] for a simulation of loaded FMUs, one per unit of `resolved`.
fn plan_for_fmus(
    scenario: &Path,
    fmus: &[AnyFmu],
    resolved: &Resolved,
) -> Result<schedule::Schedule, SimulationError> {
    assert_eq!(fmus.len(), resolved.units.len(), "one FMU per unit");
    let models: Vec<_> = fmus.iter().map(AnyFmu::model_description).collect();
    plan_schedule(scenario, &models, resolved)
}

/// fmi2Instantiate one unit of a scenario, with its debug-logging categories.
fn instantiate(
    scenario: &Path,
    fmu: &Fmu,
    plan: &UnitPlan,
    call_log: Option<CallLog>,
) -> Result<Unit, SimulationError> {
    let mut instance = fmu
        .instantiate_logged(&plan.instance, plan.logging, call_log)
        .map_err(|source| SimulationError::Fmu {
            scenario: scenario.to_owned(),
            unit: plan.name.clone(),
            error: Box::new(source),
        })?;
    apply_log_categories(&mut instance, plan)?;
    Ok(Unit::Fmu(instance))
}

/// fmi3InstantiateCoSimulation of one unit of a scenario, with its debug-logging categories.
fn instantiate_fmi3(
    scenario: &Path,
    fmu: &Fmu3,
    plan: &UnitPlan,
    call_log: Option<CallLog>,
) -> Result<Unit, SimulationError> {
    let mut unit = fmu
        .instantiate(&plan.instance, plan.logging, call_log)
        .map_err(|source| SimulationError::Fmu {
            scenario: scenario.to_owned(),
            unit: plan.name.clone(),
            error: Box::new(source),
        })?;
    unit.set_log_categories(&plan.log_categories)?;
    Ok(Unit::External(Box::new(unit)))
}

/// fmi2SetDebugLogging with the unit's categories, if it names any.
fn apply_log_categories(instance: &mut Instance, plan: &UnitPlan) -> Result<(), CallError> {
    if !plan.log_categories.is_empty() {
        let categories: Vec<&str> = plan.log_categories.iter().map(String::as_str).collect();
        instance.set_debug_logging(true, &categories)?;
    }
    Ok(())
}

/// Sets parameters and start values before initialisation, one call per type (also for a unit served
/// outside a simulation, such as an FMU made a ROS 2 node).
pub fn apply_settings(
    instance: &mut Unit,
    settings: &[crate::scenario::Setting],
) -> Result<(), UnitError> {
    let mut reals = (Vec::new(), Vec::new());
    let mut integers = (Vec::new(), Vec::new());
    let mut booleans = (Vec::new(), Vec::new());
    let mut strings: (Vec<u32>, Vec<&str>) = (Vec::new(), Vec::new());
    for setting in settings {
        match &setting.value {
            SettingValue::Real(v) => {
                reals.0.push(setting.value_reference);
                reals.1.push(*v);
            }
            SettingValue::Integer(v) => {
                integers.0.push(setting.value_reference);
                integers.1.push(*v);
            }
            SettingValue::Boolean(v) => {
                booleans.0.push(setting.value_reference);
                booleans.1.push(i32::from(*v));
            }
            SettingValue::String(v) => {
                strings.0.push(setting.value_reference);
                strings.1.push(v.as_str());
            }
        }
    }
    if !reals.0.is_empty() {
        instance.set_real(&reals.0, &reals.1)?;
    }
    if !integers.0.is_empty() {
        instance.set_integer(&integers.0, &integers.1)?;
    }
    if !booleans.0.is_empty() {
        instance.set_boolean(&booleans.0, &booleans.1)?;
    }
    if !strings.0.is_empty() {
        instance.set_string(&strings.0, &strings.1)?;
    }
    Ok(())
}
