//! The AuvPlant interface of design.md §4: value references, units and the variable table. Start values are
//! the defaults of `auv` (design.md §7), read from the library so the FMU and the library cannot disagree.

use std::f64::consts::PI;

use auv::environment::{Current, Disturbance};
use auv::params::VehicleParams;
use auv::plant::{PlantConfig, DEFAULT_MAX_STEP};
use auv::thrusters::ThrusterFault;
use auv::THRUSTERS;
use fmi2::{
    integer, real_block, unit, unit_with_display, BaseUnit, Block, Causality::*, Definition,
    Variability::*, VariableArray,
};

/// Six degrees of freedom: the length of every generalised quantity.
const DOF_COUNT: u32 = 6;
/// Eight thrusters.
const THRUSTER_COUNT: u32 = THRUSTERS as u32;

/// `thruster_cmd[1..8]` (inputs).
pub const THRUSTER_CMD: Block = Block::vector(0, THRUSTER_COUNT);
/// `eta[1..6]` (outputs).
pub const ETA: Block = Block::vector(100, DOF_COUNT);
/// `nu[1..6]` (outputs).
pub const NU: Block = Block::vector(106, DOF_COUNT);
/// `thrust[1..8]` (outputs).
pub const THRUST: Block = Block::vector(112, THRUSTER_COUNT);
/// `tau[1..6]` (outputs).
pub const TAU: Block = Block::vector(120, DOF_COUNT);
/// Parameters.
pub const MASS: Block = Block::scalar(200);
pub const WEIGHT: Block = Block::scalar(201);
pub const BUOYANCY: Block = Block::scalar(202);
pub const R_G: Block = Block::vector(203, 3);
pub const R_B: Block = Block::vector(206, 3);
pub const INERTIA: Block = Block::vector(209, 3);
pub const ADDED_MASS: Block = Block::vector(212, DOF_COUNT);
pub const LINEAR_DAMPING: Block = Block::vector(218, DOF_COUNT);
pub const QUADRATIC_DAMPING: Block = Block::vector(224, DOF_COUNT);
/// `thruster_position[i,j]`: `THRUSTER_POSITION.first + 3 (i − 1) + (j − 1)`.
pub const THRUSTER_POSITION: Block = Block::matrix(230, THRUSTER_COUNT, 3);
/// `thruster_direction[i,j]`: `THRUSTER_DIRECTION.first + 3 (i − 1) + (j − 1)`.
pub const THRUSTER_DIRECTION: Block = Block::matrix(254, THRUSTER_COUNT, 3);
pub const THRUST_MAX: Block = Block::scalar(278);
pub const THRUST_MIN: Block = Block::scalar(279);
/// Integer parameter.
pub const FAULT_THRUSTER: u32 = 280;
pub const FAULT_TIME: Block = Block::scalar(281);
pub const FAULT_EFFECTIVENESS: Block = Block::scalar(282);
pub const CURRENT_SPEED: Block = Block::scalar(283);
pub const CURRENT_DIRECTION: Block = Block::scalar(284);
pub const DISTURBANCE_BIAS: Block = Block::vector(285, DOF_COUNT);
pub const DISTURBANCE_AMPLITUDE: Block = Block::vector(291, DOF_COUNT);
pub const DISTURBANCE_FREQUENCY: Block = Block::vector(297, DOF_COUNT);
pub const ETA0: Block = Block::vector(303, DOF_COUNT);
pub const NU0: Block = Block::vector(309, DOF_COUNT);
pub const MAX_STEP: Block = Block::scalar(315);
/// The Real parameters in value-reference order (every reference of 200..=315 but [`FAULT_THRUSTER`]):
/// the order of the FMU-state payload.
pub const REAL_PARAMETERS: [Block; 23] = [
    MASS,
    WEIGHT,
    BUOYANCY,
    R_G,
    R_B,
    INERTIA,
    ADDED_MASS,
    LINEAR_DAMPING,
    QUADRATIC_DAMPING,
    THRUSTER_POSITION,
    THRUSTER_DIRECTION,
    THRUST_MAX,
    THRUST_MIN,
    FAULT_TIME,
    FAULT_EFFECTIVENESS,
    CURRENT_SPEED,
    CURRENT_DIRECTION,
    DISTURBANCE_BIAS,
    DISTURBANCE_AMPLITUDE,
    DISTURBANCE_FREQUENCY,
    ETA0,
    NU0,
    MAX_STEP,
];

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

/// The interface (design.md §4): the header, then the variables in value-reference order.
pub fn definition() -> Definition {
    let parts: [fn(Definition) -> Definition; 6] = [
        inputs,
        outputs,
        vehicle_parameters,
        thruster_parameters,
        environment_parameters,
        initial_state_and_solver,
    ];
    parts.into_iter().fold(header(), |d, part| part(d))
}

/// Identity, units and the default experiment.
fn header() -> Definition {
    let deg = 180.0 / PI;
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
}

/// `thruster_cmd`, held over a step.
fn inputs(d: Definition) -> Definition {
    d.variable(
        real_block("thruster_cmd", THRUSTER_CMD, Input, Continuous)
            .unit("N")
            .start_all(0.0)
            .describe_each(|i| format!("commanded force of thruster {i} (held over a step; saturated and faulted by the plant)")),
    )
}

/// eta, nu, thrust, tau: functions of the state only (no direct feedthrough).
fn outputs(d: Definition) -> Definition {
    let no_feedthrough = |a: VariableArray| a.depends_on(&[]);
    d.variable(no_feedthrough(per_dof(
        real_block("eta", ETA, Output, Continuous)
            .initial_depends_on_each(|i| vec![ETA0.vr(i - 1)])
            .describe_each(dof_names("position/attitude in NED")),
        "m",
        "rad",
    )))
    .variable(no_feedthrough(per_dof(
        real_block("nu", NU, Output, Continuous)
            .initial_depends_on_each(|i| vec![NU0.vr(i - 1)])
            .describe_each(dof_names("body-frame velocity")),
        "m/s",
        "rad/s",
    )))
    .variable(no_feedthrough(
        real_block("thrust", THRUST, Output, Continuous)
            .unit("N")
            .initial_depends_on(&[])
            .describe_each(|i| format!("force thruster {i} actually produced over the last substep (saturated, faulted)")),
    ))
    .variable(no_feedthrough(per_dof(
        real_block("tau", TAU, Output, Continuous)
            .initial_depends_on(&[])
            .describe_each(dof_names("generalised thruster force B f applied over the last substep (without tau_dist)")),
        "N",
        "N.m",
    )))
}

/// Rigid body, added mass and damping (Fossen's M_RB, M_A, D).
fn vehicle_parameters(d: Definition) -> Definition {
    let p = VehicleParams::default();
    d.variable(param("mass", MASS, p.mass, "kg", "dry mass m").min(0.0))
        .variable(param("weight", WEIGHT, p.weight, "N", "weight W = m g").min(0.0))
        .variable(param("buoyancy", BUOYANCY, p.buoyancy, "N", "buoyancy B = rho g V").min(0.0))
        .variable(
            fixed("r_g", R_G, p.r_g.as_slice())
                .unit("m")
                .describe_each(|i| format!("centre of gravity r_g relative to CO, body axis {i}")),
        )
        .variable(
            fixed("r_b", R_B, p.r_b.as_slice())
                .unit("m")
                .describe_each(|i| format!("centre of buoyancy r_b relative to CO, body axis {i}")),
        )
        .variable(
            fixed("inertia", INERTIA, p.inertia.as_slice())
                .unit("kg.m2")
                .min(0.0)
                .describe_each(|i| format!("diagonal element {i} of the inertia dyadic I_g about the centre of gravity")),
        )
        .variable(per_dof(
            fixed("added_mass", ADDED_MASS, p.added_mass.as_slice())
                .min(0.0)
                .describe_each(dof_names("added mass, positive magnitude (-X_udot ... -N_rdot)")),
            "kg",
            "kg.m2",
        ))
        .variable(per_dof(
            fixed("linear_damping", LINEAR_DAMPING, p.linear_damping.as_slice())
                .min(0.0)
                .describe_each(dof_names("linear damping, positive magnitude (-X_u ... -N_r)")),
            "N.s/m",
            "N.m.s/rad",
        ))
        .variable(per_dof(
            fixed("quadratic_damping", QUADRATIC_DAMPING, p.quadratic_damping.as_slice())
                .min(0.0)
                .describe_each(dof_names("quadratic damping, positive magnitude (-X_|u|u ... -N_|r|r)")),
            "N.s2/m2",
            "N.m.s2/rad2",
        ))
}

/// Thruster geometry, limits and the fault.
fn thruster_parameters(d: Definition) -> Definition {
    let p = VehicleParams::default();
    let fault = ThrusterFault::NONE;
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
    d.variable(
        fixed("thruster_position", THRUSTER_POSITION, &positions)
            .unit("m")
            .describe_each(|k| {
                format!(
                    "position of thruster {} relative to CO, body axis {}",
                    (k - 1) / 3 + 1,
                    (k - 1) % 3 + 1
                )
            }),
    )
    .variable(
        fixed("thruster_direction", THRUSTER_DIRECTION, &directions).describe_each(|k| {
            format!(
                "unit thrust direction of thruster {}, body axis {} (|d| must be 1 within 1e-3)",
                (k - 1) / 3 + 1,
                (k - 1) % 3 + 1
            )
        }),
    )
    .variable(
        param(
            "thrust_max",
            THRUST_MAX,
            p.thrust_max,
            "N",
            "largest forward thrust of one thruster",
        )
        .min(0.0),
    )
    .variable(
        param(
            "thrust_min",
            THRUST_MIN,
            p.thrust_min,
            "N",
            "largest reverse thrust of one thruster (negative)",
        )
        .max(0.0),
    )
    .variable(
        integer("fault_thruster", FAULT_THRUSTER, Parameter, Fixed)
            .start(fault.thruster as i32)
            .min(0.0)
            .max(8.0)
            .description("faulty thruster 1..8; 0 = no fault"),
    )
    .variable(param(
        "fault_time",
        FAULT_TIME,
        fault.time,
        "s",
        "time the thruster fault starts (active for t >= fault_time)",
    ))
    .variable(
        real_block("fault_effectiveness", FAULT_EFFECTIVENESS, Parameter, Fixed)
            .start_all(fault.effectiveness)
            .min(0.0)
            .max(1.0)
            .description("remaining effectiveness of the faulty thruster (0 = dead, 1 = healthy)"),
    )
}

/// Ocean current and the disturbance tau_dist.
fn environment_parameters(d: Definition) -> Definition {
    let (current, dist) = (Current::default(), Disturbance::default());
    d.variable(
        param(
            "current_speed",
            CURRENT_SPEED,
            current.speed,
            "m/s",
            "speed of the ocean current (constant, irrotational, horizontal in NED)",
        )
        .min(0.0),
    )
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
        fixed("disturbance_bias", DISTURBANCE_BIAS, dist.bias.as_slice()).describe_each(dof_names(
            "constant part of the body-frame disturbance tau_dist",
        )),
        "N",
        "N.m",
    ))
    .variable(per_dof(
        fixed(
            "disturbance_amplitude",
            DISTURBANCE_AMPLITUDE,
            dist.amplitude.as_slice(),
        )
        .describe_each(dof_names("amplitude of the sinusoidal part of tau_dist")),
        "N",
        "N.m",
    ))
    .variable(
        fixed(
            "disturbance_frequency",
            DISTURBANCE_FREQUENCY,
            dist.frequency.as_slice(),
        )
        .unit("Hz")
        .min(0.0)
        .describe_each(dof_names("frequency of the sinusoidal part of tau_dist")),
    )
}

/// eta0, nu0 and the RK4 substep.
fn initial_state_and_solver(d: Definition) -> Definition {
    let c = PlantConfig::default();
    d.variable(per_dof(
        fixed("eta0", ETA0, c.eta0.as_slice()).describe_each(dof_names("initial eta")),
        "m",
        "rad",
    ))
    .variable(per_dof(
        fixed("nu0", NU0, c.nu0.as_slice()).describe_each(dof_names("initial nu")),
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

/// A fixed scalar Real parameter with unit, start value and description.
fn param(name: &str, block: Block, start: f64, unit: &str, description: &str) -> VariableArray {
    real_block(name, block, Parameter, Fixed)
        .start_all(start)
        .unit(unit)
        .description(description)
}

/// A block of fixed Real parameters with their start values.
fn fixed(name: &str, block: Block, starts: &[f64]) -> VariableArray {
    real_block(name, block, Parameter, Fixed).starts(starts)
}
