//! What is measured on each run: a [`Metrics`] provider names the metric columns of `runs.csv` and,
//! per run, gives an [`Accumulator`] that sees the communication points as the master records them
//! (in blocks of up to [`BLOCK`] rows) and yields one number per column at the end. Nothing is
//! recorded in between: a 180 s run at 0.01 s would otherwise write and re-read 18,001 rows of every
//! observed column, which cost more than the 5 % of a run's stepping time a campaign may spend
//! outside stepping (issue 12). The campaign file names the provider (`metrics = "…"`); the program
//! that runs the campaign maps names to providers (the `fmu-master` CLI knows `signals`, below, and
//! the AUV study's `auv`).
//!
//! [`SegmentedStatistics`] is the streaming form of the usual windowed max |x| and mean ∫|x| dt that
//! providers build on.

// 3 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

/// Why a run's metrics could not be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum MetricError {
    /// The run's signals left any sensible range (non-finite values, a tracking error beyond the
    /// provider's bound): the row's status is `diverged`. Returned from [`Accumulator::block`], it
    /// stops the run there.
    Diverged { time: Option<f64>, message: String },
    /// The run lacks what the provider needs: the row's status is `error`.
    Failed(String),
}

/// A metric provider. Lower is better for every metric (the summary's win shares and the sign of the
/// paired differences assume it).
pub trait Metrics: Send + Sync {
    /// The metric column names, in row order.
    fn names(&self) -> Vec<String>;
    /// The variables each run must observe (`unit.variable`, families allowed), replacing the base
    /// scenario's `record` list (so a run reads only what its metrics need).
    fn record(&self) -> Vec<String>;
    /// The accumulator of one run whose observed columns are `columns` (labels `unit.variable[i]`, in
    /// the order of [`Accumulator::block`]'s values) and whose communication points run from `start`
    /// to `end` (the time of the last sample). `Failed` when a column it needs is missing or the run
    /// is too short.
    fn accumulator(
        &self,
        columns: &[String],
        start: f64,
        end: f64,
    ) -> Result<Box<dyn Accumulator>, MetricError>;
    /// The few metrics the summary's figures show (all metrics are in its tables).
    fn headline(&self) -> Vec<String> {
        self.names().into_iter().take(4).collect()
    }
    /// The unit of metric column `name` (`"m"`, `"deg"`), for the summary's axes and tables; `None`
    /// (the default) when the provider does not know it.
    fn unit(&self, name: &str) -> Option<String> {
        let _ = name;
        None
    }
}

/// One run's metrics, built up block by block.
pub trait Accumulator {
    /// Consecutive communication points, in time order: the sample at `times[k]` is the row
    /// `values[k * width..(k + 1) * width]`, `width` being the number of observed columns the
    /// accumulator was made for; every value is finite (the worker stops a run at the first
    /// non-finite value itself). The worker hands the samples over in blocks (of up to
    /// [`BLOCK`] rows) so that a provider can work signal by signal over many samples, its state in
    /// registers, instead of paying its bookkeeping once per sample. `Err(Diverged)` at the first
    /// sample that diverges stops the run there (the samples after it are not looked at).
    fn block(&mut self, times: &[f64], values: &[f64]) -> Result<(), MetricError>;
    /// One value per metric name, after the last sample.
    fn finish(&mut self) -> Result<Vec<f64>, MetricError>;
}

/// The most rows the worker hands to [`Accumulator::block`] at once: 64 rows of the AUV's 28
/// observed columns are 14 KiB, which stay in a core's L1 cache while a provider goes over them
/// signal by signal; a run stops at most this many communication points after a divergence a
/// provider detects (the row still says where it diverged).
pub const BLOCK: usize = 64;

/// The index of each of `wanted` in `columns`, or `Failed` naming the first one missing.
pub fn column_indices(columns: &[String], wanted: &[String]) -> Result<Vec<usize>, MetricError> {
    wanted
        .iter()
        .map(|name| {
            columns
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| MetricError::Failed(format!("`{name}` is not recorded")))
        })
        .collect()
}

/// max |x| and ∫|x| dt of sampled signals x (several at once, sharing the sample times) over the
/// segments between consecutive breakpoints `p0 < p1 < … < pm`, one sample at a time; a window
/// `[pi, pj]` is then the union of its segments ([`SegmentedStatistics::window`]).
///
/// This is the paper's MaxAE and MIAE (eqs. 29, 30) as `auv::metrics::{max_abs, mean_integral_abs}`
/// define them on a whole recording: x at a breakpoint linearly interpolated between the neighbouring
/// samples, the samples strictly inside taken as they are, the integral of |x| by trapezoids through
/// the interpolated ends, the mean divided by the window's length. Where every breakpoint inside a
/// window lies on a sample (the AUV windows at 5 s and T − 15 s on any grid that divides 5 s), the
/// maxima are the same bits and the integrals differ only by the order of the additions (a window's
/// integral is its segments' sums added at the end, each a sum of positive terms: no cancellation), a
/// few ulp (tested in the AUV study). A breakpoint between two samples is a node of the
/// piecewise-linear signal, which changes a window that spans it only where x changes sign between
/// those two samples (by at most the step times max |x| there). Each sample costs one pass over the signals, whatever the number of windows: a campaign
/// feeds it 18,001 samples a run, and per-window passes cost more than the 5 % of a run's stepping
/// time a campaign may spend outside stepping (issue 12).
#[derive(Debug, Clone)]
pub struct SegmentedStatistics {
    breakpoints: Vec<f64>,
    signals: usize,
    phase: Phase,
    /// The previous sample's time and values.
    previous_time: f64,
    previous: Vec<f64>,
    /// The time the current segment's integral reached, and |x| there.
    last_time: f64,
    last: Vec<f64>,
    /// Per segment (row-major, `signals` each): max |x| and ∫|x| dt.
    max: Vec<f64>,
    integral: Vec<f64>,
    /// Scratch: a [`Pass`]'s half time steps; one row of values for [`SegmentedStatistics::block`].
    steps: Vec<f64>,
    row: Vec<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// No sample yet.
    Empty,
    /// Samples at or before the first breakpoint only.
    Before,
    /// Inside segment `k` (between breakpoints k and k + 1).
    Inside(usize),
    /// A sample at or after the last breakpoint closed the last segment.
    Done,
}

impl SegmentedStatistics {
    /// Segments between `breakpoints` (strictly increasing, at least two), over `signals` signals.
    pub fn new(breakpoints: Vec<f64>, signals: usize) -> Self {
        assert!(
            breakpoints.len() >= 2 && breakpoints.windows(2).all(|w| w[0] < w[1]),
            "breakpoints must increase strictly: {breakpoints:?}"
        );
        let segments = breakpoints.len() - 1;
        SegmentedStatistics {
            breakpoints,
            signals,
            phase: Phase::Empty,
            previous_time: f64::NAN,
            previous: vec![0.0; signals],
            last_time: f64::NAN,
            last: vec![0.0; signals],
            max: vec![0.0; segments * signals],
            integral: vec![0.0; segments * signals],
            steps: Vec::with_capacity(BLOCK),
            row: vec![0.0; signals],
        }
    }

    /// Consecutive samples at `times` (strictly increasing, after every earlier sample), signal `i`
    /// at `times[k]` being `value(i, k)`: the same, to the bit, as [`SegmentedStatistics::sample`]
    /// on each row in turn (the same operations on each signal in the same order; tested). A block
    /// wholly inside one segment, as all but the few around a run's breakpoints are, goes signal by
    /// signal, that signal's max, integral and last |x| in registers.
    pub fn block(&mut self, times: &[f64], value: impl Fn(usize, usize) -> f64) {
        match self.pass(times) {
            Some(mut pass) => {
                for i in 0..pass.stats.signals {
                    pass.signal(i, (0..times.len()).map(|k| value(i, k)));
                }
            }
            None => {
                let mut row = std::mem::take(&mut self.row);
                for (k, &t) in times.iter().enumerate() {
                    for (i, x) in row.iter_mut().enumerate() {
                        *x = value(i, k);
                    }
                    self.sample(t, &row);
                }
                self.row = row;
            }
        }
    }

    /// [`SegmentedStatistics::block`] for a signal count known when it is compiled: one row
    /// `[x_0, …, x_{N−1}]` for each of `times`. Inside a segment the update of all signals at one
    /// time is one straight-line sequence in vector registers (two signals an instruction), which
    /// is cheaper than a loop per signal where there are a dozen signals. The same bits again.
    #[inline]
    pub fn rows<const N: usize>(
        &mut self,
        times: &[f64],
        rows: impl IntoIterator<Item = [f64; N]>,
    ) {
        match self.pass(times) {
            Some(mut pass) => pass.rows(rows),
            None => {
                let mut count = 0;
                for (&t, x) in times.iter().zip(rows) {
                    self.sample(t, &x);
                    count += 1;
                }
                assert_eq!(count, times.len(), "one row per time");
            }
        }
    }

    /// A pass over consecutive samples at `times` that lie wholly inside one segment; `None` for
    /// any other block (the first, one that reaches a breakpoint), which goes sample by sample.
    #[inline]
    fn pass(&mut self, times: &[f64]) -> Option<Pass<'_>> {
        let (&first, &end) = (times.first()?, times.last()?);
        let Phase::Inside(segment) = self.phase else {
            return None;
        };
        if end >= self.breakpoints[segment + 1] || first <= self.last_time {
            return None;
        }
        // Half the time steps: the trapezoids' (|x|ₖ₋₁ + |x|ₖ)·Δt/2, as in `sample`.
        self.steps.clear();
        let mut before = self.last_time;
        self.steps.extend(times.iter().map(|&t| {
            let dt = t - before;
            before = t;
            0.5 * dt
        }));
        self.last_time = end;
        self.previous_time = end;
        Some(Pass {
            offset: segment * self.signals,
            stats: self,
        })
    }

    /// The next sample (times strictly increasing; one finite value per signal).
    #[inline]
    pub fn sample(&mut self, t: f64, x: &[f64]) {
        debug_assert_eq!(x.len(), self.signals);
        let mut segment = match self.phase {
            Phase::Done => return,
            _ if t <= self.breakpoints[0] => {
                self.phase = Phase::Before;
                self.remember(t, x);
                return;
            }
            Phase::Empty => {
                // The first sample already lies past the first breakpoint: the segment starts at
                // this sample (the caller puts breakpoints within the run).
                self.open(0, t, x.iter().copied());
                self.phase = Phase::Inside(0);
                self.remember(t, x);
                return;
            }
            Phase::Before => {
                let p = self.breakpoints[0];
                let (tp, previous) = (self.previous_time, std::mem::take(&mut self.previous));
                self.open(
                    0,
                    p,
                    previous
                        .iter()
                        .zip(x)
                        .map(|(&a, &b)| interpolate(tp, a, t, b, p)),
                );
                self.previous = previous;
                0
            }
            Phase::Inside(k) => k,
        };
        // Close every segment whose end this sample reaches, opening the next at the breakpoint.
        while t >= self.breakpoints[segment + 1] {
            let p = self.breakpoints[segment + 1];
            let tp = self.previous_time;
            let dt = p - self.last_time;
            let row = segment * self.signals..(segment + 1) * self.signals;
            for ((((last, max), integral), &a), &b) in self
                .last
                .iter_mut()
                .zip(&mut self.max[row.clone()])
                .zip(&mut self.integral[row])
                .zip(&self.previous)
                .zip(x)
            {
                let end = interpolate(tp, a, t, b, p).abs();
                *max = if end > *max { end } else { *max };
                *integral += (end + *last) * (0.5 * dt);
                *last = end;
            }
            segment += 1;
            if segment + 1 == self.breakpoints.len() {
                self.phase = Phase::Done;
                return;
            }
            let next = segment * self.signals..(segment + 1) * self.signals;
            self.max[next].copy_from_slice(&self.last);
            self.last_time = p;
        }
        self.phase = Phase::Inside(segment);
        if t > self.last_time {
            let dt = t - self.last_time;
            let row = segment * self.signals..(segment + 1) * self.signals;
            for (((last, max), integral), &v) in self
                .last
                .iter_mut()
                .zip(&mut self.max[row.clone()])
                .zip(&mut self.integral[row])
                .zip(x)
            {
                let here = v.abs();
                *max = if here > *max { here } else { *max };
                *integral += (here + *last) * (0.5 * dt);
                *last = here;
            }
            self.last_time = t;
        }
        self.remember(t, x);
    }

    #[inline]
    fn remember(&mut self, t: f64, x: &[f64]) {
        self.previous_time = t;
        self.previous.copy_from_slice(x);
    }

    /// Starts segment `k` at time `t` with values `x`.
    fn open(&mut self, k: usize, t: f64, x: impl Iterator<Item = f64>) {
        let row = k * self.signals..(k + 1) * self.signals;
        for ((last, max), v) in self.last.iter_mut().zip(&mut self.max[row]).zip(x) {
            *last = v.abs();
            *max = v.abs();
        }
        self.last_time = t;
    }

    /// Per signal `[max |x|, mean |x|]` over the window from breakpoint `from` to breakpoint `to`
    /// (indices, `from < to`); `None` until a sample at or after the last breakpoint closed the last
    /// segment.
    pub fn window(&self, from: usize, to: usize) -> Option<Vec<[f64; 2]>> {
        assert!(
            from < to && to < self.breakpoints.len(),
            "window {from}..{to}"
        );
        if self.phase != Phase::Done {
            return None;
        }
        let span = self.breakpoints[to] - self.breakpoints[from];
        Some(
            (0..self.signals)
                .map(|i| {
                    let (mut max, mut integral) = (0.0f64, 0.0);
                    for k in from..to {
                        max = max.max(self.max[k * self.signals + i]);
                        integral += self.integral[k * self.signals + i];
                    }
                    [max, integral / span]
                })
                .collect(),
        )
    }
}

/// A block of samples inside one segment ([`SegmentedStatistics::pass`]).
struct Pass<'a> {
    stats: &'a mut SegmentedStatistics,
    offset: usize,
}

impl Pass<'_> {
    /// Every signal at once, row by row (see [`SegmentedStatistics::rows`]).
    #[inline]
    fn rows<const N: usize>(&mut self, rows: impl IntoIterator<Item = [f64; N]>) {
        let stats = &mut *self.stats;
        assert_eq!(N, stats.signals, "one value per signal");
        let at = self.offset;
        let mut last: [f64; N] = std::array::from_fn(|i| stats.last[i]);
        let mut max: [f64; N] = std::array::from_fn(|i| stats.max[at + i]);
        let mut integral: [f64; N] = std::array::from_fn(|i| stats.integral[at + i]);
        let mut latest: [f64; N] = std::array::from_fn(|i| stats.previous[i]);
        let mut count = 0;
        for (x, &half_step) in rows.into_iter().zip(&stats.steps) {
            for i in 0..N {
                let here = x[i].abs();
                max[i] = if here > max[i] { here } else { max[i] };
                integral[i] += (here + last[i]) * half_step;
                last[i] = here;
            }
            latest = x;
            count += 1;
        }
        assert_eq!(count, stats.steps.len(), "one row per time");
        stats.last.copy_from_slice(&last);
        stats.max[at..at + N].copy_from_slice(&max);
        stats.integral[at..at + N].copy_from_slice(&integral);
        stats.previous.copy_from_slice(&latest);
    }

    /// Signal `i`'s values in the block, one for each of its times, in order. Every signal once.
    #[inline]
    fn signal(&mut self, i: usize, values: impl IntoIterator<Item = f64>) {
        let stats = &mut *self.stats;
        let at = self.offset + i;
        let (mut last, mut max, mut integral) = (stats.last[i], stats.max[at], stats.integral[at]);
        let mut latest = stats.previous[i];
        let mut count = 0;
        for (x, &half_step) in values.into_iter().zip(&stats.steps) {
            let here = x.abs();
            max = if here > max { here } else { max };
            integral += (here + last) * half_step;
            last = here;
            latest = x;
            count += 1;
        }
        assert_eq!(count, stats.steps.len(), "signal {i}: one value per time");
        stats.last[i] = last;
        stats.max[at] = max;
        stats.integral[at] = integral;
        stats.previous[i] = latest;
    }
}

/// x at `t` on the line through (ta, xa) and (tb, xb); exactly xb at t = tb.
#[inline]
fn interpolate(ta: f64, xa: f64, tb: f64, xb: f64, t: f64) -> f64 {
    if t == tb {
        xb
    } else {
        xa + (xb - xa) * (t - ta) / (tb - ta)
    }
}

/// A generic provider: for each listed scalar variable, its final value, max |x| and time-mean |x|
/// (trapezoidal) over the whole run. A run that observes a non-finite value is `diverged` (the
/// worker's own check).
#[derive(Debug, Clone)]
pub struct Signals {
    variables: Vec<String>,
}

impl Signals {
    pub fn new(variables: Vec<String>) -> Self {
        Signals { variables }
    }
}

struct SignalsAccumulator {
    columns: Vec<usize>,
    /// Values in a sample's row.
    width: usize,
    window: SegmentedStatistics,
    /// The last sample's values of the signals.
    row: Vec<f64>,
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

    fn accumulator(
        &self,
        columns: &[String],
        start: f64,
        end: f64,
    ) -> Result<Box<dyn Accumulator>, MetricError> {
        let indices = column_indices(columns, &self.variables).map_err(|e| match e {
            MetricError::Failed(m) => {
                MetricError::Failed(format!("{m} (the signals provider needs scalar variables)"))
            }
            other => other,
        })?;
        if end <= start {
            return Err(MetricError::Failed(format!(
                "the run covers {start}–{end} s: no time to average over"
            )));
        }
        Ok(Box::new(SignalsAccumulator {
            width: columns.len(),
            window: SegmentedStatistics::new(vec![start, end], indices.len()),
            row: vec![f64::NAN; indices.len()],
            columns: indices,
        }))
    }
}

impl Accumulator for SignalsAccumulator {
    fn block(&mut self, times: &[f64], values: &[f64]) -> Result<(), MetricError> {
        let (width, columns) = (self.width, &self.columns);
        self.window
            .block(times, |i, k| values[k * width + columns[i]]);
        if let Some(last) = times.len().checked_sub(1) {
            for (x, &c) in self.row.iter_mut().zip(columns) {
                *x = values[last * width + c];
            }
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<Vec<f64>, MetricError> {
        let stats = self
            .window
            .window(0, 1)
            .ok_or_else(|| MetricError::Failed("the run ended before its stop time".to_owned()))?;
        Ok(self
            .row
            .iter()
            .zip(stats)
            .flat_map(|(&last, [max, mean])| [last, max, mean])
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stream(time: &[f64], x: &[f64], a: f64, b: f64) -> Option<[f64; 2]> {
        let mut w = SegmentedStatistics::new(vec![a, b], 2);
        for (t, v) in time.iter().zip(x) {
            // A second signal, −2x, alongside: its statistics are twice the first's, exactly.
            w.sample(*t, &[*v, -2.0 * v]);
        }
        w.window(0, 1).map(|s| {
            assert_eq!(s[1], [2.0 * s[0][0], 2.0 * s[0][1]]);
            s[0]
        })
    }

    /// Windows of several segments, by hand: e = 0, 2, −2, 1 at t = 0, 1, 2, 3 s, breakpoints
    /// 0.5, 1, 2.2, 2.5, 3. [0.5, 2.5] (three segments) is 1.6875 as computed whole above: the
    /// breakpoint 1 lies on a sample, and between 2 and 2.5 |e| is linear, so the node at 2.2 changes
    /// nothing. [2.2, 3] (two segments): e(2.2) = −1.4, e(2.5) = −0.5, e(3) = 1; the breakpoint 2.5 is
    /// a node: (1.4+0.5)/2·0.3 + (0.5+1)/2·0.5 = 0.285 + 0.375 = 0.66 over 0.8 s = 0.825 (taken whole,
    /// with the zero crossing between nodes, 1.2: the documented difference).
    #[test]
    fn windows_of_several_segments() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let e = [0.0, 2.0, -2.0, 1.0];
        let mut w = SegmentedStatistics::new(vec![0.5, 1.0, 2.2, 2.5, 3.0], 1);
        for (t, e) in t.iter().zip(e) {
            w.sample(*t, &[e]);
        }
        let [max, mean] = w.window(0, 3).unwrap()[0];
        assert_eq!(max, 2.0);
        assert!((mean - 1.6875).abs() < 1e-15, "{mean}");
        let [max, mean] = w.window(2, 4).unwrap()[0];
        assert!((max - 1.4).abs() < 1e-15, "{max}");
        assert!((mean - 0.825).abs() < 1e-15, "{mean}");
        assert!((stream(&t, &e, 2.2, 3.0).unwrap()[1] - 1.2).abs() < 1e-15);
    }

    /// Hand calculation: e = 0, 2, −2, 1 at t = 0, 1, 2, 3 s. Whole signal: |e| trapezoids
    /// (0+2)/2 + (2+2)/2 + (2+1)/2 = 4.5 over 3 s = 1.5, max 2. Window [0.5, 2.5]: e(0.5) = 1,
    /// e(2.5) = −0.5; trapezoids (1+2)/2·0.5 + (2+2)/2·1 + (2+0.5)/2·0.5 = 0.75 + 2 + 0.625 = 3.375
    /// over 2 s = 1.6875, max 2. Window [2.2, 2.8]: e = −1.4 and 0.4, the zero crossing is not a
    /// sample, so the trapezoid through the ends gives (1.4+0.4)/2·0.6 = 0.54 over 0.6 s = 0.9.
    #[test]
    fn windows_against_hand_calculations() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let e = [0.0, 2.0, -2.0, 1.0];
        assert_eq!(stream(&t, &e, 0.0, 3.0), Some([2.0, 1.5]));
        let [max, mean] = stream(&t, &e, 0.5, 2.5).unwrap();
        assert_eq!(max, 2.0);
        assert!((mean - 1.6875).abs() < 1e-15, "{mean}");
        let [max, mean] = stream(&t, &e, 2.2, 2.8).unwrap();
        assert!((max - 1.4).abs() < 1e-15, "{max}");
        assert!((mean - 0.9).abs() < 1e-15, "{mean}");
    }

    /// [`SegmentedStatistics::block`] and [`SegmentedStatistics::rows`] against
    /// [`SegmentedStatistics::sample`], the definition: random signals of both signs on a jittered
    /// time grid, breakpoints on samples and between them, fed in blocks of random lengths (1 to
    /// 100, so blocks start, end and lie across breakpoints): every segment's max and integral are
    /// the same bits.
    #[test]
    fn blocks_equal_samples_to_the_bit() {
        use rand::{RngExt, SeedableRng};
        const SIGNALS: usize = 3;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut time = vec![0.0];
        for _ in 1..2000 {
            let dt = 0.01 * (0.5 + rng.random::<f64>());
            time.push(time.last().unwrap() + dt);
        }
        let x: Vec<f64> = (0..time.len() * SIGNALS)
            .map(|_| rng.random::<f64>() * 2.0 - 1.0)
            .collect();
        let row = |k: usize| -> [f64; SIGNALS] { std::array::from_fn(|i| x[k * SIGNALS + i]) };
        // On samples (time[0], time[700]) and between them (the others).
        let breakpoints = vec![time[0], 1.234_567, time[700], 15.0, time[1990] + 0.003];
        for start_before in [false, true] {
            let new = || {
                let mut s = SegmentedStatistics::new(breakpoints.clone(), SIGNALS);
                if start_before {
                    // A sample before the first breakpoint: the `Before` phase.
                    s.sample(time[0] - 0.5, &[0.3, -0.1, 0.0]);
                }
                s
            };
            let mut reference = new();
            for (k, &t) in time.iter().enumerate() {
                reference.sample(t, &row(k));
            }
            let (mut by_block, mut by_rows) = (new(), new());
            let (mut k, mut passes) = (0, 0);
            while k < time.len() {
                let n = rng.random_range(1..=100).min(time.len() - k);
                let (base, times) = (k, &time[k..k + n]);
                passes += usize::from(by_block.clone().pass(times).is_some());
                by_block.block(times, |i, j| x[(base + j) * SIGNALS + i]);
                by_rows.rows(times, (base..base + n).map(row));
                k += n;
            }
            for s in [&by_block, &by_rows] {
                assert_eq!(s.phase, Phase::Done);
                for (a, b) in s.max.iter().zip(&reference.max) {
                    assert_eq!(a.to_bits(), b.to_bits());
                }
                for (a, b) in s.integral.iter().zip(&reference.integral) {
                    assert_eq!(a.to_bits(), b.to_bits());
                }
            }
            assert!(reference.integral.iter().all(|v| *v > 0.0));
            // Most blocks went through a pass (about 40 blocks, a handful at the breakpoints).
            assert!(passes > 25, "{passes} passes");
        }
    }

    #[test]
    fn a_window_not_reached_has_no_value() {
        assert_eq!(stream(&[0.0, 1.0], &[1.0, 1.0], 0.0, 2.0), None);
    }

    #[test]
    fn signals_provider_final_max_mean() {
        let provider = Signals::new(vec!["u.y".into()]);
        let columns = vec!["u.other".to_string(), "u.y".to_string()];
        let mut acc = provider.accumulator(&columns, 0.0, 2.0).unwrap();
        // y = 1, −3, 1 at t = 0, 1, 2: |y| trapezoids 2 + 2 = 4 over 2 s.
        acc.block(&[0.0], &[99.0, 1.0]).unwrap();
        acc.block(&[1.0, 2.0], &[99.0, -3.0, 99.0, 1.0]).unwrap();
        assert_eq!(acc.finish().unwrap(), vec![1.0, 3.0, 2.0]);
        let missing = provider.accumulator(&columns[..1], 0.0, 2.0).err().unwrap();
        assert!(
            matches!(&missing, MetricError::Failed(m) if m.contains("`u.y` is not recorded")),
            "{missing:?}"
        );
    }
}
