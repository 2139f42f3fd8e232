//! `AuvPlant`: the thin adapter between the FMI variables and [`auv::plant::Plant`].
//!
//! Parameters live in a [`PlantConfig`] until `fmi2ExitInitializationMode` builds the plant from it (and
//! reports an invalid parameter set there, with the parameter's name). Before that, the outputs show the
//! initial state: eta = eta0, nu = nu0, thrust = tau = 0. Each `fmi2DoStep` is one [`Plant::step`] with the
//! inputs held; the outputs are the plant's values at the end of the step and depend on its state only (no
//! direct feedthrough). A failed step (non-finite input or state) returns fmi2Error and keeps the last good
//! state, so the master can read it, restore an FMU state or reset.

use auv::plant::{Plant, PlantConfig, PlantState};
use auv::{Vector6, THRUSTERS};
use fmi2::serialize::{Fields, StateReader, StateWriter};
use fmi2::{Definition, Environment, Logger, Model, StepError};

use crate::variables::*;

/// One AuvPlant instance: parameters, held inputs, and the plant once initialised.
#[derive(Clone, Debug)]
pub struct AuvPlant {
    config: PlantConfig,
    thruster_cmd: [f64; THRUSTERS],
    /// From fmi2SetupExperiment (via EnterInitializationMode).
    start_time: f64,
    plant: Option<Plant>,
}

impl Default for AuvPlant {
    fn default() -> Self {
        Self {
            config: PlantConfig::default(),
            thruster_cmd: [0.0; THRUSTERS],
            start_time: 0.0,
            plant: None,
        }
    }
}

/// The Real parameter a value reference names, as a place in the configuration. One dispatch over the
/// parameter blocks for get, set and the FMU state (`$($mut)?` chooses `&` or `&mut`), so they can never
/// map a reference differently.
macro_rules! parameter_slot {
    ($config:expr, $vr:expr $(, $mut:tt)?) => {{
        let c = & $($mut)? $config;
        fmi2::block_match!($vr;
            MASS => |_| Some(& $($mut)? c.vehicle.mass),
            WEIGHT => |_| Some(& $($mut)? c.vehicle.weight),
            BUOYANCY => |_| Some(& $($mut)? c.vehicle.buoyancy),
            R_G => |i| Some(& $($mut)? c.vehicle.r_g[i]),
            R_B => |i| Some(& $($mut)? c.vehicle.r_b[i]),
            INERTIA => |i| Some(& $($mut)? c.vehicle.inertia[i]),
            ADDED_MASS => |i| Some(& $($mut)? c.vehicle.added_mass[i]),
            LINEAR_DAMPING => |i| Some(& $($mut)? c.vehicle.linear_damping[i]),
            QUADRATIC_DAMPING => |i| Some(& $($mut)? c.vehicle.quadratic_damping[i]),
            THRUSTER_POSITION => |k| Some(& $($mut)? c.vehicle.thrusters[k / 3].position[k % 3]),
            THRUSTER_DIRECTION => |k| Some(& $($mut)? c.vehicle.thrusters[k / 3].direction[k % 3]),
            THRUST_MAX => |_| Some(& $($mut)? c.vehicle.thrust_max),
            THRUST_MIN => |_| Some(& $($mut)? c.vehicle.thrust_min),
            FAULT_TIME => |_| Some(& $($mut)? c.fault.time),
            FAULT_EFFECTIVENESS => |_| Some(& $($mut)? c.fault.effectiveness),
            CURRENT_SPEED => |_| Some(& $($mut)? c.current.speed),
            CURRENT_DIRECTION => |_| Some(& $($mut)? c.current.direction),
            DISTURBANCE_BIAS => |i| Some(& $($mut)? c.disturbance.bias[i]),
            DISTURBANCE_AMPLITUDE => |i| Some(& $($mut)? c.disturbance.amplitude[i]),
            DISTURBANCE_FREQUENCY => |i| Some(& $($mut)? c.disturbance.frequency[i]),
            ETA0 => |i| Some(& $($mut)? c.eta0[i]),
            NU0 => |i| Some(& $($mut)? c.nu0[i]),
            MAX_STEP => |_| Some(& $($mut)? c.max_step),
            _ => None
        )
    }};
}

/// What an FMU state holds, as plain fields: the parameters, the held inputs and, after
/// initialization, the plant's state.
struct StateImage {
    config: PlantConfig,
    fault_thruster: i32,
    start_time: f64,
    thruster_cmd: [f64; THRUSTERS],
    plant: Option<PlantState>,
}

impl StateImage {
    /// The payload layout, once for both directions (see [`Fields`]): every Real parameter in
    /// [`REAL_PARAMETERS`] order, `fault_thruster`, the start time, `thruster_cmd`, then whether the
    /// plant exists and its time, eta, nu, fault activation, thrust and tau.
    fn fields(&mut self, f: &mut impl Fields) -> Result<(), String> {
        for vr in REAL_PARAMETERS.iter().flat_map(|b| b.vrs()) {
            let slot = parameter_slot!(self.config, vr, mut)
                .ok_or_else(|| format!("no parameter for value reference {vr}"))?;
            f.f64(slot)?;
        }
        f.i32(&mut self.fault_thruster)?;
        f.f64(&mut self.start_time)?;
        f.f64s(&mut self.thruster_cmd)?;
        let mut initialized = self.plant.is_some();
        f.bool(&mut initialized)?;
        if initialized {
            let s = self.plant.get_or_insert(PlantState {
                time: 0.0,
                eta: Vector6::zeros(),
                nu: Vector6::zeros(),
                fault_active: false,
                thrust: [0.0; THRUSTERS],
                tau: Vector6::zeros(),
            });
            f.f64(&mut s.time)?;
            f.f64s(s.eta.as_mut_slice())?;
            f.f64s(s.nu.as_mut_slice())?;
            f.bool(&mut s.fault_active)?;
            f.f64s(&mut s.thrust)?;
            f.f64s(s.tau.as_mut_slice())?;
        }
        Ok(())
    }
}

impl AuvPlant {
    /// The plant's configuration (parameters as set so far).
    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// The plant, once initialization has ended.
    pub fn plant(&self) -> Option<&Plant> {
        self.plant.as_ref()
    }

    fn eta(&self) -> &Vector6 {
        self.plant.as_ref().map_or(&self.config.eta0, |p| p.eta())
    }

    fn nu(&self) -> &Vector6 {
        self.plant.as_ref().map_or(&self.config.nu0, |p| p.nu())
    }

    /// The input array holding `vr`, from `vr` to its end (for [`fmi2::scatter`]).
    fn input_block(&mut self, vr: u32) -> Option<&mut [f64]> {
        fmi2::block_match!(vr;
            THRUSTER_CMD => |i| self.thruster_cmd.get_mut(i..),
            _ => None
        )
    }
}

impl Model for AuvPlant {
    type State = AuvPlant;

    fn definition() -> Definition {
        definition()
    }

    fn instantiate(_env: &Environment) -> Result<Self, String> {
        Ok(Self::default())
    }

    fn get_real(&self, vr: u32) -> f64 {
        fmi2::block_match!(vr;
            THRUSTER_CMD => |i| self.thruster_cmd[i],
            ETA => |i| self.eta()[i],
            NU => |i| self.nu()[i],
            THRUST => |i| self.plant.as_ref().map_or(0.0, |p| p.thrust()[i]),
            TAU => |i| self.plant.as_ref().map_or(0.0, |p| p.tau()[i]),
            // The layer only passes declared Real references; every other one is a parameter.
            _ => parameter_slot!(self.config, vr).copied().unwrap_or(f64::NAN)
        )
    }

    /// The array variable holding Real `vr`, from `vr` to its end (read by fmi2GetReal as one slice).
    fn real_block(&self, vr: u32) -> Option<&[f64]> {
        fmi2::block_match!(vr;
            THRUSTER_CMD => |i| self.thruster_cmd.get(i..),
            ETA => |i| self.eta().as_slice().get(i..),
            NU => |i| self.nu().as_slice().get(i..),
            THRUST => |i| self.plant.as_ref()?.thrust().get(i..),
            TAU => |i| self.plant.as_ref()?.tau().as_slice().get(i..),
            _ => None
        )
    }

    /// All values checked first: a non-finite one sets none.
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), (usize, String)> {
        fmi2::check_finite(values)?;
        fmi2::scatter(self, vrs, values, Self::input_block, Self::set_real)
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("value {value} is not finite"));
        }
        let slot = fmi2::block_match!(vr;
            THRUSTER_CMD => |i| Some(&mut self.thruster_cmd[i]),
            _ => parameter_slot!(self.config, vr, mut)
        );
        match slot {
            Some(slot) => *slot = value,
            None => return Err(format!("value reference {vr} is not a settable Real")),
        }
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, String> {
        match vr {
            FAULT_THRUSTER => Ok(self.config.fault.thruster as i32),
            _ => Err(format!("value reference {vr} is not an Integer")),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        match vr {
            FAULT_THRUSTER => {
                self.config.fault.thruster = usize::try_from(value)
                    .map_err(|_| format!("fault_thruster must be 0..=8, got {value}"))?;
                Ok(())
            }
            _ => Err(format!("value reference {vr} is not a settable Integer")),
        }
    }

    fn enter_initialization(&mut self, start_time: f64, _log: &Logger) -> Result<(), String> {
        self.start_time = start_time;
        Ok(())
    }

    fn exit_initialization(&mut self, _log: &Logger) -> Result<(), String> {
        let plant = Plant::new(&self.config, self.start_time).map_err(|e| e.to_string())?;
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64, _log: &Logger) -> Result<(), StepError> {
        let plant = self
            .plant
            .as_mut()
            .ok_or("doStep before initialization ended")?;
        plant
            .step(&self.thruster_cmd, h)
            .map_err(|e| StepError::Error(e.to_string()))
    }

    fn snapshot(&self) -> AuvPlant {
        self.clone()
    }

    fn restore(&mut self, state: &AuvPlant) {
        self.clone_from(state);
    }

    fn serialize_state(state: &AuvPlant, out: &mut Vec<u8>) {
        let mut image = StateImage {
            config: state.config.clone(),
            fault_thruster: state.config.fault.thruster as i32,
            start_time: state.start_time,
            thruster_cmd: state.thruster_cmd,
            plant: state.plant.as_ref().map(|p| *p.state()),
        };
        image
            .fields(&mut StateWriter::append_to(out))
            .expect("every Real parameter block has a slot (writing cannot fail otherwise)");
    }

    /// Every value passes the checks of fmi2SetReal/fmi2SetInteger and the plant's own, as if it had
    /// been set through the C API.
    fn deserialize_state(bytes: &[u8]) -> Result<AuvPlant, String> {
        let mut r = StateReader::new(bytes);
        let mut image = StateImage {
            config: PlantConfig::default(),
            fault_thruster: 0,
            start_time: 0.0,
            thruster_cmd: [0.0; THRUSTERS],
            plant: None,
        };
        image.fields(&mut r)?;
        r.finish()?;
        let mut m = AuvPlant::default();
        for vr in REAL_PARAMETERS.iter().flat_map(|b| b.vrs()) {
            let v = parameter_slot!(image.config, vr)
                .copied()
                .unwrap_or(f64::NAN);
            m.set_real(vr, v)
                .map_err(|e| format!("serialized parameter {vr}: {e}"))?;
        }
        m.set_integer(FAULT_THRUSTER, image.fault_thruster)?;
        m.start_time = image.start_time;
        m.thruster_cmd = image.thruster_cmd;
        if let Some(s) = image.plant {
            let mut plant =
                Plant::new(&m.config, s.time).map_err(|e| format!("serialized parameters: {e}"))?;
            plant
                .set_state(s)
                .map_err(|e| format!("serialized state: {e}"))?;
            m.plant = Some(plant);
        }
        Ok(m)
    }
}
