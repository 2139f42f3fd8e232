//! Cost of the controller: one sample (`Controller::command`), one sample plus `advance`, and the 180 s paper
//! run in closed loop with the plant (18 000 steps of 0.01 s) next to the plant alone over the same run, so
//! the controller's share is a ratio measured side by side.
//! `cargo bench -p auv --bench control`

use std::hint::black_box;

use auv::control::closed_loop::run;
use auv::control::{Controller, ControllerConfig, ControllerKind};
use auv::environment::{Current, Disturbance};
use auv::plant::{Plant, PlantConfig};
use auv::thrusters::ThrusterFault;
use auv::Vector6;
use criterion::{criterion_group, criterion_main, Criterion};

/// The paper scenario of `examples/paper_loop.rs`.
fn paper_plant() -> PlantConfig {
    PlantConfig {
        fault: ThrusterFault {
            thruster: 3,
            time: 0.0,
            effectiveness: 0.0,
        },
        current: Current {
            speed: 0.15,
            direction: std::f64::consts::FRAC_PI_4,
        },
        disturbance: Disturbance {
            bias: Vector6::new(2.0, -1.5, 1.0, 0.1, -0.1, 0.05),
            amplitude: Vector6::new(3.0, 3.0, 2.0, 0.2, 0.2, 0.1),
            frequency: Vector6::new(0.1, 0.125, 0.15, 0.2, 0.2, 0.1),
        },
        ..PlantConfig::default()
    }
}

fn benches(c: &mut Criterion) {
    let eta = Vector6::new(1.0, 2.0, 3.0, 0.1, -0.05, 0.7);
    let nu = Vector6::new(0.5, -0.1, 0.05, 0.1, -0.2, 0.2);
    for kind in [ControllerKind::Bstsmc, ControllerKind::Abstsmc] {
        let controller = Controller::new(ControllerConfig {
            kind,
            ..Default::default()
        })
        .unwrap();
        c.bench_function(&format!("{kind:?} command (one sample)"), |b| {
            b.iter(|| {
                controller
                    .command(black_box(12.3), black_box(&eta), black_box(&nu))
                    .unwrap()
            })
        });
        let mut stepping = controller.clone();
        c.bench_function(&format!("{kind:?} command + advance"), |b| {
            b.iter(|| {
                let cmd = stepping
                    .command(black_box(12.3), black_box(&eta), black_box(&nu))
                    .unwrap();
                stepping.advance(&cmd, 0.01).unwrap();
                cmd.thruster_cmd[0]
            })
        });
    }
    let mut group = c.benchmark_group("paper run 180 s, h = 0.01 s");
    group.sample_size(20);
    group.bench_function("plant alone (commands held at zero)", |b| {
        b.iter(|| {
            let mut plant = Plant::new(&paper_plant(), 0.0).unwrap();
            for _ in 0..18_000 {
                plant.step(&[0.0; 8], 0.01).unwrap();
            }
            *plant.eta()
        })
    });
    for kind in [ControllerKind::Bstsmc, ControllerKind::Abstsmc] {
        group.bench_function(format!("closed loop, {kind:?} + plant"), |b| {
            b.iter(|| {
                let mut controller = Controller::new(ControllerConfig {
                    kind,
                    ..Default::default()
                })
                .unwrap();
                let mut plant = Plant::new(&paper_plant(), 0.0).unwrap();
                let mut last = 0.0;
                run(&mut controller, &mut plant, 0.01, 18_000, |s| {
                    last = s.command.lyapunov
                })
                .unwrap();
                last
            })
        });
    }
    group.finish();
}

criterion_group!(control, benches);
criterion_main!(control);
