//! Real-time pacing: communication point t_k is released at wall-clock time
//! `W_0 + (t_k − t_0)`, where W_0 is the wall clock at the first point.
//!
//! The loop sleeps until `spin` before the release time (the OS sleep overshoots by tens of µs or
//! more), then spins on the monotonic clock to the release. *Lateness* is how long after its release a
//! point actually starts (the release jitter; 0 for the first point, which defines W_0). A *deadline
//! miss* is a point whose release had already passed when the previous point's work (propagation,
//! recording, stepping — including the remote exchanges) was done: the work overran its period.
//! Late points are not skipped: the schedule stays anchored to W_0, so the loop catches up.

// 5 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::time::{Duration, Instant};

/// Where a [`Pacer`] reads the time and waits: the monotonic clock in a run, a simulated one in
/// tests (release times then follow from the arithmetic of the schedule, not from the machine's load).
pub trait Clock {
    /// Time since the clock's origin.
    fn now(&self) -> Duration;
    /// Sleeps about `duration` (an OS sleep overshoots).
    fn sleep(&self, duration: Duration);
    /// One turn of the busy wait before a release.
    fn spin(&self) {
        std::hint::spin_loop();
    }
}

/// The monotonic clock ([`Instant`]), from when it was made.
#[derive(Debug, Clone, Copy)]
pub struct MonotonicClock(Instant);

impl Default for MonotonicClock {
    fn default() -> Self {
        MonotonicClock(Instant::now())
    }
}

impl Clock for MonotonicClock {
    fn now(&self) -> Duration {
        self.0.elapsed()
    }
    fn sleep(&self, duration: Duration) {
        std::thread::sleep(duration);
    }
}

impl<C: Clock> Clock for &C {
    fn now(&self) -> Duration {
        (**self).now()
    }
    fn sleep(&self, duration: Duration) {
        (**self).sleep(duration)
    }
    fn spin(&self) {
        (**self).spin()
    }
}

/// Paces a run to the wall clock and records the lateness of every point.
#[derive(Debug, Clone)]
pub struct Pacer<C: Clock = MonotonicClock> {
    clock: C,
    spin: Duration,
    anchor: Option<(Duration, f64)>,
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
        Pacer::with_clock(points, spin, MonotonicClock::default())
    }
}

impl<C: Clock> Pacer<C> {
    /// A pacer on `clock`.
    pub fn with_clock(points: usize, spin: Duration, clock: C) -> Pacer<C> {
        Pacer {
            clock,
            spin,
            anchor: None,
            lateness: Vec::with_capacity(points),
            misses: 0,
        }
    }

    /// Waits for the release of the point at simulation time `time`; returns its lateness (s).
    pub fn wait(&mut self, time: f64) -> f64 {
        let clock = &self.clock;
        let (wall0, time0) = *self.anchor.get_or_insert_with(|| (clock.now(), time));
        let offset = (time - time0).max(0.0);
        let release = wall0 + Duration::from_secs_f64(offset);
        let arrived = clock.now();
        if arrived > release && !self.lateness.is_empty() {
            self.misses += 1;
        } else {
            if let Some(sleep_until) = release.checked_sub(self.spin) {
                let now = clock.now();
                if sleep_until > now {
                    clock.sleep(sleep_until - now);
                }
            }
            while clock.now() < release {
                clock.spin();
            }
        }
        let lateness = clock.now().saturating_sub(release).as_secs_f64();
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
    use std::cell::{Cell, RefCell};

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

    /// A simulated clock: `advance` is the work between points, a sleep lasts what was asked plus
    /// `oversleep`, a turn of the busy wait 1 µs. Every sleep asked for is kept.
    struct FakeClock {
        now: Cell<Duration>,
        oversleep: Duration,
        sleeps: RefCell<Vec<Duration>>,
    }

    impl FakeClock {
        fn at(start: Duration, oversleep: Duration) -> FakeClock {
            FakeClock {
                now: Cell::new(start),
                oversleep,
                sleeps: RefCell::new(Vec::new()),
            }
        }
        fn advance(&self, work: Duration) {
            self.now.set(self.now.get() + work);
        }
    }

    impl Clock for FakeClock {
        fn now(&self) -> Duration {
            self.now.get()
        }
        fn sleep(&self, duration: Duration) {
            self.sleeps.borrow_mut().push(duration);
            self.advance(duration + self.oversleep);
        }
        fn spin(&self) {
            self.advance(Duration::from_micros(1));
        }
    }

    /// The period 2^-7 s = 7.8125 ms, exact in binary and in ns.
    const PERIOD: f64 = 0.0078125;
    const MS: Duration = Duration::from_millis(1);
    const US: Duration = Duration::from_micros(1);

    /// Point k is released at W_0 + k·7.8125 ms exactly, W_0 being the clock at the first point:
    /// with 3 ms of work per point the pacer sleeps 7.8125 − 3 − 0.1 (spin) = 4.7125 ms, wakes 30 µs
    /// late and spins the remaining 70 µs.
    #[test]
    fn points_are_released_on_the_schedule() {
        let w0 = Duration::from_secs(5);
        let clock = FakeClock::at(w0, Duration::from_micros(30));
        let mut pacer = Pacer::with_clock(11, Duration::from_micros(100), &clock);
        assert_eq!(pacer.wait(0.0), 0.0);
        assert_eq!(clock.now(), w0, "the first point is released at once");
        for k in 1..=10u32 {
            clock.advance(3 * MS);
            let lateness = pacer.wait(f64::from(k) * PERIOD);
            assert_eq!(clock.now(), w0 + Duration::from_nanos(7_812_500) * k);
            assert_eq!(lateness, 0.0);
        }
        assert_eq!(
            *clock.sleeps.borrow(),
            vec![Duration::from_nanos(4_712_500); 10]
        );
        assert_eq!(pacer.report().misses, 0);
        assert_eq!(pacer.lateness(), &[0.0; 11]);
    }

    /// A sleep that overshoots the spin margin (250 µs against 100 µs) releases the point 150 µs late,
    /// and that is its lateness.
    #[test]
    fn an_oversleep_beyond_the_spin_margin_is_lateness() {
        let clock = FakeClock::at(Duration::ZERO, Duration::from_micros(250));
        let mut pacer = Pacer::with_clock(2, Duration::from_micros(100), &clock);
        pacer.wait(0.0);
        clock.advance(MS);
        let lateness = pacer.wait(PERIOD);
        assert_eq!(clock.now(), Duration::from_nanos(7_812_500) + 150 * US);
        assert_eq!(lateness, (150 * US).as_secs_f64());
        assert_eq!(pacer.report().misses, 0, "released late, but the work fit");
    }

    /// Work longer than the period (10 ms against 7.8125 ms) is a deadline miss: the point starts at
    /// once, 2.1875 ms late, without sleeping. The schedule stays anchored to W_0: the next point,
    /// after 3 ms of work, is released at W_0 + 2·7.8125 ms again.
    #[test]
    fn an_overrun_is_a_miss_and_the_schedule_catches_up() {
        let w0 = Duration::from_millis(2);
        let clock = FakeClock::at(w0, Duration::ZERO);
        let mut pacer = Pacer::with_clock(3, Duration::from_micros(100), &clock);
        pacer.wait(0.0);
        clock.advance(10 * MS);
        let lateness = pacer.wait(PERIOD);
        assert_eq!(clock.now(), w0 + 10 * MS, "not delayed");
        assert_eq!(lateness, Duration::from_nanos(2_187_500).as_secs_f64());
        assert!(clock.sleeps.borrow().is_empty());
        assert_eq!(pacer.report().misses, 1);
        clock.advance(3 * MS);
        assert_eq!(pacer.wait(2.0 * PERIOD), 0.0);
        assert_eq!(clock.now(), w0 + Duration::from_nanos(15_625_000));
        assert_eq!(pacer.report().misses, 1);
        assert_eq!(pacer.report().max, lateness);
    }

    /// Any overrun is a miss, however small: work of one period plus 1 µs.
    #[test]
    fn an_overrun_of_one_microsecond_is_a_miss() {
        let clock = FakeClock::at(Duration::ZERO, Duration::ZERO);
        let mut pacer = Pacer::with_clock(2, Duration::from_micros(100), &clock);
        pacer.wait(0.0);
        clock.advance(Duration::from_nanos(7_812_500) + US);
        assert_eq!(pacer.wait(PERIOD), US.as_secs_f64());
        assert_eq!(pacer.report().misses, 1);
    }

    /// W_0 pairs the wall clock with the first point's simulation time, whatever it is: a run that
    /// starts at t = 1.5 s releases t = 1.5 + 2·2^-7 s two periods after its first point.
    #[test]
    fn the_first_point_anchors_the_schedule() {
        let clock = FakeClock::at(Duration::from_secs(1), Duration::ZERO);
        let mut pacer = Pacer::with_clock(2, Duration::ZERO, &clock);
        pacer.wait(1.5);
        pacer.wait(1.5 + 2.0 * PERIOD);
        assert_eq!(
            clock.now(),
            Duration::from_secs(1) + Duration::from_nanos(15_625_000)
        );
        assert_eq!(
            *clock.sleeps.borrow(),
            vec![Duration::from_nanos(15_625_000)]
        );
    }
}
