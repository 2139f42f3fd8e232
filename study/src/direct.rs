//! The paper's closed loop calling `auv` directly, with the timing convention of design.md §4: at t_k
//! the controller's command is computed from the plant's eta, nu; the controller's state and the plant
//! advance over [t_k, t_k + h) with that command held. It is the reference the FMI path is
//! measured against (`fmu-master bench`) and checked against (tests/auv_fmus.rs).
//!
//! The configuration is read from the scenario's parameter tables by the FMU variable names of
//! design.md §4 — an independent mapping from the FMUs' own, so that agreement of the two loops also
//! checks the FMUs' variable tables. A parameter this mapping does not know is an error, not ignored.

use anyhow::{bail, Context};
use nalgebra::Vector3;

use auv::control::closed_loop::{self, Sample};
use auv::control::{Controller, ControllerConfig, ControllerKind};
use auv::params::VehicleParams;
use auv::plant::{Plant, PlantConfig};
use auv::reference::{Hold, Spiral, SpiralMapping, Trajectory};
use auv::{Vector6, THRUSTERS};

use cosim::scenario::Scenario;

/// The two models and the times of a scenario.
pub struct DirectLoop {
    pub plant: Plant,
    pub controller: Controller,
    pub start_time: f64,
    pub step: f64,
    pub steps: usize,
}

fn number(name: &str, value: &toml::Value) -> anyhow::Result<f64> {
    match value {
        toml::Value::Float(x) => Ok(*x),
        toml::Value::Integer(i) => Ok(*i as f64),
        _ => bail!("`{name}` must be a number"),
    }
}

fn numbers<const N: usize>(name: &str, value: &toml::Value) -> anyhow::Result<[f64; N]> {
    let items = value
        .as_array()
        .with_context(|| format!("`{name}` must be an array of {N} numbers"))?;
    if items.len() != N {
        bail!("`{name}` must have {N} values, has {}", items.len());
    }
    let mut out = [0.0; N];
    for (o, item) in out.iter_mut().zip(items) {
        *o = number(name, item)?;
    }
    Ok(out)
}

fn vector6(name: &str, value: &toml::Value) -> anyhow::Result<Vector6> {
    Ok(Vector6::from(numbers::<6>(name, value)?))
}

fn vector3(name: &str, value: &toml::Value) -> anyhow::Result<Vector3<f64>> {
    Ok(Vector3::from(numbers::<3>(name, value)?))
}

/// `thruster_position` / `thruster_direction`: 8 rows of 3.
fn rows(name: &str, value: &toml::Value) -> anyhow::Result<[Vector3<f64>; THRUSTERS]> {
    let items = value
        .as_array()
        .with_context(|| format!("`{name}` must be {THRUSTERS} arrays of 3"))?;
    if items.len() != THRUSTERS {
        bail!("`{name}` must have {THRUSTERS} rows");
    }
    let mut out = [Vector3::zeros(); THRUSTERS];
    for (o, item) in out.iter_mut().zip(items) {
        *o = vector3(name, item)?;
    }
    Ok(out)
}

/// Applies a vehicle parameter (plant and controller's nominal model share the names); false if `name`
/// is not one.
fn vehicle_parameter(
    vehicle: &mut VehicleParams,
    name: &str,
    value: &toml::Value,
) -> anyhow::Result<bool> {
    match name {
        "mass" => vehicle.mass = number(name, value)?,
        "weight" => vehicle.weight = number(name, value)?,
        "buoyancy" => vehicle.buoyancy = number(name, value)?,
        "r_g" => vehicle.r_g = vector3(name, value)?,
        "r_b" => vehicle.r_b = vector3(name, value)?,
        "inertia" => vehicle.inertia = vector3(name, value)?,
        "added_mass" => vehicle.added_mass = vector6(name, value)?,
        "linear_damping" => vehicle.linear_damping = vector6(name, value)?,
        "quadratic_damping" => vehicle.quadratic_damping = vector6(name, value)?,
        "thruster_position" => {
            for (thruster, position) in vehicle.thrusters.iter_mut().zip(rows(name, value)?) {
                thruster.position = position;
            }
        }
        "thruster_direction" => {
            for (thruster, direction) in vehicle.thrusters.iter_mut().zip(rows(name, value)?) {
                thruster.direction = direction;
            }
        }
        "thrust_max" => vehicle.thrust_max = number(name, value)?,
        "thrust_min" => vehicle.thrust_min = number(name, value)?,
        _ => return Ok(false),
    }
    Ok(true)
}

/// The plant configuration of `units.plant.parameters`.
pub fn plant_config(scenario: &Scenario) -> anyhow::Result<PlantConfig> {
    let unit = scenario
        .file
        .units
        .get("plant")
        .context("the scenario has no unit `plant`")?;
    let mut config = PlantConfig::default();
    for (name, value) in &unit.parameters {
        let key = || format!("{}: units.plant.parameters.{name}", scenario.path.display());
        if vehicle_parameter(&mut config.vehicle, name, value).with_context(key)? {
            continue;
        }
        match name.as_str() {
            "fault_thruster" => {
                config.fault.thruster = number(name, value).with_context(key)? as usize
            }
            "fault_time" => config.fault.time = number(name, value).with_context(key)?,
            "fault_effectiveness" => {
                config.fault.effectiveness = number(name, value).with_context(key)?
            }
            "current_speed" => config.current.speed = number(name, value).with_context(key)?,
            "current_direction" => {
                config.current.direction = number(name, value).with_context(key)?
            }
            "disturbance_bias" => {
                config.disturbance.bias = vector6(name, value).with_context(key)?
            }
            "disturbance_amplitude" => {
                config.disturbance.amplitude = vector6(name, value).with_context(key)?
            }
            "disturbance_frequency" => {
                config.disturbance.frequency = vector6(name, value).with_context(key)?
            }
            "eta0" => config.eta0 = vector6(name, value).with_context(key)?,
            "nu0" => config.nu0 = vector6(name, value).with_context(key)?,
            "max_step" => config.max_step = number(name, value).with_context(key)?,
            _ => bail!(
                "{}: the direct loop does not know this plant parameter",
                key()
            ),
        }
    }
    Ok(config)
}

/// The controller configuration of `units.controller.parameters`.
pub fn controller_config(scenario: &Scenario) -> anyhow::Result<ControllerConfig> {
    let unit = scenario
        .file
        .units
        .get("controller")
        .context("the scenario has no unit `controller`")?;
    let mut config = ControllerConfig::default();
    let mut spiral = Spiral::default();
    let mut hold_pose = None;
    let mut trajectory = 1;
    let mut beta0 = None;
    for (name, value) in &unit.parameters {
        let key = || {
            format!(
                "{}: units.controller.parameters.{name}",
                scenario.path.display()
            )
        };
        if vehicle_parameter(&mut config.nominal, name, value).with_context(key)? {
            continue;
        }
        match name.as_str() {
            "controller" => {
                config.kind = match number(name, value).with_context(key)? as i64 {
                    1 => ControllerKind::Bstsmc,
                    2 => ControllerKind::Abstsmc,
                    other => bail!("{}: {other} is neither 1 (BSTSMC) nor 2 (ABSTSMC)", key()),
                }
            }
            "K1" => config.gains.k1 = vector6(name, value).with_context(key)?,
            "K2" => config.gains.k2 = vector6(name, value).with_context(key)?,
            "K3" => config.gains.k3 = vector6(name, value).with_context(key)?,
            "alpha0" => config.alpha0 = vector6(name, value).with_context(key)?,
            "beta0" => beta0 = Some(vector6(name, value).with_context(key)?),
            "epsilon" => config.adaptation.epsilon = vector6(name, value).with_context(key)?,
            "lambda" => config.adaptation.lambda = vector6(name, value).with_context(key)?,
            "gamma1" => config.adaptation.gamma1 = vector6(name, value).with_context(key)?,
            "omega1" => config.adaptation.omega1 = vector6(name, value).with_context(key)?,
            "mu" => config.adaptation.mu = vector6(name, value).with_context(key)?,
            "alpha_min" => config.adaptation.alpha_min = vector6(name, value).with_context(key)?,
            "current_speed" => config.current.speed = number(name, value).with_context(key)?,
            "current_direction" => {
                config.current.direction = number(name, value).with_context(key)?
            }
            "trajectory" => trajectory = number(name, value).with_context(key)? as i64,
            "U_d" => spiral.u_d = number(name, value).with_context(key)?,
            "w_d" => spiral.w_d = number(name, value).with_context(key)?,
            "r_d" => spiral.r_d = number(name, value).with_context(key)?,
            "spiral_mapping" => {
                spiral.mapping = match value {
                    toml::Value::String(s) if s == "reflect_z" => SpiralMapping::ReflectZ,
                    toml::Value::String(s) if s == "rotate_x" => SpiralMapping::RotateX,
                    toml::Value::Integer(1) => SpiralMapping::ReflectZ,
                    toml::Value::Integer(2) => SpiralMapping::RotateX,
                    other => bail!(
                        "{}: {other} is neither 1 (reflect_z) nor 2 (rotate_x)",
                        key()
                    ),
                }
            }
            "eta_d0" => {
                let pose = vector6(name, value).with_context(key)?;
                spiral.eta0 = pose;
                hold_pose = Some(pose);
            }
            _ => bail!(
                "{}: the direct loop does not know this controller parameter",
                key()
            ),
        }
    }
    // beta0: an element 0 (the FMU's start value) is eq. (17) from this scenario's alpha0, epsilon,
    // lambda; all six 0 or absent is the default.
    config.beta0 = beta0.filter(|b| *b != Vector6::zeros()).map(|b| {
        let (a, alpha0) = (&config.adaptation, &config.alpha0);
        Vector6::from_fn(|i, _| {
            if b[i] == 0.0 {
                let e = a.epsilon[i];
                2.0 * e * alpha0[i] + a.lambda[i] + 4.0 * e * e
            } else {
                b[i]
            }
        })
    });
    config.trajectory = match trajectory {
        1 => Trajectory::Spiral(spiral),
        2 => Trajectory::Hold(Hold {
            eta0: hold_pose.unwrap_or(spiral.eta0),
        }),
        other => bail!(
            "{}: trajectory {other} is neither 1 (spiral) nor 2 (hold)",
            scenario.path.display()
        ),
    };
    Ok(config)
}

impl DirectLoop {
    /// Builds the plant and controller of a paper-style scenario (units `plant` and `controller`).
    pub fn from_scenario(scenario: &Scenario) -> anyhow::Result<DirectLoop> {
        let start_time = scenario.file.start_time.unwrap_or(0.0);
        let stop_time = scenario
            .file
            .stop_time
            .context("the scenario has no stop_time")?;
        let step = scenario.file.step.context("the scenario has no step")?;
        let plant = Plant::new(&plant_config(scenario)?, start_time)
            .map_err(|e| anyhow::anyhow!("plant: {e}"))?;
        let controller = Controller::new(controller_config(scenario)?)
            .map_err(|e| anyhow::anyhow!("controller: {e:?}"))?;
        let steps = ((stop_time - start_time) / step).round() as usize;
        Ok(DirectLoop {
            plant,
            controller,
            start_time,
            step,
            steps,
        })
    }

    /// Runs to the stop time with `auv::control::closed_loop::run` (the controller owner's reference loop:
    /// one clock, the plant's, advanced by h per step exactly as both FMUs advance theirs);
    /// `observe` sees every communication point, the first at the start and the last at the stop time.
    pub fn run(&mut self, observe: impl FnMut(&Sample)) -> anyhow::Result<()> {
        closed_loop::run(
            &mut self.controller,
            &mut self.plant,
            self.step,
            self.steps,
            observe,
        )
        .map_err(|e| anyhow::anyhow!("direct auv loop: {e}"))
    }
}
