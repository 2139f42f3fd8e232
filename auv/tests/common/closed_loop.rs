//! A closed loop for studies of the plant alone: the paper's spiral (design.md §3, NED) tracked by a simple
//! transpose-Jacobian PD law with restoring-force and damping feed-forward, sampled every communication step
//! and allocated with the pseudo-inverse of B. Not the paper's controller (that is `auv::control`): it only
//! has to produce a realistic 180 s spiral run with saturating, faulty thrust to measure integration error.

use auv::angles::wrap_to_pi;
use auv::dynamics::{damping_coefficients, restoring_forces};
use auv::kinematics::{j_inverse, j_matrix};
use auv::plant::{Plant, PlantConfig, PlantState};
use auv::Vector6;
use nalgebra::SMatrix;

/// Spiral of the paper in NED: U_d = 4 m, w_d = 0.06 m/s, r_d = 0.2 rad/s, eta_d0 = (0, 0, 0.2, 0, 0, 0).
pub fn spiral(t: f64) -> (Vector6, Vector6) {
    let (u_d, w_d, r_d, z0) = (4.0, 0.06, 0.2, 0.2);
    let psi = r_d * t;
    let eta_d = Vector6::new(
        u_d * (1.0 - libm::cos(psi)),
        u_d * libm::sin(psi),
        z0 + w_d * t,
        0.0,
        0.0,
        psi,
    );
    let eta_d_dot = Vector6::new(
        u_d * r_d * libm::sin(psi),
        u_d * r_d * libm::cos(psi),
        w_d,
        0.0,
        0.0,
        r_d,
    );
    (eta_d, eta_d_dot)
}

/// The PD law.
pub struct PdTracker {
    config: PlantConfig,
    b_pinv: SMatrix<f64, 8, 6>,
}

impl PdTracker {
    pub fn new(config: &PlantConfig) -> Self {
        let b = auv::thrusters::configuration_matrix(&config.vehicle);
        Self {
            config: config.clone(),
            b_pinv: b.pseudo_inverse(1e-12).unwrap(),
        }
    }

    pub fn command(&self, t: f64, eta: &Vector6, nu: &Vector6) -> [f64; 8] {
        let (eta_d, eta_d_dot) = spiral(t);
        let mut e = eta - eta_d;
        for i in 3..6 {
            e[i] = wrap_to_pi(e[i]);
        }
        let e_dot = j_matrix(eta) * nu - eta_d_dot;
        let kp = Vector6::new(40.0, 40.0, 40.0, 20.0, 20.0, 20.0);
        let kd = Vector6::new(30.0, 30.0, 30.0, 5.0, 5.0, 5.0);
        let nu_d = j_inverse(eta) * eta_d_dot;
        let p = &self.config.vehicle;
        let tau = j_matrix(eta).transpose() * (-kp.component_mul(&e) - kd.component_mul(&e_dot))
            + restoring_forces(p, eta)
            + damping_coefficients(p, &nu_d).component_mul(&nu_d);
        let f = self.b_pinv * tau;
        std::array::from_fn(|i| f[i])
    }
}

/// A kick to the state during a run: `dx` added to x (north position) after the first `after_steps` steps.
/// Measures how strongly the closed loop itself amplifies a tiny difference.
#[derive(Clone, Copy, Debug)]
pub struct Perturbation {
    pub after_steps: usize,
    pub dx: f64,
}

fn perturb(plant: &mut Plant, k: usize, perturbation: Option<Perturbation>) {
    if let Some(p) = perturbation.filter(|p| p.after_steps == k + 1) {
        let mut s = *plant.state();
        s.eta[0] += p.dx;
        plant.set_state(s).unwrap();
    }
}

/// Runs the closed loop for `duration` at communication step `h`; returns the state after every step.
pub fn run(config: &PlantConfig, duration: f64, h: f64) -> Vec<PlantState> {
    run_perturbed(config, duration, h, None)
}

/// [`run`] with an optional [`Perturbation`].
pub fn run_perturbed(
    config: &PlantConfig,
    duration: f64,
    h: f64,
    perturbation: Option<Perturbation>,
) -> Vec<PlantState> {
    let tracker = PdTracker::new(config);
    let mut plant = Plant::new(config, 0.0).unwrap();
    let steps = (duration / h).round() as usize;
    let mut states = Vec::with_capacity(steps);
    for k in 0..steps {
        let t = k as f64 * h;
        let cmd = tracker.command(t, plant.eta(), plant.nu());
        plant.step(&cmd, h).unwrap();
        perturb(&mut plant, k, perturbation);
        states.push(*plant.state());
    }
    states
}

/// Largest position (m) and attitude (rad) difference between two runs over all communication points.
pub fn max_deviation(a: &[PlantState], b: &[PlantState]) -> (f64, f64) {
    a.iter()
        .zip(b)
        .fold((0.0f64, 0.0f64), |(pos, ang), (x, y)| {
            let d = x.eta - y.eta;
            (
                pos.max(d.fixed_rows::<3>(0).amax()),
                ang.max(d.fixed_rows::<3>(3).amax()),
            )
        })
}

/// Largest tracking error of a run (m, rad), to show the loop really follows the spiral.
pub fn max_tracking_error(states: &[PlantState]) -> (f64, f64) {
    states.iter().fold((0.0f64, 0.0f64), |(pos, ang), s| {
        let (eta_d, _) = spiral(s.time);
        let e = s.eta - eta_d;
        let a = (0..3)
            .map(|i| wrap_to_pi(e[3 + i]).abs())
            .fold(0.0, f64::max);
        (pos.max(e.fixed_rows::<3>(0).amax()), ang.max(a))
    })
}

/// Runs the closed loop with the paper's controller (`auv::control`, default gains) instead of the PD law,
/// with an optional [`Perturbation`].
pub fn run_paper_controller(
    config: &PlantConfig,
    kind: auv::control::ControllerKind,
    duration: f64,
    h: f64,
    perturbation: Option<Perturbation>,
) -> Vec<PlantState> {
    let mut controller = auv::control::Controller::new(auv::control::ControllerConfig {
        kind,
        ..Default::default()
    })
    .unwrap();
    let mut plant = Plant::new(config, 0.0).unwrap();
    let steps = (duration / h).round() as usize;
    let mut states = Vec::with_capacity(steps);
    for k in 0..steps {
        let t = k as f64 * h;
        let command = controller.command(t, plant.eta(), plant.nu()).unwrap();
        plant.step(&command.thruster_cmd, h).unwrap();
        controller.advance(&command, h).unwrap();
        perturb(&mut plant, k, perturbation);
        states.push(*plant.state());
    }
    states
}
