//! Thrust allocation (design.md §6): f = B⁺ tau with the pseudo-inverse of the *nominal* thruster
//! configuration matrix B (computed once), then each command limited to the thruster's range.
//!
//! B⁺ = Bᵀ(BBᵀ)⁻¹ gives the minimum-norm thrust vector that produces tau exactly when no thruster
//! saturates. The limit is the physics of the actuator: a T200 cannot push harder than `thrust_max` or pull
//! harder than `thrust_min`, and the plant applies the same limit, so sending a larger command would only hide
//! from the FMU's user what the thruster will actually do. Saturation is reported (`Allocated::saturated`),
//! not hidden. The allocation knows nothing of a thruster fault: a failed thruster's share of tau is simply
//! lost, and the feedback loop has to make up for it (as in the paper).

use crate::control::ControlError;
use crate::dynamics::Vehicle;
use crate::thrusters::saturate;
use crate::{Vector6, THRUSTERS};
use nalgebra::SMatrix;

/// The allocation of one generalised force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocated {
    /// Commanded thrusts, within [thrust_min, thrust_max] (N).
    pub thrust: [f64; THRUSTERS],
    /// Which thrusters B⁺ tau would have driven beyond their limits.
    pub saturated: [bool; THRUSTERS],
}

/// B⁺ of the nominal vehicle and the thrust limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustAllocation {
    b_pinv: SMatrix<f64, THRUSTERS, 6>,
    thrust_min: f64,
    thrust_max: f64,
}

impl ThrustAllocation {
    /// B⁺ of the vehicle's configuration matrix B, and its thrust limits. Fails if B does not have full row
    /// rank (the thrusters cannot produce every generalised force) or the thrust range is empty.
    pub fn new(vehicle: &Vehicle) -> Result<Self, ControlError> {
        let params = &vehicle.params;
        if !(params.thrust_min.is_finite() && params.thrust_max.is_finite())
            || params.thrust_min >= params.thrust_max
        {
            return Err(ControlError::InvalidParameter {
                name: "thrust_min/thrust_max",
                index: None,
                reason: "must be finite with thrust_min < thrust_max",
            });
        }
        let b = vehicle.configuration;
        let bbt = b * b.transpose();
        // Full row rank <=> BBᵀ positive definite; compare its smallest eigenvalue with its largest so the
        // test does not depend on the units of the moment rows.
        let eig = bbt.symmetric_eigenvalues();
        let (lo, hi) = (eig.min(), eig.max());
        if lo.is_nan() || lo <= 1e-10 * hi {
            return Err(ControlError::InvalidParameter {
                name: "thruster_position/thruster_direction",
                index: None,
                reason: "the thruster configuration matrix B is rank deficient: some generalised force cannot be produced",
            });
        }
        let bbt_inv = bbt.try_inverse().ok_or(ControlError::InvalidParameter {
            name: "thruster_position/thruster_direction",
            index: None,
            reason: "B Bᵀ is singular",
        })?;
        Ok(Self {
            b_pinv: b.transpose() * bbt_inv,
            thrust_min: params.thrust_min,
            thrust_max: params.thrust_max,
        })
    }

    /// B⁺ (8×6).
    pub fn pseudo_inverse(&self) -> &SMatrix<f64, THRUSTERS, 6> {
        &self.b_pinv
    }

    /// f = clamp(B⁺ tau, thrust_min, thrust_max), element-wise.
    pub fn allocate(&self, tau: &Vector6) -> Allocated {
        let f = self.b_pinv * tau;
        let mut saturated = [false; THRUSTERS];
        let thrust = core::array::from_fn(|i| {
            saturated[i] = f[i] > self.thrust_max || f[i] < self.thrust_min;
            saturate(f[i], self.thrust_min, self.thrust_max)
        });
        Allocated { thrust, saturated }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::VehicleParams;
    use crate::thrusters::{configuration_matrix, generalized_force};

    fn vehicle(p: VehicleParams) -> Vehicle {
        Vehicle::new(p).unwrap()
    }

    #[test]
    fn pseudo_inverse_matches_svd_and_reproduces_tau() {
        let p = VehicleParams::default();
        let alloc = ThrustAllocation::new(&vehicle(p.clone())).unwrap();
        let b = configuration_matrix(&p);
        // Second implementation: nalgebra's SVD-based pseudo-inverse.
        let svd_pinv = b.pseudo_inverse(1e-12).unwrap();
        assert!((alloc.pseudo_inverse() - svd_pinv).amax() < 1e-10);
        assert!((b * alloc.pseudo_inverse() - crate::Matrix6::identity()).amax() < 1e-12);
        // A small force is produced exactly, without saturation.
        let tau = Vector6::new(10.0, -5.0, 8.0, 0.5, -0.4, 1.0);
        let a = alloc.allocate(&tau);
        assert!(a.saturated.iter().all(|s| !s));
        assert!((generalized_force(&b, &a.thrust) - tau).amax() < 1e-10);
    }

    #[test]
    fn pure_heave_uses_only_the_vertical_thrusters() {
        // By symmetry of the BlueROV2 Heavy layout, a pure heave force is shared equally by T5..T8 with the
        // sign of each one's direction (z = −1, +1, +1, −1): f = ±Z/4, and T1..T4 stay idle.
        let p = VehicleParams::default();
        let alloc = ThrustAllocation::new(&vehicle(p.clone())).unwrap();
        let a = alloc.allocate(&Vector6::new(0.0, 0.0, 40.0, 0.0, 0.0, 0.0));
        let expected = [0.0, 0.0, 0.0, 0.0, -10.0, 10.0, 10.0, -10.0];
        for (i, (f, e)) in a.thrust.iter().zip(expected).enumerate() {
            assert!((f - e).abs() < 1e-9, "thruster {}: {f}", i + 1);
        }
    }

    #[test]
    fn clamps_to_the_thrust_range_and_reports_it() {
        let p = VehicleParams::default();
        let alloc = ThrustAllocation::new(&vehicle(p.clone())).unwrap();
        let tau = Vector6::new(0.0, 0.0, 400.0, 0.0, 0.0, 0.0); // ±100 N on T5..T8
        let a = alloc.allocate(&tau);
        assert_eq!(a.thrust[4], p.thrust_min);
        assert_eq!(a.thrust[5], p.thrust_max);
        assert_eq!(
            a.saturated,
            [false, false, false, false, true, true, true, true]
        );
    }

    #[test]
    fn rejects_a_configuration_that_cannot_produce_every_force() {
        let mut p = VehicleParams::default();
        for t in p.thrusters.iter_mut() {
            t.direction = nalgebra::Vector3::new(0.0, 0.0, 1.0);
        }
        assert!(ThrustAllocation::new(&vehicle(p)).is_err());
        let p = VehicleParams {
            thrust_min: 0.0,
            thrust_max: 0.0,
            ..Default::default()
        };
        assert!(ThrustAllocation::new(&vehicle(p)).is_err());
    }
}
