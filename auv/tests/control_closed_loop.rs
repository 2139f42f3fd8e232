//! The controllers in closed loop with the `auv` plant (design.md §4 timing, `control::closed_loop::run`).

use auv::control::closed_loop::{run, Sample};
use auv::control::{ControlError, Controller, ControllerConfig, ControllerKind};
use auv::environment::Current;
use auv::params::VehicleParams;
use auv::plant::{Plant, PlantConfig};
use auv::reference::{Hold, Trajectory};
use auv::Vector6;

/// The default vehicle with thrust limits so wide that nothing saturates (±1 MN).
fn unsaturated_vehicle() -> VehicleParams {
    VehicleParams {
        thrust_max: 1e6,
        thrust_min: -1e6,
        ..Default::default()
    }
}

fn record(
    kind: ControllerKind,
    plant: PlantConfig,
    config: ControllerConfig,
    seconds: f64,
) -> Vec<Sample> {
    let h = 0.01;
    let mut controller = Controller::new(ControllerConfig { kind, ..config }).unwrap();
    let mut plant = Plant::new(&plant, 0.0).unwrap();
    let mut samples = Vec::new();
    run(
        &mut controller,
        &mut plant,
        h,
        (seconds / h).round() as usize,
        |s| samples.push(*s),
    )
    .unwrap();
    samples
}

/// Perfect nominal model (controller and plant share the vehicle), no current, no disturbance, no fault, no
/// saturation: the spiral from rest (initial errors 0.2 m in z and 0.8 m/s in y) is tracked exactly. sigma and
/// z1 go to zero (to the sampled-data residual), and V = ½|z1|² + ½|sigma|² of eq. (12) decreases: over every
/// 0.02 s window its value at the window's end is below its value at the start, until it reaches the floor set
/// by the sampling ripple (V ≲ 1e-7, i.e. |sigma| of a few 1e-4, see below).
#[test]
fn perfect_model_tracks_and_lyapunov_function_decreases() {
    for kind in [ControllerKind::Bstsmc, ControllerKind::Abstsmc] {
        let plant = PlantConfig {
            vehicle: unsaturated_vehicle(),
            ..Default::default()
        };
        let config = ControllerConfig {
            nominal: unsaturated_vehicle(),
            ..Default::default()
        };
        let samples = record(kind, plant, config, 60.0);
        assert!(samples
            .iter()
            .all(|s| s.command.saturated.iter().all(|&b| !b)));
        let v: Vec<f64> = samples.iter().map(|s| s.command.lyapunov).collect();
        let floor = 1e-7;
        let mut checked = 0;
        for k in (0..v.len() - 2).step_by(2) {
            if v[k] > floor {
                assert!(
                    v[k + 2] < v[k],
                    "{kind:?}: V rose from {} to {} at t = {}",
                    v[k],
                    v[k + 10],
                    samples[k].time
                );
                checked += 1;
            }
        }
        assert!(
            checked > 40,
            "{kind:?}: V reached the floor after only {checked} windows"
        );
        let tail = &samples[samples.len() - 1000..]; // last 10 s
        let max_sigma = tail
            .iter()
            .map(|s| s.command.errors.sigma.amax())
            .fold(0.0, f64::max);
        let max_z1 = tail
            .iter()
            .map(|s| s.command.errors.z1.amax())
            .fold(0.0, f64::max);
        println!("{kind:?}: V(0) = {:.3e}, V(60) = {:.3e}, max |sigma| = {max_sigma:.2e}, max |z1| = {max_z1:.2e}, {checked} windows", v[0], v[v.len() - 1]);
        // Levant's real-sliding accuracy of a super-twisting loop sampled at h is O(h²): |sigma| ≲ c alpha² h² with
        // c of order one (alpha0² h² = 1e-4 here).
        assert!(max_sigma < 2e-4, "{kind:?}: |sigma| = {max_sigma}");
        assert!(max_z1 < 2e-5, "{kind:?}: |z1| = {max_z1}");
        // The errors really were there at the start.
        assert!(v[0] > 0.3);
    }
}

/// Station keeping at a pose away from the start (hold trajectory): the vehicle gets there and stays.
#[test]
fn hold_reaches_and_keeps_the_pose() {
    let target = Vector6::new(1.0, -0.5, 2.0, 0.0, 0.0, 1.0);
    let config = ControllerConfig {
        trajectory: Trajectory::Hold(Hold { eta0: target }),
        ..Default::default()
    };
    let samples = record(
        ControllerKind::Abstsmc,
        PlantConfig::default(),
        config,
        30.0,
    );
    let last = samples.last().unwrap();
    assert!((last.eta - target).amax() < 1e-3, "{}", last.eta);
    assert!(last.nu.amax() < 1e-3);
}

/// The current enters a(x) only if the controller is told it: with a 0.3 m/s current in the plant, telling
/// the controller the current reduces the tracking error (what is left is M_A nu_c_dot, part of d).
#[test]
fn telling_the_current_removes_most_of_its_effect() {
    let current = Current {
        speed: 0.3,
        direction: 1.0,
    };
    let plant = PlantConfig {
        current,
        ..Default::default()
    };
    let err = |config: ControllerConfig| {
        let s = record(ControllerKind::Bstsmc, plant.clone(), config, 40.0);
        s[2000..]
            .iter()
            .map(|s| s.command.errors.z1.fixed_rows::<3>(0).norm())
            .fold(0.0, f64::max)
    };
    let unknown = err(ControllerConfig::default());
    let known = err(ControllerConfig {
        current,
        ..Default::default()
    });
    println!(
        "max position error over [20, 40] s: current unknown {unknown:.2e} m, told {known:.2e} m"
    );
    assert!(known < 0.2 * unknown, "told {known}, unknown {unknown}");
}

/// `command` is pure with respect to the state; non-finite inputs and bad steps are errors that leave the state
/// untouched.
#[test]
fn command_is_pure_and_bad_input_loses_nothing() {
    let mut c = Controller::new(ControllerConfig {
        kind: ControllerKind::Abstsmc,
        ..Default::default()
    })
    .unwrap();
    let eta = Vector6::new(0.1, -0.2, 0.3, 0.05, -0.02, 0.4);
    let nu = Vector6::new(0.2, 0.1, 0.0, 0.01, 0.02, 0.1);
    for k in 0..50 {
        let cmd = c.command(k as f64 * 0.01, &eta, &nu).unwrap();
        c.advance(&cmd, 0.01).unwrap();
    }
    let before = c.state();
    let a = c.command(0.5, &eta, &nu).unwrap();
    let b = c.command(0.5, &eta, &nu).unwrap();
    assert_eq!(a, b);
    assert_eq!(c.state(), before);
    let mut bad = eta;
    bad[4] = f64::NAN;
    assert_eq!(
        c.command(0.5, &bad, &nu),
        Err(ControlError::NonFiniteInput {
            name: "eta",
            index: 4
        })
    );
    let mut bad = nu;
    bad[0] = f64::INFINITY;
    assert_eq!(
        c.command(0.5, &eta, &bad),
        Err(ControlError::NonFiniteInput {
            name: "nu",
            index: 0
        })
    );
    assert!(c.command(f64::NAN, &eta, &nu).is_err());
    assert_eq!(c.advance(&a, 0.0), Err(ControlError::InvalidStep(0.0)));
    assert!(c.advance(&a, f64::NAN).is_err());
    assert_eq!(c.state(), before);
    // And the state moves only in advance: v by −h beta sign(sigma); alpha, with the paper's law (mu = 0,
    // omega1 = 0.01, gamma1 = 0.1), by h omega1 sqrt(gamma1/2) = 0.01 · 0.01 · √0.05 = 2.2360680e-5 per
    // step of 0.01 s whatever sigma (≠ 0) is.
    c.advance(&a, 0.01).unwrap();
    let after = c.state();
    assert_eq!(
        c.config().adaptation.mu,
        Vector6::zeros(),
        "the paper's law"
    );
    for i in 0..6 {
        let s = a.errors.sigma[i];
        assert!(s != 0.0);
        let expected_v = before.v[i] - 0.01 * a.beta[i] * s.signum();
        assert!((after.v[i] - expected_v).abs() < 1e-15);
        let growth = after.alpha[i] - before.alpha[i];
        assert!(
            (growth - 2.2360680e-5).abs() < 1e-12,
            "DOF {i}: alpha grew {growth}"
        );
    }
}

#[test]
fn rejects_bad_configuration() {
    let mut cfg = ControllerConfig::default();
    cfg.gains.k2[3] = 0.0;
    assert!(matches!(
        Controller::new(cfg),
        Err(ControlError::InvalidParameter {
            name: "K2",
            index: Some(3),
            ..
        })
    ));
    let cfg = ControllerConfig {
        kind: ControllerKind::Abstsmc,
        alpha0: Vector6::from_element(0.05),
        ..Default::default()
    };
    assert!(matches!(
        Controller::new(cfg),
        Err(ControlError::InvalidParameter { name: "alpha0", .. })
    ));
    let cfg = ControllerConfig {
        nominal: VehicleParams {
            mass: -1.0,
            ..Default::default()
        },
        ..Default::default()
    };
    assert!(matches!(
        Controller::new(cfg),
        Err(ControlError::Vehicle(_))
    ));
}

/// The BSTSMC's beta0 follows eq. (17) from its own alpha0, epsilon, lambda unless set: by hand,
/// alpha0 = 3, epsilon = 0.02, lambda = 0.2 give 2·0.02·3 + 0.2 + 4·0.0004 = 0.3216 (the default 1, 0.01, 0.1
/// give 0.1204), so the BSTSMC equals the ABSTSMC at t = 0; an explicit beta0 is kept.
#[test]
fn bstsmc_beta0_follows_eq_17_from_its_own_constants() {
    assert!((ControllerConfig::default().beta0() - Vector6::from_element(0.1204)).amax() < 1e-15);
    let mut cfg = ControllerConfig {
        alpha0: Vector6::from_element(3.0),
        ..Default::default()
    };
    cfg.adaptation.epsilon = Vector6::from_element(0.02);
    cfg.adaptation.lambda = Vector6::from_element(0.2);
    let c = Controller::new(cfg.clone()).unwrap();
    assert!((c.gains().1 - Vector6::from_element(0.3216)).amax() < 1e-15);
    let adaptive = Controller::new(ControllerConfig {
        kind: ControllerKind::Abstsmc,
        ..cfg.clone()
    })
    .unwrap();
    assert_eq!(c.gains(), adaptive.gains());
    let explicit = Controller::new(ControllerConfig {
        beta0: Some(Vector6::from_element(0.5)),
        ..cfg
    })
    .unwrap();
    assert_eq!(explicit.gains().1, Vector6::from_element(0.5));
}
