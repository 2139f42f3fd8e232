//! The paper's performance metrics (Section IV): Maximum Absolute Error and Mean Integral Absolute
//! Error of the tracking error over a window [T1, T2] (eqs. 29, 30), and the same two statistics of the
//! thruster forces (Tables V, VI: max |f| and mean integral |f|).
//!
//! Signals are sampled: `time` strictly increasing, one value per sample. The integral in eq. (30) is
//! the trapezoidal rule on the samples of |e| (as MATLAB's `trapz(t, abs(e))`). A window end that falls
//! between samples gets its value by linear interpolation of e between the two neighbours, and the
//! window is integrated from there; MaxAE likewise includes the interpolated end values. A window end up
//! to 1e-9 of the signal's duration outside the samples is taken as the first/last sample (so that
//! T2 = 180 s matches a last sample at 180.00000000000003 s).
//!
//! Orientation errors are smallest signed angles ([`crate::angles::wrap_to_pi`], design.md §1) in rad;
//! the table layer converts to degrees.

use alloc::vec::Vec;
use core::cmp::Ordering;
use core::fmt;

use crate::angles::wrap_to_pi;

/// An evaluation interval [start, end] in s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    pub start: f64,
    pub end: f64,
}

impl Window {
    pub fn new(start: f64, end: f64) -> Self {
        Window { start, end }
    }
}

/// Why a metric cannot be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum MetricsError {
    /// `time` and the signal differ in length.
    LengthMismatch { time: usize, signal: usize },
    /// Fewer than two samples.
    TooFewSamples,
    /// `time[index] <= time[index - 1]`, or a non-finite time.
    NotIncreasing { index: usize },
    /// The window is empty or reversed.
    EmptyWindow { start: f64, end: f64 },
    /// The window reaches outside the samples.
    OutsideSamples {
        start: f64,
        end: f64,
        first: f64,
        last: f64,
    },
}

impl fmt::Display for MetricsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MetricsError::LengthMismatch { time, signal } => {
                write!(f, "{time} time samples but {signal} signal samples")
            }
            MetricsError::TooFewSamples => write!(f, "fewer than two samples"),
            MetricsError::NotIncreasing { index } => {
                write!(f, "time is not strictly increasing at sample {index}")
            }
            MetricsError::EmptyWindow { start, end } => {
                write!(f, "window [{start}, {end}] is empty")
            }
            MetricsError::OutsideSamples {
                start,
                end,
                first,
                last,
            } => {
                write!(
                    f,
                    "window [{start}, {end}] reaches outside the samples [{first}, {last}]"
                )
            }
        }
    }
}

impl core::error::Error for MetricsError {}

/// The window's sample range: `(i, j, t1, t2)` with samples `i..j` strictly inside (t1, t2), and
/// the window ends clamped to the samples where they are within the tolerance.
fn locate(
    time: &[f64],
    signal: &[f64],
    window: Window,
) -> Result<(usize, usize, f64, f64), MetricsError> {
    if time.len() != signal.len() {
        return Err(MetricsError::LengthMismatch {
            time: time.len(),
            signal: signal.len(),
        });
    }
    if time.len() < 2 {
        return Err(MetricsError::TooFewSamples);
    }
    if let Some(index) = (1..time.len()).find(|&k| {
        time[k].partial_cmp(&time[k - 1]) != Some(Ordering::Greater) || !time[k].is_finite()
    }) {
        return Err(MetricsError::NotIncreasing { index });
    }
    let Window { start, end } = window;
    if end.partial_cmp(&start) != Some(Ordering::Greater) {
        return Err(MetricsError::EmptyWindow { start, end });
    }
    let (first, last) = (time[0], time[time.len() - 1]);
    let slack = 1e-9 * (last - first);
    if start < first - slack || end > last + slack {
        return Err(MetricsError::OutsideSamples {
            start,
            end,
            first,
            last,
        });
    }
    let (t1, t2) = (start.max(first), end.min(last));
    // First sample strictly after t1, first sample at or after t2.
    let i = time.partition_point(|&t| t <= t1);
    let j = time.partition_point(|&t| t < t2);
    Ok((i, j, t1, t2))
}

/// The signal at `t` by linear interpolation (`time[0] <= t <= time[last]`).
fn interpolate(time: &[f64], signal: &[f64], t: f64) -> f64 {
    let k = time.partition_point(|&s| s < t);
    if k < time.len() && time[k] == t {
        return signal[k];
    }
    let k = k.clamp(1, time.len() - 1);
    let (ta, tb) = (time[k - 1], time[k]);
    let (a, b) = (signal[k - 1], signal[k]);
    a + (b - a) * (t - ta) / (tb - ta)
}

/// MaxAE (eq. 29): max |e(t)| over the window. Also max |f| of a thrust (Table V).
pub fn max_abs(time: &[f64], signal: &[f64], window: Window) -> Result<f64, MetricsError> {
    let (i, j, t1, t2) = locate(time, signal, window)?;
    let ends = interpolate(time, signal, t1)
        .abs()
        .max(interpolate(time, signal, t2).abs());
    Ok(signal[i..j].iter().fold(ends, |max, e| max.max(e.abs())))
}

/// MIAE (eq. 30): (1 / (T2 − T1)) ∫ |e(t)| dt over the window, trapezoidal on |e|. Also the mean
/// integral |f| of a thrust (Table VI).
pub fn mean_integral_abs(
    time: &[f64],
    signal: &[f64],
    window: Window,
) -> Result<f64, MetricsError> {
    let (i, j, t1, t2) = locate(time, signal, window)?;
    let mut previous = (t1, interpolate(time, signal, t1).abs());
    let mut integral = 0.0;
    for k in i..j {
        let here = (time[k], signal[k].abs());
        integral += 0.5 * (here.1 + previous.1) * (here.0 - previous.0);
        previous = here;
    }
    let end = (t2, interpolate(time, signal, t2).abs());
    integral += 0.5 * (end.1 + previous.1) * (end.0 - previous.0);
    Ok(integral / (t2 - t1))
}

/// The tracking error e = eta − eta_d of one sample: positions as they are, orientations (indices
/// 3, 4, 5: phi, theta, psi) as smallest signed angles.
pub fn pose_error(eta: &[f64; 6], eta_d: &[f64; 6]) -> [f64; 6] {
    core::array::from_fn(|i| {
        let e = eta[i] - eta_d[i];
        if i >= 3 {
            wrap_to_pi(e)
        } else {
            e
        }
    })
}

/// One degree of freedom's tracking error signal: `eta_i(t) − eta_d,i(t)`, wrapped if `i` is an angle.
pub fn tracking_error(dof: usize, eta: &[f64], eta_d: &[f64]) -> Vec<f64> {
    eta.iter()
        .zip(eta_d)
        .map(|(a, d)| if dof >= 3 { wrap_to_pi(a - d) } else { a - d })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    // The signal of the hand calculations: e = 0, 2, −2, 1 at t = 0, 1, 2, 3 s.
    const T: [f64; 4] = [0.0, 1.0, 2.0, 3.0];
    const E: [f64; 4] = [0.0, 2.0, -2.0, 1.0];

    #[test]
    fn whole_signal() {
        // |e| = 0, 2, 2, 1; trapezoids (0+2)/2 + (2+2)/2 + (2+1)/2 = 1 + 2 + 1.5 = 4.5 over 3 s = 1.5.
        assert_eq!(
            mean_integral_abs(&T, &E, Window::new(0.0, 3.0)).unwrap(),
            1.5
        );
        assert_eq!(max_abs(&T, &E, Window::new(0.0, 3.0)).unwrap(), 2.0);
    }

    #[test]
    fn window_ends_between_samples_are_interpolated() {
        // e(0.5) = 1, e(2.5) = (−2 + 1)/2 = −0.5. Nodes |e|: 0.5→1, 1→2, 2→2, 2.5→0.5.
        // 0.5·(1+2)/2 + 1·(2+2)/2 + 0.5·(2+0.5)/2 = 0.75 + 2 + 0.625 = 3.375, over 2 s = 1.6875.
        let w = Window::new(0.5, 2.5);
        assert!((mean_integral_abs(&T, &E, w).unwrap() - 1.6875).abs() < 1e-15);
        assert_eq!(max_abs(&T, &E, w).unwrap(), 2.0);
        // Inside one interval: e(1.25) = 2 − 4·0.25 = 1, e(1.75) = −1: |e| trapezoid 0.5·(1+1)/2 = 0.5,
        // over 0.5 s = 1 (the trapezoid of the |e| samples, not the exact 0.5 of |linear e|).
        let w = Window::new(1.25, 1.75);
        assert!((mean_integral_abs(&T, &E, w).unwrap() - 1.0).abs() < 1e-15);
        assert!((max_abs(&T, &E, w).unwrap() - 1.0).abs() < 1e-15);
        // Ends on samples: [1, 2] → (2 + 2)/2 = 2.
        assert_eq!(
            mean_integral_abs(&T, &E, Window::new(1.0, 2.0)).unwrap(),
            2.0
        );
        // The max of |e| over [2.5, 3] is the last sample, 1 (the interpolated start is 0.5).
        assert_eq!(max_abs(&T, &E, Window::new(2.5, 3.0)).unwrap(), 1.0);
    }

    #[test]
    fn constant_and_linear_signals() {
        // |e| = 3 everywhere: MIAE 3 on any window; e = t on [0, 10]: ∫ t dt / 10 = 5 exactly (trapezoid
        // is exact for linear signals), on [2, 4]: (16 − 4)/2 / 2 = 3.
        let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
        let three = vec![-3.0; t.len()];
        assert!(
            (mean_integral_abs(&t, &three, Window::new(1.234, 7.89)).unwrap() - 3.0).abs() < 1e-12
        );
        assert!((mean_integral_abs(&t, &t, Window::new(0.0, 10.0)).unwrap() - 5.0).abs() < 1e-12);
        assert!((mean_integral_abs(&t, &t, Window::new(2.0, 4.0)).unwrap() - 3.0).abs() < 1e-12);
        assert!((max_abs(&t, &t, Window::new(2.0, 4.05)).unwrap() - 4.05).abs() < 1e-12);
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert_eq!(
            max_abs(&T, &E[..3], Window::new(0.0, 1.0)),
            Err(MetricsError::LengthMismatch { time: 4, signal: 3 })
        );
        assert_eq!(
            max_abs(&[0.0], &[1.0], Window::new(0.0, 1.0)),
            Err(MetricsError::TooFewSamples)
        );
        assert_eq!(
            max_abs(&[0.0, 1.0, 1.0], &[1.0; 3], Window::new(0.0, 1.0)),
            Err(MetricsError::NotIncreasing { index: 2 })
        );
        assert!(matches!(
            max_abs(&T, &E, Window::new(2.0, 2.0)),
            Err(MetricsError::EmptyWindow { .. })
        ));
        assert!(matches!(
            max_abs(&T, &E, Window::new(-1.0, 2.0)),
            Err(MetricsError::OutsideSamples { .. })
        ));
        assert!(matches!(
            mean_integral_abs(&T, &E, Window::new(0.0, 3.1)),
            Err(MetricsError::OutsideSamples { .. })
        ));
        // Within the tolerance of the last sample: taken as the last sample.
        assert_eq!(
            mean_integral_abs(&T, &E, Window::new(0.0, 3.0 + 1e-12)).unwrap(),
            1.5
        );
    }

    #[test]
    fn orientation_errors_are_wrapped() {
        // psi = 3.1 against psi_d = −3.1: 6.2 rad apart, i.e. 6.2 − 2π ≈ −0.0832 rad the short way.
        let e = pose_error(
            &[1.0, 2.0, 3.0, 0.0, 0.1, 3.1],
            &[0.5, 2.5, 3.0, 2.0 * PI, 0.0, -3.1],
        );
        assert_eq!(&e[..3], &[0.5, -0.5, 0.0]);
        assert!(e[3].abs() < 1e-15);
        assert!((e[4] - 0.1).abs() < 1e-15);
        assert!((e[5] - (6.2 - 2.0 * PI)).abs() < 1e-15);
        let psi = tracking_error(5, &[3.1, 0.0], &[-3.1, 4.0 * PI]);
        assert!((psi[0] - (6.2 - 2.0 * PI)).abs() < 1e-15 && psi[1].abs() < 1e-12);
        assert_eq!(tracking_error(0, &[3.1], &[-3.1]), vec![6.2]);
    }
}
