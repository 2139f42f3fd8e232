//! AuvController through its C ABI, as an importer calls it: the exported `fmi2*` functions of this crate's
//! binary, through `fmi2::testing` (an instance with a logger that keeps the messages). The outputs must
//! equal direct `auv::control` calls bit for bit, change as soon as an input is set (direct feedthrough), and
//! bad inputs must return fmi2Error and keep the state.

use auv::control::{Controller, ControllerConfig, ControllerKind};
use auv::environment::{Current, Disturbance};
use auv::plant::{Plant, PlantConfig};
use auv::reference::{Spiral, Trajectory};
use auv::thrusters::ThrusterFault;
use auv::Vector6;
use fmi2::types::*;
use fmu_controller::variables::*;

// The entry points are this package's library's (linked into the test binary), driven through fmi2's harness.
use fmi2::testing::Instance as Fmu;

/// One AuvController instance, freed on drop.
fn new_fmu() -> Fmu {
    Fmu::new(
        fmi2::api!(fmu_controller),
        "controller",
        &fmu_controller::model_description().guid,
    )
}

/// A non-default controller: ABSTSMC, other gains, a nominal model that differs from the plant (mass +10 %),
/// a smaller spiral.
fn controller_config() -> ControllerConfig {
    let mut c = ControllerConfig {
        kind: ControllerKind::Abstsmc,
        ..Default::default()
    };
    c.gains.k3[0] = 5.0;
    c.gains.k1[5] = 4.0;
    // The boundary-layer option, with alpha_min above eq. (24)'s bound 0.12008 (no warning).
    c.adaptation.mu = Vector6::from_element(0.02);
    c.adaptation.alpha_min = Vector6::from_element(0.2);
    c.adaptation.omega1[2] = 0.05;
    c.nominal.mass *= 1.1;
    c.trajectory = Trajectory::Spiral(Spiral {
        u_d: 3.0,
        r_d: 0.25,
        ..Spiral::default()
    });
    c
}

/// The same configuration through the FMU's parameters.
fn configure(f: &Fmu, c: &ControllerConfig) {
    assert_eq!(f.set_int(CONTROLLER, ABSTSMC), fmi2OK);
    f.set_all(K1.first, c.gains.k1.as_slice());
    f.set_all(K3.first, c.gains.k3.as_slice());
    f.set_all(MU.first, c.adaptation.mu.as_slice());
    f.set_all(ALPHA_MIN.first, c.adaptation.alpha_min.as_slice());
    f.set_all(OMEGA1.first, c.adaptation.omega1.as_slice());
    assert_eq!(f.set(MASS.first, c.nominal.mass), fmi2OK);
    let Trajectory::Spiral(s) = c.trajectory else {
        unreachable!()
    };
    assert_eq!(f.set(U_D.first, s.u_d), fmi2OK);
    assert_eq!(f.set(R_D.first, s.r_d), fmi2OK);
}

fn plant_config() -> PlantConfig {
    PlantConfig {
        fault: ThrusterFault {
            thruster: 3,
            time: 0.5,
            effectiveness: 0.0,
        },
        current: Current {
            speed: 0.15,
            direction: 0.8,
        },
        disturbance: Disturbance {
            bias: Vector6::new(1.0, -1.0, 0.5, 0.05, -0.05, 0.02),
            amplitude: Vector6::new(2.0, 2.0, 1.0, 0.1, 0.1, 0.05),
            frequency: Vector6::new(0.1, 0.12, 0.15, 0.2, 0.2, 0.1),
        },
        ..Default::default()
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// thruster_cmd, eta_d, tau_cmd, sigma, alpha, beta read through fmi2GetReal.
fn outputs(f: &Fmu) -> Vec<u64> {
    bits(&f.get(
        THRUSTER_CMD.first,
        (LAST_OUTPUT - THRUSTER_CMD.first + 1) as usize,
    ))
}

fn direct_outputs(c: &Controller, t: f64, eta: &Vector6, nu: &Vector6) -> Vec<u64> {
    let cmd = c.command(t, eta, nu).unwrap();
    bits(
        &[
            &cmd.thruster_cmd[..],
            cmd.eta_d.as_slice(),
            cmd.tau_cmd.as_slice(),
            cmd.errors.sigma.as_slice(),
            cmd.alpha.as_slice(),
            cmd.beta.as_slice(),
        ]
        .concat(),
    )
}

/// A closed loop: the `auv` plant in Rust, its eta and nu set on the FMU, the FMU's thruster_cmd back to the
/// plant; a direct `auv::control::Controller` with the same configuration runs alongside. Every output equals
/// the direct call bit for bit at every communication point, with varying step sizes.
#[test]
fn outputs_equal_direct_controller_calls_bit_for_bit() {
    let config = controller_config();
    let f = new_fmu();
    configure(&f, &config);
    f.initialize();
    let mut direct = Controller::new(config).unwrap();
    let mut plant = Plant::new(&plant_config(), 0.0).unwrap();
    let mut t = 0.0;
    for k in 0..600 {
        let (eta, nu) = (*plant.eta(), *plant.nu());
        f.set_all(ETA.first, eta.as_slice());
        f.set_all(NU.first, nu.as_slice());
        assert_eq!(
            outputs(&f),
            direct_outputs(&direct, t, &eta, &nu),
            "step {k}"
        );
        let cmd = direct.command(t, &eta, &nu).unwrap();
        let h = if k % 4 == 0 { 0.02 } else { 0.01 };
        plant.step(&cmd.thruster_cmd, h).unwrap();
        direct.advance(&cmd, h).unwrap();
        assert_eq!(f.step(t, h), fmi2OK, "{}", f.last_message());
        t = plant.time();
    }
    // The run exercised the adaptation: alpha moved away from alpha0.
    let alpha = f.get(ALPHA.first, 6);
    assert!(alpha
        .iter()
        .zip(ControllerConfig::default().alpha0.iter())
        .any(|(a, a0)| a != a0));
}

/// Direct feedthrough (design.md §4): after the inputs are set, fmi2GetReal already returns the command for
/// them, before any fmi2DoStep; eta_d, alpha and beta (declared without dependencies) do not move with the
/// inputs.
#[test]
fn outputs_follow_the_inputs_before_any_step() {
    let f = new_fmu();
    f.initialize();
    let at_rest = f.get(THRUSTER_CMD.first, 38);
    let direct = Controller::new(ControllerConfig::default()).unwrap();
    assert_eq!(
        bits(&at_rest),
        direct_outputs(&direct, 0.0, &Vector6::zeros(), &Vector6::zeros())
    );
    let eta = Vector6::new(0.3, -0.1, 0.5, 0.05, 0.02, 0.3);
    f.set_all(ETA.first, eta.as_slice());
    let moved = f.get(THRUSTER_CMD.first, 38);
    assert_eq!(
        bits(&moved),
        direct_outputs(&direct, 0.0, &eta, &Vector6::zeros())
    );
    let nu = Vector6::new(0.1, 0.2, 0.0, 0.0, 0.0, 0.1);
    f.set_all(NU.first, nu.as_slice());
    let moved_again = f.get(THRUSTER_CMD.first, 38);
    assert_eq!(bits(&moved_again), direct_outputs(&direct, 0.0, &eta, &nu));
    let span =
        |v: &[f64], first: u32, n: usize| v[(first - THRUSTER_CMD.first) as usize..][..n].to_vec();
    for (first, n) in [
        (THRUSTER_CMD.first, 8),
        (TAU_CMD.first, 6),
        (SIGMA.first, 6),
    ] {
        assert_ne!(
            span(&at_rest, first, n),
            span(&moved, first, n),
            "output {first} ignores eta"
        );
        assert_ne!(
            span(&moved, first, n),
            span(&moved_again, first, n),
            "output {first} ignores nu"
        );
    }
    for (first, n) in [(ETA_D.first, 6), (ALPHA.first, 6), (BETA.first, 6)] {
        assert_eq!(
            span(&at_rest, first, n),
            span(&moved_again, first, n),
            "output {first}"
        );
    }
    // Getting does not advance anything: the same values again.
    assert_eq!(f.get(THRUSTER_CMD.first, 38), moved_again);
}

/// A NaN or infinite input is rejected with fmi2Error and a message; inputs, outputs and the internal state
/// stay as they were, and the run continues like one that never saw the bad value.
#[test]
fn non_finite_input_is_an_error_and_keeps_the_state() {
    let f = new_fmu();
    f.initialize();
    let mut direct = Controller::new(ControllerConfig::default()).unwrap();
    let eta = Vector6::new(0.1, 0.2, 0.1, 0.0, 0.01, 0.05);
    let nu = Vector6::new(0.2, 0.1, 0.0, 0.0, 0.0, 0.05);
    let mut t = 0.0;
    for _ in 0..20 {
        f.set_all(ETA.first, eta.as_slice());
        f.set_all(NU.first, nu.as_slice());
        assert_eq!(f.step(t, 0.01), fmi2OK);
        let cmd = direct.command(t, &eta, &nu).unwrap();
        direct.advance(&cmd, 0.01).unwrap();
        t += 0.01;
    }
    let before = outputs(&f);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for vr in [ETA.first + 3, NU.first + 1] {
            assert_eq!(f.set(vr, bad), fmi2Error, "vr {vr} = {bad}");
            assert!(!f.last_message().is_empty());
            assert_eq!(outputs(&f), before);
            assert_eq!(f.get(ETA.first, 6), eta.as_slice());
            assert_eq!(f.get(NU.first, 6), nu.as_slice());
        }
        // One call with all twelve inputs, the bad one last: none is applied.
        let mut values = [0.5; 12];
        values[11] = bad;
        assert_eq!(f.set_all_status(ETA.first, &values), fmi2Error);
        assert_eq!(outputs(&f), before);
        assert_eq!(
            f.get(ETA.first, 6),
            eta.as_slice(),
            "nothing of the call is set"
        );
    }
    assert_eq!(before, direct_outputs(&direct, t, &eta, &nu));
    assert_eq!(f.step(t, 0.01), fmi2OK);
    let cmd = direct.command(t, &eta, &nu).unwrap();
    direct.advance(&cmd, 0.01).unwrap();
    assert_eq!(outputs(&f), direct_outputs(&direct, t + 0.01, &eta, &nu));
}

/// One fmi2GetReal of references in any order — reversed, across array ends, repeated, mixed with
/// parameters — gives what one call per reference gives, and an input set in the same call sequence
/// reaches the outputs (the cache of the command is renewed by a batch set).
#[test]
fn batch_reads_in_any_order_equal_single_reads() {
    let f = new_fmu();
    f.initialize();
    let eta = [0.1, 0.2, 0.1, 0.0, 0.01, 0.05];
    let nu = [0.2, 0.1, 0.0, 0.0, 0.0, 0.05];
    f.set_all(ETA.first, &[eta, nu].concat()); // eta then nu: one call of twelve
    let mut vrs: Vec<u32> = (THRUSTER_CMD.first..THRUSTER_CMD.first + 8).rev().collect();
    vrs.extend(ETA.first + 4..NU.first + 2);
    vrs.extend(THRUSTER_CMD.first + 6..LAST_OUTPUT + 1); // every output array, one run
    vrs.extend([
        BETA.first,
        ALPHA.first + 5,
        SIGMA.first,
        SIGMA.first,
        K1.first,
        ETA_D.first + 2,
    ]);
    let batch = f.get_list(&vrs);
    let single: Vec<f64> = vrs.iter().map(|&vr| f.get(vr, 1)[0]).collect();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&batch), bits(&single));
    assert!(single.iter().all(|x| x.is_finite()));
    // A new input through the batch path changes the command.
    let before = f.get(THRUSTER_CMD.first, 8);
    f.set_all(ETA.first, &[0.5, 0.2, 0.1, 0.0, 0.01, 0.05]);
    assert_ne!(f.get(THRUSTER_CMD.first, 8), before);
}

#[test]
fn invalid_parameters_are_reported_at_initialization() {
    let f = new_fmu();
    assert_eq!(f.set(K2.first + 3, 0.0), fmi2OK);
    f.enter_initialization();
    // During initialization the outputs of an invalid parameter set are NaN, not a guess.
    assert!(f.get(THRUSTER_CMD.first, 8).iter().all(|x| x.is_nan()));
    assert_eq!(f.exit_initialization(), fmi2Error);
    assert!(f.last_message().contains("K2[4]"), "{}", f.last_message());

    let g = new_fmu();
    assert_eq!(g.set(MASS.first, -1.0), fmi2Error, "below min = 0");
    assert_eq!(
        g.set_int(CONTROLLER, 3),
        fmi2Error,
        "not an enumeration item"
    );
    let h = new_fmu();
    assert_eq!(h.set_int(CONTROLLER, ABSTSMC), fmi2OK);
    assert_eq!(h.set_all_status(ALPHA0.first, &[0.01; 6]), fmi2OK);
    h.enter_initialization();
    assert_eq!(h.exit_initialization(), fmi2Error);
    assert!(h.last_message().contains("alpha0"), "{}", h.last_message());
}

/// FMU state get/set and serialize/deserialize continue bit for bit, also in a fresh instance (the state
/// carries parameters, inputs, time and the controller's v and alpha).
#[test]
fn fmu_state_round_trips_bit_for_bit() {
    let config = controller_config();
    let f = new_fmu();
    configure(&f, &config);
    f.initialize();
    let input = |k: usize| {
        let s = k as f64 * 0.01;
        (
            Vector6::new(0.1 * s, 0.7 * s, 0.2 + 0.05 * s, 0.01, -0.02, 0.2 * s),
            Vector6::new(0.1, 0.7, 0.05, 0.0, 0.0, 0.2),
        )
    };
    let mut t = 0.0;
    for k in 0..40 {
        let (eta, nu) = input(k);
        f.set_all(ETA.first, eta.as_slice());
        f.set_all(NU.first, nu.as_slice());
        assert_eq!(f.step(t, 0.01), fmi2OK);
        t += 0.01;
    }
    let state = f.get_state();
    let continue_run = |f: &Fmu, t0: f64| {
        let mut t = t0;
        (40..90)
            .map(|k| {
                if k > 40 {
                    let (eta, nu) = input(k);
                    f.set_all(ETA.first, eta.as_slice());
                    f.set_all(NU.first, nu.as_slice());
                }
                let out = outputs(f);
                assert_eq!(f.step(t, 0.01), fmi2OK);
                t += 0.01;
                out
            })
            .collect::<Vec<_>>()
    };
    let first = continue_run(&f, t);
    assert_eq!(f.set_state(state), fmi2OK);
    assert_eq!(continue_run(&f, t), first);

    let bytes = f.serialize(state);
    let g = new_fmu();
    let restored = g.deserialize(&bytes);
    assert_eq!(g.set_state(restored), fmi2OK);
    assert_eq!(
        g.get(MASS.first, 1),
        vec![config.nominal.mass],
        "parameters travel with the state"
    );
    assert_eq!(continue_run(&g, t), first);
}

/// Eq. (24) at initialisation: with the paper's epsilon = 0.01, lambda = 0.1 the bound is 0.12008 (by hand in
/// `auv::control::adaptation`). The defaults (mu = 0, alpha0 = 1) pass silently; the boundary-layer option with
/// the default alpha_min = 0.1 returns fmi2Warning from fmi2ExitInitializationMode and names the gain; an alpha0
/// below the bound does so for the BSTSMC too. The controller is built either way (the bound is sufficient,
/// not necessary) and steps.
#[test]
fn gains_below_the_finite_time_bound_of_eq_24_are_warned_at_initialisation() {
    let f = new_fmu();
    f.initialize();

    let f = new_fmu();
    assert_eq!(f.set_int(CONTROLLER, ABSTSMC), fmi2OK);
    f.set_all(MU.first, &[0.01; 6]);
    f.enter_initialization();
    assert_eq!(f.exit_initialization(), fmi2Warning);
    let message = f.last_message();
    assert!(message.contains("alpha_min[6] = 0.1"), "{message}");
    assert!(message.contains("0.120080"), "{message}");
    assert_eq!(f.step(0.0, 0.01), fmi2OK, "{}", f.last_message());

    let f = new_fmu();
    assert_eq!(f.set(ALPHA0.first + 2, 0.12), fmi2OK);
    f.enter_initialization();
    assert_eq!(f.exit_initialization(), fmi2Warning);
    assert!(
        f.last_message().contains("alpha0[3] = 0.12"),
        "{}",
        f.last_message()
    );
}

/// beta0 left at 0 follows eq. (17) from the controller's own alpha0, epsilon, lambda; set explicitly it is
/// kept. By hand: alpha0 = 2, epsilon = 0.05, lambda = 0.3 give 2·0.05·2 + 0.3 + 4·0.0025 = 0.51.
#[test]
fn bstsmc_beta0_follows_eq_17_unless_set() {
    let f = new_fmu();
    f.set_all(ALPHA0.first, &[2.0; 6]);
    f.set_all(EPSILON.first, &[0.05; 6]);
    f.set_all(LAMBDA.first, &[0.3; 6]);
    assert_eq!(f.set(BETA0.first + 4, 0.7), fmi2OK);
    f.initialize();
    let beta = f.get(BETA.first, 6);
    for (i, b) in beta.iter().enumerate() {
        let want = if i == 4 { 0.7 } else { 0.51 };
        assert!((b - want).abs() < 1e-15, "beta[{}] = {b}", i + 1);
    }
}
