//! The paper's two controllers (Section III) as one sampled-data controller object.
//!
//! **BSTSMC** (eqs. 4–16): u = u_nc + u_sc with the backstepping errors of [`bstsmc`], the nominal model
//! of [`nominal`] and the super-twisting term of [`super_twisting`]:
//! u = b⁻¹ [−K3 sigma − K2⁻¹ z2 − K2 z1 − a(x) + alpha_virtual_dot − alpha |sigma|^½ sign(sigma) + v],
//! v_dot = −beta sign(sigma), with constant alpha = `alpha0`, beta = `beta0` (by default
//! beta0 = 2 epsilon alpha0 + lambda + 4 epsilon², eq. 17 from its own alpha0, epsilon, lambda).
//!
//! **ABSTSMC** (eqs. 17, 27, 28): the same law with alpha adapted per DOF and
//! beta = 2 epsilon alpha + lambda + 4 epsilon² ([`adaptation`]; by default the paper's law, alpha grows
//! while sigma ≠ 0).
//!
//! The generalised force u (`tau_cmd`) is turned into thruster commands by [`crate::allocation`].
//!
//! **Timing** (design.md §4): [`Controller::command`] computes the command for [t_k, t_k + h) from the
//! sampled eta, nu and the internal state (v, alpha) without changing that state (so it can be called as
//! often as a master likes: direct feedthrough). [`Controller::advance`] then moves the state over h with
//! sigma held at its sampled value: explicit Euler, v += −h beta sign(sigma), alpha per [`adaptation`]. This is
//! exactly what a digital controller running at 1/h does, and it makes the result independent of how the
//! master chooses to integrate the plant.

pub mod adaptation;
pub mod bstsmc;
pub mod closed_loop;
pub mod nominal;
pub mod super_twisting;

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::fmt;

use crate::allocation::ThrustAllocation;
use crate::dynamics::Vehicle;
use crate::environment::Current;
use crate::params::{ParameterError, VehicleParams};
use crate::reference::{Reference, Trajectory};
use crate::{Vector6, THRUSTERS};

pub use adaptation::Adaptation;
pub use bstsmc::{BacksteppingGains, TrackingErrors};
pub use nominal::NominalModel;

// Default gains (tuned on the default vehicle in the paper scenario, see `ControllerConfig::default`).
/// Default K1 (1/s): translation 2, rotation 5.
pub const DEFAULT_K1: Vector6 = Vector6::new(2.0, 2.0, 2.0, 5.0, 5.0, 5.0);
/// Default K2 (1/s): translation 2, rotation 5.
pub const DEFAULT_K2: Vector6 = Vector6::new(2.0, 2.0, 2.0, 5.0, 5.0, 5.0);
/// Default K3 (1/s): translation 4, rotation 30.
pub const DEFAULT_K3: Vector6 = Vector6::new(4.0, 4.0, 4.0, 30.0, 30.0, 30.0);
/// Default alpha0 (units of sigma^½ / s: m^½ s^-3/2, rad^½ s^-3/2).
pub const DEFAULT_ALPHA0: Vector6 = Vector6::new(1.0, 1.0, 1.0, 1.0, 1.0, 1.0);
/// Default boundary layer mu of the adaptation (m/s, rad/s): 0, the paper's law (eq. 17 as printed).
pub const DEFAULT_MU: Vector6 = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
/// Default floor alpha_min of the adaptation (a tenth of alpha0; only reached with mu > 0).
pub const DEFAULT_ALPHA_MIN: Vector6 = Vector6::new(0.1, 0.1, 0.1, 0.1, 0.1, 0.1);

/// Why a controller could not be built or could not compute a command.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlError {
    /// An input (`eta`, `nu`, `t`) holds NaN or ±inf; `index` is 0-based.
    NonFiniteInput { name: &'static str, index: usize },
    /// A controller parameter is out of range; `index` is the 0-based element of a vector parameter.
    InvalidParameter {
        name: &'static str,
        index: Option<usize>,
        reason: &'static str,
    },
    /// The nominal vehicle model (or the current the controller is told) is not physical.
    Vehicle(ParameterError),
    /// The law produced a non-finite force: the attitude is at the Euler-angle singularity theta = ±pi/2,
    /// where T(Θ) and J_dot are undefined.
    NonFiniteCommand,
    /// A step size that is not finite and > 0.
    InvalidStep(f64),
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::NonFiniteInput { name, index } => {
                write!(f, "input {name}[{}] is not a finite number", index + 1)
            }
            ControlError::InvalidParameter { name, index: Some(i), reason } => {
                write!(f, "parameter {name}[{}] {reason}", i + 1)
            }
            ControlError::InvalidParameter { name, index: None, reason } => write!(f, "parameter {name} {reason}"),
            ControlError::Vehicle(e) => write!(f, "nominal model: {e}"),
            ControlError::NonFiniteCommand => f.write_str(
                "the control law produced a non-finite force (pitch at ±90°, where the Euler-angle \
                 kinematics are singular)",
            ),
            ControlError::InvalidStep(h) => write!(f, "step size must be finite and > 0, got {h}"),
        }
    }
}

impl core::error::Error for ControlError {}

impl From<ParameterError> for ControlError {
    fn from(e: ParameterError) -> Self {
        ControlError::Vehicle(e)
    }
}

/// Which of the paper's two controllers (the FMU's `controller` enumeration: 1 = BSTSMC, 2 = ABSTSMC).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ControllerKind {
    /// Constant super-twisting gains alpha0, beta0.
    #[default]
    Bstsmc,
    /// alpha adapted per DOF, beta = 2 epsilon alpha + lambda + 4 epsilon².
    Abstsmc,
}

/// Everything that defines a controller (the FMU's parameters).
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerConfig {
    pub kind: ControllerKind,
    /// K1, K2, K3.
    pub gains: BacksteppingGains,
    /// alpha of the BSTSMC, and the initial alpha of the ABSTSMC.
    pub alpha0: Vector6,
    /// beta of the BSTSMC (the ABSTSMC computes its beta from alpha). `None` (the default): eq. (17)'s
    /// 2 epsilon alpha0 + lambda + 4 epsilon² from this configuration's alpha0, epsilon, lambda, so the
    /// BSTSMC stays the ABSTSMC at t = 0 whatever a scenario changes.
    pub beta0: Option<Vector6>,
    /// The ABSTSMC's adaptive law.
    pub adaptation: Adaptation,
    /// The controller's nominal vehicle model (defaults to the plant's default vehicle).
    pub nominal: VehicleParams,
    /// The ocean current the controller is told (enters a(x)); the default zero current means the current is
    /// unknown, as in the paper.
    pub current: Current,
    /// The desired trajectory.
    pub trajectory: Trajectory,
}

impl Default for ControllerConfig {
    /// BSTSMC on the default vehicle and the paper's spiral, with gains tuned in the paper scenario
    /// (`cargo run --release -p auv --example paper_loop`: thruster 3 dead, 0.15 m/s current, disturbance).
    ///
    /// Tuning by the linear part of the error dynamics (see [`bstsmc`]): per DOF the closed loop without the
    /// switching term has s² + (k1 + k3 + 1/k2) s + (k1 + k2) k3 + k1/k2 + k2, so a slowly varying acceleration
    /// disturbance d leaves z1 ≈ d / ωn² with ωn² = (k1 + k2) k3 + k1/k2 + k2.
    /// - Translation, k1 = k2 = 2, k3 = 4: ωn ≈ 4.4 rad/s, ζ ≈ 0.75. The limit is thrust: the vehicle starts at
    ///   rest while the spiral moves at 0.8 m/s and 0.2 m away, and higher gains only lengthen the initial
    ///   saturation (k3 = 8 saturates the vertical thrusters as well) for a few millimetres less error.
    /// - Rotation, k1 = k2 = 5, k3 = 30: ωn ≈ 17.5 rad/s, ζ ≈ 1. The rotational inertia (0.28 kg m² with
    ///   added mass) is 60–100 times smaller than the translational mass (17–27 kg), while the unknown fault
    ///   injects a yaw moment of 0.19 N m per newton that thruster 3 fails to give (its moment arm): with the
    ///   translational gains the heading was lost entirely. The thrusters have tens of N m of moment to spare,
    ///   so the rotational bandwidth is limited by the sampling instead: the fastest pole, ≈ 20 rad/s, gives
    ///   ω h = 0.2 at h = 0.01 s.
    /// - alpha0 = 1: near sigma = 0 the sampled super-twisting term chatters with an amplitude that grows like
    ///   alpha² h. alpha0 = 3 more than halved the position error but multiplied the step-to-step thrust
    ///   change of the vertical thrusters by ~14 (0.03 → 0.4 N per 0.01 s step, i.e. chattering); alpha0 = 0.3
    ///   gave ~40 % more position error (vertical thrust change 0.03 → 0.012 N per step, horizontal unchanged).
    /// - beta0 = 2 epsilon alpha0 + lambda + 4 epsilon² (the ABSTSMC's initial beta, eq. 17), so the two
    ///   controllers start identical and differ by the adaptation only.
    /// - mu = 0: the paper's adaptive law as printed (alpha grows while sigma ≠ 0). The option mu > 0 (the
    ///   Shtessel et al. boundary layer; 0.01 m/s, rad/s was our earlier default) lets alpha fall to
    ///   alpha_min = 0.1, which is below eq. (24)'s bound 0.12008 (delta = 0) with the paper's epsilon, lambda.
    fn default() -> Self {
        let adaptation = Adaptation::default();
        Self {
            kind: ControllerKind::Bstsmc,
            gains: BacksteppingGains {
                k1: DEFAULT_K1,
                k2: DEFAULT_K2,
                k3: DEFAULT_K3,
            },
            alpha0: DEFAULT_ALPHA0,
            // The ABSTSMC's initial beta (eq. 17), so that both controllers start identical and differ only
            // by the adaptation.
            beta0: None,
            adaptation,
            nominal: VehicleParams::default(),
            current: Current::default(),
            trajectory: Trajectory::default(),
        }
    }
}

impl ControllerConfig {
    /// The BSTSMC's beta: `beta0` if set, else eq. (17)'s 2 epsilon alpha0 + lambda + 4 epsilon².
    pub fn beta0(&self) -> Vector6 {
        self.beta0
            .unwrap_or_else(|| self.adaptation.beta(&self.alpha0))
    }

    /// beta0 as the AuvController FMU's `beta0` parameter gives it: all 0 (its start value) is eq. (17)
    /// (`None`); otherwise the elements set, eq. (17) from this configuration's alpha0, epsilon,
    /// lambda for those left at 0. The FMU and the PIL firmware build their configuration with it.
    pub fn beta0_from_parameter(&self, beta0: &Vector6) -> Option<Vector6> {
        (*beta0 != Vector6::zeros()).then(|| {
            let derived = self.adaptation.beta(&self.alpha0);
            Vector6::from_fn(|i, _| {
                if beta0[i] == 0.0 {
                    derived[i]
                } else {
                    beta0[i]
                }
            })
        })
    }

    /// The gains this controller can run with that are below eq. (24)'s finite-time bound (delta = 0):
    /// alpha0, and for the ABSTSMC with mu > 0 alpha_min (alpha can fall to it). Not an error: eq. (24)
    /// is sufficient, not necessary, and delta is unknown; the FMU logs them as warnings.
    pub fn below_finite_time_bound(&self) -> Vec<adaptation::BelowBound> {
        let mut below = self.adaptation.below_finite_time_bound(&self.alpha0);
        if self.kind == ControllerKind::Bstsmc {
            below.retain(|b| b.name == "alpha0");
        }
        below
    }

    /// One line naming the law that runs, e.g. for a report: which controller, and for the ABSTSMC
    /// whether eq. (17) as printed (mu = 0) or the boundary-layer option.
    pub fn law_description(&self) -> String {
        let a = &self.adaptation;
        match self.kind {
            ControllerKind::Bstsmc => {
                let source = if self.beta0.is_some() {
                    "set explicitly"
                } else {
                    "eq. (17) from alpha0, epsilon, lambda"
                };
                let beta0 = self.beta0().map(|b| libm::round(b * 1e6) / 1e6);
                format!(
                    "BSTSMC: constant alpha = alpha0 = {}, beta = beta0 = {} ({source})",
                    fmt_vector(&self.alpha0),
                    fmt_vector(&beta0)
                )
            }
            ControllerKind::Abstsmc => match a.law() {
                adaptation::AdaptiveLaw::Paper => format!(
                    "ABSTSMC: the paper's adaptive law, eq. (17) as printed (mu = 0): alpha_dot = omega1 \
                     sqrt(gamma1/2) = {:.6} /s while sigma != 0, from alpha0 = {}; beta = 2 epsilon alpha + \
                     lambda + 4 epsilon^2",
                    a.omega1[0] * libm::sqrt(0.5 * a.gamma1[0]),
                    fmt_vector(&self.alpha0)
                ),
                adaptation::AdaptiveLaw::BoundaryLayer => format!(
                    "ABSTSMC: boundary-layer adaptive law (Shtessel, Taleb & Plestan 2012; option, not the \
                     paper's): alpha_dot = omega1 sqrt(gamma1/2) sign(|sigma| - mu), mu = {}, alpha >= \
                     alpha_min = {}",
                    fmt_vector(&a.mu),
                    fmt_vector(&a.alpha_min)
                ),
            },
        }
    }
}

/// A vector as one number when all six elements are equal, else as a list.
fn fmt_vector(v: &Vector6) -> String {
    if v.iter().all(|x| *x == v[0]) {
        format!("{}", v[0])
    } else {
        let items: Vec<String> = v.iter().map(|x| x.to_string()).collect();
        format!("[{}]", items.join(", "))
    }
}

/// The controller's internal state: the super-twisting integrator v and the (adapted) alpha.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerState {
    /// Super-twisting integrator v of eq. (16) (m/s², rad/s²).
    pub v: Vector6,
    /// alpha: alpha0 for the BSTSMC, the adapted gain for the ABSTSMC.
    pub alpha: Vector6,
}

/// The output of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Thruster commands, B⁺ tau_cmd limited to the thrust range (N).
    pub thruster_cmd: [f64; THRUSTERS],
    /// Which thrusters were limited.
    pub saturated: [bool; THRUSTERS],
    /// u = u_nc + u_sc, the requested generalised force (N, N m).
    pub tau_cmd: Vector6,
    /// eta_d(t).
    pub eta_d: Vector6,
    /// z1, z2, sigma, alpha_virtual.
    pub errors: TrackingErrors,
    /// alpha used in this sample.
    pub alpha: Vector6,
    /// beta used in this sample (and by the following `advance`).
    pub beta: Vector6,
    /// V of eq. (12).
    pub lyapunov: f64,
}

/// BSTSMC or ABSTSMC with its nominal model, allocation and state. Owns no global state; any number can run
/// side by side.
#[derive(Debug, Clone)]
pub struct Controller {
    config: ControllerConfig,
    model: NominalModel,
    allocation: ThrustAllocation,
    state: ControllerState,
}

fn check_vector(name: &'static str, v: &Vector6, positive: bool) -> Result<(), ControlError> {
    match v
        .iter()
        .position(|x| !x.is_finite() || (positive && *x <= 0.0))
    {
        None => Ok(()),
        Some(index) => Err(ControlError::InvalidParameter {
            name,
            index: Some(index),
            reason: if positive {
                "must be finite and > 0"
            } else {
                "must be finite"
            },
        }),
    }
}

fn check_input(name: &'static str, v: &Vector6) -> Result<(), ControlError> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(ControlError::NonFiniteInput { name, index }),
    }
}

impl Controller {
    /// Validates the configuration and precomputes the nominal model (M, M⁻¹, B⁺).
    pub fn new(config: ControllerConfig) -> Result<Self, ControlError> {
        config.gains.validate()?;
        check_vector("alpha0", &config.alpha0, true)?;
        if let Some(beta0) = &config.beta0 {
            check_vector("beta0", beta0, true)?;
        }
        config.adaptation.validate()?;
        if config.kind == ControllerKind::Abstsmc {
            if let Some(index) = (0..6).find(|&i| config.alpha0[i] < config.adaptation.alpha_min[i])
            {
                return Err(ControlError::InvalidParameter {
                    name: "alpha0",
                    index: Some(index),
                    reason: "must be ≥ alpha_min for the ABSTSMC",
                });
            }
        }
        config.current.validate()?;
        config.trajectory.validate()?;
        let vehicle = Vehicle::new(config.nominal.clone())?;
        let allocation = ThrustAllocation::new(&vehicle)?;
        let current_ned = config.current.velocity_ned();
        let state = ControllerState {
            v: Vector6::zeros(),
            alpha: config.alpha0,
        };
        Ok(Self {
            model: NominalModel::new(vehicle, current_ned),
            allocation,
            state,
            config,
        })
    }

    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    pub fn nominal_model(&self) -> &NominalModel {
        &self.model
    }

    pub fn allocation(&self) -> &ThrustAllocation {
        &self.allocation
    }

    /// The internal state (for FMU get/set-state and tests).
    pub fn state(&self) -> ControllerState {
        self.state
    }

    /// Restores a state saved with [`Controller::state`]; rejects non-finite values and, for the ABSTSMC,
    /// an alpha below alpha_min, leaving the current state as it was.
    pub fn set_state(&mut self, state: ControllerState) -> Result<(), ControlError> {
        check_vector("v", &state.v, false)?;
        check_vector("alpha", &state.alpha, true)?;
        if self.config.kind == ControllerKind::Abstsmc {
            if let Some(index) =
                (0..6).find(|&i| state.alpha[i] < self.config.adaptation.alpha_min[i])
            {
                return Err(ControlError::InvalidParameter {
                    name: "alpha",
                    index: Some(index),
                    reason: "is below alpha_min",
                });
            }
        }
        self.state = state;
        Ok(())
    }

    /// Back to the initial state: v = 0, alpha = alpha0.
    pub fn reset(&mut self) {
        self.state = ControllerState {
            v: Vector6::zeros(),
            alpha: self.config.alpha0,
        };
    }

    /// alpha and beta in force now.
    pub fn gains(&self) -> (Vector6, Vector6) {
        match self.config.kind {
            ControllerKind::Bstsmc => (self.config.alpha0, self.config.beta0()),
            ControllerKind::Abstsmc => (
                self.state.alpha,
                self.config.adaptation.beta(&self.state.alpha),
            ),
        }
    }

    /// The command for the sample at time t with measured eta and nu (eqs. 4–16); the state is not changed.
    pub fn command(&self, t: f64, eta: &Vector6, nu: &Vector6) -> Result<Command, ControlError> {
        if !t.is_finite() {
            return Err(ControlError::NonFiniteInput {
                name: "time",
                index: 0,
            });
        }
        check_input("eta", eta)?;
        check_input("nu", nu)?;
        let reference = self.config.trajectory.at(t);
        let k = self.model.kinematics(eta, nu);
        let gains = &self.config.gains;
        let errors = bstsmc::tracking_errors(eta, &k.eta_dot, &reference, gains);
        let (alpha, beta) = self.gains();
        // u_nc + u_sc = b⁻¹ [bracket of (15) + bracket of (16) − a(x)].
        let w = bstsmc::nominal_acceleration(&errors, gains)
            + super_twisting::switching_term(&alpha, &errors.sigma, &self.state.v);
        let tau_cmd = self.model.force_for(nu, &k, &w);
        if tau_cmd.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::NonFiniteCommand);
        }
        let allocated = self.allocation.allocate(&tau_cmd);
        Ok(Command {
            thruster_cmd: allocated.thrust,
            saturated: allocated.saturated,
            tau_cmd,
            eta_d: reference.eta,
            lyapunov: bstsmc::lyapunov(&errors),
            errors,
            alpha,
            beta,
        })
    }

    /// Advances v and (ABSTSMC) alpha over a step h with the sampled sigma of `command` held (explicit Euler).
    pub fn advance(&mut self, command: &Command, h: f64) -> Result<(), ControlError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ControlError::InvalidStep(h));
        }
        let sigma = &command.errors.sigma;
        check_input("sigma", sigma)?;
        let (_, beta) = self.gains();
        let v = self.state.v + super_twisting::integrator_rate(&beta, sigma) * h;
        let alpha = match self.config.kind {
            ControllerKind::Bstsmc => self.state.alpha,
            ControllerKind::Abstsmc => self.config.adaptation.advance(&self.state.alpha, sigma, h),
        };
        self.state = ControllerState { v, alpha };
        Ok(())
    }
}
