//! Gain adaptation of the ABSTSMC (eqs. 17, 27, 28) in the form of Shtessel, Taleb & Plestan, "A novel
//! adaptive-gain supertwisting sliding mode controller: methodology and application", Automatica 48(5), 2012
//! (design.md §6), per degree of freedom:
//!
//! alpha_dot = omega1 sqrt(gamma1 / 2) sign(|sigma| − mu)  while alpha > alpha_min,
//! beta = 2 epsilon alpha + lambda + 4 epsilon².
//!
//! The paper prints alpha_dot = omega1 sqrt(gamma1/2) for sigma ≠ 0 and 0 for sigma = 0 (eq. 17): that is the
//! mu → 0 limit of the law above, but with a sampled sigma that is never exactly zero it would make alpha grow
//! for ever. Shtessel et al. use a boundary layer mu > 0 inside which alpha decreases, so the gain settles at
//! the smallest value that keeps |sigma| ≈ mu; we keep that. alpha never goes below alpha_min: where Shtessel
//! et al. switch to a small positive rate at alpha ≤ alpha_min, the sampled update here simply stops at the
//! floor (`max(alpha + h alpha_dot, alpha_min)`), which has the same effect without a second tuning constant.

use super::super_twisting::sign;
use super::ControlError;
use crate::Vector6;

/// Parameters of the adaptive law, one value per DOF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adaptation {
    /// epsilon in beta = 2 epsilon alpha + lambda + 4 epsilon² (paper: 0.01).
    pub epsilon: Vector6,
    /// lambda in beta (paper: 0.1).
    pub lambda: Vector6,
    /// gamma1 in the adaptation rate omega1 sqrt(gamma1/2) (paper: 0.1).
    pub gamma1: Vector6,
    /// omega1 in the adaptation rate (paper: 0.01).
    pub omega1: Vector6,
    /// Boundary layer mu on |sigma| (units of sigma: m/s, rad/s): alpha grows outside it, shrinks inside.
    pub mu: Vector6,
    /// Lower bound of alpha.
    pub alpha_min: Vector6,
}

impl Default for Adaptation {
    /// The paper's epsilon, lambda, gamma1, omega1; mu and alpha_min from the tuning (see `control` docs).
    fn default() -> Self {
        Self {
            epsilon: Vector6::from_element(0.01),
            lambda: Vector6::from_element(0.1),
            gamma1: Vector6::from_element(0.1),
            omega1: Vector6::from_element(0.01),
            mu: super::DEFAULT_MU,
            alpha_min: super::DEFAULT_ALPHA_MIN,
        }
    }
}

impl Adaptation {
    /// beta = 2 epsilon alpha + lambda + 4 epsilon² (eq. 17), element-wise.
    pub fn beta(&self, alpha: &Vector6) -> Vector6 {
        Vector6::from_fn(|i, _| {
            let e = self.epsilon[i];
            2.0 * e * alpha[i] + self.lambda[i] + 4.0 * e * e
        })
    }

    /// alpha_dot = omega1 sqrt(gamma1/2) sign(|sigma| − mu), and 0 where alpha is at its floor and would
    /// decrease.
    pub fn alpha_rate(&self, alpha: &Vector6, sigma: &Vector6) -> Vector6 {
        Vector6::from_fn(|i, _| {
            let rate =
                self.omega1[i] * (0.5 * self.gamma1[i]).sqrt() * sign(sigma[i].abs() - self.mu[i]);
            if alpha[i] <= self.alpha_min[i] && rate < 0.0 {
                0.0
            } else {
                rate
            }
        })
    }

    /// alpha after a step h with sigma held (explicit Euler, floored at alpha_min).
    pub fn advance(&self, alpha: &Vector6, sigma: &Vector6, h: f64) -> Vector6 {
        let rate = self.alpha_rate(alpha, sigma);
        Vector6::from_fn(|i, _| (alpha[i] + h * rate[i]).max(self.alpha_min[i]))
    }

    /// Every parameter finite; epsilon, lambda, gamma1, omega1 > 0 (the paper's "arbitrary positive
    /// constants"); mu ≥ 0; alpha_min > 0 (alpha must stay positive for eq. 16 to be a super-twisting law).
    pub fn validate(&self) -> Result<(), ControlError> {
        let positive = [
            ("epsilon", &self.epsilon),
            ("lambda", &self.lambda),
            ("gamma1", &self.gamma1),
            ("omega1", &self.omega1),
            ("alpha_min", &self.alpha_min),
        ];
        for (name, v) in positive {
            if let Some(i) = v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                return Err(ControlError::InvalidParameter {
                    name,
                    index: Some(i),
                    reason: "must be finite and > 0",
                });
            }
        }
        if let Some(i) = self.mu.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
            return Err(ControlError::InvalidParameter {
                name: "mu",
                index: Some(i),
                reason: "must be finite and ≥ 0",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beta_by_hand() {
        let a = Adaptation::default();
        // 2·0.01·3 + 0.1 + 4·0.0001 = 0.06 + 0.1 + 0.0004.
        let b = a.beta(&Vector6::from_element(3.0));
        assert!((b - Vector6::from_element(0.1604)).amax() < 1e-15);
    }

    /// A sigma that is large for 50 s, then inside the boundary layer for 400 s: alpha ramps up at exactly
    /// omega1 sqrt(gamma1/2) (0.01·√0.05 = 2.236e-3 /s with the paper's constants), then down at the same
    /// rate until it sits on alpha_min, and it is never below alpha_min.
    #[test]
    fn alpha_rises_outside_mu_falls_inside_and_never_below_alpha_min() {
        let a = Adaptation {
            mu: Vector6::from_element(0.01),
            alpha_min: Vector6::from_element(0.3),
            ..Default::default()
        };
        let rate = 0.01 * (0.05f64).sqrt();
        let h = 0.01;
        let alpha0 = 0.5;
        let mut alpha = Vector6::from_element(alpha0);
        let mut t: f64 = 0.0;
        let mut k = 0usize;
        while t < 450.0 - 1e-9 {
            let s = if t < 50.0 {
                0.2 * (1.0 + (0.3 * t).sin()) + 0.011
            } else {
                0.009 * (0.7 * t).cos()
            };
            let sigma = Vector6::from_fn(|i, _| if i % 2 == 0 { s } else { -s });
            let next = a.advance(&alpha, &sigma, h);
            for i in 0..6 {
                if t < 50.0 {
                    assert!(next[i] > alpha[i], "alpha must rise while |sigma| > mu");
                } else {
                    assert!(
                        next[i] <= alpha[i],
                        "alpha must not rise while |sigma| < mu"
                    );
                }
                assert!(next[i] >= 0.3, "alpha below alpha_min");
            }
            alpha = next;
            k += 1;
            t = k as f64 * h;
            if (t - 50.0).abs() < 1e-9 {
                assert!((alpha - Vector6::from_element(alpha0 + 50.0 * rate)).amax() < 1e-9);
            }
            if (t - 100.0).abs() < 1e-9 {
                assert!((alpha - Vector6::from_element(alpha0)).amax() < 1e-9);
            }
        }
        // (0.5 + 0.1118 − 0.3) / 2.236e-3 ≈ 139 s after t = 50 s it reaches the floor and stays there.
        assert_eq!(alpha, Vector6::from_element(0.3));
    }

    #[test]
    fn rejects_bad_parameters() {
        let mut a = Adaptation::default();
        assert!(a.validate().is_ok());
        a.lambda[2] = 0.0;
        assert!(matches!(
            a.validate(),
            Err(ControlError::InvalidParameter {
                name: "lambda",
                index: Some(2),
                ..
            })
        ));
        let mut a = Adaptation::default();
        a.mu[5] = f64::NAN;
        assert!(matches!(
            a.validate(),
            Err(ControlError::InvalidParameter {
                name: "mu",
                index: Some(5),
                ..
            })
        ));
    }
}
