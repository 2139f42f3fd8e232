//! Vehicle parameters of the 6-DOF model (paper Section II, eq. 1) and their defaults.
//!
//! The paper gives no vehicle data, so the defaults are the BlueROV2 Heavy of design.md §7 (eight T200
//! thrusters) as identified by Wu (2018, MSc thesis "6-DoF modelling and control of a remotely operated
//! vehicle", Flinders University; the same numbers are in OsloMet-OceanLab/BlueROV2 `BlueRov_m_script.m`).
//! Hydrodynamic coefficients are stored as *positive magnitudes* (Wu writes X_udot = -5.5 etc.); the sign is
//! in the equations of motion, see [`crate::dynamics`].

use alloc::format;
use alloc::string::String;
use core::fmt;

use nalgebra::Vector3;

use crate::{Vector6, THRUSTERS};

/// One thruster: where it sits and which way it pushes (body frame, x forward, y starboard, z down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thruster {
    /// Position r_i of the thruster relative to the body origin CO (m).
    pub position: Vector3<f64>,
    /// Unit direction d_i of the force a positive command produces.
    pub direction: Vector3<f64>,
}

/// Everything eq. (1) needs to know about the vehicle itself (no environment, no initial state).
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleParams {
    /// Dry mass m (kg).
    pub mass: f64,
    /// Weight W = m g (N).
    pub weight: f64,
    /// Buoyancy B = rho g V (N). W < B: the vehicle is slightly positively buoyant.
    pub buoyancy: f64,
    /// Centre of gravity r_g relative to CO, body frame (m).
    pub r_g: Vector3<f64>,
    /// Centre of buoyancy r_b relative to CO, body frame (m).
    pub r_b: Vector3<f64>,
    /// Diagonal (I_x, I_y, I_z) of the inertia dyadic I_g about the centre of gravity (kg m²).
    pub inertia: Vector3<f64>,
    /// Diagonal added mass (-X_udot, -Y_vdot, -Z_wdot, -K_pdot, -M_qdot, -N_rdot), positive
    /// (kg, kg, kg, kg m², kg m², kg m²).
    pub added_mass: Vector6,
    /// Linear damping (-X_u, -Y_v, -Z_w, -K_p, -M_q, -N_r), positive (N s/m, N m s/rad).
    pub linear_damping: Vector6,
    /// Quadratic damping (-X_|u|u, …, -N_|r|r), positive (N s²/m², N m s²/rad²).
    pub quadratic_damping: Vector6,
    /// The eight thrusters, in the order of the thruster configuration matrix columns.
    pub thrusters: [Thruster; THRUSTERS],
    /// Largest forward thrust of one thruster (N).
    pub thrust_max: f64,
    /// Largest reverse thrust of one thruster, negative (N).
    pub thrust_min: f64,
}

impl Default for VehicleParams {
    /// BlueROV2 Heavy, design.md §7.
    ///
    /// Mass, weight, buoyancy, r_g, r_b, inertia, added mass and damping: Wu (2018), identical to
    /// `BlueRov_m_script.m` (m = 11.5 kg, W = 112.8 N, B = 114.8 N, r_g = (0, 0, 0.02) m, r_b = 0,
    /// I = diag(0.16)). Thruster geometry: the positions and directions that reproduce Wu's published
    /// thruster configuration matrix (tested in [`crate::thrusters`]). Thrust limits: Blue Robotics T200
    /// performance data at 16 V (51.4 N forward, 39.9 N reverse).
    fn default() -> Self {
        let s = core::f64::consts::FRAC_1_SQRT_2;
        let horizontal = |x: f64, y: f64, dx: f64, dy: f64| Thruster {
            position: Vector3::new(x, y, 0.085),
            direction: Vector3::new(dx * s, dy * s, 0.0),
        };
        let vertical = |x: f64, y: f64, dz: f64| Thruster {
            position: Vector3::new(x, y, 0.0),
            direction: Vector3::new(0.0, 0.0, dz),
        };
        Self {
            mass: 11.5,
            weight: 112.8,
            buoyancy: 114.8,
            r_g: Vector3::new(0.0, 0.0, 0.02),
            r_b: Vector3::zeros(),
            inertia: Vector3::new(0.16, 0.16, 0.16),
            added_mass: Vector6::new(5.5, 12.7, 14.57, 0.12, 0.12, 0.12),
            linear_damping: Vector6::new(4.03, 6.22, 5.18, 0.07, 0.07, 0.07),
            quadratic_damping: Vector6::new(18.18, 21.66, 36.99, 1.55, 1.55, 1.55),
            thrusters: [
                horizontal(0.156, 0.111, 1.0, -1.0),   // T1 front starboard
                horizontal(0.156, -0.111, 1.0, 1.0),   // T2 front port
                horizontal(-0.156, 0.111, -1.0, -1.0), // T3 rear starboard
                horizontal(-0.156, -0.111, -1.0, 1.0), // T4 rear port
                vertical(0.12, 0.218, -1.0),           // T5
                vertical(0.12, -0.218, 1.0),           // T6
                vertical(-0.12, 0.218, 1.0),           // T7
                vertical(-0.12, -0.218, -1.0),         // T8
            ],
            thrust_max: 51.4,
            thrust_min: -39.9,
        }
    }
}

/// A parameter set that cannot describe a physical vehicle; the message names the parameter.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParameterError(pub String);

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl core::error::Error for ParameterError {}

/// Largest accepted deviation of a thruster direction's length from 1 (Wu's TCM prints 0.707 for 1/√2).
pub const DIRECTION_NORM_TOLERANCE: f64 = 1e-3;

impl VehicleParams {
    /// Checks that the parameters describe a physical vehicle: finite numbers, positive mass and inertia,
    /// non-negative added mass and damping, unit thruster directions, thrust_min ≤ 0 ≤ thrust_max.
    /// Nothing is corrected silently: the first violation is reported.
    pub fn validate(&self) -> Result<(), ParameterError> {
        let err = |msg: String| Err(ParameterError(msg));
        if !(self.mass.is_finite() && self.mass > 0.0) {
            return err(format!("mass must be finite and > 0 kg, got {}", self.mass));
        }
        for (name, value) in [("weight", self.weight), ("buoyancy", self.buoyancy)] {
            if !(value.is_finite() && value >= 0.0) {
                return err(format!("{name} must be finite and >= 0 N, got {value}"));
            }
        }
        for (name, v) in [("r_g", &self.r_g), ("r_b", &self.r_b)] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return err(format!("{name}[{}] must be finite, got {}", i + 1, v[i]));
            }
        }
        if let Some(i) = self
            .inertia
            .iter()
            .position(|x| !(x.is_finite() && *x > 0.0))
        {
            return err(format!(
                "inertia[{}] must be finite and > 0 kg m^2, got {}",
                i + 1,
                self.inertia[i]
            ));
        }
        for (name, v) in [
            ("added_mass", &self.added_mass),
            ("linear_damping", &self.linear_damping),
            ("quadratic_damping", &self.quadratic_damping),
        ] {
            if let Some(i) = v.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
                return err(format!(
                    "{name}[{}] must be finite and >= 0 (a positive magnitude), got {}",
                    i + 1,
                    v[i]
                ));
            }
        }
        for (k, t) in self.thrusters.iter().enumerate() {
            if let Some(i) = t.position.iter().position(|x| !x.is_finite()) {
                return err(format!(
                    "thruster_position[{},{}] must be finite, got {}",
                    k + 1,
                    i + 1,
                    t.position[i]
                ));
            }
            let norm = t.direction.norm();
            if !norm.is_finite() || (norm - 1.0).abs() > DIRECTION_NORM_TOLERANCE {
                return err(format!(
                    "thruster_direction[{},1..3] must be a unit vector (|d| within {DIRECTION_NORM_TOLERANCE} of 1), got |d| = {norm}",
                    k + 1
                ));
            }
        }
        if !(self.thrust_max.is_finite() && self.thrust_max >= 0.0) {
            return err(format!(
                "thrust_max must be finite and >= 0 N, got {}",
                self.thrust_max
            ));
        }
        if !(self.thrust_min.is_finite() && self.thrust_min <= 0.0) {
            return err(format!(
                "thrust_min must be finite and <= 0 N, got {}",
                self.thrust_min
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_match_design_section_7() {
        let p = VehicleParams::default();
        p.validate().unwrap();
        // W = m g with g = 9.81 to Wu's printed precision (11.5 * 9.81 = 112.815).
        assert!((p.weight - p.mass * 9.81).abs() < 0.02);
        assert_eq!(p.thrusters[4].position, Vector3::new(0.12, 0.218, 0.0));
        assert_eq!(p.thrusters[7].direction, Vector3::new(0.0, 0.0, -1.0));
    }

    #[test]
    fn validate_names_the_offending_parameter() {
        let mut p = VehicleParams::default();
        p.inertia[1] = 0.0;
        assert!(p.validate().unwrap_err().0.contains("inertia[2]"));
        let mut p = VehicleParams::default();
        p.thrusters[2].direction *= 2.0;
        assert!(p.validate().unwrap_err().0.contains("thruster_direction[3"));
        let mut p = VehicleParams::default();
        p.quadratic_damping[5] = f64::NAN;
        assert!(p.validate().unwrap_err().0.contains("quadratic_damping[6]"));
        let p = VehicleParams {
            thrust_min: 1.0,
            ..Default::default()
        };
        assert!(p.validate().unwrap_err().0.contains("thrust_min"));
    }
}
