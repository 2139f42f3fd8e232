//! The AUV study's metric provider for campaigns (`metrics = "auv"` in a campaign file), plugged into
//! the generic runner of the `campaign` crate.
//!
//! Per run, from `plant.eta`, `controller.eta_d`, `plant.thrust` and `controller.thruster_cmd`, with T
//! the stop time (the paper's windows for T = 180 s):
//! - `maxae_D`, `miae_D`: MaxAE and MIAE (eqs. 29, 30) of the tracking error of DOF D (x, y, z in m;
//!   phi, theta, psi in degrees) over [0, T − 15] (Tables I, II);
//! - `maxae_ss_D`, `miae_ss_D`: the same over [T − 15, T] (Tables III, IV);
//! - `maxae5_D`, `miae5_D`: over [5, T], the start transient (the vehicle starts off the spiral)
//!   excluded, so that it does not dominate;
//! - `thrust_max_i`, `thrust_mean_i`: max |f_i| and mean integral |f_i| over [0, T] (Tables V, VI);
//! - `chattering`: mean |Δ thruster_cmd| per communication step after 10 s, averaged over the 8
//!   thrusters (N per step): how much the commands switch once the transient is over.
//!
//! A run whose position error exceeds 100 m (25 spiral radii) is `diverged`; non-finite values are
//! caught by the runner itself.

use std::sync::Arc;

use auv::metrics::{self, MetricsError, Window};
use auv::THRUSTERS;
use campaign::{Campaign, CampaignError, MetricError, Metrics, Signals};
use cosim::recorder::MemoryRecorder;

const DOFS: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];

/// Beyond this position error (m) a run is called diverged.
pub const DIVERGED_POSITION_ERROR: f64 = 100.0;

/// The settling window excluded from `*_5` metrics and from the chattering index (s).
const START_TRANSIENT: f64 = 5.0;
const CHATTERING_AFTER: f64 = 10.0;
/// The paper's steady-state window is the last 15 s (165–180 s).
const STEADY_WINDOW: f64 = 15.0;

/// The metric provider a campaign names (`auv`, or the generic `signals`).
pub fn metrics_for(campaign: &Campaign) -> Result<Arc<dyn Metrics>, CampaignError> {
    match campaign.metrics.as_str() {
        "auv" => Ok(Arc::new(AuvMetrics)),
        "signals" => {
            if campaign.signals.is_empty() {
                return Err(campaign.error(
                    "signals",
                    "the signals provider needs the variables to measure (signals = [\"unit.y\"])",
                ));
            }
            Ok(Arc::new(Signals::new(campaign.signals.clone())))
        }
        other => Err(campaign.error(
            "metrics",
            format!("`{other}` is not a metric provider (auv, signals)"),
        )),
    }
}

/// See the module documentation.
#[derive(Debug, Clone, Copy, Default)]
pub struct AuvMetrics;

fn failed(e: MetricsError) -> MetricError {
    MetricError::Failed(e.to_string())
}

/// The sample index at `t` when a sample lies within 1e-9 of the signal's duration of it.
fn sample_at(time: &[f64], t: f64) -> Option<usize> {
    let slack = 1e-9 * (time[time.len() - 1] - time[0]);
    let k = time.partition_point(|&s| s < t - slack);
    (k < time.len() && (time[k] - t).abs() <= slack).then_some(k)
}

/// [`metrics::max_abs`] and [`metrics::mean_integral_abs`] of one signal over one window, in one pass
/// when both window ends fall on samples (the campaign's hot path: two passes per statistic cost
/// more than the 5 % of a run's stepping time a campaign may spend outside stepping); otherwise
/// `auv::metrics` itself. The two agree to rounding (tested).
fn max_and_mean(time: &[f64], signal: &[f64], window: Window) -> Result<[f64; 2], MetricError> {
    match (sample_at(time, window.start), sample_at(time, window.end)) {
        (Some(i), Some(j)) if j > i && signal.len() == time.len() => {
            let mut max = signal[i].abs();
            let mut integral = 0.0;
            let mut previous = max;
            for k in i + 1..=j {
                let here = signal[k].abs();
                max = max.max(here);
                integral += 0.5 * (here + previous) * (time[k] - time[k - 1]);
                previous = here;
            }
            Ok([max, integral / (time[j] - time[i])])
        }
        _ => Ok([
            metrics::max_abs(time, signal, window).map_err(failed)?,
            metrics::mean_integral_abs(time, signal, window).map_err(failed)?,
        ]),
    }
}

impl Metrics for AuvMetrics {
    fn names(&self) -> Vec<String> {
        let mut names = Vec::new();
        for prefix in ["maxae", "miae", "maxae_ss", "miae_ss", "maxae5", "miae5"] {
            names.extend(DOFS.iter().map(|d| format!("{prefix}_{d}")));
        }
        for prefix in ["thrust_max", "thrust_mean"] {
            names.extend((1..=THRUSTERS).map(|i| format!("{prefix}_{i}")));
        }
        names.push("chattering".into());
        names
    }

    fn record(&self) -> Vec<String> {
        [
            "plant.eta",
            "controller.eta_d",
            "plant.thrust",
            "controller.thruster_cmd",
        ]
        .map(String::from)
        .to_vec()
    }

    fn headline(&self) -> Vec<String> {
        [
            "miae_x",
            "miae_y",
            "miae_z",
            "miae5_x",
            "miae_psi",
            "chattering",
        ]
        .map(String::from)
        .to_vec()
    }

    fn compute(&self, recording: &MemoryRecorder) -> Result<Vec<f64>, MetricError> {
        let column = |name: String| {
            recording
                .column(&name)
                .ok_or_else(|| MetricError::Failed(format!("`{name}` is not recorded")))
        };
        let time = &recording.time;
        let (Some(&start), Some(&end)) = (time.first(), time.last()) else {
            return Err(MetricError::Failed("no samples".into()));
        };
        if end - start <= STEADY_WINDOW + CHATTERING_AFTER {
            return Err(MetricError::Failed(format!(
                "the run covers {start}–{end} s; the metrics need more than {} s",
                STEADY_WINDOW + CHATTERING_AFTER
            )));
        }
        let errors: Vec<Vec<f64>> = (0..6)
            .map(|d| {
                let eta = column(format!("plant.eta[{}]", d + 1))?;
                let eta_d = column(format!("controller.eta_d[{}]", d + 1))?;
                Ok(metrics::tracking_error(d, eta, eta_d))
            })
            .collect::<Result<_, MetricError>>()?;
        for k in 0..time.len() {
            let distance = (0..3).map(|d| errors[d][k].powi(2)).sum::<f64>().sqrt();
            if distance > DIVERGED_POSITION_ERROR {
                return Err(MetricError::Diverged {
                    time: Some(time[k]),
                    message: format!(
                        "position error {distance:.1} m exceeds {DIVERGED_POSITION_ERROR} m"
                    ),
                });
            }
        }
        let windows = [
            Window::new(start, end - STEADY_WINDOW),
            Window::new(end - STEADY_WINDOW, end),
            Window::new(start + START_TRANSIENT, end),
        ];
        let mut out = Vec::with_capacity(6 * 6 + 2 * THRUSTERS + 1);
        for window in windows {
            let stats: Vec<[f64; 2]> = errors
                .iter()
                .map(|e| max_and_mean(time, e, window))
                .collect::<Result<_, _>>()?;
            for statistic in 0..2 {
                for (d, s) in stats.iter().enumerate() {
                    let value = s[statistic];
                    out.push(if d >= 3 { value.to_degrees() } else { value });
                }
            }
        }
        let whole = Window::new(start, end);
        let thrust: Vec<[f64; 2]> = (1..=THRUSTERS)
            .map(|i| max_and_mean(time, column(format!("plant.thrust[{i}]"))?, whole))
            .collect::<Result<_, _>>()?;
        for statistic in 0..2 {
            out.extend(thrust.iter().map(|s| s[statistic]));
        }
        let from = time.partition_point(|&t| t < start + CHATTERING_AFTER);
        let mut total = 0.0;
        let mut count = 0usize;
        for i in 1..=THRUSTERS {
            let command = column(format!("controller.thruster_cmd[{i}]"))?;
            for k in from.max(1)..command.len() {
                total += (command[k] - command[k - 1]).abs();
                count += 1;
            }
        }
        out.push(total / count.max(1) as f64);
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The one-pass statistics against `auv::metrics` on a sampled signal, windows on samples and
    /// between them.
    #[test]
    fn one_pass_statistics_agree_with_auv_metrics() {
        let time: Vec<f64> = (0..=18000).map(|k| k as f64 * 0.01).collect();
        let signal: Vec<f64> = time
            .iter()
            .map(|t| (0.7 * t).sin() * (-0.01 * t).exp() + 0.05 * (13.0 * t).cos())
            .collect();
        for window in [
            Window::new(0.0, 165.0),
            Window::new(165.0, 180.0),
            Window::new(5.0, 180.0),
            Window::new(3.333, 100.005),
        ] {
            let [max, mean] = max_and_mean(&time, &signal, window).unwrap();
            let reference = (
                metrics::max_abs(&time, &signal, window).unwrap(),
                metrics::mean_integral_abs(&time, &signal, window).unwrap(),
            );
            assert_eq!(max, reference.0, "{window:?}");
            assert!(
                (mean - reference.1).abs() <= 1e-12 * reference.1,
                "{window:?}: {mean} vs {}",
                reference.1
            );
        }
    }
}
