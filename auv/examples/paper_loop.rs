//! The paper scenario (Section IV) in a pure-Rust closed loop: BSTSMC and ABSTSMC with their default gains on
//! the default plant, 3D spiral, 180 s, h = 0.01 s, thruster 3 dead from t = 0, a current and a disturbance
//! (see `paper_scenario`). Prints Tables I–VI's metrics for both controllers, saturation and chattering
//! indicators, and the wall time of each run.
//!
//! `cargo run --release -p auv --example paper_loop`

use std::time::Instant;

use auv::control::closed_loop::{run, Sample};
use auv::control::{Controller, ControllerConfig, ControllerKind};
use auv::environment::{Current, Disturbance};
use auv::metrics::{max_abs, mean_integral_abs, Window};
use auv::plant::{Plant, PlantConfig};
use auv::thrusters::ThrusterFault;
use auv::{Vector6, THRUSTERS};

/// The plant of the paper scenario. Thruster 3 is dead for the whole run: the paper's Table V reports no force
/// for it at all, which only a fault from t = 0 gives. Current 0.15 m/s setting north-east (unknown to the
/// controller): a mild tidal/pool current, a fifth of the spiral's 0.8 m/s, across both horizontal axes so
/// that the relative speed varies around the circle. Disturbance: bias plus one sinusoid per DOF at wave
/// periods of 5–10 s (0.1–0.2 Hz), a few newtons (about 5–10 % of the thrust the vehicle has with T3 dead) and
/// a few tenths of a newton metre (tilting the vehicle by ~5° against its 2.3 N m/rad restoring moment if
/// uncompensated).
fn paper_scenario() -> PlantConfig {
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

struct Record {
    time: Vec<f64>,
    error: [Vec<f64>; 6],
    thrust: [Vec<f64>; THRUSTERS],
    saturated_samples: usize,
    /// Samples in which a thruster other than the dead T3 was commanded beyond its limits.
    saturated_healthy: usize,
    /// Time of the last such sample (s).
    last_healthy_saturation: f64,
    alpha_end: Vector6,
}

fn simulate(kind: ControllerKind) -> (Record, f64) {
    let h = 0.01;
    let steps = 18_000;
    let mut rec = Record {
        time: Vec::with_capacity(steps + 1),
        error: Default::default(),
        thrust: Default::default(),
        saturated_samples: 0,
        saturated_healthy: 0,
        last_healthy_saturation: f64::NAN,
        alpha_end: Vector6::zeros(),
    };
    let mut controller = Controller::new(ControllerConfig {
        kind,
        ..ControllerConfig::default()
    })
    .unwrap();
    let mut plant = Plant::new(&paper_scenario(), 0.0).unwrap();
    let start = Instant::now();
    run(&mut controller, &mut plant, h, steps, |s: &Sample| {
        rec.time.push(s.time);
        for i in 0..6 {
            rec.error[i].push(s.command.errors.z1[i]);
        }
        for i in 0..THRUSTERS {
            rec.thrust[i].push(s.thrust[i]);
        }
        if s.command.saturated.iter().any(|&b| b) {
            rec.saturated_samples += 1;
        }
        if s.command
            .saturated
            .iter()
            .enumerate()
            .any(|(i, &b)| b && i != 2)
        {
            rec.saturated_healthy += 1;
            rec.last_healthy_saturation = s.time;
        }
        rec.alpha_end = s.command.alpha;
    })
    .unwrap();
    let elapsed = start.elapsed().as_secs_f64();
    (rec, elapsed)
}

fn main() {
    let names = [
        "x (m)",
        "y (m)",
        "z (m)",
        "phi (deg)",
        "theta (deg)",
        "psi (deg)",
    ];
    let runs = [ControllerKind::Bstsmc, ControllerKind::Abstsmc].map(|k| (k, simulate(k)));
    for (title, window) in [
        ("MIAE [0, 165] s (Table II)", Window::new(0.0, 165.0)),
        ("MaxAE [0, 165] s (Table I)", Window::new(0.0, 165.0)),
        ("MIAE [165, 180] s (Table IV)", Window::new(165.0, 180.0)),
        ("MaxAE [165, 180] s (Table III)", Window::new(165.0, 180.0)),
    ] {
        println!("\n{title}\n{:<12} {:>12} {:>12}", "", "BSTSMC", "ABSTSMC");
        for (i, name) in names.iter().enumerate() {
            let scale = if i >= 3 {
                180.0 / std::f64::consts::PI
            } else {
                1.0
            };
            let v: Vec<f64> = runs
                .iter()
                .map(|(_, (r, _))| {
                    let f = if title.starts_with("MIAE") {
                        mean_integral_abs
                    } else {
                        max_abs
                    };
                    f(&r.time, &r.error[i], window).unwrap() * scale
                })
                .collect();
            println!("{name:<12} {:>12.4} {:>12.4}", v[0], v[1]);
        }
    }
    let all = Window::new(0.0, 180.0);
    println!("\nThrust over [0, 180] s: max |f| / mean |f| (N) (Tables V, VI)");
    println!("{:<12} {:>20} {:>20}", "", "BSTSMC", "ABSTSMC");
    for i in 0..THRUSTERS {
        let v: Vec<String> = runs
            .iter()
            .map(|(_, (r, _))| {
                let mx = max_abs(&r.time, &r.thrust[i], all).unwrap();
                let mean = mean_integral_abs(&r.time, &r.thrust[i], all).unwrap();
                format!("{mx:.3} / {mean:.3}")
            })
            .collect();
        println!("{:<12} {:>20} {:>20}", format!("T{}", i + 1), v[0], v[1]);
    }
    println!("\nChattering: mean |f(t_k+1) − f(t_k)| per step, over [10, 180] s (N)");
    for (kind, (r, _)) in &runs {
        let k0 = 1000;
        let per: Vec<String> = (0..THRUSTERS)
            .map(|i| {
                let f = &r.thrust[i][k0..];
                let tv: f64 =
                    f.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>() / (f.len() - 1) as f64;
                format!("{tv:.4}")
            })
            .collect();
        println!("{kind:?}: {}", per.join(" "));
    }
    for (kind, (r, elapsed)) in &runs {
        println!(
            "{kind:?}: samples with a command beyond the limits {:.2} % (healthy thrusters only: {:.2} %, the last at \
             t = {:.2} s), alpha at 180 s {:?}, closed loop 180 s in {:.1} ms",
            100.0 * r.saturated_samples as f64 / r.time.len() as f64,
            100.0 * r.saturated_healthy as f64 / r.time.len() as f64,
            r.last_healthy_saturation,
            r.alpha_end.as_slice().iter().map(|a| (a * 1000.0).round() / 1000.0).collect::<Vec<_>>(),
            elapsed * 1e3
        );
    }
}
