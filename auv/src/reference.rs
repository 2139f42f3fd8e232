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

/// How the paper's spiral, written in a z-up frame (z_d0 = −0.2 m, w_d = −0.06 m/s: a descent), is
/// placed in our NED frame. The two differ by the sense of the turn: the same motion or its mirror image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpiralMapping {
    /// z only is flipped; x_d, y_d, psi_d keep the paper's printed formulas (the default): the paper's
    /// Figs. 4–5 curves of x, y, psi are ours one to one. A reflection: the vehicle flies the mirror image
    /// of the paper's (z-up, right-handed) motion.
    #[default]
    ReflectZ,
    /// A rotation by 180° about the x axis (x, y, z, psi) → (x, −y, −z, −psi), the proper change from a
    /// right-handed z-up frame to NED: the same physical motion as the paper's, with y_d and psi_d negated
    /// against its formulas. Equal to `ReflectZ` with r_d → −r_d.
    RotateX,
}

/// The 3D spiral of Section IV, in NED (design.md §1: a descent, so z_d0 = +0.2 m and w_d = +0.06 m/s):
/// x_d = x_d0 + U_d (1 − cos psi_d), y_d = y_d0 + U_d sin psi_d, z_d = z_d0 + w_d t,
/// phi_d = phi_d0, theta_d = theta_d0, psi_d = psi_d0 + s r_d t, with s = +1 for
/// [`SpiralMapping::ReflectZ`] and −1 for [`SpiralMapping::RotateX`]. U_d, w_d, r_d and eta_d0 are NED values.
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
    /// How the paper's z-up curve is mapped to NED.
    pub mapping: SpiralMapping,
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
            mapping: SpiralMapping::ReflectZ,
        }
    }
}

impl Reference for Spiral {
    fn at(&self, t: f64) -> ReferencePoint {
        let e0 = &self.eta0;
        let r = match self.mapping {
            SpiralMapping::ReflectZ => self.r_d,
            SpiralMapping::RotateX => -self.r_d,
        };
        let psi = e0[5] + r * t;
        let (s, c) = libm::sincos(psi);
        let u = self.u_d;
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
#[allow(clippy::disallowed_methods)] // std's libm: an independent implementation to compare against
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
            mapping: SpiralMapping::ReflectZ,
        };
        let rotated = Spiral {
            mapping: SpiralMapping::RotateX,
            ..spiral
        };
        let dt = 1e-4;
        for (spiral, &t) in [spiral, rotated]
            .iter()
            .flat_map(|s| [0.0, 0.7, 13.0, 91.3, 179.9].iter().map(move |t| (s, t)))
        {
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

    /// The rotation mapping against the paper's z-up formulas rotated by hand: the paper's curve (U_d = 4,
    /// w_d = −0.06, r_d = 0.2, z_d0 = −0.2, up) is p(t) = (4 (1 − cos 0.2t), 4 sin 0.2t, −0.2 − 0.06t) with
    /// psi = 0.2t; a 180° rotation about x maps (x, y, z, psi) to (x, −y, −z, −psi). The default mapping
    /// only flips z.
    #[test]
    fn mappings_against_the_papers_z_up_spiral() {
        let rotated = Spiral {
            mapping: SpiralMapping::RotateX,
            ..Spiral::default()
        };
        let reflected = Spiral::default();
        for t in [0.0f64, 3.3, 7.853981633974483, 61.0, 180.0] {
            let (x, y, z, psi) = (
                4.0 * (1.0 - (0.2 * t).cos()),
                4.0 * (0.2 * t).sin(),
                -0.2 - 0.06 * t,
                0.2 * t,
            );
            let want_rot = Vector6::new(x, -y, -z, 0.0, 0.0, -psi);
            let want_ref = Vector6::new(x, y, -z, 0.0, 0.0, psi);
            assert!((rotated.at(t).eta - want_rot).amax() < 1e-12, "t = {t}");
            assert!((reflected.at(t).eta - want_ref).amax() < 1e-12, "t = {t}");
            // Velocities rotate the same way: (ẋ, −ẏ, −ż, −psi_dot).
            let v = Vector6::new(
                0.8 * (0.2 * t).sin(),
                -0.8 * (0.2 * t).cos(),
                0.06,
                0.0,
                0.0,
                -0.2,
            );
            assert!((rotated.at(t).eta_dot - v).amax() < 1e-12, "t = {t}");
        }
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
