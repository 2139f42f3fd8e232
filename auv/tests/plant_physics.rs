//! Physics checks of the plant against independent derivations (issue 3). Each test states its tolerance
//! and why; `cargo test -p auv --test plant_physics -- --nocapture` prints the measured errors.

use auv::dynamics::Vehicle;
use auv::environment::{Current, Disturbance};
use auv::kinematics::j_matrix;
use auv::params::VehicleParams;
use auv::plant::{rk4_step, Plant, PlantConfig, PlantState};
use auv::thrusters::ThrusterFault;
use auv::Vector6;
use nalgebra::{Matrix3, Vector3};
use std::ops::{AddAssign, SubAssign};

fn run(plant: &mut Plant, cmd: &[f64; 8], h: f64, steps: usize) {
    for _ in 0..steps {
        plant.step(cmd, h).unwrap();
    }
}

/// Step (communication and RK4) of the steady-state tests. An equilibrium x* (f(x*) = 0) is a fixed point
/// of the RK4 map, so the step size changes only the transient, not the limit the tests check.
const STEADY_STEP: f64 = 0.05;

/// Positive root s of a s² + b s − c = 0 (a, b, c > 0), in the cancellation-free form 2c / (b + √(b² + 4ac)).
fn damping_root(a: f64, b: f64, c: f64) -> f64 {
    2.0 * c / (b + (b * b + 4.0 * a * c).sqrt())
}

/// Without damping, restoring forces and thrust, d/dt ½ nuᵀ M nu = −nuᵀ (C_RB + C_A) nu = 0. Tumbling for
/// 100 s (|omega| up to 2 rad/s, r_g off every axis) with the plant's RK4 at 4 ms: relative drift < 1e-9
/// (RK4's energy error is O(h⁴): measured 1.2e-13 at 1 ms, 1.7e-10 at 5 ms).
/// Only nu is integrated: with W = B = 0 and no current, nu_dot does not depend on eta, and the Euler angles
/// of a tumbling body pass theta = ±90° where eta_dot is singular.
#[test]
fn kinetic_energy_is_conserved_while_tumbling() {
    let params = VehicleParams {
        weight: 0.0,
        buoyancy: 0.0,
        r_g: Vector3::new(0.01, -0.015, 0.02),
        linear_damping: Vector6::zeros(),
        quadratic_damping: Vector6::zeros(),
        ..Default::default()
    };
    let vehicle = Vehicle::new(params).unwrap();
    let identity = Matrix3::identity();
    let (zero, no_current) = (Vector6::zeros(), Vector3::zeros());
    let f = |_t: f64, nu: &Vector6| vehicle.acceleration(&identity, nu, &zero, &no_current);
    let mut nu = Vector6::new(0.3, -0.2, 0.1, 0.8, -1.0, 0.6);
    let e0 = vehicle.kinetic_energy(&nu);
    let h = 4e-3;
    let mut worst: f64 = 0.0;
    let mut max_rate: f64 = 0.0;
    for k in 0..25_000 {
        nu = rk4_step(f, k as f64 * h, &nu, h);
        worst = worst.max((vehicle.kinetic_energy(&nu) - e0).abs() / e0);
        max_rate = max_rate.max(nu.fixed_rows::<3>(3).norm());
    }
    println!("kinetic energy: max relative drift over 100 s = {worst:e} (tolerance 1e-9), max |omega| = {max_rate}");
    assert!(max_rate > 1.0, "the motion must actually tumble");
    assert!(worst < 1e-9);
}

/// W < B, zero thrust, level attitude: the vehicle rises until Z_w w + Z_|w|w |w| w balances B − W, i.e.
/// |w| is the positive root of 36.99 s² + 5.18 s − 2 = 0 (= 0.17278 m/s). r_g lies on the z axis, so
/// nothing tilts the vehicle. After 60 s (≈ 40 time constants) the error is below 1e-6.
#[test]
fn terminal_heave_velocity_is_the_damping_root() {
    let p = VehicleParams::default();
    let expected = -damping_root(
        p.quadratic_damping[2],
        p.linear_damping[2],
        p.buoyancy - p.weight,
    );
    let config = PlantConfig {
        max_step: STEADY_STEP,
        ..Default::default()
    };
    let mut plant = Plant::new(&config, 0.0).unwrap();
    run(
        &mut plant,
        &[0.0; 8],
        STEADY_STEP,
        (60.0 / STEADY_STEP) as usize,
    );
    let err = (plant.nu()[2] - expected).abs();
    println!(
        "terminal heave: w = {} m/s, root = {expected} m/s, error = {err:e} (tolerance 1e-6)",
        plant.nu()[2]
    );
    assert!(err < 1e-6);
    assert!(
        plant.eta().fixed_rows::<3>(3).norm() < 1e-12,
        "attitude must stay level"
    );
    let z_rate = (j_matrix(plant.eta()) * plant.nu())[2];
    assert!(
        (z_rate - expected).abs() < 1e-6,
        "rises in NED (z decreasing)"
    );
}

/// Constant surge thrust: the four horizontal thrusters give f = (a, a, −a, −a) and the vertical ones
/// (−c, c, −c, c) cancel the pitch moment of the horizontal ones (they sit 0.085 m below CO). By hand from the
/// design.md §7 geometry: X = 4 a cos 45° = 2√2 a, M = 4 · 0.085 a sin 45° − 4 · 0.12 c = 0 for
/// c = 0.085 a / (√2 · 0.12), all other components 0. With W = B and the metacentric height moved from r_g to
/// r_b (r_g = 0, r_b = (0, 0, −0.02): same restoring stiffness, diagonal M), pure surge is an exact solution:
/// C_RB(nu) nu = C_A(nu) nu = 0 for nu = (u, 0, …), so u obeys (m + X_udot) u_dot = X − X_u u − X_|u|u u|u|
/// and settles at the root of X_u u + X_|u|u u² = X (time constant ≈ 0.7 s; 60 s simulated).
/// Tolerance 1e-9 relative. (With r_g = (0, 0, 0.02) the surge transient excites, through M_RB's m z_g
/// coupling, a pitch–heave mode that decays over ~2000 s; the same root is reached, too slowly for a test.)
#[test]
fn steady_surge_speed_is_the_damping_root() {
    let a = 2.0;
    let c = 0.085 * a * std::f64::consts::FRAC_1_SQRT_2 / 0.12;
    let params = VehicleParams {
        buoyancy: VehicleParams::default().weight,
        r_g: Vector3::zeros(),
        r_b: Vector3::new(0.0, 0.0, -0.02),
        ..Default::default()
    };
    let x = 2.0 * std::f64::consts::SQRT_2 * a;
    let u_expected = damping_root(params.quadratic_damping[0], params.linear_damping[0], x);
    let config = PlantConfig {
        vehicle: params,
        ..Default::default()
    };
    let mut plant = Plant::new(&config, 0.0).unwrap();
    run(&mut plant, &[a, a, -a, -a, -c, c, -c, c], 0.01, 6000);
    let nu = plant.nu();
    let u_err = (nu[0] - u_expected).abs() / u_expected;
    println!("steady surge: u = {} m/s, root = {u_expected} m/s, rel. error = {u_err:e} (tolerance 1e-9)", nu[0]);
    assert!(u_err < 1e-9);
    let tau_err = (plant.tau() - Vector6::new(x, 0.0, 0.0, 0.0, 0.0, 0.0)).amax();
    assert!(tau_err < 1e-3, "tau = {} (Wu's TCM to 1e-3)", plant.tau());
    for i in 1..6 {
        assert!(nu[i].abs() < 1e-9, "nu[{i}] = {}", nu[i]);
    }
}

/// Zero thrust in a current of 0.3 m/s setting 60° from north, vehicle heading 40°: it drifts with the
/// water, so its NED velocity tends to v_c^n = 0.3 (cos 60°, sin 60°, 0) horizontally, while it keeps rising
/// at the terminal heave velocity (W < B). Slowest time constant (M_22 / Y_v ≈ 3.9 s): 150 s leave < 1e-6.
#[test]
fn drifts_with_the_current() {
    let p = VehicleParams::default();
    let current = Current {
        speed: 0.3,
        direction: 60f64.to_radians(),
    };
    let config = PlantConfig {
        current,
        eta0: Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, 40f64.to_radians()),
        max_step: STEADY_STEP,
        ..Default::default()
    };
    let mut plant = Plant::new(&config, 0.0).unwrap();
    run(
        &mut plant,
        &[0.0; 8],
        STEADY_STEP,
        (150.0 / STEADY_STEP) as usize,
    );
    let eta_dot = j_matrix(plant.eta()) * plant.nu();
    let v_c = current.velocity_ned();
    let err = ((eta_dot[0] - v_c[0]).powi(2) + (eta_dot[1] - v_c[1]).powi(2)).sqrt();
    let w_t = damping_root(
        p.quadratic_damping[2],
        p.linear_damping[2],
        p.buoyancy - p.weight,
    );
    println!(
        "current drift: |v_NED,h - v_c| = {err:e} m/s (tolerance 1e-6), z rate error = {:e}",
        (eta_dot[2] + w_t).abs()
    );
    assert!(err < 1e-6);
    assert!((eta_dot[2] + w_t).abs() < 1e-6);
}

/// Galilean invariance (Fossen 2021, Property 8.1): in an irrotational constant current, the motion relative
/// to the water is the motion in still water. A run in still water and one in a current — same eta0, same
/// relative velocity nu_r(0), thrust, tumbling and damping — must have the same nu_r(t) and
/// eta_c(t) = eta_still(t) + [v_c^n t; 0]. This checks nu_r, R^T v_c^n and the M_A nu_c_dot term (without it
/// the runs differ by O(|M_A| |omega| |v_c|) ≈ 0.1). Both runs carry their own RK4 error: measured
/// deviation 1.2e-8 / 7.4e-10 / 4.6e-11 at max_step 0.01 / 0.005 / 0.0025 s (16× per halving: integration
/// error, not model error), so at 0.0025 s the tolerance is 1e-9.
#[test]
fn current_is_galilean_for_the_relative_motion() {
    let params = VehicleParams {
        r_g: Vector3::new(0.01, -0.01, 0.02),
        ..Default::default()
    };
    let eta0 = Vector6::new(1.0, 2.0, 3.0, 0.2, -0.1, 0.5);
    let nu_r0 = Vector6::new(0.2, -0.1, 0.05, 0.4, -0.3, 0.6);
    let current = Current {
        speed: 0.4,
        direction: 2.0,
    };
    let v_c = current.velocity_ned();
    let nu_c0 = j_matrix(&eta0).fixed_view::<3, 3>(0, 0).transpose() * v_c;
    let still = PlantConfig {
        vehicle: params.clone(),
        eta0,
        nu0: nu_r0,
        ..Default::default()
    };
    let mut nu0 = nu_r0;
    nu0.fixed_rows_mut::<3>(0).add_assign(&nu_c0);
    let moving = PlantConfig {
        vehicle: params,
        eta0,
        nu0,
        current,
        ..Default::default()
    };
    let max_step = 0.0025;
    let still = PlantConfig { max_step, ..still };
    let moving = PlantConfig { max_step, ..moving };
    let mut a = Plant::new(&still, 0.0).unwrap();
    let mut b = Plant::new(&moving, 0.0).unwrap();
    let cmd = [3.0, -2.0, 1.0, 4.0, -1.5, 2.0, 0.5, -3.0];
    let mut worst: f64 = 0.0;
    for k in 1..=2000 {
        a.step(&cmd, 0.01).unwrap();
        b.step(&cmd, 0.01).unwrap();
        let t = k as f64 * 0.01;
        let mut shifted = *a.eta();
        shifted.fixed_rows_mut::<3>(0).add_assign(&(v_c * t));
        let nu_c = j_matrix(b.eta()).fixed_view::<3, 3>(0, 0).transpose() * v_c;
        let mut nu_r = *b.nu();
        nu_r.fixed_rows_mut::<3>(0).sub_assign(&nu_c);
        worst = worst
            .max((b.eta() - shifted).amax())
            .max((nu_r - a.nu()).amax());
    }
    println!("Galilean invariance: max deviation over 20 s = {worst:e} (tolerance 1e-9)");
    assert!(
        a.nu().fixed_rows::<3>(3).amax() > 0.1,
        "the run must rotate, or M_A nu_c_dot is not tested"
    );
    assert!(worst < 1e-9);
}

/// Order of the integrator: with the commands held for 2 s, disturbance on and a tumbling start, the
/// difference between substeps h and h/2 shrinks 16× when h halves (Richardson: d(h)/d(h/2) → 2⁴).
/// The quadratic damping is switched off here: x|x| has a discontinuous second derivative at nu_r = 0, and
/// RK4 steps across such a kink lose an order (measured with it on: ratios 10–19, erratic, falling towards 8).
/// Everything else (Coriolis, restoring, disturbance in t) is smooth. Tolerance: each ratio 16 ± 1.
#[test]
fn rk4_is_fourth_order() {
    let disturbance = Disturbance {
        bias: Vector6::new(1.0, -0.5, 0.2, 0.0, 0.1, 0.0),
        amplitude: Vector6::new(3.0, 2.0, 1.0, 0.2, 0.1, 0.3),
        frequency: Vector6::new(0.2, 0.3, 0.1, 0.5, 0.4, 0.25),
    };
    let vehicle = VehicleParams {
        quadratic_damping: Vector6::zeros(),
        ..Default::default()
    };
    let final_state = |max_step: f64| {
        let config = PlantConfig {
            vehicle: vehicle.clone(),
            disturbance,
            nu0: Vector6::new(0.5, -0.3, 0.2, 0.8, -0.6, 1.0),
            max_step,
            ..Default::default()
        };
        let mut plant = Plant::new(&config, 0.0).unwrap();
        run(
            &mut plant,
            &[2.0, 1.0, -0.5, 1.5, -1.0, 0.8, 1.2, -0.6],
            2.0,
            5,
        );
        let s = plant.state();
        let mut x = nalgebra::SVector::<f64, 12>::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(&s.eta);
        x.fixed_rows_mut::<6>(6).copy_from(&s.nu);
        x
    };
    let x: Vec<_> = [0.02, 0.01, 0.005, 0.0025]
        .into_iter()
        .map(final_state)
        .collect();
    let d: Vec<f64> = x.windows(2).map(|w| (w[0] - w[1]).amax()).collect();
    let ratios: Vec<f64> = d.windows(2).map(|w| w[0] / w[1]).collect();
    println!("RK4 order: |x(h) - x(h/2)| for h = 0.02, 0.01, 0.005: {d:?}, ratios {ratios:.3?} (expect 16 ± 1)");
    for r in ratios {
        assert!((r - 16.0).abs() < 1.0, "ratio {r}");
    }
}

/// Thruster 3 fails (effectiveness 0) at t = 1.005 s, inside the step [1.00, 1.01]. Independent run: a
/// healthy plant stepped to 1.005 s, then with thruster 3 commanded to zero. From fault_time on the failed
/// thruster's force is zero and the others are untouched; both runs agree to round-off (1e-12).
#[test]
fn failed_thruster_gives_zero_force_from_fault_time() {
    let cmd = [10.0, -8.0, 12.0, 6.0, -4.0, 5.0, 3.0, -7.0];
    let mut dead3 = cmd;
    dead3[2] = 0.0;
    let fault = ThrusterFault {
        thruster: 3,
        time: 1.005,
        effectiveness: 0.0,
    };
    let mut faulty = Plant::new(
        &PlantConfig {
            fault,
            ..Default::default()
        },
        0.0,
    )
    .unwrap();
    let mut healthy = Plant::new(&PlantConfig::default(), 0.0).unwrap();
    for _ in 0..100 {
        faulty.step(&cmd, 0.01).unwrap();
        healthy.step(&cmd, 0.01).unwrap();
        assert_eq!(
            faulty.thrust(),
            &cmd,
            "before fault_time all thrusters are healthy"
        );
    }
    assert_eq!(faulty.state(), healthy.state());
    healthy.step(&cmd, 0.005).unwrap();
    healthy.step(&dead3, 0.005).unwrap();
    faulty.step(&cmd, 0.01).unwrap();
    assert!(faulty.state().fault_active);
    for _ in 0..100 {
        faulty.step(&cmd, 0.01).unwrap();
        healthy.step(&dead3, 0.01).unwrap();
        assert_eq!(
            faulty.thrust(),
            &dead3,
            "thruster 3 dead, the others exactly as commanded"
        );
    }
    let dev = (faulty.eta() - healthy.eta())
        .amax()
        .max((faulty.nu() - healthy.nu()).amax());
    println!("fault: deviation from the zero-command run = {dev:e} (tolerance 1e-12)");
    assert!(dev < 1e-12);
    let b = auv::thrusters::configuration_matrix(&VehicleParams::default());
    let tau = b * nalgebra::SVector::<f64, 8>::from_column_slice(&dead3);
    assert!((faulty.tau() - tau).amax() < 1e-12);
}

/// Bad inputs are refused and lose nothing.
#[test]
fn non_finite_input_or_state_keeps_the_last_good_state() {
    let mut plant = Plant::new(&PlantConfig::default(), 0.0).unwrap();
    run(&mut plant, &[5.0; 8], 0.01, 10);
    let good: PlantState = *plant.state();
    let mut cmd = [5.0; 8];
    cmd[4] = f64::NAN;
    let err = plant.step(&cmd, 0.01).unwrap_err();
    assert!(err.to_string().contains("thruster_cmd[5]"), "{err}");
    assert_eq!(plant.state(), &good);
    assert!(plant.step(&[5.0; 8], f64::INFINITY).is_err());
    assert!(plant.step(&[5.0; 8], -0.01).is_err());
    assert_eq!(plant.state(), &good);
    // A state whose quadratic damping overflows (18.18 · (1e160)² = inf): the step is refused.
    let mut diverging = good;
    diverging.nu[0] = 1e160;
    plant.set_state(diverging).unwrap();
    let err = plant.step(&[5.0; 8], 0.01).unwrap_err();
    assert!(err.to_string().contains("non-finite"), "{err}");
    assert_eq!(plant.state(), &diverging);
    assert!(Plant::new(
        &PlantConfig {
            max_step: 0.0,
            ..Default::default()
        },
        0.0
    )
    .is_err());
}

/// psi is integrated continuously: a steady yaw rotation goes past pi without wrapping.
#[test]
fn psi_is_not_wrapped() {
    let config = PlantConfig {
        nu0: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0),
        ..Default::default()
    };
    let mut plant = Plant::new(&config, 0.0).unwrap();
    // Hold a yaw moment that balances the damping at r = 1 rad/s: N = N_r r + N_rr r² = 0.07 + 1.55.
    // Thrusters 1..4 give N = 0.1888 (−f1 + f2 + f3 − f4).
    let f = (0.07 + 1.55) / (4.0 * 0.1888);
    run(&mut plant, &[-f, f, f, -f, 0.0, 0.0, 0.0, 0.0], 0.01, 1000);
    assert!(plant.eta()[5] > 9.0, "psi = {}", plant.eta()[5]);
}

/// Each step starts with the disturbance the previous one ended with (reused, not re-evaluated). A
/// second integration that evaluates tau_dist(t) afresh at every RK4 stage (`Plant::derivative` with
/// `rk4_step`) follows the same trajectory: a reused value from any other time would be off by
/// ~1e-6 m/s after one step (3 N at 0.1 Hz moves by 0.02 N in 0.01 s); the two integrations differ only
/// in round-off (2e-11 after 500 steps: the mid-stage time is computed differently), the test allows 1e-9.
#[test]
fn the_reused_disturbance_is_the_one_at_the_step_start() {
    let config = PlantConfig {
        disturbance: Disturbance {
            bias: Vector6::new(2.0, -1.5, 1.0, 0.1, -0.1, 0.05),
            amplitude: Vector6::new(3.0, 3.0, 2.0, 0.2, 0.2, 0.1),
            frequency: Vector6::new(0.1, 0.125, 0.15, 0.2, 0.2, 0.1),
        },
        ..PlantConfig::default()
    };
    let h = 0.01;
    let cmd = [5.0, -3.0, 4.0, 2.0, 1.0, -1.0, 0.5, 3.0];
    let mut plant = Plant::new(&config, 0.0).unwrap();
    plant.step(&cmd, h).unwrap();
    let tau_thrust = *plant.tau();
    let reference = Plant::new(&config, 0.0).unwrap();
    let mut x = auv::plant::State::zeros();
    x = rk4_step(|t, x| reference.derivative(t, x, &tau_thrust), 0.0, &x, h);
    let mut t = h;
    let mut worst = 0.0_f64;
    for _ in 1..500 {
        plant.step(&cmd, h).unwrap();
        x = rk4_step(|t, x| reference.derivative(t, x, &tau_thrust), t, &x, h);
        t += h;
        let state = [plant.eta().as_slice(), plant.nu().as_slice()].concat();
        for (a, b) in state.iter().zip(x.iter()) {
            worst = worst.max((a - b).abs());
        }
    }
    println!("reused vs fresh disturbance, 500 steps: max |difference| {worst:e}");
    assert!(worst < 1e-9, "{worst:e}");
}
