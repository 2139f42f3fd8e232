//! The AuvPlant interface of design.md §4: value references, units and the variable table. Start values are
//! the defaults of `auv` (design.md §7), read from the library so the FMU and the library cannot disagree.

use std::f64::consts::PI;

use auv::environment::{Current, Disturbance};
use auv::params::VehicleParams;
use auv::plant::{PlantConfig, DEFAULT_MAX_STEP};
use auv::thrusters::ThrusterFault;
use fmi2::{
    integer, real, real_array, real_matrix, unit, unit_with_display, BaseUnit, Causality::*,
    Definition, Variability::*, Variable, VariableArray,
};

/// `thruster_cmd[1..8]` (inputs).
pub const THRUSTER_CMD: u32 = 0;
/// `eta[1..6]` (outputs).
pub const ETA: u32 = 100;
/// `nu[1..6]` (outputs).
pub const NU: u32 = 106;
/// `thrust[1..8]` (outputs).
pub const THRUST: u32 = 112;
/// `tau[1..6]` (outputs).
pub const TAU: u32 = 120;
/// Parameters.
pub const MASS: u32 = 200;
pub const WEIGHT: u32 = 201;
pub const BUOYANCY: u32 = 202;
pub const R_G: u32 = 203;
pub const R_B: u32 = 206;
pub const INERTIA: u32 = 209;
pub const ADDED_MASS: u32 = 212;
pub const LINEAR_DAMPING: u32 = 218;
pub const QUADRATIC_DAMPING: u32 = 224;
/// `thruster_position[i,j]`: `THRUSTER_POSITION + 3 (i − 1) + (j − 1)`.
pub const THRUSTER_POSITION: u32 = 230;
/// `thruster_direction[i,j]`: `THRUSTER_DIRECTION + 3 (i − 1) + (j − 1)`.
pub const THRUSTER_DIRECTION: u32 = 254;
pub const THRUST_MAX: u32 = 278;
pub const THRUST_MIN: u32 = 279;
/// Integer parameter.
pub const FAULT_THRUSTER: u32 = 280;
pub const FAULT_TIME: u32 = 281;
pub const FAULT_EFFECTIVENESS: u32 = 282;
pub const CURRENT_SPEED: u32 = 283;
pub const CURRENT_DIRECTION: u32 = 284;
pub const DISTURBANCE_BIAS: u32 = 285;
pub const DISTURBANCE_AMPLITUDE: u32 = 291;
pub const DISTURBANCE_FREQUENCY: u32 = 297;
pub const ETA0: u32 = 303;
pub const NU0: u32 = 309;
pub const MAX_STEP: u32 = 315;
/// First and last value reference of the Real parameters (all of 200..=315 except [`FAULT_THRUSTER`]).
pub const REAL_PARAMETERS: std::ops::RangeInclusive<u32> = MASS..=MAX_STEP;

/// Units of the six DOFs of a generalised quantity: translational then rotational.
fn per_dof(mut array: VariableArray, linear: &str, angular: &str) -> VariableArray {
    for (i, v) in array.variables.iter_mut().enumerate() {
        *v = v.clone().unit(if i < 3 { linear } else { angular });
        if i >= 3 && (angular == "rad" || angular == "rad/s") {
            *v = v
                .clone()
                .display_unit(if angular == "rad" { "deg" } else { "deg/s" });
        }
    }
    array
}

const DOF: [&str; 6] = [
    "surge x / u",
    "sway y / v",
    "heave z / w",
    "roll phi / p",
    "pitch theta / q",
    "yaw psi / r",
];

fn dof_names(what: &str) -> impl Fn(usize) -> String + '_ {
    move |i| format!("{what}, {} (DOF {i})", DOF[i - 1])
}

fn base(kg: i32, m: i32, s: i32, rad: i32) -> BaseUnit {
    BaseUnit {
        kg,
        m,
        s,
        rad,
        ..Default::default()
    }
}

/// The interface (design.md §4).
pub fn definition() -> Definition {
    let p = VehicleParams::default();
    let c = PlantConfig::default();
    let (fault, current, dist) = (
        ThrusterFault::NONE,
        Current::default(),
        Disturbance::default(),
    );
    let deg = 180.0 / PI;
    let positions: Vec<f64> = p
        .thrusters
        .iter()
        .flat_map(|t| t.position.iter().copied())
        .collect();
    let directions: Vec<f64> = p
        .thrusters
        .iter()
        .flat_map(|t| t.direction.iter().copied())
        .collect();
    let outputs_no_feedthrough = |a: VariableArray| a.depends_on(&[]);
    Definition::new("AuvPlant")
        .model_name("AuvPlant")
        .description(
            "6-DOF AUV (Fossen's model, paper Section II, eqs. 1-2) with eight thrusters, thruster fault, \
             ocean current and disturbance; classic RK4 with substeps <= max_step. Defaults: BlueROV2 Heavy.",
        )
        .author("auv-fmu")
        .version(env!("CARGO_PKG_VERSION"))
        .license("MIT OR Apache-2.0")
        .unit(unit("m", base(0, 1, 0, 0)))
        .unit(unit("m/s", base(0, 1, -1, 0)))
        .unit(unit_with_display("rad", base(0, 0, 0, 1), "deg", deg, 0.0))
        .unit(unit_with_display("rad/s", base(0, 0, -1, 1), "deg/s", deg, 0.0))
        .unit(unit("kg", base(1, 0, 0, 0)))
        .unit(unit("kg.m2", base(1, 2, 0, 0)))
        .unit(unit("N", base(1, 1, -2, 0)))
        .unit(unit("N.m", base(1, 2, -2, 0)))
        .unit(unit("N.s/m", base(1, 0, -1, 0)))
        .unit(unit("N.m.s/rad", base(1, 2, -1, -1)))
        .unit(unit("N.s2/m2", base(1, -1, 0, 0)))
        .unit(unit("N.m.s2/rad2", base(1, 2, 0, -2)))
        .unit(unit("s", base(0, 0, 1, 0)))
        .unit(unit("Hz", base(0, 0, -1, 0)))
        .default_experiment(0.0, 180.0, 0.01)
        .variable(
            real_array("thruster_cmd", THRUSTER_CMD, 8, Input, Continuous)
                .unit("N")
                .start_all(0.0)
                .describe_each(|i| format!("commanded force of thruster {i} (held over a step; saturated and faulted by the plant)")),
        )
        .variable(outputs_no_feedthrough(per_dof(
            real_array("eta", ETA, 6, Output, Continuous)
                .initial_depends_on_each(|i| vec![ETA0 + i as u32 - 1])
                .describe_each(dof_names("position/attitude in NED")),
            "m",
            "rad",
        )))
        .variable(outputs_no_feedthrough(per_dof(
            real_array("nu", NU, 6, Output, Continuous)
                .initial_depends_on_each(|i| vec![NU0 + i as u32 - 1])
                .describe_each(dof_names("body-frame velocity")),
            "m/s",
            "rad/s",
        )))
        .variable(outputs_no_feedthrough(
            real_array("thrust", THRUST, 8, Output, Continuous)
                .unit("N")
                .initial_depends_on(&[])
                .describe_each(|i| format!("force thruster {i} actually produced over the last substep (saturated, faulted)")),
        ))
        .variable(outputs_no_feedthrough(per_dof(
            real_array("tau", TAU, 6, Output, Continuous)
                .initial_depends_on(&[])
                .describe_each(dof_names("generalised thruster force B f applied over the last substep (without tau_dist)")),
            "N",
            "N.m",
        )))
        .variable(param("mass", MASS, p.mass, "kg", "dry mass m").min(0.0))
        .variable(param("weight", WEIGHT, p.weight, "N", "weight W = m g").min(0.0))
        .variable(param("buoyancy", BUOYANCY, p.buoyancy, "N", "buoyancy B = rho g V").min(0.0))
        .variable(
            fixed(real_array("r_g", R_G, 3, Parameter, Fixed), p.r_g.as_slice())
                .unit("m")
                .describe_each(|i| format!("centre of gravity r_g relative to CO, body axis {i}")),
        )
        .variable(
            fixed(real_array("r_b", R_B, 3, Parameter, Fixed), p.r_b.as_slice())
                .unit("m")
                .describe_each(|i| format!("centre of buoyancy r_b relative to CO, body axis {i}")),
        )
        .variable(
            fixed(real_array("inertia", INERTIA, 3, Parameter, Fixed), p.inertia.as_slice())
                .unit("kg.m2")
                .min(0.0)
                .describe_each(|i| format!("diagonal element {i} of the inertia dyadic I_g about the centre of gravity")),
        )
        .variable(per_dof(
            fixed(real_array("added_mass", ADDED_MASS, 6, Parameter, Fixed), p.added_mass.as_slice())
                .min(0.0)
                .describe_each(dof_names("added mass, positive magnitude (-X_udot ... -N_rdot)")),
            "kg",
            "kg.m2",
        ))
        .variable(per_dof(
            fixed(real_array("linear_damping", LINEAR_DAMPING, 6, Parameter, Fixed), p.linear_damping.as_slice())
                .min(0.0)
                .describe_each(dof_names("linear damping, positive magnitude (-X_u ... -N_r)")),
            "N.s/m",
            "N.m.s/rad",
        ))
        .variable(per_dof(
            fixed(
                real_array("quadratic_damping", QUADRATIC_DAMPING, 6, Parameter, Fixed),
                p.quadratic_damping.as_slice(),
            )
            .min(0.0)
            .describe_each(dof_names("quadratic damping, positive magnitude (-X_|u|u ... -N_|r|r)")),
            "N.s2/m2",
            "N.m.s2/rad2",
        ))
        .variable(
            fixed(real_matrix("thruster_position", THRUSTER_POSITION, 8, 3, Parameter, Fixed), &positions)
                .unit("m")
                .describe_each(|k| format!("position of thruster {} relative to CO, body axis {}", (k - 1) / 3 + 1, (k - 1) % 3 + 1)),
        )
        .variable(
            fixed(real_matrix("thruster_direction", THRUSTER_DIRECTION, 8, 3, Parameter, Fixed), &directions)
                .describe_each(|k| {
                    format!(
                        "unit thrust direction of thruster {}, body axis {} (|d| must be 1 within 1e-3)",
                        (k - 1) / 3 + 1,
                        (k - 1) % 3 + 1
                    )
                }),
        )
        .variable(param("thrust_max", THRUST_MAX, p.thrust_max, "N", "largest forward thrust of one thruster").min(0.0))
        .variable(param("thrust_min", THRUST_MIN, p.thrust_min, "N", "largest reverse thrust of one thruster (negative)").max(0.0))
        .variable(
            integer("fault_thruster", FAULT_THRUSTER, Parameter, Fixed)
                .start(fault.thruster as i32)
                .min(0.0)
                .max(8.0)
                .description("faulty thruster 1..8; 0 = no fault"),
        )
        .variable(param("fault_time", FAULT_TIME, fault.time, "s", "time the thruster fault starts (active for t >= fault_time)"))
        .variable(
            real("fault_effectiveness", FAULT_EFFECTIVENESS, Parameter, Fixed)
                .start(fault.effectiveness)
                .min(0.0)
                .max(1.0)
                .description("remaining effectiveness of the faulty thruster (0 = dead, 1 = healthy)"),
        )
        .variable(param("current_speed", CURRENT_SPEED, current.speed, "m/s", "speed of the ocean current (constant, irrotational, horizontal in NED)").min(0.0))
        .variable(
            param(
                "current_direction",
                CURRENT_DIRECTION,
                current.direction,
                "rad",
                "direction the current flows towards, from north clockwise (pi/2 = setting east)",
            )
            .display_unit("deg"),
        )
        .variable(per_dof(
            fixed(real_array("disturbance_bias", DISTURBANCE_BIAS, 6, Parameter, Fixed), dist.bias.as_slice())
                .describe_each(dof_names("constant part of the body-frame disturbance tau_dist")),
            "N",
            "N.m",
        ))
        .variable(per_dof(
            fixed(real_array("disturbance_amplitude", DISTURBANCE_AMPLITUDE, 6, Parameter, Fixed), dist.amplitude.as_slice())
                .describe_each(dof_names("amplitude of the sinusoidal part of tau_dist")),
            "N",
            "N.m",
        ))
        .variable(
            fixed(real_array("disturbance_frequency", DISTURBANCE_FREQUENCY, 6, Parameter, Fixed), dist.frequency.as_slice())
                .unit("Hz")
                .min(0.0)
                .describe_each(dof_names("frequency of the sinusoidal part of tau_dist")),
        )
        .variable(per_dof(
            fixed(real_array("eta0", ETA0, 6, Parameter, Fixed), c.eta0.as_slice()).describe_each(dof_names("initial eta")),
            "m",
            "rad",
        ))
        .variable(per_dof(
            fixed(real_array("nu0", NU0, 6, Parameter, Fixed), c.nu0.as_slice()).describe_each(dof_names("initial nu")),
            "m/s",
            "rad/s",
        ))
        .variable(param(
            "max_step",
            MAX_STEP,
            DEFAULT_MAX_STEP,
            "s",
            "longest RK4 substep inside a communication step. Default 0.01 s from the convergence study on the \
             paper scenario (180 s spiral, closed loop, h = 0.01 s): state error against a 10x finer substep \
             below 1e-8 m and 4e-8 rad with a continuous control law (criterion 1e-6 m, 1e-6 rad); with the \
             sliding-mode controllers the differences come from sign flips of the sampled switching terms and \
             are erratic in max_step (see auv::plant::DEFAULT_MAX_STEP)",
        ))
}

/// A fixed Real parameter with unit, start value and description.
fn param(name: &str, vr: u32, start: f64, unit: &str, description: &str) -> Variable {
    real(name, vr, Parameter, Fixed)
        .start(start)
        .unit(unit)
        .description(description)
}

/// Start values for an array of fixed parameters.
fn fixed(array: VariableArray, starts: &[f64]) -> VariableArray {
    array.starts(starts)
}
