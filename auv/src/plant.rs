//! The simulated vehicle: eq. (1)–(2) with thrusters, current and disturbance, integrated by the classic
//! fourth-order Runge–Kutta method (design.md §5). This is what the AuvPlant FMU wraps.
//!
//! One [`Plant::step`] is one communication step: the thruster commands are held over it, and it is cut into
//! equal RK4 substeps no longer than `max_step`. The thruster fault is a discontinuity in time, so a step
//! that contains `fault_time` is split there: the substeps before it integrate the healthy thrust, those after
//! it the faulty thrust, and the fault is exact whatever `max_step` is (instead of an O(h) error from
//! switching inside an RK4 stage). Within a substep the thrust is constant; the disturbance, a known function
//! of time, is evaluated at the three RK4 stage times (start, middle, end) of each substep.
//!
//! Like eq. (1), the model has no free surface and no depth dependence: W and B act in full at any z,
//! including z < 0 (above the surface), and Euler angles are used throughout (theta = ±90° is singular).

use alloc::format;
use core::fmt;

use nalgebra::{SVector, Vector3};

use crate::dynamics::Vehicle;
use crate::environment::{Current, Disturbance};
use crate::kinematics::rotation_and_eta_dot;
use crate::params::{ParameterError, VehicleParams};
use crate::thrusters::{generalized_force, produced_thrust, ThrusterFault};
use crate::{Vector6, THRUSTERS};

/// Default RK4 substep bound (s): 0.01 s, i.e. one substep per communication step of the paper scenario.
///
/// Chosen by the convergence study `cargo run --release -p auv --example max_step_study` (180 s spiral in
/// closed loop, communication step 0.01 s, max state error against a run with a 10× finer substep;
/// criterion 1e-6 m and 1e-6 rad). With a continuous control law (the PD stand-in of
/// `tests/common/closed_loop.rs`) at 0.01 s: 1.5e-9 m / 6.3e-9 rad nominal, 9.4e-9 m / 3.3e-8 rad with
/// thruster 3 dead, current and disturbance, falling 16× per halving; with the paper's BSTSMC, nominal:
/// 8.4e-10 m / 4.9e-9 rad. So 0.01 s meets the criterion 30× over for the integrator itself.
///
/// With the sliding-mode controllers in the fault scenarios the differences are set by the control law, not
/// the integrator: a sampled sign(sigma) that flips at one sample in one run and not in the other changes the
/// command by O(alpha), so the error is erratic in max_step (BSTSMC, thruster 3 dead from 60 s: 4.9e-7 rad at
/// 0.005 s but 2.1e-5 rad at 0.002 s; ABSTSMC, scenarios/paper-*.toml plant settings: 8.8e-7 rad at
/// 0.0025 s, 1.3e-5 rad at 0.001 s), and 1e-12 m added to x at t = 1 s already moves the ABSTSMC's nominal
/// run by 8e-7 m. No bound down to 0.001 s meets the criterion in every case, while each halving doubles
/// the cost, so the default stays at the bound the integrator needs.
pub const DEFAULT_MAX_STEP: f64 = 0.01;

/// The integrated state: (eta, nu) stacked, 12 numbers.
pub type State = SVector<f64, 12>;

/// Everything that defines a plant run: vehicle, fault, environment, initial state, integrator bound.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantConfig {
    /// The vehicle (defaults: BlueROV2 Heavy, design.md §7).
    pub vehicle: VehicleParams,
    /// Thruster fault (default: none).
    pub fault: ThrusterFault,
    /// Ocean current (default: none).
    pub current: Current,
    /// Disturbance tau_dist (default: none).
    pub disturbance: Disturbance,
    /// Initial position and attitude eta(t0).
    pub eta0: Vector6,
    /// Initial body velocity nu(t0).
    pub nu0: Vector6,
    /// Longest RK4 substep (s), see [`DEFAULT_MAX_STEP`].
    pub max_step: f64,
}

impl Default for PlantConfig {
    /// design.md §4: at rest at the origin, no fault, no current, no disturbance.
    fn default() -> Self {
        Self {
            vehicle: VehicleParams::default(),
            fault: ThrusterFault::NONE,
            current: Current::default(),
            disturbance: Disturbance::default(),
            eta0: Vector6::zeros(),
            nu0: Vector6::zeros(),
            max_step: DEFAULT_MAX_STEP,
        }
    }
}

/// Everything that changes while the plant runs; copying it out and back restores the plant exactly
/// (FMU state get/set).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantState {
    /// Simulation time (s).
    pub time: f64,
    /// eta = [x, y, z, phi, theta, psi] (m, rad); psi is integrated continuously (not wrapped).
    pub eta: Vector6,
    /// nu = [u, v, w, p, q, r] (m/s, rad/s).
    pub nu: Vector6,
    /// Whether the thruster fault has started (it stays active once it has).
    pub fault_active: bool,
    /// Force each thruster produced over the last substep of the last step (N); zero before the first step.
    pub thrust: [f64; THRUSTERS],
    /// tau = B f, the thrusters' generalised force over the last substep (N, N m); excludes tau_dist.
    pub tau: Vector6,
}

/// Why a plant could not be built or could not step. After a failed step the plant is unchanged.
#[derive(Clone, Debug, PartialEq)]
pub enum PlantError {
    /// A parameter is out of its physical range.
    Parameter(ParameterError),
    /// A thruster command is NaN or infinite (1-based thruster index).
    NonFiniteInput { thruster: usize, value: f64 },
    /// The communication step size is not a finite positive number.
    InvalidStepSize(f64),
    /// The step would take more than [`MAX_SUBSTEPS`] RK4 substeps of `max_step` (a step of 1e300 s,
    /// or a max_step of 1e-300 s): refused instead of computing for ever.
    TooManySubsteps { h: f64, max_step: f64 },
    /// The integration produced a non-finite state (e.g. theta reached ±pi/2, where T(eta) is singular).
    NonFiniteState { time: f64 },
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parameter(e) => write!(f, "invalid parameter: {e}"),
            Self::NonFiniteInput { thruster, value } => {
                write!(f, "thruster_cmd[{thruster}] = {value} is not finite; the step was not taken")
            }
            Self::InvalidStepSize(h) => write!(f, "communication step size {h} must be finite and > 0"),
            Self::TooManySubsteps { h, max_step } => write!(
                f,
                "a communication step of {h} s takes more than {MAX_SUBSTEPS} substeps of max_step = {max_step} s; \
                 the step was not taken"
            ),
            Self::NonFiniteState { time } => write!(
                f,
                "the state became non-finite in the step from t = {time} s (theta near ±90°, where the Euler \
                 angle rates are singular, or a diverging run); the state at t = {time} s is kept"
            ),
        }
    }
}

impl core::error::Error for PlantError {}

impl From<ParameterError> for PlantError {
    fn from(e: ParameterError) -> Self {
        Self::Parameter(e)
    }
}

/// One classic RK4 step of y' = f(y, u(t)) over h, for an input known only at the three stage times:
/// `u = [u(t), u(t + h/2), u(t + h)]`. Lets the plant evaluate its time-dependent disturbance three times per
/// step (and reuse the end value as the next start) instead of four.
pub fn rk4_step_with_input<const N: usize, U>(
    f: impl Fn(&SVector<f64, N>, &U) -> SVector<f64, N>,
    y: &SVector<f64, N>,
    h: f64,
    u: [&U; 3],
) -> SVector<f64, N> {
    let half = 0.5 * h;
    let k1 = f(y, u[0]);
    let k2 = f(&(y + k1 * half), u[1]);
    let k3 = f(&(y + k2 * half), u[1]);
    let k4 = f(&(y + k3 * h), u[2]);
    y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// One classic RK4 step of y' = f(t, y) from (t, y) over h (the same formula as [`rk4_step_with_input`]).
pub fn rk4_step<const N: usize>(
    f: impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N> {
    rk4_step_with_input(|y, t: &f64| f(*t, y), y, h, [&t, &(t + 0.5 * h), &(t + h)])
}

/// Relative tolerance of [`substep_count`]: a step up to this fraction longer than a multiple of
/// `max_step` still gets that multiple. Importers make their step sizes from accumulated time
/// (OMSimulator's t += 0.01 gives h between 0.009999999999999787 and 0.010000000000005116, 5e-13
/// relative), and the plant's own segment length t1 − t0 carries the rounding of t0 + h; the
/// discretisation must not depend on that. 1e-9, like the FMU layer's `TIME_TOLERANCE`: far above
/// round-off after 10^4 steps (≈ 1e-12), far below any step size a master means to differ.
pub const SUBSTEP_TOLERANCE: f64 = 1e-9;

/// The most RK4 substeps one communication step may take (10 000 s at the default max_step).
pub const MAX_SUBSTEPS: usize = 1_000_000;

/// Number of equal substeps no longer than `max_step` (within [`SUBSTEP_TOLERANCE`]) covering `length`.
/// A length that is a multiple of `max_step` up to round-off (0.01 / 0.005, 0.010000000000005116 / 0.01)
/// gets exactly that multiple, not one more; a substep is then at most 1e-9 relative longer than `max_step`.
pub fn substep_count(length: f64, max_step: f64) -> usize {
    let n = libm::ceil(length / max_step * (1.0 - SUBSTEP_TOLERANCE));
    n.max(1.0) as usize
}

/// The AUV plant.
#[derive(Clone, Debug)]
pub struct Plant {
    vehicle: Vehicle,
    fault: ThrusterFault,
    current_ned: Vector3<f64>,
    disturbance: Disturbance,
    max_step: f64,
    state: PlantState,
    /// tau_dist at the end of the last substep, with its time: the next step starts there, so its first
    /// RK4 stage reuses it (the same t gives the same bits; 5 of the paper scenario's 15 sines per step).
    disturbance_at_end: Option<(f64, Vector6)>,
}

impl Plant {
    /// Validates the configuration and places the vehicle at (eta0, nu0) at `start_time`.
    pub fn new(config: &PlantConfig, start_time: f64) -> Result<Self, PlantError> {
        let vehicle = Vehicle::new(config.vehicle.clone())?;
        config.fault.validate()?;
        config.current.validate()?;
        config.disturbance.validate()?;
        if !(config.max_step.is_finite() && config.max_step > 0.0) {
            return Err(ParameterError(format!(
                "max_step must be finite and > 0 s, got {}",
                config.max_step
            ))
            .into());
        }
        for (name, v) in [("eta0", &config.eta0), ("nu0", &config.nu0)] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(ParameterError(format!(
                    "{name}[{}] must be finite, got {}",
                    i + 1,
                    v[i]
                ))
                .into());
            }
        }
        if !start_time.is_finite() {
            return Err(
                ParameterError(format!("start time must be finite, got {start_time}")).into(),
            );
        }
        Ok(Self {
            vehicle,
            fault: config.fault,
            current_ned: config.current.velocity_ned(),
            disturbance: config.disturbance,
            max_step: config.max_step,
            disturbance_at_end: None,
            state: PlantState {
                time: start_time,
                eta: config.eta0,
                nu: config.nu0,
                fault_active: config.fault.is_active_at(start_time),
                thrust: [0.0; THRUSTERS],
                tau: Vector6::zeros(),
            },
        })
    }

    /// The precomputed vehicle (matrices, B).
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// The current state (time, eta, nu, fault activation, last thrust and tau).
    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// Restores a state previously taken with [`Plant::state`] (FMU state set). Rejects non-finite states.
    pub fn set_state(&mut self, state: PlantState) -> Result<(), PlantError> {
        let finite = state.time.is_finite()
            && state
                .eta
                .iter()
                .chain(state.nu.iter())
                .chain(state.tau.iter())
                .all(|x| x.is_finite())
            && state.thrust.iter().all(|x| x.is_finite());
        if !finite {
            return Err(PlantError::NonFiniteState { time: state.time });
        }
        self.state = state;
        Ok(())
    }

    /// Simulation time (s).
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// eta (m, rad).
    pub fn eta(&self) -> &Vector6 {
        &self.state.eta
    }

    /// nu (m/s, rad/s).
    pub fn nu(&self) -> &Vector6 {
        &self.state.nu
    }

    /// Force each thruster produced over the last substep (N).
    pub fn thrust(&self) -> &[f64; THRUSTERS] {
        &self.state.thrust
    }

    /// Thrusters' generalised force tau = B f over the last substep (N, N m).
    pub fn tau(&self) -> &Vector6 {
        &self.state.tau
    }

    /// d/dt [eta; nu] at time t for the thrusters' generalised force `tau_thrust`.
    pub fn derivative(&self, t: f64, x: &State, tau_thrust: &Vector6) -> State {
        self.rates(x, &(tau_thrust + self.disturbance.force(t)))
    }

    /// d/dt [eta; nu] for the total external generalised force `tau` = thrusters + disturbance (eq. 1–2).
    pub fn rates(&self, x: &State, tau: &Vector6) -> State {
        let eta: Vector6 = x.fixed_rows::<6>(0).into_owned();
        let nu: Vector6 = x.fixed_rows::<6>(6).into_owned();
        let (r, eta_dot) = rotation_and_eta_dot(&eta, &nu);
        let nu_dot = self.vehicle.acceleration(&r, &nu, tau, &self.current_ned);
        let mut dx = State::zeros();
        dx.fixed_rows_mut::<6>(0).copy_from(&eta_dot);
        dx.fixed_rows_mut::<6>(6).copy_from(&nu_dot);
        dx
    }

    /// Advances the plant by one communication step h with the thruster commands held (N).
    ///
    /// A non-finite command or step size, or a state that becomes non-finite, returns an error and leaves
    /// the plant exactly as it was.
    pub fn step(&mut self, thruster_cmd: &[f64; THRUSTERS], h: f64) -> Result<(), PlantError> {
        if let Some(i) = thruster_cmd.iter().position(|c| !c.is_finite()) {
            return Err(PlantError::NonFiniteInput {
                thruster: i + 1,
                value: thruster_cmd[i],
            });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(PlantError::InvalidStepSize(h));
        }
        if substep_count(h, self.max_step) > MAX_SUBSTEPS {
            return Err(PlantError::TooManySubsteps {
                h,
                max_step: self.max_step,
            });
        }
        let t0 = self.state.time;
        let t1 = t0 + h;
        let mut x = State::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(&self.state.eta);
        x.fixed_rows_mut::<6>(6).copy_from(&self.state.nu);

        // Split at fault_time if the fault starts strictly inside this step.
        let starts_inside = !self.state.fault_active
            && self.fault.thruster != 0
            && t0 < self.fault.time
            && self.fault.time < t1;
        let (segments, count) = if starts_inside {
            (
                [(t0, self.fault.time, false), (self.fault.time, t1, true)],
                2,
            )
        } else {
            let active = self.state.fault_active || self.fault.is_active_at(t0);
            ([(t0, t1, active), (t1, t1, active)], 1)
        };

        let mut thrust = self.state.thrust;
        let mut tau = self.state.tau;
        let mut fault_active = self.state.fault_active;
        for &(a, b, active) in &segments[..count] {
            thrust = produced_thrust(&self.vehicle.params, thruster_cmd, &self.fault, active);
            tau = generalized_force(&self.vehicle.configuration, &thrust);
            fault_active = active;
            let n = substep_count(b - a, self.max_step);
            let dt = (b - a) / n as f64;
            // Substep k spans [a + k dt, a + (k + 1) dt] (the last ends exactly at b); the force at its end
            // is the next one's start, computed from the same expression, so it is reused.
            let mut start_time = a;
            let mut start_disturbance = match self.disturbance_at_end {
                Some((time, force)) if time.to_bits() == a.to_bits() => force,
                _ => self.disturbance.force(a),
            };
            for k in 0..n {
                let end_time = if k + 1 == n {
                    b
                } else {
                    a + dt * (k + 1) as f64
                };
                let mid_force = tau + self.disturbance.force(0.5 * (start_time + end_time));
                let end_disturbance = self.disturbance.force(end_time);
                x = rk4_step_with_input(
                    |x, f| self.rates(x, f),
                    &x,
                    end_time - start_time,
                    [
                        &(tau + start_disturbance),
                        &mid_force,
                        &(tau + end_disturbance),
                    ],
                );
                start_time = end_time;
                start_disturbance = end_disturbance;
            }
            self.disturbance_at_end = Some((b, start_disturbance));
        }
        if !x.iter().all(|v| v.is_finite()) {
            return Err(PlantError::NonFiniteState { time: t0 });
        }
        self.state = PlantState {
            time: t1,
            eta: x.fixed_rows::<6>(0).into_owned(),
            nu: x.fixed_rows::<6>(6).into_owned(),
            fault_active: fault_active || self.fault.is_active_at(t1),
            thrust,
            tau,
        };
        Ok(())
    }
}
