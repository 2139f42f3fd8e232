//! `AuvController`: the thin adapter between the FMI variables and [`auv::control::Controller`].
//!
//! Timing (design.md §4): the outputs are [`Controller::command`] at the FMU's time for the inputs as they
//! are now, so they change as soon as an input is set (direct feedthrough), before any fmi2DoStep; the
//! command is computed once per change of inputs or parameters and cached. `fmi2DoStep(t, h)` applies
//! [`Controller::advance`] with that command (the inputs held over the step) and moves the time to t + h.
//!
//! Parameters live in a [`ControllerConfig`] until `fmi2ExitInitializationMode` builds the controller (and
//! reports an invalid set there, with the parameter's name). During initialization the outputs are those of
//! a controller built from the parameters set so far (NaN while they are invalid). A non-finite input is
//! rejected by fmi2SetReal with fmi2Error and changes nothing.

use std::cell::OnceCell;

use auv::control::{
    Command, ControlError, Controller, ControllerConfig, ControllerKind, ControllerState,
};
use auv::reference::{Hold, Spiral, SpiralMapping, Trajectory};
use auv::Vector6;
use fmi2::serialize::{StateReader, StateWriter};
use fmi2::{Definition, Environment, Logger, Model, StepError};

use crate::variables::*;

/// The outputs of the current inputs, parameters and state, once computed.
// One per instance, and fmi2GetReal must not allocate: boxing the large variant would cost an allocation per
// recomputation to save 500 bytes.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
enum Outputs {
    Valid(Command),
    /// The parameters are invalid (before initialization) or the law failed; the outputs read NaN.
    Failed,
}

/// One AuvController instance: parameters, held inputs, time and, once initialised, the controller.
#[derive(Debug, Clone)]
pub struct AuvController {
    config: ControllerConfig,
    /// The `trajectory` enumeration and the spiral's parameters (eta_d0 is shared with "hold").
    trajectory: i32,
    spiral: Spiral,
    /// The `beta0` parameter as set: an element 0 (the start value) means eq. (17) from alpha0, epsilon,
    /// lambda, resolved when the controller is built.
    beta0: Vector6,
    eta: Vector6,
    nu: Vector6,
    time: f64,
    controller: Option<Controller>,
    /// Empty when inputs, parameters or state changed since the last computation. Read by reference:
    /// fmi2GetReal reads one value at a time, and copying the whole command for each was a third of
    /// the FMU's cost per step.
    outputs: OnceCell<Outputs>,
}

impl Default for AuvController {
    fn default() -> Self {
        Self {
            config: ControllerConfig::default(),
            trajectory: SPIRAL,
            spiral: Spiral::default(),
            beta0: Vector6::zeros(),
            eta: Vector6::zeros(),
            nu: Vector6::zeros(),
            time: 0.0,
            controller: None,
            outputs: OnceCell::new(),
        }
    }
}

/// The Real parameter a value reference names, as a place in the model. One match for get and set
/// (`$($mut)?` chooses `&` or `&mut`), so the two can never map a reference differently.
macro_rules! parameter_slot {
    ($model:expr, $vr:expr $(, $mut:tt)?) => {{
        let m = & $($mut)? $model;
        let vr = $vr;
        let i = |first: u32| (vr - first) as usize;
        match vr {
            K1..=207 => Some(& $($mut)? m.config.gains.k1[i(K1)]),
            K2..=213 => Some(& $($mut)? m.config.gains.k2[i(K2)]),
            K3..=219 => Some(& $($mut)? m.config.gains.k3[i(K3)]),
            ALPHA0..=225 => Some(& $($mut)? m.config.alpha0[i(ALPHA0)]),
            BETA0..=231 => Some(& $($mut)? m.beta0[i(BETA0)]),
            EPSILON..=237 => Some(& $($mut)? m.config.adaptation.epsilon[i(EPSILON)]),
            LAMBDA..=243 => Some(& $($mut)? m.config.adaptation.lambda[i(LAMBDA)]),
            GAMMA1..=249 => Some(& $($mut)? m.config.adaptation.gamma1[i(GAMMA1)]),
            OMEGA1..=255 => Some(& $($mut)? m.config.adaptation.omega1[i(OMEGA1)]),
            MU..=261 => Some(& $($mut)? m.config.adaptation.mu[i(MU)]),
            ALPHA_MIN..=267 => Some(& $($mut)? m.config.adaptation.alpha_min[i(ALPHA_MIN)]),
            U_D => Some(& $($mut)? m.spiral.u_d),
            W_D => Some(& $($mut)? m.spiral.w_d),
            R_D => Some(& $($mut)? m.spiral.r_d),
            ETA_D0..=276 => Some(& $($mut)? m.spiral.eta0[i(ETA_D0)]),
            MASS => Some(& $($mut)? m.config.nominal.mass),
            WEIGHT => Some(& $($mut)? m.config.nominal.weight),
            BUOYANCY => Some(& $($mut)? m.config.nominal.buoyancy),
            R_G..=305 => Some(& $($mut)? m.config.nominal.r_g[i(R_G)]),
            R_B..=308 => Some(& $($mut)? m.config.nominal.r_b[i(R_B)]),
            INERTIA..=311 => Some(& $($mut)? m.config.nominal.inertia[i(INERTIA)]),
            ADDED_MASS..=317 => Some(& $($mut)? m.config.nominal.added_mass[i(ADDED_MASS)]),
            LINEAR_DAMPING..=323 => Some(& $($mut)? m.config.nominal.linear_damping[i(LINEAR_DAMPING)]),
            QUADRATIC_DAMPING..=329 => {
                Some(& $($mut)? m.config.nominal.quadratic_damping[i(QUADRATIC_DAMPING)])
            }
            THRUSTER_POSITION..=353 => {
                let k = i(THRUSTER_POSITION);
                Some(& $($mut)? m.config.nominal.thrusters[k / 3].position[k % 3])
            }
            THRUSTER_DIRECTION..=377 => {
                let k = i(THRUSTER_DIRECTION);
                Some(& $($mut)? m.config.nominal.thrusters[k / 3].direction[k % 3])
            }
            THRUST_MAX => Some(& $($mut)? m.config.nominal.thrust_max),
            THRUST_MIN => Some(& $($mut)? m.config.nominal.thrust_min),
            CURRENT_SPEED => Some(& $($mut)? m.config.current.speed),
            CURRENT_DIRECTION => Some(& $($mut)? m.config.current.direction),
            _ => None,
        }
    }};
}

impl AuvController {
    /// The configuration the parameters set so far describe (the trajectory assembled from its enumeration).
    pub fn config(&self) -> ControllerConfig {
        let trajectory = if self.trajectory == HOLD {
            Trajectory::Hold(Hold {
                eta0: self.spiral.eta0,
            })
        } else {
            Trajectory::Spiral(self.spiral)
        };
        // beta0: all 0 = eq. (17) (`None`); otherwise the elements set, eq. (17) for those left at 0.
        let beta0 = (self.beta0 != Vector6::zeros()).then(|| {
            let derived = self.config.adaptation.beta(&self.config.alpha0);
            Vector6::from_fn(|i, _| {
                if self.beta0[i] == 0.0 {
                    derived[i]
                } else {
                    self.beta0[i]
                }
            })
        });
        ControllerConfig {
            trajectory,
            beta0,
            ..self.config.clone()
        }
    }

    /// The controller, once initialization has ended.
    pub fn controller(&self) -> Option<&Controller> {
        self.controller.as_ref()
    }

    /// The command for the current time, inputs and state.
    fn command(&self) -> Result<Command, ControlError> {
        match &self.controller {
            Some(c) => c.command(self.time, &self.eta, &self.nu),
            None => Controller::new(self.config())?.command(self.time, &self.eta, &self.nu),
        }
    }

    /// The cached command, computed if stale (O(1), no allocation: all of `auv` is statically sized).
    fn outputs(&self) -> Option<&Command> {
        let outputs = self.outputs.get_or_init(|| match self.command() {
            Ok(c) => Outputs::Valid(c),
            Err(_) => Outputs::Failed,
        });
        match outputs {
            Outputs::Valid(c) => Some(c),
            Outputs::Failed => None,
        }
    }

    /// The input array holding `vr`, from `vr` to its end (for [`fmi2::scatter`]).
    fn input_block(&mut self, vr: u32) -> Option<&mut [f64]> {
        match vr {
            ETA..=5 => fmi2::from_element_mut(self.eta.as_mut_slice(), ETA, vr),
            NU..=11 => fmi2::from_element_mut(self.nu.as_mut_slice(), NU, vr),
            _ => None,
        }
    }

    fn invalidate(&mut self) {
        self.outputs = OnceCell::new();
    }
}

impl Model for AuvController {
    type State = AuvController;

    fn definition() -> Definition {
        definition()
    }

    fn instantiate(_env: &Environment) -> Result<Self, String> {
        Ok(Self::default())
    }

    fn get_real(&self, vr: u32) -> f64 {
        match vr {
            ETA..=5 => self.eta[vr as usize],
            NU..=11 => self.nu[(vr - NU) as usize],
            THRUSTER_CMD..=LAST_OUTPUT => {
                let Some(c) = self.outputs() else {
                    return f64::NAN;
                };
                let k = |first: u32| (vr - first) as usize;
                match vr {
                    THRUSTER_CMD..=107 => c.thruster_cmd[k(THRUSTER_CMD)],
                    ETA_D..=113 => c.eta_d[k(ETA_D)],
                    TAU_CMD..=119 => c.tau_cmd[k(TAU_CMD)],
                    SIGMA..=125 => c.errors.sigma[k(SIGMA)],
                    ALPHA..=131 => c.alpha[k(ALPHA)],
                    _ => c.beta[k(BETA)],
                }
            }
            // The layer only passes declared Real references; every other one is a parameter.
            _ => parameter_slot!(*self, vr).copied().unwrap_or(f64::NAN),
        }
    }

    /// The array variable holding Real `vr`, from `vr` to its end (read by fmi2GetReal as one slice); `None` for
    /// the outputs while they read NaN.
    fn real_block(&self, vr: u32) -> Option<&[f64]> {
        let from = |array, first| fmi2::from_element(array, first, vr);
        match vr {
            ETA..=5 => from(self.eta.as_slice(), ETA),
            NU..=11 => from(self.nu.as_slice(), NU),
            THRUSTER_CMD..=LAST_OUTPUT => {
                let c = self.outputs()?;
                match vr {
                    THRUSTER_CMD..=107 => from(&c.thruster_cmd, THRUSTER_CMD),
                    ETA_D..=113 => from(c.eta_d.as_slice(), ETA_D),
                    TAU_CMD..=119 => from(c.tau_cmd.as_slice(), TAU_CMD),
                    SIGMA..=125 => from(c.errors.sigma.as_slice(), SIGMA),
                    ALPHA..=131 => from(c.alpha.as_slice(), ALPHA),
                    _ => from(c.beta.as_slice(), BETA),
                }
            }
            _ => None,
        }
    }

    /// All values checked first: a non-finite one sets none. The outputs are recomputed once per call.
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), (usize, String)> {
        fmi2::check_finite(values)?;
        self.invalidate();
        fmi2::scatter(self, vrs, values, Self::input_block, Self::set_real)
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("value {value} is not finite; nothing was changed"));
        }
        match vr {
            ETA..=5 => self.eta[vr as usize] = value,
            NU..=11 => self.nu[(vr - NU) as usize] = value,
            _ => match parameter_slot!(*self, vr, mut) {
                Some(slot) => *slot = value,
                None => return Err(format!("value reference {vr} is not a settable Real")),
            },
        }
        self.invalidate();
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, String> {
        match vr {
            CONTROLLER => Ok(match self.config.kind {
                ControllerKind::Bstsmc => BSTSMC,
                ControllerKind::Abstsmc => ABSTSMC,
            }),
            TRAJECTORY => Ok(self.trajectory),
            SPIRAL_MAPPING => Ok(match self.spiral.mapping {
                SpiralMapping::ReflectZ => REFLECT_Z,
                SpiralMapping::RotateX => ROTATE_X,
            }),
            _ => Err(format!("value reference {vr} is not an Integer")),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        match (vr, value) {
            (CONTROLLER, BSTSMC) => self.config.kind = ControllerKind::Bstsmc,
            (CONTROLLER, ABSTSMC) => self.config.kind = ControllerKind::Abstsmc,
            (CONTROLLER, v) => {
                return Err(format!(
                    "controller must be 1 (BSTSMC) or 2 (ABSTSMC), got {v}"
                ))
            }
            (TRAJECTORY, SPIRAL | HOLD) => self.trajectory = value,
            (TRAJECTORY, v) => {
                return Err(format!(
                    "trajectory must be 1 (spiral) or 2 (hold), got {v}"
                ))
            }
            (SPIRAL_MAPPING, REFLECT_Z) => self.spiral.mapping = SpiralMapping::ReflectZ,
            (SPIRAL_MAPPING, ROTATE_X) => self.spiral.mapping = SpiralMapping::RotateX,
            (SPIRAL_MAPPING, v) => {
                return Err(format!(
                    "spiral_mapping must be 1 (reflect_z) or 2 (rotate_x), got {v}"
                ))
            }
            _ => return Err(format!("value reference {vr} is not a settable Integer")),
        }
        self.invalidate();
        Ok(())
    }

    fn enter_initialization(&mut self, start_time: f64, _log: &Logger) -> Result<(), String> {
        self.time = start_time;
        self.invalidate();
        Ok(())
    }

    /// Builds the controller; logs which law runs (logInfo) and, as warnings, every gain below eq. (24)'s
    /// finite-time bound (the call then returns fmi2Warning).
    fn exit_initialization(&mut self, log: &Logger) -> Result<(), String> {
        let controller = Controller::new(self.config()).map_err(|e| e.to_string())?;
        log.info(&controller.config().law_description());
        for below in controller.config().below_finite_time_bound() {
            log.warning(&below.to_string());
        }
        self.controller = Some(controller);
        self.invalidate();
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64, _log: &Logger) -> Result<(), StepError> {
        if self.controller.is_none() {
            return Err("doStep before initialization ended".into());
        }
        // The command the master read for [t, t + h) (or would have read): inputs held over the step.
        self.outputs();
        let Some(Outputs::Valid(command)) = self.outputs.get() else {
            return Err(StepError::Error(
                self.command().map(|_| ()).unwrap_err().to_string(),
            ));
        };
        let controller = self.controller.as_mut().expect("checked above");
        controller
            .advance(command, h)
            .map_err(|e| StepError::Error(e.to_string()))?;
        // One clock with the plant: t_{k+1} = t_k + h.
        self.time += h;
        self.invalidate();
        Ok(())
    }

    fn snapshot(&self) -> AuvController {
        self.clone()
    }

    fn restore(&mut self, state: &AuvController) {
        self.clone_from(state);
    }

    fn serialize_state(state: &AuvController, out: &mut Vec<u8>) {
        let mut w = StateWriter::append_to(out);
        for vr in real_parameters() {
            w.f64(state.get_real(vr));
        }
        w.i32(state.get_integer(CONTROLLER).unwrap_or(BSTSMC));
        w.i32(state.trajectory);
        w.i32(state.get_integer(SPIRAL_MAPPING).unwrap_or(REFLECT_Z));
        w.f64s(state.eta.as_slice());
        w.f64s(state.nu.as_slice());
        w.f64(state.time);
        w.bool(state.controller.is_some());
        if let Some(c) = &state.controller {
            let s = c.state();
            w.f64s(s.v.as_slice());
            w.f64s(s.alpha.as_slice());
        }
    }

    fn deserialize_state(bytes: &[u8]) -> Result<AuvController, String> {
        let mut r = StateReader::new(bytes);
        let mut m = AuvController::default();
        for vr in real_parameters() {
            let v = r.f64()?;
            m.set_real(vr, v)
                .map_err(|e| format!("serialized parameter {vr}: {e}"))?;
        }
        m.set_integer(CONTROLLER, r.i32()?)?;
        m.set_integer(TRAJECTORY, r.i32()?)?;
        m.set_integer(SPIRAL_MAPPING, r.i32()?)?;
        r.f64s(m.eta.as_mut_slice())?;
        r.f64s(m.nu.as_mut_slice())?;
        m.time = r.f64()?;
        if r.bool()? {
            let mut s = ControllerState {
                v: Vector6::zeros(),
                alpha: Vector6::zeros(),
            };
            r.f64s(s.v.as_mut_slice())?;
            r.f64s(s.alpha.as_mut_slice())?;
            let mut c =
                Controller::new(m.config()).map_err(|e| format!("serialized parameters: {e}"))?;
            c.set_state(s)
                .map_err(|e| format!("serialized state: {e}"))?;
            m.controller = Some(c);
        }
        r.finish()?;
        m.invalidate();
        Ok(m)
    }
}
