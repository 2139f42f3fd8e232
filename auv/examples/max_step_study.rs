//! Convergence study for the default RK4 substep bound `auv::plant::DEFAULT_MAX_STEP`: the paper's 180 s
//! spiral in closed loop at communication step 0.01 s, each candidate `max_step` against a 10× finer one,
//! with the PD stand-in of `tests/common/closed_loop.rs` and with the paper's BSTSMC and ABSTSMC.
//! `cargo run --release -p auv --example max_step_study`

// The example uses only part of the test helpers.
#[allow(dead_code)]
#[path = "../tests/common/closed_loop.rs"]
mod closed_loop;

use auv::control::ControllerKind;
use auv::environment::{Current, Disturbance};
use auv::plant::{PlantConfig, PlantState};
use auv::thrusters::ThrusterFault;
use auv::Vector6;
use closed_loop::Perturbation;

type Loop = fn(&PlantConfig, Option<Perturbation>) -> Vec<PlantState>;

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
    // The plant settings of scenarios/paper-{bstsmc,abstsmc}.toml (thruster 3 dead from t = 0, current
    // 0.1 m/s towards north-east, disturbance at 0.05 Hz).
    let scenario_file = PlantConfig {
        fault: ThrusterFault {
            thruster: 3,
            time: 0.0,
            effectiveness: 0.0,
        },
        current: Current {
            speed: 0.1,
            direction: 45f64.to_radians(),
        },
        disturbance: Disturbance {
            bias: Vector6::new(1.0, 1.0, 1.0, 0.0, 0.0, 0.0),
            amplitude: Vector6::new(2.0, 2.0, 2.0, 0.2, 0.2, 0.2),
            frequency: Vector6::repeat(0.05),
        },
        ..Default::default()
    };
    let loops: [(&str, Loop); 3] = [
        ("PD stand-in", |c, p| {
            closed_loop::run_perturbed(c, 180.0, 0.01, p)
        }),
        ("BSTSMC", |c, p| {
            closed_loop::run_paper_controller(c, ControllerKind::Bstsmc, 180.0, 0.01, p)
        }),
        ("ABSTSMC", |c, p| {
            closed_loop::run_paper_controller(c, ControllerKind::Abstsmc, 180.0, 0.01, p)
        }),
    ];
    for (controller, run) in loops {
        let cases = [
            ("nominal", &nominal),
            ("thruster 3 dead from 60 s, current, disturbance", &faulty),
            ("scenarios/paper-*.toml plant settings", &scenario_file),
        ];
        for (name, base) in cases {
            let reference = run(base, None);
            let (tp, ta) = closed_loop::max_tracking_error(&reference);
            println!("{controller}, {name}: max tracking error {tp:.3} m, {ta:.3} rad");
            println!("  max_step [s]   max |d pos| [m]   max |d att| [rad]   (vs max_step / 10, over 180 s)");
            for max_step in [0.01, 0.005, 0.0025, 0.002, 0.001] {
                let coarse = run(
                    &PlantConfig {
                        max_step,
                        ..base.clone()
                    },
                    None,
                );
                let fine = run(
                    &PlantConfig {
                        max_step: max_step / 10.0,
                        ..base.clone()
                    },
                    None,
                );
                let (dp, da) = closed_loop::max_deviation(&coarse, &fine);
                println!("  {max_step:<13} {dp:<17.3e} {da:.3e}");
            }
            // Resolution floor of the closed loop itself: the same max_step, x moved by 1e-12 m after 1 s
            // (not at t = 0, where several sliding variables are exactly 0 and any change flips a sign).
            // A control law with sampled sign functions amplifies any difference; below this floor no
            // integrator setting can make two runs agree.
            let kick = Perturbation {
                after_steps: 100,
                dx: 1e-12,
            };
            let perturbed = run(base, Some(kick));
            let (dp, da) = closed_loop::max_deviation(&reference, &perturbed);
            println!("  floor: x + 1e-12 m at t = 1 s, same max_step: {dp:.3e} m, {da:.3e} rad");
        }
    }
}
