//! Frame conventions. Our FMUs use the marine ones (Fossen): the world frame is NED (x north, y
//! east, z down), the body frame FRD (x forward, y starboard, z down), η = (x, y, z, φ, θ, ψ) with
//! the ZYX Euler angles of the body in NED, ν = (u, v, w, p, q, r) in the body frame. ROS uses ENU
//! and FLU (REP 103), and `nav_msgs/Odometry` gives the pose of `base_link` (FLU) in `odom` (ENU)
//! and the twist in `base_link` (REP 105). The bridge converts at its edge, both ways:
//! p_ENU = (y, x, −z); v_FLU = (u, −v, −w), ω_FLU = (p, −q, −r); q_ENU←FLU = q_ENU←NED ⊗ q_NED←FRD ⊗
//! q_FRD←FLU, where both fixed rotations are half turns (about (1, 1, 0)/√2 and about x), so the
//! same product converts back.

use crate::msg::{Point, Pose, Quaternion, Twist, Vector3};

/// q_ENU←NED: a half turn about (1, 1, 0)/√2.
const ENU_FROM_NED: Quaternion = Quaternion {
    x: std::f64::consts::FRAC_1_SQRT_2,
    y: std::f64::consts::FRAC_1_SQRT_2,
    z: 0.0,
    w: 0.0,
};
/// q_FRD←FLU: a half turn about x.
const FRD_FROM_FLU: Quaternion = Quaternion {
    x: 1.0,
    y: 0.0,
    z: 0.0,
    w: 0.0,
};

/// The Hamilton product a ⊗ b.
fn multiply(a: Quaternion, b: Quaternion) -> Quaternion {
    Quaternion {
        w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
        x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
        y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
        z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
    }
}

/// q_NED←FRD of the ZYX Euler angles φ, θ, ψ (R = Rz(ψ) Ry(θ) Rx(φ)).
pub fn quaternion_from_euler(phi: f64, theta: f64, psi: f64) -> Quaternion {
    let (sr, cr) = (phi / 2.0).sin_cos();
    let (sp, cp) = (theta / 2.0).sin_cos();
    let (sy, cy) = (psi / 2.0).sin_cos();
    Quaternion {
        w: cr * cp * cy + sr * sp * sy,
        x: sr * cp * cy - cr * sp * sy,
        y: cr * sp * cy + sr * cp * sy,
        z: cr * cp * sy - sr * sp * cy,
    }
}

/// The ZYX Euler angles (φ, θ, ψ) of a unit quaternion q_NED←FRD; θ in [−π/2, π/2], φ and ψ in
/// [−π, π]. The half-angle method of Bernardes and Viollet (PLoS ONE 17(11), 2022; scipy's `as_euler`,
/// here for extrinsic x-y-z, which is intrinsic Z-Y-X): each angle is an atan2 of sums of the
/// quaternion's components, so it stays accurate up to the gimbal lock (θ = ±π/2), where only φ ∓ ψ
/// is defined and ψ is taken as 0. (asin and the two atan2 of the textbook formulas lost the attitude
/// there: their arguments are rounding noise, and (φ 0.3, θ π/2, ψ −1) came back as (0, π/2, −π/2).)
pub fn euler_from_quaternion(q: Quaternion) -> [f64; 3] {
    use std::f64::consts::PI;
    let (a, b, c, d) = (q.w - q.y, q.x + q.z, q.y + q.w, q.z - q.x);
    // θ + π/2, in [0, π].
    let theta = 2.0 * c.hypot(d).atan2(a.hypot(b));
    let half_sum = b.atan2(a);
    let half_diff = d.atan2(c);
    const LOCK: f64 = 1e-7;
    let (phi, psi) = if theta.abs() <= LOCK {
        (2.0 * half_sum, 0.0)
    } else if (theta - PI).abs() <= LOCK {
        (-2.0 * half_diff, 0.0)
    } else {
        (half_sum - half_diff, half_sum + half_diff)
    };
    let wrap = |angle: f64| {
        if angle < -PI {
            angle + 2.0 * PI
        } else if angle > PI {
            angle - 2.0 * PI
        } else {
            angle
        }
    };
    [wrap(phi), theta - PI / 2.0, wrap(psi)]
}

/// The pose of the body in ROS's frames (base_link FLU in odom ENU) from η (NED, FRD).
pub fn pose_from_eta(eta: &[f64; 6]) -> Pose {
    let q = quaternion_from_euler(eta[3], eta[4], eta[5]);
    Pose {
        position: Point {
            x: eta[1],
            y: eta[0],
            z: -eta[2],
        },
        orientation: multiply(multiply(ENU_FROM_NED, q), FRD_FROM_FLU),
    }
}

/// η (NED, FRD) from a pose of base_link (FLU) in odom (ENU).
pub fn eta_from_pose(pose: &Pose) -> [f64; 6] {
    let q = multiply(multiply(ENU_FROM_NED, pose.orientation), FRD_FROM_FLU);
    let [phi, theta, psi] = euler_from_quaternion(q);
    let p = pose.position;
    [p.y, p.x, -p.z, phi, theta, psi]
}

/// The twist in base_link (FLU) from ν (FRD).
pub fn twist_from_nu(nu: &[f64; 6]) -> Twist {
    Twist {
        linear: Vector3 {
            x: nu[0],
            y: -nu[1],
            z: -nu[2],
        },
        angular: Vector3 {
            x: nu[3],
            y: -nu[4],
            z: -nu[5],
        },
    }
}

/// ν (FRD) from a twist in base_link (FLU).
pub fn nu_from_twist(twist: &Twist) -> [f64; 6] {
    let (l, a) = (twist.linear, twist.angular);
    [l.x, -l.y, -l.z, a.x, -a.y, -a.z]
}

#[cfg(test)]
mod tests {
    use super::*;

    type Matrix = [[f64; 3]; 3];

    fn product(a: &Matrix, b: &Matrix) -> Matrix {
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        c
    }

    /// The rotation matrix of a unit quaternion (the textbook formula, independent of `multiply`).
    fn matrix(q: Quaternion) -> Matrix {
        let Quaternion { x, y, z, w } = q;
        [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ]
    }

    /// Fossen's R(Θ) = Rz(ψ) Ry(θ) Rx(φ), from the elementary rotations.
    fn fossen(phi: f64, theta: f64, psi: f64) -> Matrix {
        let (s, c) = phi.sin_cos();
        let rx = [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]];
        let (s, c) = theta.sin_cos();
        let ry = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]];
        let (s, c) = psi.sin_cos();
        let rz = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        product(&rz, &product(&ry, &rx))
    }

    const CASES: [[f64; 3]; 5] = [
        [0.0, 0.0, 0.0],
        [0.1, -0.2, 0.3],
        [-0.5, 0.4, 2.9],
        [1.2, -1.1, -2.5],
        [0.0, 0.0, std::f64::consts::FRAC_PI_2],
    ];

    #[test]
    fn the_quaternion_is_fossens_rotation() {
        for [phi, theta, psi] in CASES {
            let (q, r) = (
                matrix(quaternion_from_euler(phi, theta, psi)),
                fossen(phi, theta, psi),
            );
            for i in 0..3 {
                for j in 0..3 {
                    assert!((q[i][j] - r[i][j]).abs() < 1e-15, "{phi} {theta} {psi}");
                }
            }
            let back = euler_from_quaternion(quaternion_from_euler(phi, theta, psi));
            for (a, b) in back.iter().zip([phi, theta, psi]) {
                assert!((a - b).abs() < 1e-14, "{back:?}");
            }
        }
    }

    /// R_ENU←FLU = T · R_NED←FRD · B with T the axis swap (x↔y, z↔−z) and B = diag(1, −1, −1): a
    /// vector of the body (FLU) mapped into ENU must equal the same vector converted to FRD,
    /// rotated into NED, converted to ENU.
    #[test]
    fn the_pose_is_the_body_in_enu() {
        let t = [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]];
        let b = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
        for [phi, theta, psi] in CASES {
            let eta = [1.0, -2.0, 3.0, phi, theta, psi];
            let pose = pose_from_eta(&eta);
            assert_eq!(
                (pose.position.x, pose.position.y, pose.position.z),
                (-2.0, 1.0, -3.0)
            );
            let expected = product(&t, &product(&fossen(phi, theta, psi), &b));
            let got = matrix(pose.orientation);
            for i in 0..3 {
                for j in 0..3 {
                    assert!((got[i][j] - expected[i][j]).abs() < 1e-15);
                }
            }
            let back = eta_from_pose(&pose);
            for (a, b) in back.iter().zip(eta) {
                assert!((a - b).abs() < 1e-14, "{back:?} {eta:?}");
            }
        }
        // Heading north in NED (ψ = 0) is facing +y in ENU: yaw π/2 about ENU's z.
        let q = pose_from_eta(&[0.0; 6]).orientation;
        let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
        assert!((yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    /// At θ = ±π/2 only φ ∓ ψ is defined: the attitude comes back, with ψ = 0 (found by the
    /// `ros2_sample` fuzz target: (0.3, π/2, −1) came back as (0, π/2, −π/2)).
    #[test]
    fn the_attitude_survives_the_gimbal_lock() {
        use std::f64::consts::FRAC_PI_2;
        for [phi, theta, psi] in [
            [0.3, FRAC_PI_2, -1.0],
            [-2.0, -FRAC_PI_2, 0.5],
            [0.1, FRAC_PI_2 - 1e-9, 0.2],
        ] {
            let eta = [0.0, 0.0, 0.0, phi, theta, psi];
            let back = eta_from_pose(&pose_from_eta(&eta));
            let (a, b) = (
                matrix(pose_from_eta(&eta).orientation),
                matrix(pose_from_eta(&back).orientation),
            );
            for i in 0..3 {
                for j in 0..3 {
                    assert!((a[i][j] - b[i][j]).abs() < 1e-7, "{eta:?} → {back:?}");
                }
            }
        }
        let back = eta_from_pose(&pose_from_eta(&[0.0, 0.0, 0.0, 0.3, FRAC_PI_2, -1.0]));
        assert!((back[3] - 1.3).abs() < 1e-7 && back[5] == 0.0, "{back:?}");
    }

    #[test]
    fn the_twist_is_flu_and_converts_back_exactly() {
        let nu = [0.8, -0.1, 0.06, 0.01, -0.02, 0.3];
        let twist = twist_from_nu(&nu);
        assert_eq!((twist.linear.y, twist.angular.z), (0.1, -0.3));
        assert_eq!(nu_from_twist(&twist), nu);
    }
}
