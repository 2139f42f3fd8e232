//! Reference trajectories eta_d(t) with analytic first and second derivatives (Section IV).
//!
//! The backstepping law needs eta_d, eta_d_dot (eq. 7) and eta_d_ddot (the derivative of alpha_virtual), so
//! every reference provides all three in closed form — no numerical differentiation inside the controller.

use crate::control::ControlError;
use crate::Vector6;

/// eta_d and its first two time derivatives at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferencePoint {
    /// Desired pose `[x, y, z, phi, theta, psi]` (m, rad); psi is continuous, not wrapped.
    pub eta: Vector6,
    /// d eta_d / dt (m/s, rad/s).
    pub eta_dot: Vector6,
    /// d² eta_d / dt² (m/s², rad/s²).
    pub eta_ddot: Vector6,
}

/// A desired trajectory in the NED earth frame.
pub trait Reference {
    /// eta_d(t), eta_d_dot(t), eta_d_ddot(t).
    fn at(&self, t: f64) -> ReferencePoint;
}

/// The 3D spiral of Section IV, in NED (design.md §1: a descent, so z_d0 = +0.2 m and w_d = +0.06 m/s):
/// x_d = x_d0 + U_d (1 − cos psi_d), y_d = y_d0 + U_d sin psi_d, z_d = z_d0 + w_d t,
/// phi_d = phi_d0, theta_d = theta_d0, psi_d = psi_d0 + r_d t.
///
/// The paper writes phi_d = theta_d = 0; the constants `eta0[3]`, `eta0[4]` (zero by default) generalise it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spiral {
    /// `U_d`: radius of the horizontal circle (m). The paper calls it U_d although it is a length.
    pub u_d: f64,
    /// `w_d`: vertical speed (m/s), positive = descending in NED.
    pub w_d: f64,
    /// `r_d`: yaw rate (rad/s).
    pub r_d: f64,
    /// `eta_d0`: the spiral's value at t = 0.
    pub eta0: Vector6,
}

impl Default for Spiral {
    /// The paper's spiral in NED (design.md §4): U_d = 4 m, w_d = 0.06 m/s, r_d = 0.2 rad/s,
    /// eta_d0 = (0, 0, 0.2, 0, 0, 0).
    fn default() -> Self {
        Self {
            u_d: 4.0,
            w_d: 0.06,
            r_d: 0.2,
            eta0: Vector6::new(0.0, 0.0, 0.2, 0.0, 0.0, 0.0),
        }
    }
}

impl Reference for Spiral {
    fn at(&self, t: f64) -> ReferencePoint {
        let e0 = &self.eta0;
        let psi = e0[5] + self.r_d * t;
        let (s, c) = psi.sin_cos();
        let (u, r) = (self.u_d, self.r_d);
        ReferencePoint {
            eta: Vector6::new(
                e0[0] + u * (1.0 - c),
                e0[1] + u * s,
                e0[2] + self.w_d * t,
                e0[3],
                e0[4],
                psi,
            ),
            eta_dot: Vector6::new(u * r * s, u * r * c, self.w_d, 0.0, 0.0, r),
            eta_ddot: Vector6::new(u * r * r * c, -u * r * r * s, 0.0, 0.0, 0.0, 0.0),
        }
    }
}

/// Station keeping: eta_d(t) = eta_d0, with zero derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    /// The pose to hold (m, rad).
    pub eta0: Vector6,
}

impl Reference for Hold {
    fn at(&self, _t: f64) -> ReferencePoint {
        ReferencePoint {
            eta: self.eta0,
            eta_dot: Vector6::zeros(),
            eta_ddot: Vector6::zeros(),
        }
    }
}

/// The references a controller can be configured with (the FMU's `trajectory` enumeration: 1 = spiral,
/// 2 = hold). An enum rather than a trait object so that a controller stays `Copy`-able state for FMU
/// get/set-state and needs no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Trajectory {
    Spiral(Spiral),
    Hold(Hold),
}

impl Default for Trajectory {
    fn default() -> Self {
        Trajectory::Spiral(Spiral::default())
    }
}

impl Trajectory {
    /// Every parameter finite (U_d, w_d, r_d may have any sign: a negative r_d turns the other way).
    pub fn validate(&self) -> Result<(), ControlError> {
        let (scalars, eta0): (&[(&'static str, f64)], &Vector6) = match self {
            Trajectory::Spiral(s) => (&[("U_d", s.u_d), ("w_d", s.w_d), ("r_d", s.r_d)], &s.eta0),
            Trajectory::Hold(h) => (&[], &h.eta0),
        };
        for &(name, x) in scalars {
            if !x.is_finite() {
                return Err(ControlError::InvalidParameter {
                    name,
                    index: None,
                    reason: "must be finite",
                });
            }
        }
        match eta0.iter().position(|x| !x.is_finite()) {
            Some(index) => Err(ControlError::InvalidParameter {
                name: "eta_d0",
                index: Some(index),
                reason: "must be finite",
            }),
            None => Ok(()),
        }
    }
}

impl Reference for Trajectory {
    fn at(&self, t: f64) -> ReferencePoint {
        match self {
            Trajectory::Spiral(s) => s.at(t),
            Trajectory::Hold(h) => h.at(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of `f` at t with step dt: (f(t+dt) − f(t−dt)) / 2dt, error O(dt²).
    fn central_difference(f: impl Fn(f64) -> Vector6, t: f64, dt: f64) -> Vector6 {
        (f(t + dt) - f(t - dt)) / (2.0 * dt)
    }

    #[test]
    fn spiral_derivatives_match_finite_differences() {
        let spiral = Spiral {
            u_d: 4.0,
            w_d: 0.06,
            r_d: 0.2,
            eta0: Vector6::new(1.0, -2.0, 0.2, 0.1, -0.05, 0.3),
        };
        let dt = 1e-4;
        for &t in &[0.0, 0.7, 13.0, 91.3, 179.9] {
            let p = spiral.at(t);
            let d1 = central_difference(|s| spiral.at(s).eta, t, dt);
            let d2 = central_difference(|s| spiral.at(s).eta_dot, t, dt);
            // Truncation error ≈ |f'''| dt² / 6 ≤ U r³ dt²/6 ≈ 5e-11; rounding ≈ 1e-16·|f|/dt ≈ 1e-11.
            assert!(
                (p.eta_dot - d1).amax() < 1e-8,
                "t = {t}: eta_dot {p:?} vs fd {d1:?}"
            );
            assert!(
                (p.eta_ddot - d2).amax() < 1e-8,
                "t = {t}: eta_ddot vs fd {d2:?}"
            );
        }
    }

    #[test]
    fn spiral_matches_the_papers_equations_in_ned() {
        // Hand values for the default spiral: at t = 0 the vehicle's reference is eta_d0 and moves east at
        // U_d r_d = 0.8 m/s; a quarter turn later (psi = pi/2, t = 7.854 s) x = U_d, y = U_d.
        let s = Spiral::default();
        let p0 = s.at(0.0);
        assert_eq!(p0.eta, Vector6::new(0.0, 0.0, 0.2, 0.0, 0.0, 0.0));
        assert!((p0.eta_dot - Vector6::new(0.0, 0.8, 0.06, 0.0, 0.0, 0.2)).amax() < 1e-15);
        let tq = std::f64::consts::FRAC_PI_2 / 0.2;
        let pq = s.at(tq);
        assert!((pq.eta[0] - 4.0).abs() < 1e-12 && (pq.eta[1] - 4.0).abs() < 1e-12);
        assert!((pq.eta[2] - (0.2 + 0.06 * tq)).abs() < 1e-12);
        // Centripetal acceleration of the circle, magnitude U_d r_d² = 0.16 m/s², pointing to (U_d, 0).
        assert!((pq.eta_ddot.fixed_rows::<2>(0).norm() - 0.16).abs() < 1e-12);
        assert!((pq.eta_ddot[1] + 0.16).abs() < 1e-12);
    }

    #[test]
    fn hold_is_constant() {
        let eta0 = Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3);
        let r = Trajectory::Hold(Hold { eta0 });
        for t in [0.0, 5.0, 1e4] {
            let p = r.at(t);
            assert_eq!(p.eta, eta0);
            assert_eq!(p.eta_dot, Vector6::zeros());
            assert_eq!(p.eta_ddot, Vector6::zeros());
        }
    }
}
