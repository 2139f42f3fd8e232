//! The AuvController interface of design.md §4: value references, units, enumerations and the variable
//! table. Start values are the defaults of `auv` (its `ControllerConfig::default()`), read from the library so
//! the FMU and the library cannot disagree.

use std::f64::consts::PI;

use auv::control::ControllerConfig;
use auv::reference::Spiral;
use auv::THRUSTERS;
use fmi2::{
    enumeration, enumeration_type, real_block, unit, unit_with_display, BaseUnit, Block,
    Causality::*, Definition, Variability::*, VariableArray,
};

/// Six degrees of freedom: the length of every generalised quantity and per-DOF gain.
const DOF_COUNT: u32 = 6;
/// Eight thrusters.
const THRUSTER_COUNT: u32 = THRUSTERS as u32;

/// `eta[1..6]` (inputs).
pub const ETA: Block = Block::vector(0, DOF_COUNT);
/// `nu[1..6]` (inputs).
pub const NU: Block = Block::vector(6, DOF_COUNT);
/// `thruster_cmd[1..8]` (outputs).
pub const THRUSTER_CMD: Block = Block::vector(100, THRUSTER_COUNT);
/// `eta_d[1..6]` (outputs).
pub const ETA_D: Block = Block::vector(108, DOF_COUNT);
/// `tau_cmd[1..6]` (outputs).
pub const TAU_CMD: Block = Block::vector(114, DOF_COUNT);
/// `sigma[1..6]` (outputs).
pub const SIGMA: Block = Block::vector(120, DOF_COUNT);
/// `alpha[1..6]` (outputs).
pub const ALPHA: Block = Block::vector(126, DOF_COUNT);
/// `beta[1..6]` (outputs).
pub const BETA: Block = Block::vector(132, DOF_COUNT);
/// Last output value reference.
pub const LAST_OUTPUT: u32 = BETA.last();

/// Enumeration parameters.
pub const CONTROLLER: u32 = 200;
pub const TRAJECTORY: u32 = 201;
/// Per-DOF controller parameters (6 each).
pub const K1: Block = Block::vector(202, DOF_COUNT);
pub const K2: Block = Block::vector(208, DOF_COUNT);
pub const K3: Block = Block::vector(214, DOF_COUNT);
pub const ALPHA0: Block = Block::vector(220, DOF_COUNT);
pub const BETA0: Block = Block::vector(226, DOF_COUNT);
pub const EPSILON: Block = Block::vector(232, DOF_COUNT);
pub const LAMBDA: Block = Block::vector(238, DOF_COUNT);
pub const GAMMA1: Block = Block::vector(244, DOF_COUNT);
pub const OMEGA1: Block = Block::vector(250, DOF_COUNT);
pub const MU: Block = Block::vector(256, DOF_COUNT);
pub const ALPHA_MIN: Block = Block::vector(262, DOF_COUNT);
/// Trajectory parameters.
pub const U_D: Block = Block::scalar(268);
pub const W_D: Block = Block::scalar(269);
pub const R_D: Block = Block::scalar(270);
pub const ETA_D0: Block = Block::vector(271, DOF_COUNT);
/// `spiral_mapping` (enumeration): how the paper's z-up spiral is placed in NED.
pub const SPIRAL_MAPPING: u32 = 277;
/// The nominal vehicle model, under the plant's parameter names.
pub const MASS: Block = Block::scalar(300);
pub const WEIGHT: Block = Block::scalar(301);
pub const BUOYANCY: Block = Block::scalar(302);
pub const R_G: Block = Block::vector(303, 3);
pub const R_B: Block = Block::vector(306, 3);
pub const INERTIA: Block = Block::vector(309, 3);
pub const ADDED_MASS: Block = Block::vector(312, DOF_COUNT);
pub const LINEAR_DAMPING: Block = Block::vector(318, DOF_COUNT);
pub const QUADRATIC_DAMPING: Block = Block::vector(324, DOF_COUNT);
/// `thruster_position[i,j]`: `THRUSTER_POSITION.first + 3 (i − 1) + (j − 1)`.
pub const THRUSTER_POSITION: Block = Block::matrix(330, THRUSTER_COUNT, 3);
/// `thruster_direction[i,j]`: `THRUSTER_DIRECTION.first + 3 (i − 1) + (j − 1)`.
pub const THRUSTER_DIRECTION: Block = Block::matrix(354, THRUSTER_COUNT, 3);
pub const THRUST_MAX: Block = Block::scalar(378);
pub const THRUST_MIN: Block = Block::scalar(379);
/// The current the controller is told (0 = unknown, the default).
pub const CURRENT_SPEED: Block = Block::scalar(380);
pub const CURRENT_DIRECTION: Block = Block::scalar(381);

/// Every Real parameter block, in modelDescription (value-reference) order: the order of the FMU-state
/// payload.
pub const REAL_PARAMETERS: [Block; 30] = [
    K1,
    K2,
    K3,
    ALPHA0,
    BETA0,
    EPSILON,
    LAMBDA,
    GAMMA1,
    OMEGA1,
    MU,
    ALPHA_MIN,
    U_D,
    W_D,
    R_D,
    ETA_D0,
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
    CURRENT_SPEED,
    CURRENT_DIRECTION,
];

/// Every Real parameter's value reference, in modelDescription order.
pub fn real_parameters() -> impl Iterator<Item = u32> {
    REAL_PARAMETERS.into_iter().flat_map(Block::vrs)
}

/// `controller` enumeration items.
pub const BSTSMC: i32 = 1;
pub const ABSTSMC: i32 = 2;
/// `trajectory` enumeration items.
pub const SPIRAL: i32 = 1;
pub const HOLD: i32 = 2;
/// `spiral_mapping` enumeration items.
pub const REFLECT_Z: i32 = 1;
pub const ROTATE_X: i32 = 2;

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

/// Units of the six DOFs: translational then rotational (with deg display units for angles).
fn per_dof(mut array: VariableArray, linear: &str, angular: &str) -> VariableArray {
    for (i, v) in array.variables.iter_mut().enumerate() {
        let u = if i < 3 { linear } else { angular };
        *v = v.clone().unit(u);
        if i >= 3 {
            let display = match angular {
                "rad" => Some("deg"),
                "rad/s" => Some("deg/s"),
                _ => None,
            };
            if let Some(d) = display {
                *v = v.clone().display_unit(d);
            }
        }
    }
    array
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

/// A fixed Real parameter with unit, start value and description.
fn param(name: &str, block: Block, start: f64, unit: &str, description: &str) -> VariableArray {
    real_block(name, block, Parameter, Fixed)
        .start_all(start)
        .unit(unit)
        .description(description)
}

/// A per-DOF fixed parameter array with start values.
fn gains(name: &str, block: Block, starts: &[f64], what: &str) -> VariableArray {
    real_block(name, block, Parameter, Fixed)
        .starts(starts)
        .describe_each(dof_names(what))
}

/// What the reference eta_d(t) is computed from: the trajectory, its parameters and how the spiral is
/// placed in NED.
fn reference_knowns() -> Vec<u32> {
    [TRAJECTORY, SPIRAL_MAPPING, U_D.first, W_D.first, R_D.first]
        .into_iter()
        .chain(ETA_D0.vrs())
        .collect()
}

/// What sigma[i] = K2 z1 + eta_dot − alpha_virtual (eqs. 6–10) is computed from at initialization: eta[i]
/// (z1), the inputs of eta_dot[i] = (J(eta) nu)[i], K1[i], K2[i] and the reference. J's rows (Fossen):
/// x, y use the whole rotation R(phi, theta, psi) and u, v, w; z's row of R has no psi; phi_dot =
/// p + sin(phi) tan(theta) q + cos(phi) tan(theta) r; theta_dot = cos(phi) q − sin(phi) r; psi_dot =
/// (sin(phi) q + cos(phi) r) / cos(theta). `i` is 1-based.
fn sigma_knowns(i: usize) -> Vec<u32> {
    let (phi, theta, psi) = (ETA.vr(3), ETA.vr(4), ETA.vr(5));
    let (u, v, w) = (NU.vr(0), NU.vr(1), NU.vr(2));
    let (p, q, r) = (NU.vr(3), NU.vr(4), NU.vr(5));
    let eta_dot: Vec<u32> = match i {
        1 | 2 => vec![phi, theta, psi, u, v, w],
        3 => vec![phi, theta, u, v, w],
        4 => vec![phi, theta, p, q, r],
        5 => vec![phi, q, r],
        _ => vec![phi, theta, q, r],
    };
    let k = i - 1;
    [ETA.vr(k), K1.vr(k), K2.vr(k)]
        .into_iter()
        .chain(eta_dot)
        .chain(reference_knowns())
        .collect()
}

/// The interface (design.md §4)./// The interface (design.md §4): the header, then the variables in value-reference order.
pub fn definition() -> Definition {
    let parts: [fn(Definition) -> Definition; 5] = [
        inputs,
        outputs,
        law_parameters,
        trajectory_parameters,
        nominal_model,
    ];
    parts.into_iter().fold(header(), |d, part| part(d))
}

/// Identity, the enumeration types, units and the default experiment.
fn header() -> Definition {
    let deg = 180.0 / PI;
    Definition::new("AuvController")
        .model_name("AuvController")
        .description(
            "Backstepping super-twisting sliding mode controllers of the paper (Section III): BSTSMC (eqs. 4-16) \
             and ABSTSMC (adaptive alpha, eqs. 17, 27, 28), sampled-data with direct feedthrough: the outputs \
             for [t, t + h) follow from the inputs at t and the internal state; fmi2DoStep advances the \
             super-twisting integrator (and alpha) over h.",
        )
        .author("auv-fmu")
        .version(env!("CARGO_PKG_VERSION"))
        .license("MIT OR Apache-2.0")
        .simple_type(enumeration_type(
            "ControllerType",
            "which of the paper's controllers",
            &[
                ("BSTSMC", BSTSMC, "backstepping super-twisting SMC, constant alpha0, beta0"),
                ("ABSTSMC", ABSTSMC, "adaptive BSTSMC: alpha adapted, beta = 2 epsilon alpha + lambda + 4 epsilon^2"),
            ],
        ))
        .simple_type(enumeration_type(
            "TrajectoryType",
            "desired trajectory eta_d(t)",
            &[
                ("spiral", SPIRAL, "3D spiral of Section IV (U_d, w_d, r_d, eta_d0)"),
                ("hold", HOLD, "hold the pose eta_d0"),
            ],
        ))
        .simple_type(enumeration_type(
            "SpiralMappingType",
            "how the paper's z-up spiral (z_d0 = -0.2 m, w_d = -0.06 m/s) is placed in NED",
            &[
                ("reflect_z", REFLECT_Z, "flip z only: x_d, y_d, psi_d as the paper prints them (a mirror image of its motion)"),
                ("rotate_x", ROTATE_X, "rotate 180 deg about x: y_d, z_d, psi_d negated (the paper's motion itself; r_d -> -r_d)"),
            ],
        ))
        .unit(unit("m", base(0, 1, 0, 0)))
        .unit(unit("m/s", base(0, 1, -1, 0)))
        .unit(unit("m/s3", base(0, 1, -3, 0)))
        .unit(unit_with_display("rad", base(0, 0, 0, 1), "deg", deg, 0.0))
        .unit(unit_with_display("rad/s", base(0, 0, -1, 1), "deg/s", deg, 0.0))
        .unit(unit("rad/s3", base(0, 0, -3, 1)))
        .unit(unit("1/s", base(0, 0, -1, 0)))
        .unit(unit("kg", base(1, 0, 0, 0)))
        .unit(unit("kg.m2", base(1, 2, 0, 0)))
        .unit(unit("N", base(1, 1, -2, 0)))
        .unit(unit("N.m", base(1, 2, -2, 0)))
        .unit(unit("N.s/m", base(1, 0, -1, 0)))
        .unit(unit("N.m.s/rad", base(1, 2, -1, -1)))
        .unit(unit("N.s2/m2", base(1, -1, 0, 0)))
        .unit(unit("N.m.s2/rad2", base(1, 2, 0, -2)))
        .default_experiment(0.0, 180.0, 0.01)
}

/// The measured eta and nu.
fn inputs(d: Definition) -> Definition {
    d.variable(per_dof(
        real_block("eta", ETA, Input, Continuous)
            .start_all(0.0)
            .describe_each(dof_names("measured position/attitude in NED")),
        "m",
        "rad",
    ))
    .variable(per_dof(
        real_block("nu", NU, Input, Continuous)
            .start_all(0.0)
            .describe_each(dof_names("measured body-frame velocity")),
        "m/s",
        "rad/s",
    ))
}

/// The command (thruster_cmd, tau_cmd) and the law's internals, sampled with direct feedthrough.
fn outputs(d: Definition) -> Definition {
    let inputs: Vec<u32> = ETA.vrs().chain(NU.vrs()).collect();
    // At initialization (ModelStructure/InitialUnknowns): the command (thruster_cmd, tau_cmd) uses both
    // inputs and every parameter of the law, the reference, the nominal model and the allocation.
    let command_knowns: Vec<u32> = inputs
        .iter()
        .copied()
        .chain([CONTROLLER, TRAJECTORY, SPIRAL_MAPPING])
        .chain(real_parameters())
        .collect();
    d
        .variable(
            real_block("thruster_cmd", THRUSTER_CMD, Output, Continuous)
                .unit("N")
                .depends_on(&inputs)
                .initial_depends_on(&command_knowns)
                .describe_each(|i| format!("thrust command of thruster {i}: B+ tau_cmd limited to [thrust_min, thrust_max]")),
        )
        .variable(per_dof(
            real_block("eta_d", ETA_D, Output, Continuous)
                .depends_on(&[])
                .initial_depends_on(&reference_knowns())
                .describe_each(dof_names("desired pose eta_d(t) (psi continuous, not wrapped)")),
            "m",
            "rad",
        ))
        .variable(per_dof(
            real_block("tau_cmd", TAU_CMD, Output, Continuous)
                .depends_on(&inputs)
                .initial_depends_on(&command_knowns)
                .describe_each(dof_names("requested generalised force u = u_nc + u_sc (eq. 4), before allocation")),
            "N",
            "N.m",
        ))
        .variable(per_dof(
            real_block("sigma", SIGMA, Output, Continuous)
                .depends_on(&inputs)
                .initial_depends_on_each(sigma_knowns)
                .describe_each(dof_names("sliding variable sigma = K2 z1 + z2 (eq. 10)")),
            "m/s",
            "rad/s",
        ))
        .variable(
            real_block("alpha", ALPHA, Output, Continuous)
                .depends_on(&[])
                .initial_depends_on_each(|i| vec![ALPHA0.vr(i - 1)])
                .describe_each(dof_names("super-twisting gain alpha in force (alpha0, or adapted), units sigma^(1/2)/s")),
        )
        .variable(per_dof(
            real_block("beta", BETA, Output, Continuous)
                .depends_on(&[])
                // beta0, or eq. (17)'s 2 eps alpha0 + lambda + 4 eps^2 where beta0 is 0.
                .initial_depends_on_each(|i| {
                    let k = i - 1;
                    vec![BETA0.vr(k), ALPHA0.vr(k), EPSILON.vr(k), LAMBDA.vr(k)]
                })
                .describe_each(dof_names("super-twisting integrator gain beta in force")),
            "m/s3",
            "rad/s3",
        ))
}

/// Which law, which trajectory, and the per-DOF gains of eqs. (7)-(17).
fn law_parameters(d: Definition) -> Definition {
    let c = ControllerConfig::default();
    let a = &c.adaptation;
    d
        .variable(
            enumeration("controller", CONTROLLER, "ControllerType", Parameter, Fixed)
                .start(BSTSMC)
                .description("1 = BSTSMC, 2 = ABSTSMC"),
        )
        .variable(
            enumeration("trajectory", TRAJECTORY, "TrajectoryType", Parameter, Fixed)
                .start(SPIRAL)
                .description("1 = spiral of Section IV, 2 = hold at eta_d0"),
        )
        .variable(gains("K1", K1, c.gains.k1.as_slice(), "K1 of eq. (7), diagonal, > 0").unit("1/s"))
        .variable(gains("K2", K2, c.gains.k2.as_slice(), "K2 of eq. (10), diagonal, > 0").unit("1/s"))
        .variable(gains("K3", K3, c.gains.k3.as_slice(), "K3 of eq. (15), diagonal, > 0").unit("1/s"))
        .variable(gains(
            "alpha0",
            ALPHA0,
            c.alpha0.as_slice(),
            "alpha of the BSTSMC and initial alpha of the ABSTSMC (eq. 16), > 0, units sigma^(1/2)/s",
        ))
        .variable(per_dof(
            gains(
                "beta0",
                BETA0,
                &[0.0; 6],
                "beta of the BSTSMC (eq. 16); 0 (default) = 2 epsilon alpha0 + lambda + 4 epsilon^2 of eq. (17) from this controller's alpha0, epsilon, lambda; > 0 = set explicitly; the ABSTSMC computes beta from alpha",
            )
            .min(0.0),
            "m/s3",
            "rad/s3",
        ))
        .variable(gains("epsilon", EPSILON, a.epsilon.as_slice(), "epsilon of the ABSTSMC (eq. 17), > 0"))
        .variable(gains("lambda", LAMBDA, a.lambda.as_slice(), "lambda of the ABSTSMC (eq. 17), > 0"))
        .variable(gains("gamma1", GAMMA1, a.gamma1.as_slice(), "gamma1 of the ABSTSMC adaptation rate omega1 sqrt(gamma1/2), > 0"))
        .variable(gains("omega1", OMEGA1, a.omega1.as_slice(), "omega1 of the ABSTSMC adaptation rate, > 0"))
        .variable(per_dof(
            gains(
                "mu",
                MU,
                a.mu.as_slice(),
                "ABSTSMC boundary layer: alpha grows while |sigma| > mu, shrinks inside; 0 (default) = the paper's eq. (17): alpha grows while sigma != 0; > 0 = the Shtessel et al. 2012 form (option), >= 0",
            ),
            "m/s",
            "rad/s",
        ))
        .variable(gains("alpha_min", ALPHA_MIN, a.alpha_min.as_slice(), "ABSTSMC with mu > 0: alpha never goes below alpha_min (> 0); unused with mu = 0"))
}

/// The spiral of Section IV (and the pose to hold).
fn trajectory_parameters(d: Definition) -> Definition {
    let spiral = Spiral::default();
    d
        .variable(param("U_d", U_D, spiral.u_d, "m", "spiral radius U_d (Section IV)"))
        .variable(param("w_d", W_D, spiral.w_d, "m/s", "spiral vertical speed w_d, positive = descending (NED)"))
        .variable(param("r_d", R_D, spiral.r_d, "rad/s", "spiral yaw rate r_d").display_unit("deg/s"))
        .variable(per_dof(
            real_block("eta_d0", ETA_D0, Parameter, Fixed)
                .starts(spiral.eta0.as_slice())
                .describe_each(dof_names("eta_d at t = 0 (spiral) or the pose to hold")),
            "m",
            "rad",
        ))
        .variable(
            enumeration("spiral_mapping", SPIRAL_MAPPING, "SpiralMappingType", Parameter, Fixed)
                .start(REFLECT_Z)
                .description("1 = reflect_z (default: the paper's x_d, y_d, psi_d as printed), 2 = rotate_x (a proper rotation z-up -> NED)"),
        )
}

/// The nominal vehicle model and the current the controller is told.
fn nominal_model(d: Definition) -> Definition {
    let c = ControllerConfig::default();
    let p = &c.nominal;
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
    d
        .variable(param("mass", MASS, p.mass, "kg", "nominal model: dry mass m").min(0.0))
        .variable(param("weight", WEIGHT, p.weight, "N", "nominal model: weight W = m g").min(0.0))
        .variable(param("buoyancy", BUOYANCY, p.buoyancy, "N", "nominal model: buoyancy B").min(0.0))
        .variable(
            real_block("r_g", R_G, Parameter, Fixed)
                .starts(p.r_g.as_slice())
                .unit("m")
                .describe_each(|i| format!("nominal model: centre of gravity r_g relative to CO, body axis {i}")),
        )
        .variable(
            real_block("r_b", R_B, Parameter, Fixed)
                .starts(p.r_b.as_slice())
                .unit("m")
                .describe_each(|i| format!("nominal model: centre of buoyancy r_b relative to CO, body axis {i}")),
        )
        .variable(
            real_block("inertia", INERTIA, Parameter, Fixed)
                .starts(p.inertia.as_slice())
                .unit("kg.m2")
                .min(0.0)
                .describe_each(|i| format!("nominal model: diagonal element {i} of the inertia about the centre of gravity")),
        )
        .variable(per_dof(
            real_block("added_mass", ADDED_MASS, Parameter, Fixed)
                .starts(p.added_mass.as_slice())
                .min(0.0)
                .describe_each(dof_names("nominal model: added mass, positive magnitude")),
            "kg",
            "kg.m2",
        ))
        .variable(per_dof(
            real_block("linear_damping", LINEAR_DAMPING, Parameter, Fixed)
                .starts(p.linear_damping.as_slice())
                .min(0.0)
                .describe_each(dof_names("nominal model: linear damping, positive magnitude")),
            "N.s/m",
            "N.m.s/rad",
        ))
        .variable(per_dof(
            real_block("quadratic_damping", QUADRATIC_DAMPING, Parameter, Fixed)
                .starts(p.quadratic_damping.as_slice())
                .min(0.0)
                .describe_each(dof_names("nominal model: quadratic damping, positive magnitude")),
            "N.s2/m2",
            "N.m.s2/rad2",
        ))
        .variable(
            real_block("thruster_position", THRUSTER_POSITION, Parameter, Fixed)
                .starts(&positions)
                .unit("m")
                .describe_each(|k| {
                    format!("nominal model: position of thruster {} relative to CO, body axis {}", (k - 1) / 3 + 1, (k - 1) % 3 + 1)
                }),
        )
        .variable(
            real_block("thruster_direction", THRUSTER_DIRECTION, Parameter, Fixed)
                .starts(&directions)
                .describe_each(|k| {
                    format!("nominal model: unit thrust direction of thruster {}, body axis {}", (k - 1) / 3 + 1, (k - 1) % 3 + 1)
                }),
        )
        .variable(param("thrust_max", THRUST_MAX, p.thrust_max, "N", "largest forward thrust command of one thruster").min(0.0))
        .variable(param("thrust_min", THRUST_MIN, p.thrust_min, "N", "largest reverse thrust command of one thruster (negative)").max(0.0))
        .variable(
            param(
                "current_speed",
                CURRENT_SPEED,
                c.current.speed,
                "m/s",
                "speed of the ocean current the controller is told (enters a(x)); 0 = unknown current, as in the paper",
            )
            .min(0.0),
        )
        .variable(
            param(
                "current_direction",
                CURRENT_DIRECTION,
                c.current.direction,
                "rad",
                "direction the told current flows towards, from north clockwise",
            )
            .display_unit("deg"),
        )
}
