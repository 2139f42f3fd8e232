//! The controller and the plant in closed loop, in pure Rust, with the sampled-data timing of design.md §4:
//! at each communication point t_k the plant's eta, nu go to the controller, its command goes to the plant
//! (direct feedthrough), then both advance over h with their inputs held. A co-simulation master that follows
//! the convention reproduces this loop bit for bit, so it is also the reference for the FMU tests.

use super::{Command, ControlError, Controller};
use crate::plant::{Plant, PlantError};
use crate::{Vector6, THRUSTERS};

/// One communication point of a closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// t_k (s).
    pub time: f64,
    /// The plant's eta(t_k) and nu(t_k).
    pub eta: Vector6,
    pub nu: Vector6,
    /// The controller's output at t_k (held over [t_k, t_k + h)).
    pub command: Command,
    /// The force each thruster produced over [t_k, t_k + h) (after the fault and the plant's limits); for the
    /// last sample, where no step follows, the plant's last thrust.
    pub thrust: [f64; THRUSTERS],
}

/// Why a closed-loop run stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum LoopError {
    Control(ControlError),
    Plant(PlantError),
}

impl core::fmt::Display for LoopError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LoopError::Control(e) => write!(f, "controller: {e}"),
            LoopError::Plant(e) => write!(f, "plant: {e}"),
        }
    }
}

impl core::error::Error for LoopError {}

/// Runs `steps` communication steps of length h from the plant's current time, calling `observe` at each of
/// the steps + 1 communication points (the first at the start, the last at the end).
pub fn run(
    controller: &mut Controller,
    plant: &mut Plant,
    h: f64,
    steps: usize,
    mut observe: impl FnMut(&Sample),
) -> Result<(), LoopError> {
    for k in 0..=steps {
        // One clock for both units: the plant's (t_{k+1} = t_k + h, as an FMU's time after fmi2DoStep).
        let time = plant.time();
        let (eta, nu) = (*plant.eta(), *plant.nu());
        let command = controller
            .command(time, &eta, &nu)
            .map_err(LoopError::Control)?;
        if k < steps {
            plant
                .step(&command.thruster_cmd, h)
                .map_err(LoopError::Plant)?;
            controller
                .advance(&command, h)
                .map_err(LoopError::Control)?;
        }
        observe(&Sample {
            time,
            eta,
            nu,
            command,
            thrust: *plant.thrust(),
        });
    }
    Ok(())
}
