//! `simulate(scenario, overrides=None, stop_time=None, step=None) -> dict[str, numpy.ndarray]`: one run
//! of a scenario through the `cosim` master, recorded in memory. The arrays hold exactly the values
//! `fmu-master run` writes to results.csv (that CSV round-trips f64 bit for bit).

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use cosim::recorder::MemoryRecorder;
use cosim::scenario::{Overrides, Scenario};
use cosim::simulation::{self, Simulation, SimulationError};

use crate::overrides::{self, Override};

/// Runs `scenario` (a scenario TOML file) from its start to its stop time and returns the recorded
/// columns: `"time"`, then one float64 array per recorded `unit.variable` (families expanded, the
/// same names and order as results.csv).
///
/// `overrides` sets parameters over the scenario's own: `{"unit.variable": value}`, a family
/// (`"controller.omega1": [...]`, one value per element) or one element (`"controller.omega1[2]"`).
/// `stop_time` and `step` (s) override the scenario's.
///
/// Raises `ScenarioError` (a ValueError) for an invalid scenario or override, `SimulationError` (a
/// RuntimeError) when an FMU fails to load or the run stops on an FMU error — its `results` attribute
/// then holds the rows recorded up to the failure — and TypeError for override values that are not
/// numbers, booleans, strings or sequences of them. The GIL is released while the run steps.
#[pyfunction]
#[pyo3(signature = (scenario, overrides = None, *, stop_time = None, step = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: PathBuf,
    overrides: Option<&Bound<'py, PyDict>>,
    stop_time: Option<f64>,
    step: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let overrides = overrides::from_dict(overrides)?;
    let outcome = py.detach(move || {
        run(
            scenario,
            overrides,
            Overrides {
                stop_time,
                step,
                ..Default::default()
            },
        )
    });
    for warning in &outcome.warnings {
        warn(py, warning)?;
    }
    match outcome.result {
        Ok(()) => columns(py, outcome.recorded),
        Err(error) => Err(to_python(py, error, outcome.recorded)),
    }
}

/// What a run left: its rows (also those before a failure), the scenario's warnings, how it ended.
struct Outcome {
    recorded: Option<MemoryRecorder>,
    warnings: Vec<String>,
    result: Result<(), SimulationError>,
}

fn run(path: PathBuf, overrides: Vec<Override>, settings: Overrides) -> Outcome {
    let mut outcome = Outcome {
        recorded: None,
        warnings: Vec::new(),
        result: Ok(()),
    };
    let keys: Vec<String> = overrides.iter().map(|o| o.key.clone()).collect();
    let prepared = (|| {
        let mut scenario = Scenario::load(&path)?;
        overrides::apply(&mut scenario, overrides)?;
        // The unit kinds of `fmu-master run`: a scenario with HILP or DCP units runs here too.
        let kinds = cosim::kind::UnitKinds::new()
            .with(hilp::Hilp)
            .with(dcp_fmi::Dcp);
        let loaded = simulation::load_scenario_with(scenario, settings, &kinds)
            .map_err(|error| overrides::name_override(error, &keys))?;
        outcome.warnings = loaded.resolved.warnings.clone();
        Simulation::new(loaded)
    })();
    let mut simulation = match prepared {
        Ok(simulation) => simulation,
        Err(error) => {
            outcome.result = Err(error);
            return outcome;
        }
    };
    let (steps, _, _) = simulation.step_plan();
    let mut recorder = MemoryRecorder::with_capacity(steps + 1);
    outcome.result = simulation.run(&mut recorder, None).map(|_| ());
    outcome.recorded = Some(recorder);
    outcome
}

/// `{"time": array, "unit.variable": array, ...}` in results.csv's column order.
fn columns(py: Python<'_>, recorded: Option<MemoryRecorder>) -> PyResult<Bound<'_, PyDict>> {
    use numpy::IntoPyArray;
    let dict = PyDict::new(py);
    let Some(recorded) = recorded else {
        return Ok(dict);
    };
    dict.set_item("time", recorded.time.into_pyarray(py))?;
    for (name, values) in recorded.columns.into_iter().zip(recorded.values) {
        dict.set_item(name, values.into_pyarray(py))?;
    }
    Ok(dict)
}

/// The Python exception for a failed run: ScenarioError for the scenario's (and overrides') errors,
/// SimulationError otherwise, with the rows recorded so far as `results`.
fn to_python(py: Python<'_>, error: SimulationError, recorded: Option<MemoryRecorder>) -> PyErr {
    if let SimulationError::Scenario(error) = &error {
        return crate::ScenarioError::new_err(error.to_string());
    }
    let exception = crate::SimulationError::new_err(error.to_string());
    let results = match recorded {
        Some(recorded) if !recorded.time.is_empty() => match columns(py, Some(recorded)) {
            Ok(dict) => dict.into_any(),
            Err(e) => return e,
        },
        _ => py.None().into_bound(py),
    };
    if let Err(e) = exception.value(py).setattr("results", results) {
        return e;
    }
    exception
}

/// A Python UserWarning (a scenario warning, e.g. an unconnected input keeping its start value).
fn warn(py: Python<'_>, message: &str) -> PyResult<()> {
    py.import("warnings")?.call_method1(
        "warn",
        (message, py.get_type::<pyo3::exceptions::PyUserWarning>()),
    )?;
    Ok(())
}
