//! AuvPlant through its C ABI, as an importer calls it: the exported `fmi2*` functions of this crate's
//! binary, through `fmi2::testing` (an instance with a logger that keeps the messages). The outputs must
//! equal direct `auv::plant` calls bit for bit; bad inputs must return fmi2Error and keep the last good
//! state.

use auv::environment::{Current, Disturbance};
use auv::plant::{Plant, PlantConfig};
use auv::thrusters::ThrusterFault;
use auv::Vector6;
use fmi2::types::*;
use fmu_plant::variables::*;

// The entry points are this package's library's (linked into the test binary); the harness is fmi2's.
use fmi2::testing::Instance as Fmu;
use fmu_plant::fmi2Reset;

/// One AuvPlant instance, freed on drop.
fn new_fmu() -> Fmu {
    Fmu::new(
        fmi2::api!(fmu_plant),
        "plant",
        &fmu_plant::model_description().guid,
    )
}

/// A scenario with every feature on, set through FMU parameters and directly.
fn scenario() -> PlantConfig {
    PlantConfig {
        fault: ThrusterFault {
            thruster: 3,
            time: 0.455,
            effectiveness: 0.3,
        },
        current: Current {
            speed: 0.25,
            direction: 1.2,
        },
        disturbance: Disturbance {
            bias: Vector6::new(0.5, -0.3, 0.2, 0.01, -0.02, 0.03),
            amplitude: Vector6::new(1.0, 0.5, 0.4, 0.05, 0.05, 0.1),
            frequency: Vector6::new(0.3, 0.2, 0.5, 0.7, 0.4, 0.1),
        },
        eta0: Vector6::new(0.5, -0.2, 1.0, 0.05, -0.03, 0.4),
        nu0: Vector6::new(0.1, 0.0, -0.05, 0.0, 0.02, 0.1),
        max_step: 0.004,
        ..Default::default()
    }
}

fn configure(f: &Fmu, c: &PlantConfig) {
    assert_eq!(f.set_int(FAULT_THRUSTER, c.fault.thruster as i32), fmi2OK);
    assert_eq!(f.set(FAULT_TIME.first, c.fault.time), fmi2OK);
    assert_eq!(
        f.set(FAULT_EFFECTIVENESS.first, c.fault.effectiveness),
        fmi2OK
    );
    assert_eq!(f.set(CURRENT_SPEED.first, c.current.speed), fmi2OK);
    assert_eq!(f.set(CURRENT_DIRECTION.first, c.current.direction), fmi2OK);
    f.set_all(DISTURBANCE_BIAS.first, c.disturbance.bias.as_slice());
    f.set_all(
        DISTURBANCE_AMPLITUDE.first,
        c.disturbance.amplitude.as_slice(),
    );
    f.set_all(
        DISTURBANCE_FREQUENCY.first,
        c.disturbance.frequency.as_slice(),
    );
    f.set_all(ETA0.first, c.eta0.as_slice());
    f.set_all(NU0.first, c.nu0.as_slice());
    assert_eq!(f.set(MAX_STEP.first, c.max_step), fmi2OK);
}

/// The command at step k: varying, some beyond the thrust limits (saturation).
fn command(k: usize) -> [f64; 8] {
    std::array::from_fn(|i| {
        30.0 * ((k as f64) * 0.07 + i as f64).sin() + if i == 1 { 40.0 } else { 0.0 }
    })
}

fn outputs(f: &Fmu) -> Vec<u64> {
    [
        f.get(ETA.first, 6),
        f.get(NU.first, 6),
        f.get(THRUST.first, 8),
        f.get(TAU.first, 6),
    ]
    .concat()
    .iter()
    .map(|x| x.to_bits())
    .collect()
}

fn direct_outputs(p: &Plant) -> Vec<u64> {
    [
        p.eta().as_slice(),
        p.nu().as_slice(),
        p.thrust(),
        p.tau().as_slice(),
    ]
    .concat()
    .iter()
    .map(|x| x.to_bits())
    .collect()
}

#[test]
fn outputs_equal_direct_plant_calls_bit_for_bit() {
    let config = scenario();
    let f = new_fmu();
    configure(&f, &config);
    // Initial outputs, already in initialization mode.
    f.enter_initialization();
    assert_eq!(f.get(ETA.first, 6), config.eta0.as_slice());
    assert_eq!(f.get(NU.first, 6), config.nu0.as_slice());
    assert_eq!(f.get(THRUST.first, 8), vec![0.0; 8]);
    assert_eq!(f.exit_initialization(), fmi2OK);

    let mut plant = Plant::new(&config, 0.0).unwrap();
    assert_eq!(outputs(&f), direct_outputs(&plant));
    let mut t = 0.0;
    for k in 0..200 {
        let cmd = command(k);
        f.set_all(THRUSTER_CMD.first, &cmd);
        // Varying communication step sizes (canHandleVariableCommunicationStepSize).
        let h = if k % 3 == 0 { 0.01 } else { 0.005 };
        assert_eq!(f.step(t, h), fmi2OK, "{}", f.last_message());
        plant.step(&cmd, h).unwrap();
        t += h;
        assert_eq!(outputs(&f), direct_outputs(&plant), "step {k}");
    }
    assert!(plant.state().fault_active, "the run must cross fault_time");
    assert_eq!(f.get(THRUST.first, 8)[2], plant.thrust()[2]);
}

/// One fmi2GetReal of references in any order — reversed, across array ends, repeated, mixed with
/// parameters — gives what one call per reference gives (the arrays are copied as slices).
#[test]
fn batch_reads_in_any_order_equal_single_reads() {
    let f = new_fmu();
    configure(&f, &scenario());
    f.initialize();
    let mut t = 0.0;
    for k in 0..10 {
        f.set_all(THRUSTER_CMD.first, &command(k));
        assert_eq!(f.step(t, 0.01), fmi2OK);
        t += 0.01;
    }
    let mut vrs: Vec<u32> = (THRUSTER_CMD.first..THRUSTER_CMD.first + 8).rev().collect();
    vrs.extend(ETA.first + 3..NU.first + 6); // eta[4..6] then nu, one run across two arrays
    vrs.extend([
        TAU.first + 5,
        THRUST.first,
        THRUST.first + 1,
        THRUST.first + 1,
        ETA.first,
        MASS.first,
        TAU.first,
        TAU.first + 1,
    ]);
    vrs.extend(THRUST.first..TAU.first + 6); // thrust then tau, one run
    let batch = f.get_list(&vrs);
    let single: Vec<f64> = vrs.iter().map(|&vr| f.get(vr, 1)[0]).collect();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&batch), bits(&single));
    assert!(single.iter().all(|x| x.is_finite()));
}

#[test]
fn non_finite_input_is_an_error_and_keeps_the_state() {
    let f = new_fmu();
    f.initialize();
    let mut t = 0.0;
    for k in 0..20 {
        f.set_all(THRUSTER_CMD.first, &command(k));
        assert_eq!(f.step(t, 0.01), fmi2OK);
        t += 0.01;
    }
    let before = outputs(&f);
    let cmd_before = f.get(THRUSTER_CMD.first, 8);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(
            f.set(THRUSTER_CMD.first + 4, bad),
            fmi2Error,
            "thruster_cmd[5] = {bad}"
        );
        assert!(!f.last_message().is_empty());
        assert_eq!(outputs(&f), before);
        assert_eq!(
            f.get(THRUSTER_CMD.first, 8),
            cmd_before,
            "the rejected value must not be stored"
        );
        // In a call setting all eight, the valid ones are not applied either.
        let mut all = [1.0; 8];
        all[4] = bad;
        assert_eq!(f.set_all_status(THRUSTER_CMD.first, &all), fmi2Error);
        assert_eq!(
            f.get(THRUSTER_CMD.first, 8),
            cmd_before,
            "nothing of the call is set"
        );
    }
    // The instance is still usable and continues exactly like a plant that never saw the bad value.
    let mut plant = Plant::new(&PlantConfig::default(), 0.0).unwrap();
    for k in 0..20 {
        plant.step(&command(k), 0.01).unwrap();
    }
    assert_eq!(direct_outputs(&plant), before);
    assert_eq!(f.step(t, 0.01), fmi2OK);
    plant.step(&command(19), 0.01).unwrap();
    assert_eq!(outputs(&f), direct_outputs(&plant));
}

#[test]
fn non_finite_state_is_an_error_and_keeps_the_last_good_state() {
    let f = new_fmu();
    // u = 1e160: the quadratic damping overflows in the first step.
    assert_eq!(f.set(NU0.first, 1e160), fmi2OK);
    f.initialize();
    let before = outputs(&f);
    assert_eq!(f.step(0.0, 0.01), fmi2Error);
    assert!(
        f.last_message().contains("non-finite"),
        "{}",
        f.last_message()
    );
    assert_eq!(
        outputs(&f),
        before,
        "the outputs still show the last good state"
    );
}

#[test]
fn invalid_parameters_are_reported_at_initialization() {
    let f = new_fmu();
    assert_eq!(f.set(MAX_STEP.first, 0.0), fmi2OK);
    f.enter_initialization();
    assert_eq!(f.exit_initialization(), fmi2Error);
    assert!(
        f.last_message().contains("max_step"),
        "{}",
        f.last_message()
    );
    let g = new_fmu();
    assert_eq!(
        g.set(FAULT_EFFECTIVENESS.first, 2.0),
        fmi2Error,
        "above max = 1"
    );
}

/// FMU state get/set and serialize/deserialize continue bit for bit, also in a fresh instance that was
/// never initialised (the state carries parameters, inputs, time, eta, nu and fault activation).
#[test]
fn fmu_state_round_trips_bit_for_bit() {
    let config = scenario();
    let f = new_fmu();
    configure(&f, &config);
    f.initialize();
    let mut t = 0.0;
    for k in 0..30 {
        f.set_all(THRUSTER_CMD.first, &command(k));
        assert_eq!(f.step(t, 0.01), fmi2OK);
        t += 0.01;
    }
    let state = f.get_state();
    let continue_run = |f: &Fmu, t0: f64| {
        let mut t = t0;
        (30..80)
            .map(|k| {
                // Inputs from the saved state first (k == 30 keeps the held command), then new ones.
                if k > 30 {
                    f.set_all(THRUSTER_CMD.first, &command(k));
                }
                assert_eq!(f.step(t, 0.01), fmi2OK);
                t += 0.01;
                outputs(f)
            })
            .collect::<Vec<_>>()
    };
    let first = continue_run(&f, t);
    assert_eq!(f.set_state(state), fmi2OK);
    assert_eq!(continue_run(&f, t), first);

    let bytes = f.serialize(state);
    let g = new_fmu();
    let restored = g.deserialize(&bytes);
    assert_eq!(g.set_state(restored), fmi2OK);
    assert_eq!(
        g.get(CURRENT_SPEED.first, 1),
        vec![config.current.speed],
        "parameters travel with the state"
    );
    assert_eq!(continue_run(&g, t), first);
}

/// No global mutable state: instances with different parameters run side by side on several threads and
/// each equals its own direct plant bit for bit.
#[test]
fn instances_run_independently_on_threads() {
    let handles: Vec<_> = (0..4)
        .map(|n| {
            std::thread::spawn(move || {
                let config = PlantConfig {
                    current: Current {
                        speed: 0.1 * n as f64,
                        direction: 0.5 * n as f64,
                    },
                    ..scenario()
                };
                let f = new_fmu();
                configure(&f, &config);
                f.initialize();
                let mut plant = Plant::new(&config, 0.0).unwrap();
                let mut t = 0.0;
                for k in 0..100 {
                    let cmd = command(k + n);
                    f.set_all(THRUSTER_CMD.first, &cmd);
                    assert_eq!(f.step(t, 0.01), fmi2OK);
                    plant.step(&cmd, 0.01).unwrap();
                    t += 0.01;
                }
                assert_eq!(outputs(&f), direct_outputs(&plant), "instance {n}");
                f.get(ETA.first, 1)[0]
            })
        })
        .collect();
    let x: Vec<f64> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert!(
        x.windows(2).all(|w| w[0] != w[1]),
        "different currents give different runs: {x:?}"
    );
}

/// Every vehicle parameter set by its modelDescription *name* reaches the plant: a run with all of them
/// changed equals a direct plant with the same changed VehicleParams, bit for bit. This checks the
/// name → value reference → VehicleParams field mapping of every parameter of design.md §4.
#[test]
fn every_vehicle_parameter_set_by_name_reaches_the_plant() {
    use nalgebra::Vector3;
    let md = fmu_plant::model_description();
    let vr = |name: &str| {
        md.model_variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .value_reference
    };
    let mut p = auv::params::VehicleParams {
        mass: 12.0,
        weight: 115.0,
        buoyancy: 116.5,
        r_g: Vector3::new(0.003, -0.002, 0.015),
        r_b: Vector3::new(-0.001, 0.002, -0.004),
        inertia: Vector3::new(0.2, 0.25, 0.3),
        thrust_max: 45.0,
        thrust_min: -35.0,
        ..Default::default()
    };
    for i in 0..6 {
        p.added_mass[i] *= 1.0 + 0.03 * i as f64;
        p.linear_damping[i] *= 1.1 - 0.02 * i as f64;
        p.quadratic_damping[i] *= 0.9 + 0.04 * i as f64;
    }
    for (k, t) in p.thrusters.iter_mut().enumerate() {
        t.position *= 1.0 + 0.01 * k as f64;
        let tilt = nalgebra::Rotation3::from_euler_angles(0.01 * k as f64, -0.02, 0.03);
        t.direction = tilt * t.direction;
    }
    let f = new_fmu();
    let scalars: [(&str, f64); 5] = [
        ("mass", p.mass),
        ("weight", p.weight),
        ("buoyancy", p.buoyancy),
        ("thrust_max", p.thrust_max),
        ("thrust_min", p.thrust_min),
    ];
    for (name, value) in scalars {
        assert_eq!(f.set(vr(name), value), fmi2OK, "{name}");
    }
    for i in 0..3 {
        for (name, v) in [
            ("r_g", p.r_g[i]),
            ("r_b", p.r_b[i]),
            ("inertia", p.inertia[i]),
        ] {
            assert_eq!(f.set(vr(&format!("{name}[{}]", i + 1)), v), fmi2OK);
        }
    }
    for i in 0..6 {
        for (name, v) in [
            ("added_mass", p.added_mass[i]),
            ("linear_damping", p.linear_damping[i]),
            ("quadratic_damping", p.quadratic_damping[i]),
        ] {
            assert_eq!(f.set(vr(&format!("{name}[{}]", i + 1)), v), fmi2OK);
        }
    }
    for (k, t) in p.thrusters.iter().enumerate() {
        for j in 0..3 {
            assert_eq!(
                f.set(
                    vr(&format!("thruster_position[{},{}]", k + 1, j + 1)),
                    t.position[j]
                ),
                fmi2OK
            );
            assert_eq!(
                f.set(
                    vr(&format!("thruster_direction[{},{}]", k + 1, j + 1)),
                    t.direction[j]
                ),
                fmi2OK
            );
        }
    }
    f.initialize();
    let config = PlantConfig {
        vehicle: p,
        ..Default::default()
    };
    let mut plant = Plant::new(&config, 0.0).unwrap();
    let mut t = 0.0;
    for k in 0..100 {
        let cmd = command(k);
        f.set_all(THRUSTER_CMD.first, &cmd);
        assert_eq!(f.step(t, 0.01), fmi2OK);
        plant.step(&cmd, 0.01).unwrap();
        t += 0.01;
    }
    assert_eq!(outputs(&f), direct_outputs(&plant));
    // And the run differs from the default vehicle's, so the parameters did change something.
    let mut default_plant = Plant::new(&PlantConfig::default(), 0.0).unwrap();
    for k in 0..100 {
        default_plant.step(&command(k), 0.01).unwrap();
    }
    assert_ne!(direct_outputs(&default_plant), direct_outputs(&plant));
}

/// In initialization mode every Real parameter and input reads back its modelDescription start value, and
/// the outputs read the initial state; the start values are the `auv` defaults (design.md §7).
#[test]
fn start_values_read_back_through_get_real() {
    let md = fmu_plant::model_description();
    let f = new_fmu();
    f.enter_initialization();
    let mut checked = 0;
    for v in &md.model_variables {
        if let model_description::VariableKind::Real(a) = &v.kind {
            if let Some(start) = a.start {
                assert_eq!(
                    f.get(v.value_reference, 1)[0].to_bits(),
                    start.to_bits(),
                    "{}",
                    v.name
                );
                checked += 1;
            }
        }
    }
    // 8 inputs + 115 Real parameters (116 parameters of design.md §4 less the Integer fault_thruster).
    assert_eq!(
        checked,
        8 + 115,
        "every input and Real parameter has a start value"
    );
    let p = auv::params::VehicleParams::default();
    assert_eq!(f.get(MASS.first, 1)[0], p.mass);
    assert_eq!(
        f.get(THRUSTER_POSITION.first + 3 * 4 + 1, 1)[0],
        p.thrusters[4].position[1]
    );
    assert_eq!(f.get(ETA.first, 6), vec![0.0; 6]);
}

/// fmi2Reset returns to the freshly instantiated state: default parameters again, and a new run equals a
/// fresh instance's bit for bit.
#[test]
fn reset_restarts_from_the_defaults() {
    let f = new_fmu();
    configure(&f, &scenario());
    f.initialize();
    let mut t = 0.0;
    for k in 0..50 {
        f.set_all(THRUSTER_CMD.first, &command(k));
        assert_eq!(f.step(t, 0.01), fmi2OK);
        t += 0.01;
    }
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    f.initialize();
    let g = new_fmu();
    g.initialize();
    let mut t = 0.0;
    for k in 0..50 {
        for x in [&f, &g] {
            x.set_all(THRUSTER_CMD.first, &command(k));
            assert_eq!(x.step(t, 0.01), fmi2OK);
        }
        t += 0.01;
        assert_eq!(outputs(&f), outputs(&g), "step {k}");
    }
    assert_eq!(f.get(CURRENT_SPEED.first, 1), vec![0.0]);
}
