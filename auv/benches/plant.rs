//! Cost of the plant: one RK4 substep (four evaluations of eq. 1–2), one 0.01 s communication step at the
//! default `max_step`, the 180 s paper run of the plant alone (18 000 steps, held commands) and with the
//! BSTSMC in the loop.
//! `cargo bench -p auv --bench plant`

use std::hint::black_box;

use auv::control::{Controller, ControllerConfig};
use auv::environment::{Current, Disturbance};
use auv::plant::{rk4_step, Plant, PlantConfig, State};
use auv::thrusters::ThrusterFault;
use auv::Vector6;
use criterion::{criterion_group, criterion_main, Criterion};

/// A configuration with every term active (current, disturbance with sines, fault pending).
fn busy_config() -> PlantConfig {
    PlantConfig {
        fault: ThrusterFault {
            thruster: 3,
            time: 1e9,
            effectiveness: 0.0,
        },
        current: Current {
            speed: 0.2,
            direction: 0.8,
        },
        disturbance: Disturbance {
            bias: Vector6::repeat(0.5),
            amplitude: Vector6::repeat(1.0),
            frequency: Vector6::repeat(0.1),
        },
        eta0: Vector6::new(1.0, 2.0, 3.0, 0.1, -0.05, 0.7),
        nu0: Vector6::new(0.5, -0.1, 0.05, 0.1, -0.2, 0.2),
        ..Default::default()
    }
}

fn benches(c: &mut Criterion) {
    let plant = Plant::new(&busy_config(), 0.0).unwrap();
    let mut x = State::zeros();
    x.fixed_rows_mut::<6>(0).copy_from(plant.eta());
    x.fixed_rows_mut::<6>(6).copy_from(plant.nu());
    let tau = Vector6::new(10.0, -3.0, 2.0, 0.1, -0.2, 0.3);
    c.bench_function("derivative (eq. 1-2, one evaluation)", |b| {
        b.iter(|| plant.derivative(black_box(0.3), black_box(&x), black_box(&tau)))
    });
    let nominal = Plant::new(
        &PlantConfig {
            eta0: busy_config().eta0,
            nu0: busy_config().nu0,
            ..Default::default()
        },
        0.0,
    )
    .unwrap();
    c.bench_function("derivative, nominal (no current, no disturbance)", |b| {
        b.iter(|| nominal.derivative(black_box(0.3), black_box(&x), black_box(&tau)))
    });
    // The model's trigonometry (libm: the same bits on every platform) beside the platform's C library
    // (glibc here) it replaced, in one run: the price of bit-identical results.
    c.bench_function(
        "trigonometry alone (3 sin_cos, the floor of one derivative), libm",
        |b| {
            b.iter(|| {
                let e = black_box(&x);
                let (a, b2, c2) = (libm::sincos(e[3]), libm::sincos(e[4]), libm::sincos(e[5]));
                a.0 + a.1 + b2.0 + b2.1 + c2.0 + c2.1
            })
        },
    );
    #[allow(clippy::disallowed_methods)] // the platform's libm, measured for comparison only
    c.bench_function(
        "trigonometry alone (3 sin_cos), the platform's libm (std)",
        |b| {
            b.iter(|| {
                let e = black_box(&x);
                let (a, b2, c2) = (e[3].sin_cos(), e[4].sin_cos(), e[5].sin_cos());
                a.0 + a.1 + b2.0 + b2.1 + c2.0 + c2.1
            })
        },
    );
    c.bench_function("rk4 substep", |b| {
        b.iter(|| {
            rk4_step(
                |t, x| plant.derivative(t, x, &tau),
                black_box(0.3),
                black_box(&x),
                black_box(0.01),
            )
        })
    });
    let cmd = [10.0, 8.0, -6.0, -4.0, 2.0, -3.0, 1.0, 5.0];
    c.bench_function("plant step 0.01 s (default max_step)", |b| {
        let mut p = plant.clone();
        b.iter(|| {
            let mut q = p.clone();
            q.step(black_box(&cmd), black_box(0.01)).unwrap();
            p = black_box(q).clone();
        })
    });
    c.bench_function("plant 180 s (18000 steps of 0.01 s)", |b| {
        b.iter(|| {
            let mut p = plant.clone();
            for _ in 0..18_000 {
                p.step(black_box(&cmd), 0.01).unwrap();
            }
            black_box(p.state().eta)
        })
    });
    // The paper's closed loop (plant settings of scenarios/paper-*.toml, BSTSMC with default gains): the
    // budget for the whole 180 s run is 60 ms.
    let scenario = PlantConfig {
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
    let controller = Controller::new(ControllerConfig::default()).unwrap();
    let start = Plant::new(&scenario, 0.0).unwrap();
    c.bench_function("closed loop 180 s (plant + BSTSMC, 18000 steps)", |b| {
        b.iter(|| {
            let mut plant = start.clone();
            let mut controller = controller.clone();
            for k in 0..18_000 {
                let command = controller
                    .command(k as f64 * 0.01, plant.eta(), plant.nu())
                    .unwrap();
                plant.step(&command.thruster_cmd, 0.01).unwrap();
                controller.advance(&command, 0.01).unwrap();
            }
            black_box(plant.state().eta)
        })
    });
}

criterion_group!(plant, benches);
criterion_main!(plant);
