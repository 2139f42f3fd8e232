//! What is measured on each run: a [`Metrics`] provider turns one run's recording into one number per
//! metric column of `runs.csv`. The campaign file names the provider (`metrics = "…"`); the program that
//! runs the campaign maps names to providers (the `fmu-master` CLI knows `signals`, below, and the AUV
//! study's `auv`).

use cosim::recorder::MemoryRecorder;

/// Why a run's metrics could not be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum MetricError {
    /// The run finished but its signals left any sensible range (non-finite values, a tracking error
    /// beyond the provider's bound): the row's status is `diverged`.
    Diverged { time: Option<f64>, message: String },
    /// The recording lacks what the provider needs: the row's status is `error`.
    Failed(String),
}

/// A metric provider. Lower is better for every metric (the summary's win shares and the sign of the
/// paired differences assume it).
pub trait Metrics: Send + Sync {
    /// The metric column names, in row order.
    fn names(&self) -> Vec<String>;
    /// The variables each run must record (`unit.variable`, families allowed), replacing the base
    /// scenario's `record` list (so a run records only what its metrics read).
    fn record(&self) -> Vec<String>;
    /// One value per name, from a finished run.
    fn compute(&self, recording: &MemoryRecorder) -> Result<Vec<f64>, MetricError>;
    /// The few metrics the summary's figures show (all metrics are in its tables).
    fn headline(&self) -> Vec<String> {
        self.names().into_iter().take(4).collect()
    }
}

/// A generic provider: for each listed scalar variable, its final value, max |x| and time-mean |x|
/// (trapezoidal). Any run that records a non-finite value is `diverged`.
#[derive(Debug, Clone)]
pub struct Signals {
    variables: Vec<String>,
}

impl Signals {
    pub fn new(variables: Vec<String>) -> Self {
        Signals { variables }
    }
}

/// The first non-finite sample of any column: its time and column.
pub fn first_non_finite(recording: &MemoryRecorder) -> Option<(f64, &str)> {
    let mut first: Option<(usize, &str)> = None;
    for (name, column) in recording.columns.iter().zip(&recording.values) {
        // Non-finite = all exponent bits set: a branch-free integer OR the compiler vectorises, so
        // the common (all finite) case costs one quick pass; the position is searched only when needed.
        const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
        let any = column.iter().fold(0u64, |acc, v| {
            acc | u64::from(v.to_bits() & EXPONENT == EXPONENT)
        });
        if any == 0 {
            continue;
        }
        if let Some(k) = column.iter().position(|v| !v.is_finite()) {
            if first.is_none_or(|(f, _)| k < f) {
                first = Some((k, name));
            }
        }
    }
    first.map(|(k, name)| (recording.time[k], name))
}

impl Metrics for Signals {
    fn names(&self) -> Vec<String> {
        self.variables
            .iter()
            .flat_map(|v| {
                ["final", "max_abs", "mean_abs"]
                    .into_iter()
                    .map(move |s| format!("{v}:{s}"))
            })
            .collect()
    }

    fn record(&self) -> Vec<String> {
        self.variables.clone()
    }

    fn compute(&self, recording: &MemoryRecorder) -> Result<Vec<f64>, MetricError> {
        if let Some((time, name)) = first_non_finite(recording) {
            return Err(MetricError::Diverged {
                time: Some(time),
                message: format!("{name} is not finite"),
            });
        }
        let t = &recording.time;
        let mut out = Vec::with_capacity(self.variables.len() * 3);
        for variable in &self.variables {
            let x = recording.column(variable).ok_or_else(|| {
                MetricError::Failed(format!(
                    "`{variable}` is not recorded (the signals provider needs scalar variables)"
                ))
            })?;
            let (Some(&last), true) = (x.last(), t.len() >= 2) else {
                return Err(MetricError::Failed(format!(
                    "`{variable}`: fewer than two samples"
                )));
            };
            let max_abs = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let integral: f64 = (1..t.len())
                .map(|k| 0.5 * (x[k].abs() + x[k - 1].abs()) * (t[k] - t[k - 1]))
                .sum();
            out.extend([last, max_abs, integral / (t[t.len() - 1] - t[0])]);
        }
        Ok(out)
    }
}
