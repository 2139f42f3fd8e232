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
use fmi2::serialize::{StateReader, StateWriter};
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

/// The Real parameter a value reference names, as a place in the configuration. One match for get and set
/// (`$($mut)?` chooses `&` or `&mut`), so the two can never map a reference differently.
macro_rules! parameter_slot {
    ($config:expr, $vr:expr $(, $mut:tt)?) => {{
        let c = & $($mut)? $config;
        let vr = $vr;
        match vr {
            MASS => Some(& $($mut)? c.vehicle.mass),
            WEIGHT => Some(& $($mut)? c.vehicle.weight),
            BUOYANCY => Some(& $($mut)? c.vehicle.buoyancy),
            R_G..=205 => Some(& $($mut)? c.vehicle.r_g[(vr - R_G) as usize]),
            R_B..=208 => Some(& $($mut)? c.vehicle.r_b[(vr - R_B) as usize]),
            INERTIA..=211 => Some(& $($mut)? c.vehicle.inertia[(vr - INERTIA) as usize]),
            ADDED_MASS..=217 => Some(& $($mut)? c.vehicle.added_mass[(vr - ADDED_MASS) as usize]),
            LINEAR_DAMPING..=223 => Some(& $($mut)? c.vehicle.linear_damping[(vr - LINEAR_DAMPING) as usize]),
            QUADRATIC_DAMPING..=229 => {
                Some(& $($mut)? c.vehicle.quadratic_damping[(vr - QUADRATIC_DAMPING) as usize])
            }
            THRUSTER_POSITION..=253 => {
                let k = (vr - THRUSTER_POSITION) as usize;
                Some(& $($mut)? c.vehicle.thrusters[k / 3].position[k % 3])
            }
            THRUSTER_DIRECTION..=277 => {
                let k = (vr - THRUSTER_DIRECTION) as usize;
                Some(& $($mut)? c.vehicle.thrusters[k / 3].direction[k % 3])
            }
            THRUST_MAX => Some(& $($mut)? c.vehicle.thrust_max),
            THRUST_MIN => Some(& $($mut)? c.vehicle.thrust_min),
            FAULT_TIME => Some(& $($mut)? c.fault.time),
            FAULT_EFFECTIVENESS => Some(& $($mut)? c.fault.effectiveness),
            CURRENT_SPEED => Some(& $($mut)? c.current.speed),
            CURRENT_DIRECTION => Some(& $($mut)? c.current.direction),
            DISTURBANCE_BIAS..=290 => Some(& $($mut)? c.disturbance.bias[(vr - DISTURBANCE_BIAS) as usize]),
            DISTURBANCE_AMPLITUDE..=296 => {
                Some(& $($mut)? c.disturbance.amplitude[(vr - DISTURBANCE_AMPLITUDE) as usize])
            }
            DISTURBANCE_FREQUENCY..=302 => {
                Some(& $($mut)? c.disturbance.frequency[(vr - DISTURBANCE_FREQUENCY) as usize])
            }
            ETA0..=308 => Some(& $($mut)? c.eta0[(vr - ETA0) as usize]),
            NU0..=314 => Some(& $($mut)? c.nu0[(vr - NU0) as usize]),
            MAX_STEP => Some(& $($mut)? c.max_step),
            _ => None,
        }
    }};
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
        match vr {
            THRUSTER_CMD..=7 => fmi2::from_element_mut(&mut self.thruster_cmd, THRUSTER_CMD, vr),
            _ => None,
        }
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
        match vr {
            THRUSTER_CMD..=7 => self.thruster_cmd[vr as usize],
            ETA..=105 => self.eta()[(vr - ETA) as usize],
            NU..=111 => self.nu()[(vr - NU) as usize],
            THRUST..=119 => self
                .plant
                .as_ref()
                .map_or(0.0, |p| p.thrust()[(vr - THRUST) as usize]),
            TAU..=125 => self
                .plant
                .as_ref()
                .map_or(0.0, |p| p.tau()[(vr - TAU) as usize]),
            // The layer only passes declared Real references; every other one is a parameter.
            _ => parameter_slot!(self.config, vr)
                .copied()
                .unwrap_or(f64::NAN),
        }
    }

    /// The array variable holding Real `vr`, from `vr` to its end (read by fmi2GetReal as one slice).
    fn real_block(&self, vr: u32) -> Option<&[f64]> {
        let from = |array, first| fmi2::from_element(array, first, vr);
        match vr {
            THRUSTER_CMD..=7 => from(&self.thruster_cmd, THRUSTER_CMD),
            ETA..=105 => from(self.eta().as_slice(), ETA),
            NU..=111 => from(self.nu().as_slice(), NU),
            THRUST..=119 => from(self.plant.as_ref()?.thrust(), THRUST),
            TAU..=125 => from(self.plant.as_ref()?.tau().as_slice(), TAU),
            _ => None,
        }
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
        match vr {
            THRUSTER_CMD..=7 => self.thruster_cmd[vr as usize] = value,
            _ => match parameter_slot!(self.config, vr, mut) {
                Some(slot) => *slot = value,
                None => return Err(format!("value reference {vr} is not a settable Real")),
            },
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
        let mut w = StateWriter::append_to(out);
        for vr in REAL_PARAMETERS.filter(|vr| *vr != FAULT_THRUSTER) {
            w.f64(state.get_real(vr));
        }
        w.i32(state.config.fault.thruster as i32);
        w.f64(state.start_time);
        w.f64s(&state.thruster_cmd);
        w.bool(state.plant.is_some());
        if let Some(p) = &state.plant {
            let s = p.state();
            w.f64(s.time);
            w.f64s(s.eta.as_slice());
            w.f64s(s.nu.as_slice());
            w.bool(s.fault_active);
            w.f64s(&s.thrust);
            w.f64s(s.tau.as_slice());
        }
    }

    fn deserialize_state(bytes: &[u8]) -> Result<AuvPlant, String> {
        let mut r = StateReader::new(bytes);
        let mut m = AuvPlant::default();
        for vr in REAL_PARAMETERS.filter(|vr| *vr != FAULT_THRUSTER) {
            let v = r.f64()?;
            m.set_real(vr, v)
                .map_err(|e| format!("serialized parameter {vr}: {e}"))?;
        }
        let fault_thruster = r.i32()?;
        m.set_integer(FAULT_THRUSTER, fault_thruster)?;
        m.start_time = r.f64()?;
        r.f64s(&mut m.thruster_cmd)?;
        if r.bool()? {
            let mut s = PlantState {
                time: r.f64()?,
                eta: Vector6::zeros(),
                nu: Vector6::zeros(),
                fault_active: false,
                thrust: [0.0; THRUSTERS],
                tau: Vector6::zeros(),
            };
            r.f64s(s.eta.as_mut_slice())?;
            r.f64s(s.nu.as_mut_slice())?;
            s.fault_active = r.bool()?;
            r.f64s(&mut s.thrust)?;
            r.f64s(s.tau.as_mut_slice())?;
            let mut plant =
                Plant::new(&m.config, s.time).map_err(|e| format!("serialized parameters: {e}"))?;
            plant
                .set_state(s)
                .map_err(|e| format!("serialized state: {e}"))?;
            m.plant = Some(plant);
        }
        r.finish()?;
        Ok(m)
    }
}
