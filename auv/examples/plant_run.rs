//! The plant over the paper's 180 s at h = 0.01 s with the scenario-file environment, alone (held sine
//! commands) or with `closed` in the loop with the BSTSMC; 20 runs. For profiling and CPU time, which a busy
//! machine distorts less than wall time: `perf stat -e task-clock target/release/examples/plant_run [closed]`.

use auv::control::{Controller, ControllerConfig};
use auv::environment::{Current, Disturbance};
use auv::plant::{Plant, PlantConfig};
use auv::thrusters::ThrusterFault;
use auv::Vector6;

fn main() {
    let config = PlantConfig {
        fault: ThrusterFault {
            thruster: 3,
            time: 0.0,
            effectiveness: 0.0,
        },
        current: Current {
            speed: 0.1,
            direction: std::f64::consts::FRAC_PI_4,
        },
        disturbance: Disturbance {
            bias: Vector6::new(1.0, 1.0, 1.0, 0.0, 0.0, 0.0),
            amplitude: Vector6::new(2.0, 2.0, 2.0, 0.2, 0.2, 0.2),
            frequency: Vector6::repeat(0.05),
        },
        ..Default::default()
    };
    let closed = std::env::args().any(|a| a == "closed");
    let controller = Controller::new(ControllerConfig::default()).unwrap();
    let runs = 20;
    let start = std::time::Instant::now();
    let mut checksum = 0.0;
    for _ in 0..runs {
        let mut plant = Plant::new(&config, 0.0).unwrap();
        let mut controller = controller.clone();
        for k in 0..18_000 {
            if closed {
                let command = controller
                    .command(k as f64 * 0.01, plant.eta(), plant.nu())
                    .unwrap();
                plant.step(&command.thruster_cmd, 0.01).unwrap();
                controller.advance(&command, 0.01).unwrap();
            } else {
                let c = libm::sin(k as f64 * 0.01) * 10.0;
                plant
                    .step(&[c, c, -c, -c, 1.0, -1.0, 1.0, -1.0], 0.01)
                    .unwrap();
            }
        }
        checksum += plant.eta()[0];
    }
    let per_run = start.elapsed().as_secs_f64() * 1e3 / runs as f64;
    println!("{per_run:.2} ms wall per 180 s run ({runs} runs, closed loop: {closed}; checksum {checksum})");
}
