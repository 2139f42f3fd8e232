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
//! [`Metrics::unit`] gives these units (m, deg, N) to the summary's axes and tables.
//!
//! A run whose position error exceeds 100 m (25 spiral radii) is `diverged` there and then (the run
//! stops); non-finite values are caught by the runner itself. The metrics are computed while the run
//! goes ([`campaign::Accumulator`], [`campaign::SegmentedStatistics`]): the definitions of
//! `auv::metrics` on a recording, which the paper's tables use; the test below holds them equal (the
//! maxima bit for bit, the means to a few ulp).

use std::borrow::Borrow;
use std::sync::Arc;

use auv::angles::wrap_to_pi;
use auv::THRUSTERS;
use campaign::metrics::column_indices;
use campaign::{
    Accumulator, Campaign, CampaignError, MetricError, Metrics, SegmentedStatistics, Signals,
};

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

/// How many variables [`observed`] names.
const OBSERVED: usize = 2 * 6 + 2 * THRUSTERS;

/// The observed variables: eta (6), eta_d (6), thrust (8), thruster_cmd (8).
fn observed() -> Vec<String> {
    let mut names = Vec::with_capacity(2 * 6 + 2 * THRUSTERS);
    for family in ["plant.eta", "controller.eta_d"] {
        names.extend((1..=6).map(|i| format!("{family}[{i}]")));
    }
    for family in ["plant.thrust", "controller.thruster_cmd"] {
        names.extend((1..=THRUSTERS).map(|i| format!("{family}[{i}]")));
    }
    names
}

/// One run's AUV metrics, block by block.
struct AuvAccumulator {
    /// Where each of [`observed`]'s variables is in a sample's row, and the row's length.
    at: [usize; OBSERVED],
    in_order: bool,
    width: usize,
    /// The six DOFs' errors and the eight thrusts, over the segments between start, start + 5,
    /// T − 15 and T (the windows are unions of these).
    segments: SegmentedStatistics,
    chattering_from: f64,
    /// The last sample's commands (meaningful once `samples > 0`).
    previous_command: [f64; THRUSTERS],
    samples: usize,
    /// Per thruster, Σ |Δ command| over the steps ending at or after `chattering_from`, and their count.
    chattering: [f64; THRUSTERS],
    chattering_steps: usize,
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

    /// x, y, z errors in m, phi, theta, psi in degrees (converted in [`Accumulator::finish`]); thrusts
    /// in N (`plant.thrust`); the chattering index in N (`controller.thruster_cmd` is in N; the index
    /// is its mean change per step).
    fn unit(&self, name: &str) -> Option<String> {
        if !self.names().iter().any(|n| n == name) {
            return None;
        }
        let unit = if name == "chattering" || name.starts_with("thrust_") {
            "N"
        } else {
            let (_, dof) = name.rsplit_once('_')?;
            match DOFS.iter().position(|d| *d == dof)? {
                0..=2 => "m",
                _ => "deg",
            }
        };
        Some(unit.to_owned())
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

    fn accumulator(
        &self,
        columns: &[String],
        start: f64,
        end: f64,
    ) -> Result<Box<dyn Accumulator>, MetricError> {
        if end - start <= STEADY_WINDOW + CHATTERING_AFTER {
            return Err(MetricError::Failed(format!(
                "the run covers {start}–{end} s; the metrics need more than {} s",
                STEADY_WINDOW + CHATTERING_AFTER
            )));
        }
        let indices = column_indices(columns, &observed())?;
        Ok(Box::new(AuvAccumulator {
            at: std::array::from_fn(|k| indices[k]),
            in_order: indices.iter().enumerate().all(|(k, &c)| k == c),
            width: columns.len(),
            segments: SegmentedStatistics::new(
                vec![start, start + START_TRANSIENT, end - STEADY_WINDOW, end],
                6 + THRUSTERS,
            ),
            chattering_from: start + CHATTERING_AFTER,
            previous_command: [0.0; THRUSTERS],
            samples: 0,
            chattering: [0.0; THRUSTERS],
            chattering_steps: 0,
        }))
    }
}

impl AuvAccumulator {
    /// A block whose row `r` holds the observed variables at `gather(r)` (in [`observed`]'s
    /// order); compiled once for rows in that order (the usual case: the worker records exactly
    /// [`AuvMetrics::record`]) and once for any other order.
    #[inline(always)]
    fn accumulate<'a, Row: Borrow<[f64; OBSERVED]>>(
        &mut self,
        times: &[f64],
        values: &'a [f64],
        gather: impl Fn(&'a [f64]) -> Row,
    ) -> Result<(), MetricError> {
        let rows = || values.chunks_exact(self.width).map(&gather);
        // Divergence first: nothing of a diverging block is accumulated (the run's metrics are void).
        // Squared: no square root per sample.
        for (v, &time) in rows().zip(times) {
            let v = v.borrow();
            let squared = (v[0] - v[6]).powi(2) + (v[1] - v[7]).powi(2) + (v[2] - v[8]).powi(2);
            if squared > DIVERGED_POSITION_ERROR * DIVERGED_POSITION_ERROR {
                return Err(MetricError::Diverged {
                    time: Some(time),
                    message: format!(
                        "position error {:.1} m exceeds {DIVERGED_POSITION_ERROR} m",
                        squared.sqrt()
                    ),
                });
            }
        }
        // Signals 0–5: the pose error (`auv::metrics::pose_error`: the angles wrapped); 6–13: the
        // thrusts.
        let signals = |v: Row| -> [f64; 6 + THRUSTERS] {
            let v = v.borrow();
            std::array::from_fn(|i| match i {
                0..3 => v[i] - v[6 + i],
                3..6 => wrap_to_pi(v[i] - v[6 + i]),
                _ => v[12 + (i - 6)],
            })
        };
        self.segments.rows(times, rows().map(signals));
        // The chattering index's steps: those ending at or after `chattering_from`, the run's first
        // sample ending none.
        let first = times
            .partition_point(|&t| t < self.chattering_from)
            .max(usize::from(self.samples == 0));
        let command = |v: &[f64; OBSERVED]| -> [f64; THRUSTERS] {
            std::array::from_fn(|i| v[12 + THRUSTERS + i])
        };
        let mut before = match first {
            0 => self.previous_command,
            k => command(
                rows()
                    .nth(k - 1)
                    .expect("first ≤ the block's length")
                    .borrow(),
            ),
        };
        let mut sums = self.chattering;
        for v in rows().skip(first) {
            let now = command(v.borrow());
            for i in 0..THRUSTERS {
                sums[i] += (now[i] - before[i]).abs();
            }
            before = now;
        }
        self.chattering = sums;
        // The block's last commands.
        self.previous_command = before;
        self.chattering_steps += times.len().saturating_sub(first);
        self.samples += times.len();
        Ok(())
    }
}

/// A row whose first values are the observed variables in order: the row itself, no copy.
fn in_order(row: &[f64]) -> &[f64; OBSERVED] {
    row[..OBSERVED]
        .try_into()
        .expect("a row holds the observed variables")
}

impl Accumulator for AuvAccumulator {
    fn block(&mut self, times: &[f64], values: &[f64]) -> Result<(), MetricError> {
        if times.is_empty() {
            return Ok(());
        }
        if self.in_order {
            self.accumulate(times, values, in_order)
        } else {
            let at = self.at;
            self.accumulate(times, values, move |r| std::array::from_fn(|j| r[at[j]]))
        }
    }

    fn finish(&mut self) -> Result<Vec<f64>, MetricError> {
        let unfinished = || MetricError::Failed("the run ended before its stop time".to_owned());
        let mut out = Vec::with_capacity(6 * 6 + 2 * THRUSTERS + 1);
        // Breakpoints 0 = start, 1 = start + 5, 2 = T − 15, 3 = T.
        for (from, to) in [(0, 2), (2, 3), (1, 3)] {
            let stats = self.segments.window(from, to).ok_or_else(unfinished)?;
            for statistic in 0..2 {
                for (d, s) in stats[..6].iter().enumerate() {
                    let value = s[statistic];
                    out.push(if d >= 3 { value.to_degrees() } else { value });
                }
            }
        }
        let whole = self.segments.window(0, 3).ok_or_else(unfinished)?;
        let thrust = &whole[6..];
        for statistic in 0..2 {
            out.extend(thrust.iter().map(|s| s[statistic]));
        }
        let total: f64 = self.chattering.iter().sum();
        out.push(total / (self.chattering_steps * THRUSTERS).max(1) as f64);
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv::metrics::{self, Window};
    use cosim::scenario::Scenario;

    /// A 40 s closed-loop run of the paper's ABSTSMC scenario (direct calls): every recorded column.
    fn paper_run(stop_time: f64) -> (Vec<String>, Vec<f64>, Vec<Vec<f64>>) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenarios/paper-abstsmc.toml");
        let mut scenario = Scenario::load(&path).unwrap();
        scenario.file.stop_time = Some(stop_time);
        let mut direct = crate::direct::DirectLoop::from_scenario(&scenario).unwrap();
        let columns = observed();
        let mut time = Vec::new();
        let mut rows = Vec::new();
        direct
            .run(|s| {
                time.push(s.time);
                let mut row = Vec::with_capacity(columns.len());
                row.extend(s.eta.iter());
                row.extend(s.command.eta_d.iter());
                row.extend(s.thrust);
                row.extend(s.command.thruster_cmd);
                rows.push(row);
            })
            .unwrap();
        (columns, time, rows)
    }

    /// The streaming metrics against `auv::metrics` (what the paper's tables use) on the recording of
    /// the same run: the windowed statistics bit for bit, the chattering index (summed in another
    /// order) to 1e-12, and a second, shuffled column order gives the same values.
    #[test]
    fn streaming_metrics_equal_auv_metrics_on_the_recording() {
        let (columns, time, rows) = paper_run(40.0);
        let (start, end) = (time[0], *time.last().unwrap());
        let column = |c: usize| -> Vec<f64> { rows.iter().map(|r| r[c]).collect() };
        // The reference, from the recording.
        let errors: Vec<Vec<f64>> = (0..6)
            .map(|d| metrics::tracking_error(d, &column(d), &column(6 + d)))
            .collect();
        let mut reference = Vec::new();
        for window in [
            Window::new(start, end - 15.0),
            Window::new(end - 15.0, end),
            Window::new(start + 5.0, end),
        ] {
            for statistic in 0..2 {
                for (d, e) in errors.iter().enumerate() {
                    let value = if statistic == 0 {
                        metrics::max_abs(&time, e, window).unwrap()
                    } else {
                        metrics::mean_integral_abs(&time, e, window).unwrap()
                    };
                    reference.push(if d >= 3 { value.to_degrees() } else { value });
                }
            }
        }
        let whole = Window::new(start, end);
        for statistic in 0..2 {
            for i in 0..THRUSTERS {
                let f = column(12 + i);
                reference.push(if statistic == 0 {
                    metrics::max_abs(&time, &f, whole).unwrap()
                } else {
                    metrics::mean_integral_abs(&time, &f, whole).unwrap()
                });
            }
        }
        let from = time.partition_point(|&t| t < start + 10.0);
        let (mut total, mut count) = (0.0, 0usize);
        for i in 0..THRUSTERS {
            let command = column(12 + THRUSTERS + i);
            for k in from.max(1)..command.len() {
                total += (command[k] - command[k - 1]).abs();
                count += 1;
            }
        }
        let chattering = total / count as f64;

        // Fed in blocks of the worker's size and, to cross every breakpoint and block edge
        // differently, of 1, 7 and 333 rows.
        let stream = |columns: &[String], order: &[usize], block: usize| -> Vec<f64> {
            let mut acc = AuvMetrics.accumulator(columns, start, end).unwrap();
            let mut values = Vec::new();
            for (times, rows) in time.chunks(block).zip(rows.chunks(block)) {
                values.clear();
                for r in rows {
                    values.extend(order.iter().map(|&c| r[c]));
                }
                acc.block(times, &values).unwrap();
            }
            acc.finish().unwrap()
        };
        let identity: Vec<usize> = (0..columns.len()).collect();
        let values = stream(&columns, &identity, campaign::BLOCK);
        for block in [1, 7, 333] {
            assert_eq!(
                stream(&columns, &identity, block),
                values,
                "blocks of {block}"
            );
        }
        assert_eq!(values.len(), AuvMetrics.names().len());
        let n = reference.len();
        // MaxAE and max |f| bit for bit; MIAE and mean |f| to rounding (the segments' sums are added
        // at the end; 1e-14 relative is ~50 ulp).
        for (k, (v, r)) in values[..n].iter().zip(&reference).enumerate() {
            let name = &AuvMetrics.names()[k];
            if name.contains("max") {
                assert_eq!(v, r, "{name}");
            } else {
                assert!((v - r).abs() <= 1e-14 * r.abs(), "{name}: {v} vs {r}");
            }
        }
        let relative = (values[n] - chattering).abs() / chattering;
        assert!(
            chattering > 0.0 && relative < 1e-12,
            "{} vs {chattering}",
            values[n]
        );
        // The same run with the columns in reverse order (and an extra column) gives the same values.
        let mut reversed: Vec<usize> = identity.iter().rev().copied().collect();
        reversed.push(0);
        let mut names: Vec<String> = reversed.iter().map(|&c| columns[c].clone()).collect();
        names[columns.len()] = "plant.extra".into();
        assert_eq!(stream(&names, &reversed, campaign::BLOCK), values);
    }

    /// Every metric column has a unit; a few checked by hand against the module documentation (the
    /// angles are converted to degrees, thrust and thruster_cmd are in N); a name that is not a
    /// column has none.
    #[test]
    fn every_auv_metric_has_its_unit() {
        for name in AuvMetrics.names() {
            assert!(AuvMetrics.unit(&name).is_some(), "{name} has no unit");
        }
        for (name, unit) in [
            ("miae_x", "m"),
            ("maxae_z", "m"),
            ("miae_ss_y", "m"),
            ("maxae5_x", "m"),
            ("maxae_psi", "deg"),
            ("miae_phi", "deg"),
            ("miae_ss_theta", "deg"),
            ("maxae5_psi", "deg"),
            ("thrust_max_3", "N"),
            ("thrust_mean_8", "N"),
            ("chattering", "N"),
        ] {
            assert_eq!(AuvMetrics.unit(name).as_deref(), Some(unit), "{name}");
        }
        for name in ["miae_w", "thrust_max_9", "x", "signals"] {
            assert_eq!(AuvMetrics.unit(name), None, "{name}");
        }
    }

    #[test]
    fn a_run_too_short_or_missing_a_column_is_an_error() {
        let columns = observed();
        let short = AuvMetrics.accumulator(&columns, 0.0, 20.0).err().unwrap();
        assert!(
            matches!(&short, MetricError::Failed(m) if m.contains("more than 25 s")),
            "{short:?}"
        );
        let missing = AuvMetrics
            .accumulator(&columns[1..], 0.0, 180.0)
            .err()
            .unwrap();
        assert!(
            matches!(&missing, MetricError::Failed(m) if m.contains("`plant.eta[1]` is not recorded")),
            "{missing:?}"
        );
    }

    /// A position error beyond 100 m stops the run at that sample, with its time, wherever it lies
    /// in a block.
    #[test]
    fn a_diverging_run_is_stopped_where_it_diverges() {
        let columns = observed();
        let width = columns.len();
        let mut acc = AuvMetrics.accumulator(&columns, 0.0, 180.0).unwrap();
        let mut values = vec![0.0; 3 * width];
        values[width] = 60.0;
        values[width + 1] = 80.0; // |e| = 100 m: not beyond
        values[2 * width] = 60.0;
        values[2 * width + 1] = 80.1; // |e| = 100.06 m
        match acc.block(&[0.0, 0.01, 0.02], &values) {
            Err(MetricError::Diverged { time, message }) => {
                assert_eq!(time, Some(0.02));
                assert!(message.contains("100.1 m exceeds 100 m"), "{message}");
            }
            other => panic!("{other:?}"),
        }
    }
}
