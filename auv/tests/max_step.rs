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

/// Found by the C-ABI fuzz target (fuzz/regressions/c_abi_plant/dostep-1e300-hangs): a step of 1e300 s,
/// or a max_step of 1e-300 s, asked for ~1e302 substeps and never returned. Refused now, before
/// anything changes; the largest step still taken is MAX_SUBSTEPS substeps long.
#[test]
fn a_step_of_too_many_substeps_is_refused_and_changes_nothing() {
    use auv::plant::{Plant, PlantError, MAX_SUBSTEPS};
    let cmd = [0.0; auv::THRUSTERS];
    for (max_step, h) in [(DEFAULT_MAX_STEP, 1e300), (1e-300, 0.01)] {
        let config = PlantConfig {
            max_step,
            ..Default::default()
        };
        let mut plant = Plant::new(&config, 0.0).unwrap();
        let before = *plant.state();
        let e = plant.step(&cmd, h).unwrap_err();
        assert!(matches!(e, PlantError::TooManySubsteps { .. }), "{e}");
        assert!(e.to_string().contains("substeps of max_step"), "{e}");
        assert_eq!(plant.state(), &before);
    }
    // MAX_SUBSTEPS substeps exactly is still a step.
    let config = PlantConfig {
        max_step: 1e-6,
        ..Default::default()
    };
    let mut plant = Plant::new(&config, 0.0).unwrap();
    plant.step(&cmd, 1e-6 * MAX_SUBSTEPS as f64).unwrap();
}
