//! Time in DCP: a resolution `numerator / denominator` seconds (§3.1.16), steps as integer multiples
//! of it (§3.1.17), and simulation time as a count of resolution intervals.
//!
//! A master that must reproduce its in-process run bit for bit needs the slave to compute, from the
//! integers on the wire, exactly the `f64` times and step sizes it computes itself. With one
//! resolution interval per communication step (`steps = 1`) and `numerator as f64 / denominator as
//! f64 == h`, the slave's `t_k = k as f64 * resolution` is the master's `start + k as f64 * h` for
//! start 0 — [`Resolution::of_step`] finds such a fraction.

// 2 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

/// A time resolution, s.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Resolution {
    pub numerator: u32,
    pub denominator: u32,
}

impl Resolution {
    /// The resolution as an `f64` (correctly rounded division).
    pub fn seconds(self) -> f64 {
        f64::from(self.numerator) / f64::from(self.denominator)
    }

    /// A fraction whose `f64` value is `step` exactly, with a denominator a power of ten or of two
    /// (the steps people write); `None` if there is none within u32.
    pub fn of_step(step: f64) -> Option<Resolution> {
        if !(step.is_finite() && step > 0.0) {
            return None;
        }
        let tens = (0..=9).map(|e| 10u64.pow(e));
        let twos = (0..=31).map(|e| 1u64 << e);
        for denominator in tens.chain(twos) {
            let numerator = (step * denominator as f64).round();
            if numerator < 1.0 || numerator > f64::from(u32::MAX) {
                continue;
            }
            let candidate = Resolution {
                numerator: numerator as u32,
                denominator: denominator as u32,
            };
            if denominator <= u64::from(u32::MAX) && candidate.seconds() == step {
                return Some(candidate);
            }
        }
        None
    }

    /// The simulation time after `ticks` resolution intervals from 0.
    pub fn time(self, ticks: u64) -> f64 {
        ticks as f64 * self.seconds()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimal_steps_have_exact_fractions() {
        for (step, n, d) in [(0.01, 1, 100), (0.05, 1, 20), (1.0, 1, 1), (0.125, 1, 8)] {
            let r = Resolution::of_step(step).unwrap();
            assert_eq!(r.seconds(), step);
            // The smallest such fraction found first: same value as n/d.
            assert_eq!(
                f64::from(r.numerator) / f64::from(r.denominator),
                f64::from(n) / f64::from(d)
            );
        }
        assert!(Resolution::of_step(0.0).is_none());
        assert!(Resolution::of_step(f64::NAN).is_none());
        // 1/3 has no power-of-ten or power-of-two denominator.
        assert!(Resolution::of_step(1.0 / 3.0).is_none());
    }

    #[test]
    fn tick_times_are_the_masters_times() {
        let h = 0.01;
        let r = Resolution::of_step(h).unwrap();
        for k in [0u64, 1, 7, 999, 17_999, 18_000] {
            assert_eq!(r.time(k).to_bits(), (0.0 + k as f64 * h).to_bits());
        }
    }
}
