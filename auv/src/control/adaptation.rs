//! Gain adaptation of the ABSTSMC (eqs. 17, 27, 28), per degree of freedom:
//!
//! alpha_dot = omega1 sqrt(gamma1 / 2) sign(|sigma| − mu)  while alpha > alpha_min,
//! beta = 2 epsilon alpha + lambda + 4 epsilon².
//!
//! **mu = 0 (the default) is the paper's law as printed** (eqs. 17 and 27): alpha_dot = omega1 sqrt(gamma1/2)
//! while sigma ≠ 0 and 0 when sigma = 0 — sign(|sigma|) is exactly that. With a sampled sigma that is never
//! exactly zero, alpha then only grows, at omega1 sqrt(gamma1/2) (2.236e-3 /s with the paper's constants).
//!
//! **mu > 0** is the form of Shtessel, Taleb & Plestan, "A novel adaptive-gain supertwisting sliding mode
//! controller: methodology and application", Automatica 48(5), 2012 (design.md §6), an option: inside the
//! boundary layer |sigma| < mu alpha decreases, so the gain settles at the smallest value that keeps
//! |sigma| ≈ mu. alpha never goes below alpha_min: where Shtessel et al. switch to a small positive rate at
//! alpha ≤ alpha_min, the sampled update here simply stops at the floor (`max(alpha + h alpha_dot,
//! alpha_min)`), which has the same effect without a second tuning constant. With mu = 0 alpha never
//! decreases and alpha_min plays no part.
//!
//! beta is not integrated separately (the paper's beta_dot of eq. 27 with omega2, gamma2): with epsilon tied to
//! them by eq. (28), beta = 2 epsilon alpha + lambda + 4 epsilon² follows alpha algebraically, as in
//! Shtessel et al., so omega2 and gamma2 never need values of their own.
//!
//! Eq. (24) bounds alpha from below for the finite-time convergence of sigma:
//! alpha > [epsilon delta + (lambda + 4 epsilon²)(2 epsilon + delta) + epsilon] / lambda, with delta the unknown
//! bound of |d_i| ≤ delta |sigma_i|^½; [`Adaptation::finite_time_bound`] gives it, and
//! [`Adaptation::below_finite_time_bound`] lists the gains below its delta = 0 value (the smallest it can be).

use alloc::vec::Vec;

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
    /// 0 (the default) is the paper's law: alpha grows while sigma ≠ 0.
    pub mu: Vector6,
    /// Lower bound of alpha (only reached when mu > 0).
    pub alpha_min: Vector6,
}

/// Which adaptive law a set of [`Adaptation`] parameters is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AdaptiveLaw {
    /// mu = 0 in every DOF: eq. (17) as printed, alpha grows while sigma ≠ 0.
    Paper,
    /// mu > 0 in at least one DOF: the boundary-layer form of Shtessel, Taleb & Plestan (2012).
    BoundaryLayer,
}

/// One gain below the delta = 0 value of eq. (24).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BelowBound {
    /// `alpha0` or `alpha_min`.
    pub name: &'static str,
    /// 0-based DOF.
    pub index: usize,
    pub value: f64,
    /// The eq. (24) bound with delta = 0.
    pub bound: f64,
}

impl core::fmt::Display for BelowBound {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{}[{}] = {} is below the finite-time bound of eq. (24), {:.6} (with delta = 0, its smallest \
             value: [epsilon delta + (lambda + 4 epsilon^2)(2 epsilon + delta) + epsilon] / lambda)",
            self.name,
            self.index + 1,
            self.value,
            self.bound
        )
    }
}

impl Default for Adaptation {
    /// The paper's epsilon, lambda, gamma1, omega1 and its law (mu = 0); alpha_min = 0.1 for the mu > 0 option.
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
    /// The paper's law (all mu = 0) or the boundary-layer form.
    pub fn law(&self) -> AdaptiveLaw {
        if self.mu.iter().all(|m| *m == 0.0) {
            AdaptiveLaw::Paper
        } else {
            AdaptiveLaw::BoundaryLayer
        }
    }

    /// The right-hand side of eq. (24) per DOF for a perturbation bound delta ≥ 0:
    /// [epsilon delta + (lambda + 4 epsilon²)(2 epsilon + delta) + epsilon] / lambda.
    pub fn finite_time_bound(&self, delta: f64) -> Vector6 {
        Vector6::from_fn(|i, _| {
            let (e, l) = (self.epsilon[i], self.lambda[i]);
            (e * delta + (l + 4.0 * e * e) * (2.0 * e + delta) + e) / l
        })
    }

    /// The gains alpha can take that are below eq. (24) with delta = 0 (any delta > 0 raises the bound):
    /// `alpha0`, and `alpha_min` where alpha can fall to it (mu > 0 in that DOF).
    pub fn below_finite_time_bound(&self, alpha0: &Vector6) -> Vec<BelowBound> {
        let bound = self.finite_time_bound(0.0);
        let mut out = Vec::new();
        for i in 0..6 {
            if alpha0[i] <= bound[i] {
                out.push(BelowBound {
                    name: "alpha0",
                    index: i,
                    value: alpha0[i],
                    bound: bound[i],
                });
            }
        }
        for i in 0..6 {
            if self.mu[i] > 0.0 && self.alpha_min[i] <= bound[i] {
                out.push(BelowBound {
                    name: "alpha_min",
                    index: i,
                    value: self.alpha_min[i],
                    bound: bound[i],
                });
            }
        }
        out
    }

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
            let rate = self.omega1[i]
                * libm::sqrt(0.5 * self.gamma1[i])
                * sign(sigma[i].abs() - self.mu[i]);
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
#[allow(clippy::disallowed_methods)] // std's libm: an independent implementation to compare against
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

    /// Eq. (24) by hand with the paper's epsilon = 0.01, lambda = 0.1: delta = 0 gives
    /// ((0.1 + 0.0004)(0.02) + 0.01) / 0.1 = (0.002008 + 0.01) / 0.1 = 0.12008; delta = 1 gives
    /// (0.01 + 0.1004 · 1.02 + 0.01) / 0.1 = 1.22408.
    #[test]
    fn finite_time_bound_by_hand() {
        let a = Adaptation::default();
        assert!((a.finite_time_bound(0.0) - Vector6::from_element(0.12008)).amax() < 1e-15);
        assert!((a.finite_time_bound(1.0) - Vector6::from_element(1.22408)).amax() < 1e-14);
        // alpha0 = 1 is above it; alpha_min = 0.1 is below, but only matters where mu > 0.
        assert!(a
            .below_finite_time_bound(&Vector6::from_element(1.0))
            .is_empty());
        let with_mu = Adaptation {
            mu: Vector6::new(0.01, 0.0, 0.0, 0.0, 0.0, 0.0),
            ..a
        };
        let below = with_mu.below_finite_time_bound(&Vector6::new(1.0, 0.1, 1.0, 1.0, 1.0, 1.0));
        let found: Vec<(&str, usize)> = below.iter().map(|b| (b.name, b.index)).collect();
        assert_eq!(found, [("alpha0", 1), ("alpha_min", 0)]);
        assert!((below[1].bound - 0.12008).abs() < 1e-15 && below[1].value == 0.1);
        assert!(below[1].to_string().contains("alpha_min[1] = 0.1"));
    }

    /// The default is the paper's eq. (17): alpha grows by exactly h omega1 sqrt(gamma1/2) per step for any
    /// sigma ≠ 0, however small or of either sign, and stays put at sigma = 0.
    #[test]
    fn default_is_the_papers_law() {
        let a = Adaptation::default();
        assert_eq!(a.law(), AdaptiveLaw::Paper);
        let rate = 0.01 * (0.1f64 / 2.0).sqrt();
        let alpha = Vector6::from_element(1.0);
        let sigma = Vector6::new(1e-300, -1e-12, 0.5, -3.0, 0.0, -0.0);
        let next = a.advance(&alpha, &sigma, 0.01);
        for i in 0..4 {
            assert!(
                (next[i] - (1.0 + 0.01 * rate)).abs() < 1e-16,
                "DOF {i}: {}",
                next[i]
            );
        }
        assert_eq!((next[4], next[5]), (1.0, 1.0));
        let option = Adaptation {
            mu: Vector6::from_element(0.01),
            ..a
        };
        assert_eq!(option.law(), AdaptiveLaw::BoundaryLayer);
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
