//! Kinetics, paper eq. (1) in Fossen's (2021) matrix form:
//!
//! (M_RB + M_A) nu_dot = tau + tau_dist + M_A nu_c_dot − C_RB(nu) nu − C_A(nu_r) nu_r − D(nu_r) nu_r − g(eta)
//!
//! with nu_r = nu − nu_c (design.md §5). All coefficients of [`VehicleParams`] are positive magnitudes, so
//! M_A = diag(added_mass) and D = diag(linear) + diag(quadratic)|nu_r| appear with the signs above.

use nalgebra::{Cholesky, Matrix3, SMatrix, Vector3};

use crate::environment::{current_in_body, current_rate_in_body};
use crate::params::{ParameterError, VehicleParams};
use crate::thrusters::configuration_matrix;
use crate::{Matrix6, Vector6, THRUSTERS};

/// Skew-symmetric cross-product matrix S(v): S(v) w = v × w.
#[doc(alias = "Smtrx")]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v[2], v[1], v[2], 0.0, -v[0], -v[1], v[0], 0.0)
}

/// Rigid-body inertia about CO with the full r_g terms (Fossen 2021, eq. 3.44):
/// M_RB = [[m I, −m S(r_g)], [m S(r_g), I_g − m S(r_g)²]].
#[doc(alias = "M_RB")]
pub fn m_rb(p: &VehicleParams) -> Matrix6 {
    let m = p.mass;
    let s = skew(&p.r_g);
    let i_g = Matrix3::from_diagonal(&p.inertia);
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * m));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-m * s));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * s));
    out.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(i_g - m * s * s));
    out
}

/// Hydrodynamic added mass M_A = diag(−X_udot, …, −N_rdot) (a box-shaped vehicle with three planes of
/// symmetry: no off-diagonal terms identified by Wu).
#[doc(alias = "M_A")]
pub fn m_a(p: &VehicleParams) -> Matrix6 {
    Matrix6::from_diagonal(&p.added_mass)
}

/// Coriolis–centripetal matrix of a 6×6 inertia matrix (Fossen 2021, Theorem 3.2; MSS `m2c`):
/// C(nu) = [[0, −S(M11 nu1 + M12 nu2)], [−S(M11 nu1 + M12 nu2), −S(M21 nu1 + M22 nu2)]],
/// nu1 = [u, v, w], nu2 = [p, q, r]. Like `m2c`, M is symmetrised first, so C is skew-symmetric for any nu.
#[doc(alias = "m2c")]
pub fn coriolis_from_mass(m: &Matrix6, nu: &Vector6) -> Matrix6 {
    let (a, b) = coriolis_momenta(m, nu);
    let sa = skew(&a);
    let mut c = Matrix6::zeros();
    c.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-sa));
    c.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-sa));
    c.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-skew(&b)));
    c
}

/// C(nu) nu of [`coriolis_from_mass`] without forming C: [nu2 × a; nu1 × a + nu2 × b] with
/// a = M11 nu1 + M12 nu2, b = M21 nu1 + M22 nu2 (M symmetrised). The plant's derivative uses this.
pub fn coriolis_forces(m: &Matrix6, nu: &Vector6) -> Vector6 {
    coriolis_from_momentum(nu, &(((m + m.transpose()) * 0.5) * nu))
}

/// C(nu) nu from the generalised momentum M nu of a symmetric M: [nu2 × a; nu1 × a + nu2 × b] with
/// (a, b) = M nu split in halves. Lets the plant skip the symmetrisation and exploit a diagonal M_A.
pub fn coriolis_from_momentum(nu: &Vector6, momentum: &Vector6) -> Vector6 {
    let nu1 = Vector3::new(nu[0], nu[1], nu[2]);
    let nu2 = Vector3::new(nu[3], nu[4], nu[5]);
    let a = Vector3::new(momentum[0], momentum[1], momentum[2]);
    let b = Vector3::new(momentum[3], momentum[4], momentum[5]);
    let top = nu2.cross(&a);
    let bottom = nu1.cross(&a) + nu2.cross(&b);
    Vector6::new(top[0], top[1], top[2], bottom[0], bottom[1], bottom[2])
}

/// The linear and angular momenta (a, b) = (M nu) split in halves, with M symmetrised.
fn coriolis_momenta(m: &Matrix6, nu: &Vector6) -> (Vector3<f64>, Vector3<f64>) {
    let momentum = ((m + m.transpose()) * 0.5) * nu;
    (
        Vector3::new(momentum[0], momentum[1], momentum[2]),
        Vector3::new(momentum[3], momentum[4], momentum[5]),
    )
}

/// Rigid-body Coriolis–centripetal matrix C_RB(nu), from M_RB by Theorem 3.2.
#[doc(alias = "C_RB")]
pub fn c_rb(p: &VehicleParams, nu: &Vector6) -> Matrix6 {
    coriolis_from_mass(&m_rb(p), nu)
}

/// Hydrodynamic Coriolis–centripetal matrix C_A(nu_r), from M_A by Theorem 3.2 (with the Munk moment; no
/// slender-body simplification).
#[doc(alias = "C_A")]
pub fn c_a(p: &VehicleParams, nu_r: &Vector6) -> Matrix6 {
    coriolis_from_mass(&m_a(p), nu_r)
}

/// Hydrodynamic damping D(nu_r) = diag(linear) + diag(quadratic ⊙ |nu_r|).
pub fn damping(p: &VehicleParams, nu_r: &Vector6) -> Matrix6 {
    Matrix6::from_diagonal(&damping_coefficients(p, nu_r))
}

/// The diagonal of [`damping`]; D(nu_r) nu_r is its element-wise product with nu_r.
pub fn damping_coefficients(p: &VehicleParams, nu_r: &Vector6) -> Vector6 {
    p.linear_damping + p.quadratic_damping.component_mul(&nu_r.abs())
}

/// Restoring forces g(eta) (Fossen's `gvect`, W ≠ B, r_g ≠ r_b): minus the generalised force of weight
/// W at r_g and buoyancy B at r_b, both vertical in NED.
#[doc(alias = "gvect")]
pub fn restoring_forces(p: &VehicleParams, eta: &Vector6) -> Vector6 {
    restoring_from_rotation(p, &crate::kinematics::rotation(eta[3], eta[4], eta[5]))
}

/// [`restoring_forces`] from an already computed R_b^n (only its third row, R^T e_z, is used).
pub fn restoring_from_rotation(p: &VehicleParams, r: &Matrix3<f64>) -> Vector6 {
    let down_in_body = Vector3::new(r[(2, 0)], r[(2, 1)], r[(2, 2)]);
    let f_g = down_in_body * p.weight;
    let f_b = -down_in_body * p.buoyancy;
    let force = f_g + f_b;
    let moment = p.r_g.cross(&f_g) + p.r_b.cross(&f_b);
    -Vector6::new(
        force[0], force[1], force[2], moment[0], moment[1], moment[2],
    )
}

/// The vehicle with everything that does not depend on the state computed once: the inertia matrices,
/// M^{-1} (from a Cholesky factorisation, which also proves M symmetric positive definite) and the thruster
/// configuration matrix B. Plant and controller both build on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Vehicle {
    /// The parameters the matrices were built from.
    pub params: VehicleParams,
    /// M_RB, [`m_rb`].
    pub m_rb: Matrix6,
    /// M_A, [`m_a`].
    pub m_a: Matrix6,
    /// M = M_RB + M_A.
    pub mass_matrix: Matrix6,
    /// M^{-1}.
    pub mass_matrix_inverse: Matrix6,
    /// Thruster configuration matrix B (tau = B f), [`configuration_matrix`].
    pub configuration: SMatrix<f64, 6, THRUSTERS>,
}

impl Vehicle {
    /// Validates the parameters and precomputes the constant matrices.
    pub fn new(params: VehicleParams) -> Result<Self, ParameterError> {
        params.validate()?;
        let m_rb = m_rb(&params);
        let m_a = m_a(&params);
        let mass_matrix = m_rb + m_a;
        let mass_matrix_inverse = Cholesky::new(mass_matrix)
            .ok_or_else(|| ParameterError("M_RB + M_A is not positive definite".into()))?
            .inverse();
        let configuration = configuration_matrix(&params);
        Ok(Self {
            params,
            m_rb,
            m_a,
            mass_matrix,
            mass_matrix_inverse,
            configuration,
        })
    }

    /// Kinetic energy ½ nuᵀ M nu (no current); conserved without damping, restoring forces and thrust.
    pub fn kinetic_energy(&self, nu: &Vector6) -> f64 {
        0.5 * nu.dot(&(self.mass_matrix * nu))
    }

    /// nu_dot from eq. (1): `rotation` is R_b^n(eta), `tau` the total external generalised force
    /// (thrusters + disturbance) and `current_ned` the current's velocity v_c^n, constant and irrotational,
    /// so nu_c = [R^T v_c^n; 0] and nu_c_dot = [−omega × v_c^b; 0].
    pub fn acceleration(
        &self,
        rotation: &Matrix3<f64>,
        nu: &Vector6,
        tau: &Vector6,
        current_ned: &Vector3<f64>,
    ) -> Vector6 {
        let nu_c = current_in_body(rotation, current_ned);
        let nu_c_dot = current_rate_in_body(nu, &nu_c);
        let nu_r = nu - nu_c;
        // The terms of eq. (1), M nu_dot = tau + M_A nu_c_dot − C_RB(nu) nu − C_A(nu_r) nu_r
        // − D(nu_r) nu_r − g(eta), named as in Fossen's code. M_RB is symmetric by construction and M_A
        // diagonal: C(nu) nu straight from the momenta (m2c without the matrix).
        let added = &self.params.added_mass;
        let m_a_nu_c_dot = added.component_mul(&nu_c_dot);
        let c_rb_nu = coriolis_from_momentum(nu, &(self.m_rb * nu));
        let c_a_nu_r = coriolis_from_momentum(&nu_r, &added.component_mul(&nu_r));
        let d_nu_r = damping_coefficients(&self.params, &nu_r).component_mul(&nu_r);
        let g_eta = restoring_from_rotation(&self.params, rotation);
        let rhs = tau + m_a_nu_c_dot - c_rb_nu - c_a_nu_r - d_nu_r - g_eta;
        self.mass_matrix_inverse * rhs
    }
}

#[cfg(test)]
#[allow(clippy::disallowed_methods)] // std's libm: an independent implementation to compare against
mod tests {
    use super::*;
    use crate::kinematics::rotation;
    use rand::{RngExt, SeedableRng};

    /// Default vehicle with the centre of gravity off every axis, so no r_g term can hide.
    fn offset_cg() -> VehicleParams {
        VehicleParams {
            r_g: Vector3::new(0.01, -0.03, 0.02),
            ..Default::default()
        }
    }

    fn random_nu(rng: &mut rand::rngs::StdRng) -> Vector6 {
        Vector6::from_fn(|_, _| rng.random_range(-2.0..2.0))
    }

    #[test]
    fn skew_is_the_cross_product() {
        let a = Vector3::new(0.3, -1.2, 2.0);
        let b = Vector3::new(-0.7, 0.4, 1.1);
        assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-15);
    }

    /// M_RB against the textbook block form built independently from the parallel-axis theorem:
    /// I_o = I_g + m (|r_g|² I − r_g r_gᵀ).
    #[test]
    fn m_rb_has_parallel_axis_inertia_and_is_symmetric() {
        let p = offset_cg();
        let m = m_rb(&p);
        assert!((m - m.transpose()).norm() < 1e-15);
        let rg = p.r_g;
        let i_o = Matrix3::from_diagonal(&p.inertia)
            + p.mass * (Matrix3::identity() * rg.norm_squared() - rg * rg.transpose());
        assert!((m.fixed_view::<3, 3>(3, 3) - i_o).norm() < 1e-15);
        // M12 omega = −m S(r_g) omega = m omega × r_g.
        let omega = Vector3::new(0.2, -0.5, 0.9);
        let m12 = m.fixed_view::<3, 3>(0, 3) * omega;
        assert!((m12 - p.mass * omega.cross(&rg)).norm() < 1e-15);
    }

    /// Theorem 3.2 makes C_RB and C_A skew-symmetric for every nu (so nuᵀ C nu = 0); checked for 1000
    /// random nu with r_g off every axis. Tolerance 1e-12 absolute on entries of size ≤ 30.
    #[test]
    fn coriolis_matrices_are_skew_symmetric() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let p = offset_cg();
        let mut worst: f64 = 0.0;
        for _ in 0..1000 {
            let nu = random_nu(&mut rng);
            for c in [c_rb(&p, &nu), c_a(&p, &nu)] {
                worst = worst
                    .max((c + c.transpose()).abs().max())
                    .max(nu.dot(&(c * nu)).abs());
            }
        }
        println!("C_RB, C_A: max |C + C^T|, |nu^T C nu| over 1000 random nu = {worst:e} (tolerance 1e-12)");
        assert!(worst < 1e-12);
    }

    /// The fast C(nu) nu equals the matrix form; and C_RB(nu) nu equals the Newton–Euler rigid-body terms
    /// derived independently (Fossen 2021, eq. 3.28–3.29 about CO):
    /// [m (omega × v + omega × (omega × r_g)); I_o omega-term: omega × (I_o omega) + m r_g × (omega × v)].
    #[test]
    fn coriolis_vector_matches_matrix_and_newton_euler() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        let p = offset_cg();
        let m = m_rb(&p);
        let i_o = m.fixed_view::<3, 3>(3, 3).into_owned();
        for _ in 0..100 {
            let nu = random_nu(&mut rng);
            assert!((coriolis_forces(&m, &nu) - c_rb(&p, &nu) * nu).norm() < 1e-12);
            let ma = m_a(&p);
            assert!((coriolis_forces(&ma, &nu) - c_a(&p, &nu) * nu).norm() < 1e-12);
            let v = Vector3::new(nu[0], nu[1], nu[2]);
            let w = Vector3::new(nu[3], nu[4], nu[5]);
            let force = p.mass * (w.cross(&v) + w.cross(&w.cross(&p.r_g)));
            let moment = w.cross(&(i_o * w)) + p.mass * p.r_g.cross(&w.cross(&v));
            let ne = Vector6::new(
                force[0], force[1], force[2], moment[0], moment[1], moment[2],
            );
            assert!(
                (coriolis_forces(&m, &nu) - ne).norm() < 1e-12,
                "{}",
                coriolis_forces(&m, &nu) - ne
            );
        }
    }

    /// g(eta) against Fossen's `gvect` written out component by component.
    #[test]
    fn restoring_forces_match_gvect() {
        let p = VehicleParams {
            r_b: Vector3::new(-0.02, 0.01, -0.01),
            ..offset_cg()
        };
        let (w, b) = (p.weight, p.buoyancy);
        let (xg, yg, zg) = (p.r_g[0], p.r_g[1], p.r_g[2]);
        let (xb, yb, zb) = (p.r_b[0], p.r_b[1], p.r_b[2]);
        for (phi, theta) in [(0.0, 0.0), (0.3, -0.2), (-1.0, 0.7), (2.5, 1.3)] {
            let eta = Vector6::new(1.0, 2.0, 3.0, phi, theta, 0.8);
            let (sth, cth, sphi, cphi) = (
                f64::sin(theta),
                f64::cos(theta),
                f64::sin(phi),
                f64::cos(phi),
            );
            let gvect = Vector6::new(
                (w - b) * sth,
                -(w - b) * cth * sphi,
                -(w - b) * cth * cphi,
                -(yg * w - yb * b) * cth * cphi + (zg * w - zb * b) * cth * sphi,
                (zg * w - zb * b) * sth + (xg * w - xb * b) * cth * cphi,
                -(xg * w - xb * b) * cth * sphi - (yg * w - yb * b) * sth,
            );
            assert!((restoring_forces(&p, &eta) - gvect).norm() < 1e-12);
        }
    }

    #[test]
    fn damping_is_linear_plus_quadratic() {
        let p = VehicleParams::default();
        let nu_r = Vector6::new(0.5, -0.2, 0.1, -1.0, 0.3, 0.0);
        let d = damping(&p, &nu_r) * nu_r;
        for i in 0..6 {
            let hand =
                p.linear_damping[i] * nu_r[i] + p.quadratic_damping[i] * nu_r[i].abs() * nu_r[i];
            assert!((d[i] - hand).abs() < 1e-15);
        }
    }

    /// The fast derivative against eq. (1) assembled from the matrix functions and solved by LU.
    #[test]
    fn acceleration_matches_matrix_form_of_eq_1() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let vehicle = Vehicle::new(VehicleParams::default()).unwrap();
        let p = &vehicle.params;
        for _ in 0..50 {
            let eta = Vector6::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let nu = random_nu(&mut rng);
            let tau = Vector6::from_fn(|_, _| rng.random_range(-20.0..20.0));
            let v_c_n = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                0.0,
            );
            let r = rotation(eta[3], eta[4], eta[5]);
            let v_c = r.transpose() * v_c_n;
            let nu_c = Vector6::new(v_c[0], v_c[1], v_c[2], 0.0, 0.0, 0.0);
            let w = Vector3::new(nu[3], nu[4], nu[5]);
            let vcd = -w.cross(&v_c);
            let nu_c_dot = Vector6::new(vcd[0], vcd[1], vcd[2], 0.0, 0.0, 0.0);
            let nu_r = nu - nu_c;
            let rhs = tau + m_a(p) * nu_c_dot
                - c_rb(p, &nu) * nu
                - c_a(p, &nu_r) * nu_r
                - damping(p, &nu_r) * nu_r
                - restoring_forces(p, &eta);
            let expected = (m_rb(p) + m_a(p)).lu().solve(&rhs).unwrap();
            let got = vehicle.acceleration(&r, &nu, &tau, &v_c_n);
            assert!((got - expected).norm() < 1e-10 * (1.0 + expected.norm()));
        }
    }
}
