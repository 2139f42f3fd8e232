//! The environment of eq. (1): an ocean current (entering through nu_r = nu − nu_c and M_A nu_c_dot) and the
//! disturbance tau_dist (design.md §5). Both are unknown to the controller.

use alloc::format;

use nalgebra::{Matrix3, Vector3};

use crate::params::ParameterError;
use crate::Vector6;

/// A horizontal ocean current, constant and irrotational in NED.
///
/// `direction` is the direction the water flows *towards* (oceanographic "setting" convention), measured from
/// north clockwise to east: v_c^n = speed · [cos direction, sin direction, 0]. So direction = pi/2 is a current
/// setting east. No vertical component (design.md §4 has none).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Current {
    /// Speed V_c ≥ 0 (m/s).
    pub speed: f64,
    /// Direction beta_c the current flows towards, rad from north (clockwise seen from above).
    pub direction: f64,
}

impl Current {
    /// Checks a finite, non-negative speed and a finite direction.
    pub fn validate(&self) -> Result<(), ParameterError> {
        if !(self.speed.is_finite() && self.speed >= 0.0) {
            return Err(ParameterError(format!(
                "current_speed must be finite and >= 0 m/s, got {}",
                self.speed
            )));
        }
        if !self.direction.is_finite() {
            return Err(ParameterError(format!(
                "current_direction must be finite, got {}",
                self.direction
            )));
        }
        Ok(())
    }

    /// v_c^n, the current's velocity in NED (m/s).
    pub fn velocity_ned(&self) -> Vector3<f64> {
        let (s, c) = libm::sincos(self.direction);
        Vector3::new(self.speed * c, self.speed * s, 0.0)
    }
}

/// nu_c = [R^T v_c^n; 0]: the current in the body frame (an irrotational current has no angular part).
pub fn current_in_body(rotation: &Matrix3<f64>, current_ned: &Vector3<f64>) -> Vector6 {
    let v = rotation.tr_mul(current_ned);
    Vector6::new(v[0], v[1], v[2], 0.0, 0.0, 0.0)
}

/// nu_c_dot = [−omega × v_c^b; 0]: v_c^n is constant, so only the body's rotation changes v_c^b = R^T v_c^n
/// (d/dt R^T = −S(omega) R^T).
pub fn current_rate_in_body(nu: &Vector6, nu_c: &Vector6) -> Vector6 {
    let omega = Vector3::new(nu[3], nu[4], nu[5]);
    let v_c = Vector3::new(nu_c[0], nu_c[1], nu_c[2]);
    let rate = -omega.cross(&v_c);
    Vector6::new(rate[0], rate[1], rate[2], 0.0, 0.0, 0.0)
}

/// The disturbance tau_dist_j(t) = bias_j + amplitude_j sin(2 pi frequency_j t), body frame, per DOF
/// (N for j = 1..3, N m for j = 4..6).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Disturbance {
    /// Constant part (N, N m).
    pub bias: Vector6,
    /// Amplitude of the sinusoid (N, N m).
    pub amplitude: Vector6,
    /// Frequency of the sinusoid (Hz), ≥ 0.
    pub frequency: Vector6,
}

impl Disturbance {
    /// Checks finite values and non-negative frequencies.
    pub fn validate(&self) -> Result<(), ParameterError> {
        for (name, v) in [
            ("disturbance_bias", &self.bias),
            ("disturbance_amplitude", &self.amplitude),
        ] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(ParameterError(format!(
                    "{name}[{}] must be finite, got {}",
                    i + 1,
                    v[i]
                )));
            }
        }
        if let Some(i) = self
            .frequency
            .iter()
            .position(|x| !(x.is_finite() && *x >= 0.0))
        {
            return Err(ParameterError(format!(
                "disturbance_frequency[{}] must be finite and >= 0 Hz, got {}",
                i + 1,
                self.frequency[i]
            )));
        }
        Ok(())
    }

    /// tau_dist(t). DOFs with zero amplitude skip the sine, and a DOF with the same frequency as the one
    /// before reuses its sine (the same argument gives the same value, so this is exact): the common cases
    /// (no disturbance, one frequency for all DOFs) cost none or one sine instead of six.
    pub fn force(&self, t: f64) -> Vector6 {
        let mut out = self.bias;
        let mut last: Option<(f64, f64)> = None;
        for j in 0..6 {
            if self.amplitude[j] == 0.0 {
                continue;
            }
            let f = self.frequency[j];
            let sine = match last {
                Some((frequency, sine)) if frequency == f => sine,
                _ => libm::sin(core::f64::consts::TAU * f * t),
            };
            last = Some((f, sine));
            out[j] += self.amplitude[j] * sine;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::rotation;

    #[test]
    fn current_direction_is_towards_from_north_clockwise() {
        let east = Current {
            speed: 0.5,
            direction: std::f64::consts::FRAC_PI_2,
        }
        .velocity_ned();
        assert!((east - Vector3::new(0.0, 0.5, 0.0)).norm() < 1e-15);
        // Heading east, an eastward current comes from behind: +u in the body frame.
        let nu_c = current_in_body(&rotation(0.0, 0.0, std::f64::consts::FRAC_PI_2), &east);
        assert!((nu_c - Vector6::new(0.5, 0.0, 0.0, 0.0, 0.0, 0.0)).norm() < 1e-15);
        assert!(Current {
            speed: -1.0,
            direction: 0.0
        }
        .validate()
        .is_err());
    }

    /// nu_c_dot against a central difference of R(t)^T v_c^n along a rotation with constant body rate
    /// (R(t ± δ) = R exp(±δ S(omega))); δ = 1e-5 gives a truncation error ≈ 1e-10, tolerance 1e-8.
    #[test]
    fn current_rate_is_the_derivative_of_the_body_current() {
        let v_n = Vector3::new(0.3, -0.4, 0.0);
        let r = rotation(0.2, -0.3, 1.1);
        let omega = Vector3::new(0.5, -0.7, 0.9);
        let nu = Vector6::new(0.0, 0.0, 0.0, omega[0], omega[1], omega[2]);
        let delta = 1e-5;
        let step = |s: f64| r * nalgebra::Rotation3::new(omega * s).into_inner();
        let fd = (current_in_body(&step(delta), &v_n) - current_in_body(&step(-delta), &v_n))
            / (2.0 * delta);
        let analytic = current_rate_in_body(&nu, &current_in_body(&r, &v_n));
        assert!((fd - analytic).norm() < 1e-8, "{}", (fd - analytic).norm());
    }

    #[test]
    fn disturbance_is_bias_plus_sine() {
        let d = Disturbance {
            bias: Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, -0.5),
            amplitude: Vector6::new(2.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            frequency: Vector6::new(0.25, 0.0, 0.0, 0.0, 0.0, 0.0),
        };
        // t = 1 s: sin(2 pi 0.25) = 1.
        assert!((d.force(1.0) - Vector6::new(3.0, 0.0, 0.0, 0.0, 0.0, -0.5)).norm() < 1e-15);
        assert!((d.force(2.0)[0] - 1.0).abs() < 1e-15);
    }

    /// The shared-sine shortcut gives exactly the per-DOF formula.
    #[test]
    fn shared_frequencies_give_the_per_dof_formula() {
        let d = Disturbance {
            bias: Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3),
            amplitude: Vector6::new(2.0, 0.0, 1.5, 0.2, 0.2, 0.1),
            frequency: Vector6::new(0.05, 0.05, 0.05, 0.3, 0.3, 0.05),
        };
        for t in [0.0, 0.37, 12.5, 179.99] {
            let f = d.force(t);
            for j in 0..6 {
                let hand = d.bias[j]
                    + d.amplitude[j] * libm::sin(std::f64::consts::TAU * d.frequency[j] * t);
                assert_eq!(f[j], hand, "DOF {j} at t = {t}");
            }
        }
    }
}
