//! The plant alone over the paper's 180 s at h = 0.01 s with the scenario-file environment (for profiling:
//! `perf record target/release/examples/plant_run`).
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
    let runs = 20;
    let start = std::time::Instant::now();
    let mut sum = 0.0;
    for _ in 0..runs {
        let mut plant = Plant::new(&config, 0.0).unwrap();
        for k in 0..18_000 {
            let c = (k as f64 * 0.01).sin() * 10.0;
            plant
                .step(&[c, c, -c, -c, 1.0, -1.0, 1.0, -1.0], 0.01)
                .unwrap();
        }
        sum += plant.eta()[0];
    }
    println!(
        "{:.2} ms per 180 s run ({sum})",
        start.elapsed().as_secs_f64() * 1e3 / runs as f64
    );
}
