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
use fmi2::serialize::{Fields, StateReader, StateWriter};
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

/// The Real parameter a value reference names, as a place in the model. One dispatch over the
/// parameter blocks for get, set and the FMU state (`$($mut)?` chooses `&` or `&mut`), so they can never
/// map a reference differently.
macro_rules! parameter_slot {
    ($model:expr, $vr:expr $(, $mut:tt)?) => {{
        let m = & $($mut)? $model;
        fmi2::block_match!($vr;
            K1 => |i| Some(& $($mut)? m.config.gains.k1[i]),
            K2 => |i| Some(& $($mut)? m.config.gains.k2[i]),
            K3 => |i| Some(& $($mut)? m.config.gains.k3[i]),
            ALPHA0 => |i| Some(& $($mut)? m.config.alpha0[i]),
            BETA0 => |i| Some(& $($mut)? m.beta0[i]),
            EPSILON => |i| Some(& $($mut)? m.config.adaptation.epsilon[i]),
            LAMBDA => |i| Some(& $($mut)? m.config.adaptation.lambda[i]),
            GAMMA1 => |i| Some(& $($mut)? m.config.adaptation.gamma1[i]),
            OMEGA1 => |i| Some(& $($mut)? m.config.adaptation.omega1[i]),
            MU => |i| Some(& $($mut)? m.config.adaptation.mu[i]),
            ALPHA_MIN => |i| Some(& $($mut)? m.config.adaptation.alpha_min[i]),
            U_D => |_| Some(& $($mut)? m.spiral.u_d),
            W_D => |_| Some(& $($mut)? m.spiral.w_d),
            R_D => |_| Some(& $($mut)? m.spiral.r_d),
            ETA_D0 => |i| Some(& $($mut)? m.spiral.eta0[i]),
            MASS => |_| Some(& $($mut)? m.config.nominal.mass),
            WEIGHT => |_| Some(& $($mut)? m.config.nominal.weight),
            BUOYANCY => |_| Some(& $($mut)? m.config.nominal.buoyancy),
            R_G => |i| Some(& $($mut)? m.config.nominal.r_g[i]),
            R_B => |i| Some(& $($mut)? m.config.nominal.r_b[i]),
            INERTIA => |i| Some(& $($mut)? m.config.nominal.inertia[i]),
            ADDED_MASS => |i| Some(& $($mut)? m.config.nominal.added_mass[i]),
            LINEAR_DAMPING => |i| Some(& $($mut)? m.config.nominal.linear_damping[i]),
            QUADRATIC_DAMPING => |i| Some(& $($mut)? m.config.nominal.quadratic_damping[i]),
            THRUSTER_POSITION => |k| Some(& $($mut)? m.config.nominal.thrusters[k / 3].position[k % 3]),
            THRUSTER_DIRECTION => |k| Some(& $($mut)? m.config.nominal.thrusters[k / 3].direction[k % 3]),
            THRUST_MAX => |_| Some(& $($mut)? m.config.nominal.thrust_max),
            THRUST_MIN => |_| Some(& $($mut)? m.config.nominal.thrust_min),
            CURRENT_SPEED => |_| Some(& $($mut)? m.config.current.speed),
            CURRENT_DIRECTION => |_| Some(& $($mut)? m.config.current.direction),
            _ => None
        )
    }};
}

/// The output block `vr` falls in, as a slice of `c` from `vr` on.
fn output_from(c: &Command, vr: u32) -> Option<&[f64]> {
    fmi2::block_match!(vr;
        THRUSTER_CMD => |i| c.thruster_cmd.get(i..),
        ETA_D => |i| c.eta_d.as_slice().get(i..),
        TAU_CMD => |i| c.tau_cmd.as_slice().get(i..),
        SIGMA => |i| c.errors.sigma.as_slice().get(i..),
        ALPHA => |i| c.alpha.as_slice().get(i..),
        BETA => |i| c.beta.as_slice().get(i..),
        _ => None
    )
}

/// What an FMU state holds, as plain fields: the parameter blocks (in `model`, whose other fields
/// this does not touch), the enumerations, the inputs, the time and, after initialization, the law's
/// state.
struct StateImage {
    model: AuvController,
    controller: i32,
    trajectory: i32,
    spiral_mapping: i32,
    law: Option<ControllerState>,
}

impl StateImage {
    /// The payload layout, once for both directions (see [`Fields`]): every Real parameter in
    /// [`REAL_PARAMETERS`] order, the three enumerations, eta, nu, the time, then whether the controller
    /// exists and its super-twisting integrator v and alpha.
    fn fields(&mut self, f: &mut impl Fields) -> Result<(), String> {
        for vr in real_parameters() {
            let slot = parameter_slot!(self.model, vr, mut)
                .ok_or_else(|| format!("no parameter for value reference {vr}"))?;
            f.f64(slot)?;
        }
        f.i32(&mut self.controller)?;
        f.i32(&mut self.trajectory)?;
        f.i32(&mut self.spiral_mapping)?;
        f.f64s(self.model.eta.as_mut_slice())?;
        f.f64s(self.model.nu.as_mut_slice())?;
        f.f64(&mut self.model.time)?;
        let mut initialized = self.law.is_some();
        f.bool(&mut initialized)?;
        if initialized {
            let s = self.law.get_or_insert(ControllerState {
                v: Vector6::zeros(),
                alpha: Vector6::zeros(),
            });
            f.f64s(s.v.as_mut_slice())?;
            f.f64s(s.alpha.as_mut_slice())?;
        }
        Ok(())
    }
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
        let beta0 = self.config.beta0_from_parameter(&self.beta0);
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
        fmi2::block_match!(vr;
            ETA => |i| self.eta.as_mut_slice().get_mut(i..),
            NU => |i| self.nu.as_mut_slice().get_mut(i..),
            _ => None
        )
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
        fmi2::block_match!(vr;
            ETA => |i| self.eta[i],
            NU => |i| self.nu[i],
            _ => if (THRUSTER_CMD.first..=LAST_OUTPUT).contains(&vr) {
                self.outputs()
                    .and_then(|c| output_from(c, vr))
                    .map_or(f64::NAN, |values| values[0])
            } else {
                // The layer only passes declared Real references; every other one is a parameter.
                parameter_slot!(*self, vr).copied().unwrap_or(f64::NAN)
            }
        )
    }

    /// The array variable holding Real `vr`, from `vr` to its end (read by fmi2GetReal as one slice); `None` for
    /// the outputs while they read NaN.
    fn real_block(&self, vr: u32) -> Option<&[f64]> {
        fmi2::block_match!(vr;
            ETA => |i| self.eta.as_slice().get(i..),
            NU => |i| self.nu.as_slice().get(i..),
            _ => if (THRUSTER_CMD.first..=LAST_OUTPUT).contains(&vr) {
                output_from(self.outputs()?, vr)
            } else {
                None
            }
        )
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
        let slot = fmi2::block_match!(vr;
            ETA => |i| Some(&mut self.eta[i]),
            NU => |i| Some(&mut self.nu[i]),
            _ => parameter_slot!(*self, vr, mut)
        );
        match slot {
            Some(slot) => *slot = value,
            None => return Err(format!("value reference {vr} is not a settable Real")),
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
        let mut image = StateImage {
            model: state.clone(),
            controller: state.get_integer(CONTROLLER).unwrap_or(BSTSMC),
            trajectory: state.trajectory,
            spiral_mapping: state.get_integer(SPIRAL_MAPPING).unwrap_or(REFLECT_Z),
            law: state.controller.as_ref().map(Controller::state),
        };
        image
            .fields(&mut StateWriter::append_to(out))
            .expect("every Real parameter block has a slot (writing cannot fail otherwise)");
    }

    /// Every value passes the checks of fmi2SetReal/fmi2SetInteger and the controller's own, as if it
    /// had been set through the C API.
    fn deserialize_state(bytes: &[u8]) -> Result<AuvController, String> {
        let mut r = StateReader::new(bytes);
        let mut image = StateImage {
            model: AuvController::default(),
            controller: BSTSMC,
            trajectory: SPIRAL,
            spiral_mapping: REFLECT_Z,
            law: None,
        };
        image.fields(&mut r)?;
        r.finish()?;
        let mut m = AuvController::default();
        for vr in real_parameters() {
            let v = image.model.get_real(vr);
            m.set_real(vr, v)
                .map_err(|e| format!("serialized parameter {vr}: {e}"))?;
        }
        m.set_integer(CONTROLLER, image.controller)?;
        m.set_integer(TRAJECTORY, image.trajectory)?;
        m.set_integer(SPIRAL_MAPPING, image.spiral_mapping)?;
        m.eta = image.model.eta;
        m.nu = image.model.nu;
        m.time = image.model.time;
        if let Some(s) = image.law {
            let mut c =
                Controller::new(m.config()).map_err(|e| format!("serialized parameters: {e}"))?;
            c.set_state(s)
                .map_err(|e| format!("serialized state: {e}"))?;
            m.controller = Some(c);
        }
        m.invalidate();
        Ok(m)
    }
}
