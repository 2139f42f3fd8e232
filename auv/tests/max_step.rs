//! The default RK4 substep bound meets the convergence criterion of issue 3 on the paper scenario: over the
//! 180 s spiral in closed loop (communication step 0.01 s) the state differs from a run with a 10× finer
//! substep by less than 1e-6 m and 1e-6 rad. The full study over several bounds is
//! `cargo run --release -p auv --example max_step_study`.

mod common;

use auv::environment::{Current, Disturbance};
use auv::plant::{PlantConfig, DEFAULT_MAX_STEP};
use auv::thrusters::ThrusterFault;
use auv::Vector6;
use common::closed_loop;

#[test]
fn default_max_step_converges_on_the_paper_scenario() {
    // The harder of the study's two cases: thruster 3 dead from 60 s, current and disturbance on.
    let base = PlantConfig {
        fault: ThrusterFault {
            thruster: 3,
            time: 60.0,
            effectiveness: 0.0,
        },
        current: Current {
            speed: 0.2,
            direction: 45f64.to_radians(),
        },
        disturbance: Disturbance {
            bias: Vector6::new(1.0, 1.0, 0.5, 0.0, 0.0, 0.1),
            amplitude: Vector6::new(2.0, 2.0, 1.0, 0.1, 0.1, 0.2),
            frequency: Vector6::new(0.1, 0.15, 0.2, 0.3, 0.25, 0.05),
        },
        ..Default::default()
    };
    assert_eq!(base.max_step, DEFAULT_MAX_STEP);
    let coarse = closed_loop::run(&base, 180.0, 0.01);
    let fine = closed_loop::run(
        &PlantConfig {
            max_step: DEFAULT_MAX_STEP / 10.0,
            ..base
        },
        180.0,
        0.01,
    );
    let (tracking_pos, _) = closed_loop::max_tracking_error(&coarse);
    assert!(
        tracking_pos < 2.0,
        "the loop must follow the spiral (max error {tracking_pos} m)"
    );
    let (dp, da) = closed_loop::max_deviation(&coarse, &fine);
    println!("max_step {DEFAULT_MAX_STEP} s vs /10 over 180 s: {dp:e} m, {da:e} rad (tolerance 1e-6 each)");
    assert!(dp < 1e-6 && da < 1e-6);
}
