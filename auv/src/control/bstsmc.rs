//! The backstepping part of the BSTSMC, eqs. (6)–(15), with diagonal K1, K2, K3 (one gain per DOF):
//!
//! z1 = eta − eta_d (orientation components wrapped to (−pi, pi], design.md §1)        (6)
//! alpha_virtual = −K1 z1 + eta_d_dot                                                  (7)
//! z2 = eta_dot − alpha_virtual                                                        (8)
//! sigma = K2 z1 + z2                                                                  (10)
//! u_nc = b⁻¹ [−K3 sigma − K2⁻¹ z2 − K2 z1 − a(x) + alpha_virtual_dot]                 (15)
//!
//! alpha_virtual_dot is exact and needs no acceleration measurement: differentiating (7),
//! alpha_virtual_dot = −K1 z1_dot + eta_d_ddot with z1_dot = eta_dot − eta_d_dot (the wrap of the angle
//! errors has derivative 1 away from ±pi). Using z1_dot = −K1 z1 + z2 from (9) gives the same value, since
//! z2 − K1 z1 = eta_dot − eta_d_dot identically.
//!
//! Note on (15) as printed: with it, sigma_dot = K2 z1_dot − K3 sigma − K2⁻¹ z2 − K2 z1 + d + b u_sc, not the
//! paper's (18) (which drops K2 z1_dot − K2 z1). Per DOF, with the switching term and d left out, the error
//! dynamics are z1_dot = −(k1 + k2) z1 + sigma, sigma_dot = c z1 + e sigma with c = 1 − k2 − k2(k1 + k2),
//! e = k2 − k3 − 1/k2, whose characteristic polynomial s² + (k1 + k3 + 1/k2) s + (k1 + k2) k3 + k1/k2 + k2
//! is Hurwitz for every positive k1, k2, k3: the printed law is stable, we implement it unchanged.

use crate::angles::wrap_to_pi;
use crate::reference::ReferencePoint;
use crate::Vector6;

use super::ControlError;

/// The diagonals of K1, K2, K3 (1/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BacksteppingGains {
    /// K1 of eq. (7): bandwidth of the virtual velocity loop.
    pub k1: Vector6,
    /// K2 of eq. (10): slope of the sliding surface.
    pub k2: Vector6,
    /// K3 of eq. (15): linear reaching gain on sigma.
    pub k3: Vector6,
}

impl BacksteppingGains {
    /// Every gain finite and > 0 (the paper: K1 positive definite, K2 and K3 positive diagonals).
    pub fn validate(&self) -> Result<(), ControlError> {
        for (name, v) in [("K1", &self.k1), ("K2", &self.k2), ("K3", &self.k3)] {
            if let Some(i) = v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                return Err(ControlError::InvalidParameter {
                    name,
                    index: Some(i),
                    reason: "must be finite and > 0",
                });
            }
        }
        Ok(())
    }
}

/// z1, z2, sigma and the virtual control of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingErrors {
    /// z1 = eta − eta_d, angles wrapped (eq. 6).
    pub z1: Vector6,
    /// alpha_virtual (eq. 7).
    pub alpha_virtual: Vector6,
    /// d alpha_virtual / dt (see the module docs).
    pub alpha_virtual_dot: Vector6,
    /// z2 = eta_dot − alpha_virtual (eq. 8).
    pub z2: Vector6,
    /// sigma = K2 z1 + z2 (eq. 10).
    pub sigma: Vector6,
}

/// z1 of eq. (6): position errors as they are, orientation errors as smallest signed angles.
pub fn pose_error(eta: &Vector6, eta_d: &Vector6) -> Vector6 {
    Vector6::from_fn(|i, _| {
        if i < 3 {
            eta[i] - eta_d[i]
        } else {
            wrap_to_pi(eta[i] - eta_d[i])
        }
    })
}

/// Eqs. (6)–(10) for measured eta, eta_dot = J(eta) nu and the reference at the same instant.
pub fn tracking_errors(
    eta: &Vector6,
    eta_dot: &Vector6,
    reference: &ReferencePoint,
    gains: &BacksteppingGains,
) -> TrackingErrors {
    let z1 = pose_error(eta, &reference.eta);
    let alpha_virtual = -gains.k1.component_mul(&z1) + reference.eta_dot;
    let z1_dot = eta_dot - reference.eta_dot;
    let alpha_virtual_dot = -gains.k1.component_mul(&z1_dot) + reference.eta_ddot;
    let z2 = eta_dot - alpha_virtual;
    let sigma = gains.k2.component_mul(&z1) + z2;
    TrackingErrors {
        z1,
        alpha_virtual,
        alpha_virtual_dot,
        z2,
        sigma,
    }
}

/// The bracket of (15) without −a(x): −K3 sigma − K2⁻¹ z2 − K2 z1 + alpha_virtual_dot (m/s², rad/s²).
pub fn nominal_acceleration(e: &TrackingErrors, gains: &BacksteppingGains) -> Vector6 {
    -gains.k3.component_mul(&e.sigma)
        - e.z2.component_div(&gains.k2)
        - gains.k2.component_mul(&e.z1)
        + e.alpha_virtual_dot
}

/// The Lyapunov function of eq. (12): V = ½ z1ᵀz1 + ½ sigmaᵀsigma.
pub fn lyapunov(e: &TrackingErrors) -> f64 {
    0.5 * (e.z1.norm_squared() + e.sigma.norm_squared())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn gains() -> BacksteppingGains {
        BacksteppingGains {
            k1: Vector6::from_element(0.5),
            k2: Vector6::new(1.0, 2.0, 1.0, 1.0, 1.0, 4.0),
            k3: Vector6::from_element(3.0),
        }
    }

    #[test]
    fn errors_by_hand_with_wrapped_heading() {
        // Heading 179° vs desired −179°: the error is −2°, not 358°.
        let deg = PI / 180.0;
        let eta = Vector6::new(1.0, 2.0, 3.0, 0.0, 0.0, 179.0 * deg);
        let eta_dot = Vector6::new(0.1, 0.0, 0.0, 0.0, 0.0, 0.2);
        let reference = ReferencePoint {
            eta: Vector6::new(0.5, 2.0, 3.0, 0.0, 0.0, -179.0 * deg),
            eta_dot: Vector6::new(0.3, 0.0, 0.0, 0.0, 0.0, 0.1),
            eta_ddot: Vector6::new(0.01, 0.0, 0.0, 0.0, 0.0, 0.0),
        };
        let e = tracking_errors(&eta, &eta_dot, &reference, &gains());
        assert!((e.z1[0] - 0.5).abs() < 1e-15);
        assert!((e.z1[5] + 2.0 * deg).abs() < 1e-12);
        // x: alpha_v = −0.5·0.5 + 0.3 = 0.05, z2 = 0.1 − 0.05 = 0.05, sigma = 1·0.5 + 0.05 = 0.55,
        // alpha_v_dot = −0.5·(0.1 − 0.3) + 0.01 = 0.11.
        assert!((e.alpha_virtual[0] - 0.05).abs() < 1e-15);
        assert!((e.z2[0] - 0.05).abs() < 1e-15);
        assert!((e.sigma[0] - 0.55).abs() < 1e-15);
        assert!((e.alpha_virtual_dot[0] - 0.11).abs() < 1e-15);
        // psi: z2 = 0.2 − (0.5·2° + 0.1) with the wrapped error; sigma = 4·(−2°) + z2.
        let z2 = 0.2 - (0.5 * 2.0 * deg + 0.1);
        assert!((e.z2[5] - z2).abs() < 1e-12);
        assert!((e.sigma[5] - (-8.0 * deg + z2)).abs() < 1e-12);
        // (15)'s bracket for x: −3·0.55 − 0.05/1 − 1·0.5 + 0.11.
        let w = nominal_acceleration(&e, &gains());
        assert!((w[0] - (-1.65 - 0.05 - 0.5 + 0.11)).abs() < 1e-14);
    }

    /// alpha_virtual_dot against a finite difference of alpha_virtual along a motion with constant eta_ddot.
    #[test]
    fn alpha_virtual_dot_matches_finite_difference() {
        let spiral = crate::reference::Spiral::default();
        use crate::reference::Reference;
        let eta0 = Vector6::new(0.3, -0.2, 0.5, 0.05, -0.03, 0.4);
        let v0 = Vector6::new(0.2, 0.5, 0.0, 0.1, -0.05, 0.25);
        let acc = Vector6::new(0.1, -0.05, 0.02, 0.0, 0.01, -0.02);
        let state = |t: f64| (eta0 + v0 * t + acc * (0.5 * t * t), v0 + acc * t);
        let av = |t: f64| {
            let (eta, eta_dot) = state(t);
            tracking_errors(&eta, &eta_dot, &spiral.at(t), &gains()).alpha_virtual
        };
        let (t, dt) = (3.0, 1e-5);
        let (eta, eta_dot) = state(t);
        let e = tracking_errors(&eta, &eta_dot, &spiral.at(t), &gains());
        let fd = (av(t + dt) - av(t - dt)) / (2.0 * dt);
        assert!(
            (e.alpha_virtual_dot - fd).amax() < 1e-8,
            "{} vs {}",
            e.alpha_virtual_dot,
            fd
        );
    }

    /// The module docs' per-DOF error dynamics of the printed law, checked against the code: on a double
    /// integrator eta_ddot = w (perfect nominal model, no d, no switching term) with w from
    /// [`nominal_acceleration`], a finite difference of sigma equals c z1 + e sigma, and z1_dot equals
    /// −(k1 + k2) z1 + sigma; and the docs' characteristic polynomial (positive coefficients: Hurwitz) is that
    /// of the dynamics the code produces.
    #[test]
    fn printed_law_error_dynamics_match_the_derivation() {
        let reference = ReferencePoint {
            eta: Vector6::zeros(),
            eta_dot: Vector6::zeros(),
            eta_ddot: Vector6::zeros(),
        };
        for &(k1, k2, k3) in &[
            (0.5, 1.0, 3.0),
            (2.0, 0.3, 0.1),
            (0.1, 5.0, 0.2),
            (1.0, 1.0, 1.0),
        ] {
            let g = BacksteppingGains {
                k1: Vector6::from_element(k1),
                k2: Vector6::from_element(k2),
                k3: Vector6::from_element(k3),
            };
            let eta = Vector6::new(0.3, -0.2, 0.1, 0.05, -0.1, 0.2);
            let eta_dot = Vector6::new(-0.1, 0.4, 0.2, 0.0, 0.3, -0.2);
            let e0 = tracking_errors(&eta, &eta_dot, &reference, &g);
            let w = nominal_acceleration(&e0, &g);
            let dt = 1e-6;
            let at = |s: f64| {
                tracking_errors(
                    &(eta + eta_dot * s + w * (0.5 * s * s)),
                    &(eta_dot + w * s),
                    &reference,
                    &g,
                )
            };
            let sigma_dot = (at(dt).sigma - at(-dt).sigma) / (2.0 * dt);
            let z1_dot = (at(dt).z1 - at(-dt).z1) / (2.0 * dt);
            let c = 1.0 - k2 - k2 * (k1 + k2);
            let e = k2 - k3 - 1.0 / k2;
            let expected = e0.z1 * c + e0.sigma * e;
            assert!(
                (sigma_dot - expected).amax() < 1e-7,
                "{sigma_dot} vs {expected}"
            );
            assert!((z1_dot - (e0.sigma - e0.z1 * (k1 + k2))).amax() < 1e-7);
            // The characteristic polynomial s² + a1 s + a0 of the module docs, against the matrix the
            // code's own error dynamics measure: with (z1, sigma) of DOFs 0 and 1 as two columns,
            // A = [ż1; σ̇] · [z1; σ]⁻¹ from the finite differences; a1 = −trace A, a0 = det A.
            let columns = |x: &Vector6, y: &Vector6| nalgebra::Matrix2::new(x[0], x[1], y[0], y[1]);
            let measured = columns(&z1_dot, &sigma_dot)
                * columns(&e0.z1, &e0.sigma)
                    .try_inverse()
                    .expect("independent DOFs");
            let (a1, a0) = (k1 + k3 + 1.0 / k2, (k1 + k2) * k3 + k1 / k2 + k2);
            assert!(
                (-measured.trace() - a1).abs() < 1e-6,
                "{measured} vs a1 = {a1}"
            );
            assert!(
                (measured.determinant() - a0).abs() < 1e-6,
                "{measured} vs a0 = {a0}"
            );
        }
    }
}
