//! Convergence study for the default RK4 substep bound `auv::plant::DEFAULT_MAX_STEP`: the paper's 180 s
//! spiral in closed loop at communication step 0.01 s, each candidate `max_step` against a 10× finer one.
//! `cargo run --release -p auv --example max_step_study`

#[path = "../tests/common/closed_loop.rs"]
mod closed_loop;

use auv::environment::{Current, Disturbance};
use auv::plant::PlantConfig;
use auv::thrusters::ThrusterFault;
use auv::Vector6;

fn main() {
    let nominal = PlantConfig::default();
    let faulty = PlantConfig {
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
    for (name, base) in [("nominal", nominal), ("fault+current+disturbance", faulty)] {
        let reference = closed_loop::run(&base, 180.0, 0.01);
        let (tp, ta) = closed_loop::max_tracking_error(&reference);
        println!("{name}: tracking error of the PD loop max {tp:.3} m, {ta:.3} rad");
        println!(
            "  max_step [s]   max |d pos| [m]   max |d att| [rad]   (vs max_step / 10, over 180 s)"
        );
        for max_step in [0.01, 0.005, 0.0025, 0.001] {
            let coarse = closed_loop::run(
                &PlantConfig {
                    max_step,
                    ..base.clone()
                },
                180.0,
                0.01,
            );
            let fine = closed_loop::run(
                &PlantConfig {
                    max_step: max_step / 10.0,
                    ..base.clone()
                },
                180.0,
                0.01,
            );
            let (dp, da) = closed_loop::max_deviation(&coarse, &fine);
            println!("  {max_step:<13} {dp:<17.3e} {da:.3e}");
        }
    }
}
