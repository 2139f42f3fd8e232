//! Kinematics, paper eq. (2): eta_dot = J(eta) nu with J = diag(R_b^n, T) (Fossen 2021, §2.2, zyx Euler
//! angles). T is singular at theta = ±pi/2 (cos theta = 0); the callers see that as a non-finite value.

use nalgebra::{Matrix3, Vector3};

use crate::dynamics::skew;
use crate::{Matrix6, Vector6};

/// Rotation matrix R_b^n(Θ_nb) = R_z(psi) R_y(theta) R_x(phi): body-frame vectors to NED.
#[doc(alias = "Rzyx")]
pub fn rotation(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    let (sphi, cphi) = libm::sincos(phi);
    let (sth, cth) = libm::sincos(theta);
    let (spsi, cpsi) = libm::sincos(psi);
    Matrix3::new(
        cpsi * cth,
        -spsi * cphi + cpsi * sth * sphi,
        spsi * sphi + cpsi * cphi * sth,
        spsi * cth,
        cpsi * cphi + sphi * sth * spsi,
        -cpsi * sphi + sth * spsi * cphi,
        -sth,
        cth * sphi,
        cth * cphi,
    )
}

/// Angular-velocity transformation T(Θ_nb): Θ_dot = T omega, with omega = [p, q, r] in the body frame.
#[doc(alias = "Tzyx")]
pub fn attitude_transform(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sphi, cphi) = libm::sincos(phi);
    let (sth, cth) = libm::sincos(theta);
    let tth = sth / cth;
    Matrix3::new(
        1.0,
        sphi * tth,
        cphi * tth,
        0.0,
        cphi,
        -sphi,
        0.0,
        sphi / cth,
        cphi / cth,
    )
}

/// Inverse of [`attitude_transform`], analytic (finite also at theta = ±pi/2, where T itself is not).
pub fn attitude_transform_inverse(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sphi, cphi) = libm::sincos(phi);
    let (sth, cth) = libm::sincos(theta);
    Matrix3::new(
        1.0,
        0.0,
        -sth,
        0.0,
        cphi,
        cth * sphi,
        0.0,
        -sphi,
        cth * cphi,
    )
}

/// J(eta) = diag(R_b^n, T), eq. (2).
#[doc(alias = "eulerang")]
pub fn j_matrix(eta: &Vector6) -> Matrix6 {
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&rotation(eta[3], eta[4], eta[5]));
    j.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&attitude_transform(eta[3], eta[4]));
    j
}

/// J(eta)^{-1} = diag(R^T, T^{-1}), analytic.
pub fn j_inverse(eta: &Vector6) -> Matrix6 {
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&rotation(eta[3], eta[4], eta[5]).transpose());
    j.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&attitude_transform_inverse(eta[3], eta[4]));
    j
}

/// eta_dot = J(eta) nu from an already computed R_b^n, without forming the 6×6 J.
pub fn eta_dot(rotation: &Matrix3<f64>, phi: f64, theta: f64, nu: &Vector6) -> Vector6 {
    let (sphi, cphi) = libm::sincos(phi);
    let (sth, cth) = libm::sincos(theta);
    euler_rates(rotation, sphi, cphi, sth, cth, nu)
}

/// [R nu1; T nu2] from R and the sines and cosines of phi and theta.
fn euler_rates(
    r: &Matrix3<f64>,
    sphi: f64,
    cphi: f64,
    sth: f64,
    cth: f64,
    nu: &Vector6,
) -> Vector6 {
    let v = r * nu.fixed_rows::<3>(0);
    let (p, q, rr) = (nu[3], nu[4], nu[5]);
    let a = q * sphi + rr * cphi;
    Vector6::new(
        v[0],
        v[1],
        v[2],
        p + a * sth / cth,
        q * cphi - rr * sphi,
        a / cth,
    )
}

/// R_b^n(eta) and eta_dot = J(eta) nu from one evaluation of the trigonometric functions, without forming
/// the 6×6 J (the plant's derivative uses this).
pub fn rotation_and_eta_dot(eta: &Vector6, nu: &Vector6) -> (Matrix3<f64>, Vector6) {
    let (sphi, cphi) = libm::sincos(eta[3]);
    let (sth, cth) = libm::sincos(eta[4]);
    let (spsi, cpsi) = libm::sincos(eta[5]);
    let r = Matrix3::new(
        cpsi * cth,
        -spsi * cphi + cpsi * sth * sphi,
        spsi * sphi + cpsi * cphi * sth,
        spsi * cth,
        cpsi * cphi + sphi * sth * spsi,
        -cpsi * sphi + sth * spsi * cphi,
        -sth,
        cth * sphi,
        cth * cphi,
    );
    let v = r * nu.fixed_rows::<3>(0);
    let (p, q, rr) = (nu[3], nu[4], nu[5]);
    let a = q * sphi + rr * cphi;
    let eta_dot = Vector6::new(
        v[0],
        v[1],
        v[2],
        p + a * sth / cth,
        q * cphi - rr * sphi,
        a / cth,
    );
    (r, eta_dot)
}

/// dJ/dt along the motion eta_dot = J(eta) nu, analytic:
/// dR/dt = R S(omega) and dT/dt = ∂T/∂phi · phi_dot + ∂T/∂theta · theta_dot with [phi_dot, theta_dot, ·] = T omega.
pub fn j_matrix_dot(eta: &Vector6, nu: &Vector6) -> Matrix6 {
    let (phi, theta, psi) = (eta[3], eta[4], eta[5]);
    let omega = Vector3::new(nu[3], nu[4], nu[5]);
    let r_dot = rotation(phi, theta, psi) * skew(&omega);
    let attitude_rate = attitude_transform(phi, theta) * omega;
    let (phi_dot, theta_dot) = (attitude_rate[0], attitude_rate[1]);
    let (sphi, cphi) = libm::sincos(phi);
    let (sth, cth) = libm::sincos(theta);
    let tth = sth / cth;
    let sec2 = 1.0 / (cth * cth);
    #[rustfmt::skip]
    let dt_dphi = Matrix3::new(
        0.0, cphi * tth, -sphi * tth,
        0.0, -sphi, -cphi,
        0.0, cphi / cth, -sphi / cth,
    );
    #[rustfmt::skip]
    let dt_dtheta = Matrix3::new(
        0.0, sphi * sec2, cphi * sec2,
        0.0, 0.0, 0.0,
        0.0, sphi * tth / cth, cphi * tth / cth,
    );
    let t_dot = dt_dphi * phi_dot + dt_dtheta * theta_dot;
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&r_dot);
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&t_dot);
    j
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_states() -> Vec<(Vector6, Vector6)> {
        vec![
            (
                Vector6::new(1.0, -2.0, 3.0, 0.3, -0.4, 2.5),
                Vector6::new(0.5, -0.2, 0.1, 0.7, -0.3, 0.9),
            ),
            (
                Vector6::new(0.0, 0.0, 0.0, -1.1, 1.2, -3.0),
                Vector6::new(-0.3, 0.4, 0.2, -0.5, 0.8, -0.6),
            ),
            (
                Vector6::zeros(),
                Vector6::new(0.0, 0.0, 0.0, 0.2, 0.1, -0.4),
            ),
        ]
    }

    #[test]
    fn rotation_is_orthonormal_and_composes_elementary_rotations() {
        for (eta, _) in sample_states() {
            let r = rotation(eta[3], eta[4], eta[5]);
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
            assert!((r.determinant() - 1.0).abs() < 1e-14);
            // Independent construction from nalgebra's axis rotations: R = Rz Ry Rx.
            let rz = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), eta[5]);
            let ry = nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), eta[4]);
            let rx = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), eta[3]);
            assert!((r - (rz * ry * rx).into_inner()).norm() < 1e-14);
        }
    }

    #[test]
    fn inverses_are_inverses_and_eta_dot_matches_j() {
        for (eta, nu) in sample_states() {
            let j = j_matrix(&eta);
            assert!((j * j_inverse(&eta) - Matrix6::identity()).norm() < 1e-12);
            let (r, eta_dot) = rotation_and_eta_dot(&eta, &nu);
            assert_eq!(r, rotation(eta[3], eta[4], eta[5]));
            assert!((eta_dot - j * nu).norm() < 1e-14);
            assert_eq!(super::eta_dot(&r, eta[3], eta[4], &nu), eta_dot);
        }
    }

    /// dJ/dt against a central difference of J along eta(t) ≈ eta ± δ J(eta) nu. The truncation error of
    /// the difference is O(δ²) ≈ 1e-10 for δ = 1e-5 and unit-size derivatives, the round-off ≈ ε/δ ≈ 1e-11,
    /// so 1e-8 (element-wise, absolute) is a safe bound that still catches any wrong term (those are O(1)).
    #[test]
    fn j_dot_matches_central_difference() {
        let delta = 1e-5;
        for (eta, nu) in sample_states() {
            let eta_rate = j_matrix(&eta) * nu;
            let fd = (j_matrix(&(eta + eta_rate * delta)) - j_matrix(&(eta - eta_rate * delta)))
                / (2.0 * delta);
            let analytic = j_matrix_dot(&eta, &nu);
            let err = (fd - analytic).abs().max();
            println!("dJ/dt: max |analytic - central difference| = {err:e} (tolerance 1e-8)");
            assert!(err < 1e-8, "max |dJ/dt - FD| = {err:e}");
        }
    }
}
