//! The controller's nominal model of eq. (5) in the paper's earth-frame form (eq. 3):
//!
//! eta_ddot = a(x) + b(x) u + d,  b(x) = M_eta⁻¹ = J M⁻¹,
//! a(x) = M_eta⁻¹ [−C_eta eta_dot − D_eta eta_dot − g_eta + C_A(nu_r) nu_c + D(nu_r) nu_c],
//!
//! with M_eta = M J⁻¹, C_eta = [C_RB(nu) + C_A(nu_r)] J⁻¹ − M_eta J_dot J⁻¹, D_eta = D(nu_r) J⁻¹. Since
//! eta_dot = J nu, C_eta eta_dot = [C_RB(nu) + C_A(nu_r)] nu − M J⁻¹ J_dot nu, so the bracket is
//! −n(x) + M J⁻¹ J_dot nu with n(x) = C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta), and
//!
//! a(x) = J_dot nu − J M⁻¹ n(x).
//!
//! The control law never needs a(x) and b(x) separately, only b⁻¹(w − a) for an acceleration w:
//! b⁻¹(w − a) = M J⁻¹ (w − J_dot nu) + n(x). That is what [`NominalModel::force_for`] computes, with
//! J⁻¹ = diag(Rᵀ, T⁻¹) in closed form and no 6×6 inverse at run time.
//!
//! The current enters a(x) only if the controller is told it (`current_ned`, zero by default, as in the paper
//! where the current is an unknown perturbation); M_A nu_c_dot and tau_dist are part of the unknown d.

use nalgebra::Vector3;

use crate::dynamics::{coriolis_forces, damping_coefficients, restoring_from_rotation, Vehicle};
use crate::kinematics::{
    attitude_transform_inverse, j_matrix, j_matrix_dot, rotation, rotation_and_eta_dot,
};
use crate::{Matrix6, Vector6};

/// The controller's own vehicle model (its parameters may differ from the plant's) and the current it
/// believes in.
#[derive(Debug, Clone, PartialEq)]
pub struct NominalModel {
    /// Inertia matrices, M⁻¹ and B of the nominal vehicle.
    pub vehicle: Vehicle,
    /// The ocean current the controller is told, in NED (m/s); zero = unknown current.
    pub current_ned: Vector3<f64>,
}

/// Kinematic quantities of one state that several terms of the law share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KinematicState {
    /// R_b^n(eta).
    pub rotation: nalgebra::Matrix3<f64>,
    /// eta_dot = J(eta) nu.
    pub eta_dot: Vector6,
}

impl NominalModel {
    pub fn new(vehicle: Vehicle, current_ned: Vector3<f64>) -> Self {
        Self {
            vehicle,
            current_ned,
        }
    }

    /// R_b^n and eta_dot = J(eta) nu (non-finite at theta = ±pi/2).
    pub fn kinematics(&self, eta: &Vector6, nu: &Vector6) -> KinematicState {
        let (rotation, eta_dot) = rotation_and_eta_dot(eta, nu);
        KinematicState { rotation, eta_dot }
    }

    /// nu_r = nu − nu_c with nu_c = [Rᵀ v_c^n; 0].
    fn relative_velocity(&self, r: &nalgebra::Matrix3<f64>, nu: &Vector6) -> Vector6 {
        let v_c = r.tr_mul(&self.current_ned);
        Vector6::new(
            nu[0] - v_c[0],
            nu[1] - v_c[1],
            nu[2] - v_c[2],
            nu[3],
            nu[4],
            nu[5],
        )
    }

    /// n(x) = C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta): the body-frame forces the thrusters
    /// must balance to hold nu (see the module docs).
    pub fn body_forces(&self, r: &nalgebra::Matrix3<f64>, nu: &Vector6) -> Vector6 {
        let v = &self.vehicle;
        let nu_r = self.relative_velocity(r, nu);
        coriolis_forces(&v.m_rb, nu)
            + coriolis_forces(&v.m_a, &nu_r)
            + damping_coefficients(&v.params, &nu_r).component_mul(&nu_r)
            + restoring_from_rotation(&v.params, r)
    }

    /// u = b(x)⁻¹ (w − a(x)) = M J⁻¹ (w − J_dot nu) + n(x): the generalised force that gives the nominal
    /// model the earth-frame acceleration eta_ddot = w (eq. 5 with d = 0).
    pub fn force_for(
        &self,
        eta: &Vector6,
        nu: &Vector6,
        k: &KinematicState,
        w: &Vector6,
    ) -> Vector6 {
        let y = w - j_matrix_dot(eta, nu) * nu;
        let lin = k.rotation.tr_mul(&y.fixed_rows::<3>(0));
        let ang = attitude_transform_inverse(eta[3], eta[4]) * y.fixed_rows::<3>(3);
        let body_acc = Vector6::new(lin[0], lin[1], lin[2], ang[0], ang[1], ang[2]);
        self.vehicle.mass_matrix * body_acc + self.body_forces(&k.rotation, nu)
    }

    /// a(x) of eq. (5), for tests and diagnostics: J_dot nu − J M⁻¹ n(x).
    pub fn a(&self, eta: &Vector6, nu: &Vector6) -> Vector6 {
        let r = rotation(eta[3], eta[4], eta[5]);
        j_matrix_dot(eta, nu) * nu
            - j_matrix(eta) * (self.vehicle.mass_matrix_inverse * self.body_forces(&r, nu))
    }

    /// b(x) = M_eta⁻¹ = J M⁻¹ of eq. (5), for tests and diagnostics.
    pub fn b(&self, eta: &Vector6) -> Matrix6 {
        j_matrix(eta) * self.vehicle.mass_matrix_inverse
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::VehicleParams;

    fn states() -> [(Vector6, Vector6); 3] {
        [
            (
                Vector6::new(1.0, -2.0, 3.0, 0.3, -0.4, 2.5),
                Vector6::new(0.5, -0.2, 0.1, 0.7, -0.3, 0.9),
            ),
            (
                Vector6::new(0.0, 0.0, 0.2, 0.0, 0.0, 0.0),
                Vector6::new(0.0, 0.8, 0.06, 0.0, 0.0, 0.2),
            ),
            (
                Vector6::new(-4.0, 1.0, 9.0, -1.1, 1.2, -7.0),
                Vector6::new(-0.9, 0.4, -0.3, -0.2, 0.6, -0.5),
            ),
        ]
    }

    /// Independent derivation: the physics' nu_dot (dynamics::Vehicle::acceleration, written from eq. 1) gives
    /// eta_ddot = J_dot nu + J nu_dot. The controller's a(x) + b(x) tau must equal it when the controller knows
    /// the current; the difference is then exactly b M_A nu_c_dot, the current's share of d.
    #[test]
    fn a_plus_b_tau_is_the_plants_earth_frame_acceleration() {
        let params = VehicleParams {
            r_g: Vector3::new(0.01, -0.03, 0.02),
            ..Default::default()
        };
        let vehicle = Vehicle::new(params).unwrap();
        let tau = Vector6::new(12.0, -7.0, 3.0, 0.4, -0.2, 0.9);
        for current in [Vector3::zeros(), Vector3::new(0.12, -0.08, 0.0)] {
            let model = NominalModel::new(vehicle.clone(), current);
            for (eta, nu) in states() {
                let r = rotation(eta[3], eta[4], eta[5]);
                let nu_dot = vehicle.acceleration(&r, &nu, &tau, &current);
                let eta_ddot = j_matrix_dot(&eta, &nu) * nu + j_matrix(&eta) * nu_dot;
                let omega = Vector3::new(nu[3], nu[4], nu[5]);
                let v_c_dot = -omega.cross(&r.tr_mul(&current));
                let nu_c_dot = Vector6::new(v_c_dot[0], v_c_dot[1], v_c_dot[2], 0.0, 0.0, 0.0);
                let d = model.b(&eta) * (vehicle.m_a * nu_c_dot);
                let model_acc = model.a(&eta, &nu) + model.b(&eta) * tau + d;
                assert!(
                    (model_acc - eta_ddot).amax() < 1e-10,
                    "{model_acc} vs {eta_ddot}"
                );
                // force_for inverts it: the force for acceleration a + b tau is tau.
                let k = model.kinematics(&eta, &nu);
                let f = model.force_for(&eta, &nu, &k, &(model.a(&eta, &nu) + model.b(&eta) * tau));
                assert!((f - tau).amax() < 1e-10, "{f} vs {tau}");
            }
        }
    }

    /// b⁻¹ = M_eta = M J⁻¹ (the paper's definition): b(x) M J⁻¹ = I, with J⁻¹ from the physics' j_inverse.
    #[test]
    fn b_is_the_inverse_of_m_eta() {
        let model = NominalModel::new(
            Vehicle::new(VehicleParams::default()).unwrap(),
            Vector3::zeros(),
        );
        for (eta, _) in states() {
            let m_eta = model.vehicle.mass_matrix * crate::kinematics::j_inverse(&eta);
            assert!((model.b(&eta) * m_eta - Matrix6::identity()).amax() < 1e-12);
        }
    }
}
