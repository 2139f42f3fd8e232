//! The super-twisting algorithm (Levant 1993) as used in eq. (16), per degree of freedom:
//! u_sw = −alpha |sigma|^½ sign(sigma) + v,  v_dot = −beta sign(sigma).
//!
//! These are the continuous-time right-hand sides; the sampled-data controller ([`super::Controller`])
//! holds sigma over a step and integrates v with explicit Euler.

use crate::Vector6;

/// sgn as the paper defines it: −1, 0 or +1 (unlike `f64::signum`, which returns ±1 at ±0).
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// −alpha |sigma|^½ sign(sigma) + v, element-wise: the bracket of eq. (16), in acceleration units (eta_ddot).
pub fn switching_term(alpha: &Vector6, sigma: &Vector6, v: &Vector6) -> Vector6 {
    Vector6::from_fn(|i, _| -alpha[i] * libm::sqrt(sigma[i].abs()) * sign(sigma[i]) + v[i])
}

/// v_dot = −beta sign(sigma), element-wise (eq. 16).
pub fn integrator_rate(beta: &Vector6, sigma: &Vector6) -> Vector6 {
    Vector6::from_fn(|i, _| -beta[i] * sign(sigma[i]))
}

#[cfg(test)]
#[allow(clippy::disallowed_methods)] // std's libm: an independent implementation to compare against
mod tests {
    use super::*;

    /// Eigenvalues (min, max) of the symmetric 2×2 matrix [[a, b], [b, c]], closed form.
    fn eig2(a: f64, b: f64, c: f64) -> (f64, f64) {
        let m = 0.5 * (a + c);
        let r = (0.25 * (a - c) * (a - c) + b * b).sqrt();
        (m - r, m + r)
    }

    /// Upper bound on the reaching time of sigma_dot = −a|sigma|^½ sgn sigma + v + d(t), v_dot = −b sgn sigma,
    /// |d_dot| ≤ l, from the quadratic Lyapunov functions of Moreno & Osorio ("Strict Lyapunov functions for
    /// the super-twisting algorithm", IEEE TAC 57(4), 2012), derived here independently of the code under
    /// test: V = ζᵀPζ with ζ = (|σ|^½ sgn σ, v + d) obeys ζ_dot = (Aζ + e2 ρ)/|ζ1|, A = [[−a/2, ½], [−b, 0]],
    /// ρ = |ζ1| d_dot, |ρ| ≤ l|ζ1|. Adding the S-procedure term θ(l²ζ1² − ρ²) ≥ 0 and maximising over ρ,
    /// V_dot ≤ −ζᵀQζ/|ζ1| with −Q = AᵀP + PA + θ l² e1e1ᵀ + P e2 e2ᵀ P / θ. If Q > 0, then (their Thm. 2)
    /// V_dot ≤ −γ V^½ with γ = λmin(P)^½ λmin(Q) / λmax(P), so σ = 0 is reached before T = 2 V(0)^½ / γ.
    /// Any P > 0 and θ > 0 give a valid bound; a grid over P = [[p1, p3], [p3, 1]] and θ returns the smallest.
    /// None if no grid point makes Q positive definite.
    fn moreno_osorio_reaching_time_bound(a: f64, b: f64, l: f64, zeta0: (f64, f64)) -> Option<f64> {
        let mut best: Option<f64> = None;
        for i in 0..60 {
            let p11 = 10f64.powf(-1.0 + 3.0 * i as f64 / 59.0);
            for j in 0..61 {
                let (p12, p22) = (-3.0 + 0.1 * j as f64, 1.0);
                if p11 * p22 - p12 * p12 <= 0.0 {
                    continue;
                }
                // S = AᵀP + PA for A = [[−a/2, 1/2], [−b, 0]].
                let (a11, a12, a21, a22) = (-0.5 * a, 0.5, -b, 0.0);
                let s11 = 2.0 * (a11 * p11 + a21 * p12);
                let s12 = a11 * p12 + a21 * p22 + p11 * a12 + p12 * a22;
                let s22 = 2.0 * (a12 * p12 + a22 * p22);
                let mut q_min = f64::NEG_INFINITY;
                for k in 0..200 {
                    let theta = 10f64.powf(-3.0 + 6.0 * k as f64 / 199.0);
                    let (q11, q12, q22) = (
                        -(s11 + theta * l * l + p12 * p12 / theta),
                        -(s12 + p12 * p22 / theta),
                        -(s22 + p22 * p22 / theta),
                    );
                    q_min = q_min.max(eig2(q11, q12, q22).0);
                }
                if q_min <= 0.0 {
                    continue;
                }
                let (pmin, pmax) = eig2(p11, p12, p22);
                let (z1, z2) = zeta0;
                let v0 = p11 * z1 * z1 + 2.0 * p12 * z1 * z2 + p22 * z2 * z2;
                let t = 2.0 * v0.sqrt() / (pmin.sqrt() * q_min / pmax);
                best = Some(best.map_or(t, |b: f64| b.min(t)));
            }
        }
        best
    }

    #[test]
    fn sign_is_zero_at_zero() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(2.5), 1.0);
        assert_eq!(sign(-1e-300), -1.0);
    }

    #[test]
    fn switching_term_by_hand() {
        let alpha = Vector6::from_element(2.0);
        let sigma = Vector6::new(4.0, -0.25, 0.0, 1.0, -1.0, 9.0);
        let v = Vector6::new(0.0, 0.0, 0.5, -1.0, 1.0, 0.0);
        // −2·√4 = −4; −2·√0.25·(−1) = +1; 0 + 0.5; −2 − 1; +2 + 1; −2·3.
        assert_eq!(
            switching_term(&alpha, &sigma, &v),
            Vector6::new(-4.0, 1.0, 0.5, -3.0, 3.0, -6.0)
        );
        let beta = Vector6::from_element(0.3);
        assert_eq!(
            integrator_rate(&beta, &sigma),
            Vector6::new(-0.3, 0.3, 0.0, -0.3, 0.3, -0.3)
        );
    }

    /// Scalar test system sigma_dot = u + d(t), u = the super-twisting term, d = 0.4 + 0.5 sin(t) + 0.3 cos(0.5 t)
    /// so |d_dot| ≤ 0.5 + 0.15 = 0.65 = L, and three gain pairs above Levant's classical β > L. sigma reaches
    /// 0 (|sigma| < 1e-6 from then on; the Euler step 2e-5 s leaves an O(h²) ripple far below that) in finite
    /// time, no later than the Moreno–Osorio bound.
    #[test]
    fn reaches_sigma_zero_within_the_lyapunov_bound() {
        let l = 0.65;
        let d = |t: f64| 0.4 + 0.5 * t.sin() + 0.3 * (0.5 * t).cos();
        for &(a, b, sigma0) in &[(4.0, 3.0, 1.0), (5.0, 5.0, -1.0), (3.0, 2.0, 0.5)] {
            let zeta0 = (f64::abs(sigma0).sqrt() * sign(sigma0), d(0.0));
            let bound = moreno_osorio_reaching_time_bound(a, b, l, zeta0).unwrap_or_else(|| {
                panic!("gains a = {a}, b = {b} do not satisfy the quadratic bound")
            });
            let (alpha, beta) = (Vector6::from_element(a), Vector6::from_element(b));
            let h = 2e-5;
            let mut sigma = Vector6::from_element(sigma0);
            let mut v = Vector6::zeros();
            let mut last_outside = 0.0;
            // Long enough to see sigma settle and stay (the bound is conservative: ≥ 10 s for these gains).
            let t_end = bound.min(4.0);
            let steps = (t_end / h) as usize;
            for k in 0..steps {
                let t = k as f64 * h;
                if sigma[0].abs() >= 1e-6 {
                    last_outside = t;
                }
                let u = switching_term(&alpha, &sigma, &v);
                let vdot = integrator_rate(&beta, &sigma);
                sigma += (u + Vector6::from_element(d(t))) * h;
                v += vdot * h;
            }
            assert!(
                last_outside < t_end - 2.0,
                "a = {a}: sigma did not settle (last |σ| ≥ 1e-6 at {last_outside})"
            );
            assert!(
                last_outside <= bound,
                "a = {a}, b = {b}: reached at {last_outside} s, beyond the bound {bound} s"
            );
            // The integrator has learned the disturbance: on the sliding set v = −d (to the Euler accuracy).
            assert!(
                (v[0] + d(t_end)).abs() < 1e-3,
                "v = {} vs −d = {}",
                v[0],
                -d(t_end)
            );
            println!("a = {a}, b = {b}, sigma0 = {sigma0}: reached at {last_outside:.3} s, bound {bound:.2} s");
        }
    }
}
