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
//! J⁻¹ = diag(Rᵀ, T⁻¹) in closed form and no 6×6 inverse at run time. J_dot nu is needed only as a vector:
//! [`KinematicState`] computes it from the same sines and cosines as R and T, so one sample
//! costs three `sin_cos` for the attitude.
//!
//! The current enters a(x) only if the controller is told it (`current_ned`, zero by default, as in the paper
//! where the current is an unknown perturbation); M_A nu_c_dot and tau_dist are part of the unknown d.

use nalgebra::{Matrix3, Vector3};

use crate::dynamics::{coriolis_forces, damping_coefficients, restoring_from_rotation, Vehicle};
use crate::kinematics::{j_matrix, j_matrix_dot, rotation};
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

/// Kinematic quantities of one state that several terms of the law share, from one evaluation of the
/// attitude's sines and cosines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KinematicState {
    /// R_b^n(eta).
    pub rotation: Matrix3<f64>,
    /// T(Θ)⁻¹ (finite for every attitude).
    pub attitude_inverse: Matrix3<f64>,
    /// eta_dot = J(eta) nu (non-finite at theta = ±pi/2).
    pub eta_dot: Vector6,
    /// J_dot(eta, nu) nu.
    pub jdot_nu: Vector6,
}

impl KinematicState {
    pub fn new(eta: &Vector6, nu: &Vector6) -> Self {
        let (sphi, cphi) = libm::sincos(eta[3]);
        let (sth, cth) = libm::sincos(eta[4]);
        let (spsi, cpsi) = libm::sincos(eta[5]);
        // R_b^n = R_z(psi) R_y(theta) R_x(phi) and T⁻¹ (Fossen 2021, eqs. 2.18, 2.29), as in `kinematics`.
        #[rustfmt::skip]
        let r = Matrix3::new(
            cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth,
            spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi,
            -sth, cth * sphi, cth * cphi,
        );
        #[rustfmt::skip]
        let t_inv = Matrix3::new(
            1.0, 0.0, -sth,
            0.0, cphi, cth * sphi,
            0.0, -sphi, cth * cphi,
        );
        let v = Vector3::new(nu[0], nu[1], nu[2]);
        let omega = Vector3::new(nu[3], nu[4], nu[5]);
        let v_n = r * v;
        let (p, q, rr) = (nu[3], nu[4], nu[5]);
        let a = q * sphi + rr * cphi;
        let b = q * cphi - rr * sphi;
        let tth = sth / cth;
        let (phi_dot, theta_dot) = (p + a * tth, b);
        let eta_dot = Vector6::new(v_n[0], v_n[1], v_n[2], phi_dot, theta_dot, a / cth);
        let lin = r * omega.cross(&v);
        let jdot_nu = jdot_nu_angular(a, b, phi_dot, theta_dot, tth, cth);
        KinematicState {
            rotation: r,
            attitude_inverse: t_inv,
            eta_dot,
            jdot_nu: Vector6::new(lin[0], lin[1], lin[2], jdot_nu[0], jdot_nu[1], jdot_nu[2]),
        }
    }
}

/// The angular half of J_dot nu, T_dot omega with omega held: differentiating
/// [phi_dot, theta_dot, psi_dot] = [p + a tan theta, b, a / cos theta] (a = q sin phi + r cos phi,
/// b = q cos phi − r sin phi, so a_dot = b phi_dot and b_dot = −a phi_dot at constant omega) gives
/// [b phi_dot tan theta + a theta_dot / cos² theta, −a phi_dot, (b phi_dot + a theta_dot tan theta) / cos theta].
/// The linear half is dR/dt v = R S(omega) v = R (omega × v). Tested against `kinematics::j_matrix_dot`.
fn jdot_nu_angular(
    a: f64,
    b: f64,
    phi_dot: f64,
    theta_dot: f64,
    tth: f64,
    cth: f64,
) -> Vector3<f64> {
    Vector3::new(
        b * phi_dot * tth + a * theta_dot / (cth * cth),
        -a * phi_dot,
        (b * phi_dot + a * theta_dot * tth) / cth,
    )
}

impl NominalModel {
    pub fn new(vehicle: Vehicle, current_ned: Vector3<f64>) -> Self {
        Self {
            vehicle,
            current_ned,
        }
    }

    /// R_b^n, T⁻¹, eta_dot = J(eta) nu and J_dot nu (non-finite at theta = ±pi/2).
    pub fn kinematics(&self, eta: &Vector6, nu: &Vector6) -> KinematicState {
        KinematicState::new(eta, nu)
    }

    /// nu_r = nu − nu_c with nu_c = [Rᵀ v_c^n; 0].
    fn relative_velocity(&self, r: &Matrix3<f64>, nu: &Vector6) -> Vector6 {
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
    pub fn body_forces(&self, r: &Matrix3<f64>, nu: &Vector6) -> Vector6 {
        let v = &self.vehicle;
        let nu_r = self.relative_velocity(r, nu);
        coriolis_forces(&v.m_rb, nu)
            + coriolis_forces(&v.m_a, &nu_r)
            + damping_coefficients(&v.params, &nu_r).component_mul(&nu_r)
            + restoring_from_rotation(&v.params, r)
    }

    /// u = b(x)⁻¹ (w − a(x)) = M J⁻¹ (w − J_dot nu) + n(x): the generalised force that gives the nominal
    /// model the earth-frame acceleration eta_ddot = w (eq. 5 with d = 0).
    pub fn force_for(&self, nu: &Vector6, k: &KinematicState, w: &Vector6) -> Vector6 {
        let y = w - k.jdot_nu;
        let lin = k.rotation.tr_mul(&y.fixed_rows::<3>(0));
        let ang = k.attitude_inverse * y.fixed_rows::<3>(3);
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
                let f = model.force_for(&nu, &k, &(model.a(&eta, &nu) + model.b(&eta) * tau));
                assert!((f - tau).amax() < 1e-10, "{f} vs {tau}");
            }
        }
    }

    /// The shared-trigonometry kinematics against the physics' functions (J_dot there is tested against a
    /// finite difference): eta_dot = J nu, J_dot nu, R and T⁻¹.
    #[test]
    fn kinematic_state_matches_kinematics_module() {
        for (eta, nu) in states() {
            let k = KinematicState::new(&eta, &nu);
            assert!((k.eta_dot - j_matrix(&eta) * nu).amax() < 1e-13);
            assert!(
                (k.jdot_nu - j_matrix_dot(&eta, &nu) * nu).amax() < 1e-12,
                "{} vs {}",
                k.jdot_nu,
                j_matrix_dot(&eta, &nu) * nu
            );
            assert!((k.rotation - rotation(eta[3], eta[4], eta[5])).amax() < 1e-15);
            let t_inv = crate::kinematics::attitude_transform_inverse(eta[3], eta[4]);
            assert!((k.attitude_inverse - t_inv).amax() < 1e-15);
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
