//! Real-time pacing: communication point t_k is released at wall-clock time
//! `W_0 + (t_k − t_0)`, where W_0 is the wall clock at the first point.
//!
//! The loop sleeps until `spin` before the release time (the OS sleep overshoots by tens of µs or
//! more), then spins on the monotonic clock to the release. *Lateness* is how long after its release a
//! point actually starts (the release jitter; 0 for the first point, which defines W_0). A *deadline
//! miss* is a point whose release had already passed when the previous point's work (propagation,
//! recording, stepping — including the remote exchanges) was done: the work overran its period.
//! Late points are not skipped: the schedule stays anchored to W_0, so the loop catches up.

use std::time::{Duration, Instant};

/// Paces a run to the wall clock and records the lateness of every point.
#[derive(Debug, Clone)]
pub struct Pacer {
    spin: Duration,
    anchor: Option<(Instant, f64)>,
    lateness: Vec<f64>,
    misses: usize,
}

/// Lateness statistics of a paced run, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PacingReport {
    pub points: usize,
    pub mean: f64,
    pub p99: f64,
    pub max: f64,
    pub misses: usize,
}

impl std::fmt::Display for PacingReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "real time: {} communication points, lateness mean {:.1} µs, p99 {:.1} µs, max {:.1} µs; {} deadline miss{}",
            self.points,
            self.mean * 1e6,
            self.p99 * 1e6,
            self.max * 1e6,
            self.misses,
            if self.misses == 1 { "" } else { "es" }
        )
    }
}

impl Pacer {
    /// A pacer for up to `points` communication points (reserved up front: pacing does not
    /// allocate), spinning the last `spin` before each release.
    pub fn new(points: usize, spin: Duration) -> Pacer {
        Pacer {
            spin,
            anchor: None,
            lateness: Vec::with_capacity(points),
            misses: 0,
        }
    }

    /// Waits for the release of the point at simulation time `time`; returns its lateness (s).
    pub fn wait(&mut self, time: f64) -> f64 {
        let (wall0, time0) = *self.anchor.get_or_insert_with(|| (Instant::now(), time));
        let offset = (time - time0).max(0.0);
        let release = wall0 + Duration::from_secs_f64(offset);
        let arrived = Instant::now();
        if arrived > release && !self.lateness.is_empty() {
            self.misses += 1;
        } else {
            if let Some(sleep_until) = release.checked_sub(self.spin) {
                let now = Instant::now();
                if sleep_until > now {
                    std::thread::sleep(sleep_until - now);
                }
            }
            while Instant::now() < release {
                std::hint::spin_loop();
            }
        }
        let lateness = Instant::now()
            .saturating_duration_since(release)
            .as_secs_f64();
        let lateness = if self.lateness.is_empty() {
            0.0
        } else {
            lateness
        };
        self.lateness.push(lateness);
        lateness
    }

    /// Every point's lateness so far, s.
    pub fn lateness(&self) -> &[f64] {
        &self.lateness
    }

    /// Mean, 99th percentile (nearest rank), maximum and misses.
    pub fn report(&self) -> PacingReport {
        let n = self.lateness.len();
        if n == 0 {
            return PacingReport {
                points: 0,
                mean: 0.0,
                p99: 0.0,
                max: 0.0,
                misses: 0,
            };
        }
        let mut sorted = self.lateness.clone();
        sorted.sort_by(f64::total_cmp);
        let rank = ((0.99 * n as f64).ceil() as usize).clamp(1, n);
        PacingReport {
            points: n,
            mean: sorted.iter().sum::<f64>() / n as f64,
            p99: sorted[rank - 1],
            max: sorted[n - 1],
            misses: self.misses,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The statistics of known lateness values, by hand: 100 values 1..=100 µs → mean 50.5, the
    /// 99th percentile by nearest rank is the 99th value, the max the 100th.
    #[test]
    fn report_statistics() {
        let mut pacer = Pacer::new(100, Duration::ZERO);
        pacer.lateness = (1..=100).map(|i| i as f64 * 1e-6).collect();
        let report = pacer.report();
        assert_eq!(report.points, 100);
        assert!((report.mean - 50.5e-6).abs() < 1e-15);
        assert_eq!(report.p99, 99.0 * 1e-6);
        assert_eq!(report.max, 100.0 * 1e-6);
    }

    /// Paced points are never released early (the wall clock between the first and the last point
    /// is at least their simulated distance), and an overrun is counted as a miss.
    #[test]
    fn never_early_and_overruns_count() {
        let mut pacer = Pacer::new(8, Duration::from_micros(100));
        let started = Instant::now();
        for k in 0..5 {
            pacer.wait(k as f64 * 0.002);
        }
        assert!(started.elapsed() >= Duration::from_millis(8));
        let before = pacer.report().misses;
        std::thread::sleep(Duration::from_millis(5)); // the work of point 4 overruns
        pacer.wait(0.010);
        assert_eq!(pacer.report().misses, before + 1);
        assert!(pacer.lateness()[5] > 0.0);
    }
}
