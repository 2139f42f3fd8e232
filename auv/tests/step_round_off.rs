//! The plant's discretisation must not depend on how an importer rounds its time grid (issue 15).
//! OMSimulator accumulates t += 0.01 and passes h = t_{k+1} − t_k, which varies between
//! 0.009999999999999787 and 0.010000000000005116; fmusim's grid does the same now and then. Each such step
//! must still be one RK4 substep of max_step = 0.01, and a run on that grid must match the run at exactly
//! h = 0.01 as closely as the step sizes themselves do.

use auv::environment::{Current, Disturbance};
use auv::plant::{rk4_step, substep_count, Plant, PlantConfig, State, DEFAULT_MAX_STEP};
use auv::thrusters::ThrusterFault;
use auv::Vector6;

/// The step sizes OMSimulator's accumulated grid produced around h = 0.01 (a few ulps off), and 0.01.
const ROUNDED_STEPS: [f64; 4] = [
    0.010000000000005116,
    0.009999999999999787,
    0.010000000000000009,
    0.01,
];

#[test]
fn a_step_a_few_ulps_off_max_step_is_one_substep() {
    for h in ROUNDED_STEPS {
        assert_eq!(substep_count(h, DEFAULT_MAX_STEP), 1, "h = {h:e}");
        assert_eq!(
            substep_count(2.0 * h, DEFAULT_MAX_STEP),
            2,
            "2h = {:e}",
            2.0 * h
        );
        assert_eq!(substep_count(h, 0.0025), 4, "h = {h:e}, max_step 0.0025");
    }
    // A real excess is still split: 1e-7 relative is far beyond round-off (1e-9 tolerance).
    assert_eq!(substep_count(0.01 * (1.0 + 1e-7), 0.01), 2);
    assert_eq!(substep_count(0.015, 0.01), 2);
    assert_eq!(substep_count(1e-6, 0.01), 1);
}

/// A plant away from every equilibrium: moving, turning, thrusting, with current and a disturbance.
fn moving_plant() -> (Plant, [f64; 8]) {
    let config = PlantConfig {
        current: Current {
            speed: 0.15,
            direction: 0.8,
        },
        disturbance: Disturbance {
            bias: Vector6::new(1.0, -0.5, 0.8, 0.05, -0.05, 0.1),
            amplitude: Vector6::new(2.0, 1.5, 1.0, 0.1, 0.1, 0.2),
            frequency: Vector6::from_element(0.15),
        },
        fault: ThrusterFault::NONE,
        nu0: Vector6::new(0.8, 0.1, 0.06, 0.05, -0.04, 0.25),
        eta0: Vector6::new(1.0, -2.0, 0.5, 0.1, -0.05, 0.7),
        ..Default::default()
    };
    let plant = Plant::new(&config, 0.0).unwrap();
    (plant, [20.0, -10.0, 15.0, -5.0, 8.0, -8.0, 12.0, -12.0])
}

fn state(p: &Plant) -> State {
    let mut x = State::zeros();
    x.fixed_rows_mut::<6>(0).copy_from(p.eta());
    x.fixed_rows_mut::<6>(6).copy_from(p.nu());
    x
}

/// One plant step of a rounded h is exactly one classic RK4 step of h (computed here with `rk4_step` and the
/// plant's own derivative), not two half steps: two substeps differ from one by the RK4 truncation error,
/// ≈ 1e-11 here, while one substep reproduces the independent step to round-off (1e-14).
#[test]
fn a_rounded_step_is_one_rk4_step_of_that_size() {
    for h in ROUNDED_STEPS {
        let (mut plant, cmd) = moving_plant();
        let x0 = state(&plant);
        plant.step(&cmd, h).unwrap();
        let tau = *plant.tau();
        let one = rk4_step(|t, x| plant.derivative(t, x, &tau), 0.0, &x0, h);
        let half = rk4_step(|t, x| plant.derivative(t, x, &tau), 0.0, &x0, h / 2.0);
        let two = rk4_step(|t, x| plant.derivative(t, x, &tau), h / 2.0, &half, h / 2.0);
        let got = state(&plant);
        let to_one = (got - one).amax();
        let one_to_two = (one - two).amax();
        println!("h = {h:e}: |plant - one RK4 step| = {to_one:e}, |one - two half steps| = {one_to_two:e}");
        assert!(
            one_to_two > 1e-13,
            "the test must tell one substep from two ({one_to_two:e})"
        );
        assert!(to_one < 1e-14, "h = {h:e}: {to_one:e} from one RK4 step");
    }
}

/// 18,000 steps (the paper run's 180 s) on OMSimulator's accumulated grid (t += 0.01, h = t_{k+1} − t_k)
/// against an independent integration with exactly h = 0.01 at t_k = k·0.01, one `rk4_step` per step. Each
/// grid step differs from 0.01 by at most 5.2e-15 s and the grid from k·0.01 by < 1e-11 s; with rates of a
/// few units that moves the state by < 1e-10, so 1e-9 is the tolerance. Two substeps on a fraction of the
/// steps (the round-off dependence) put the plant 1e-6…1e-5 away.
#[test]
fn an_accumulated_time_grid_gives_the_run_at_exact_steps() {
    let (mut plant, cmd) = moving_plant();
    let mut x = state(&plant);
    let mut t = 0.0f64;
    let mut off_by_ulps = 0;
    let mut worst: f64 = 0.0;
    for k in 0..18_000 {
        let next = t + 0.01;
        let h = next - t;
        if h != 0.01 {
            off_by_ulps += 1;
        }
        plant.step(&cmd, h).unwrap();
        let tau = *plant.tau();
        x = rk4_step(
            |t, x| plant.derivative(t, x, &tau),
            k as f64 * 0.01,
            &x,
            0.01,
        );
        worst = worst.max((state(&plant) - x).amax());
        t = next;
    }
    println!("{off_by_ulps} of 18000 steps off 0.01 by ulps; largest state difference {worst:e}");
    assert!(off_by_ulps > 1000, "the grid must exercise rounded steps");
    assert!(worst < 1e-9, "largest state difference {worst:e}");
}
