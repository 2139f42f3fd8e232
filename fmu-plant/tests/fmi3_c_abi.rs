//! AuvPlant through its FMI 3.0 C ABI, as an FMI 3.0 importer calls it: the exported `fmi3*` functions of
//! this crate's binary, through `fmi3::testing`. The outputs must equal direct `auv::plant` calls bit for
//! bit (the independent derivation; the FMI 2.0 C-ABI tests hold the same for `fmi2*`); every misuse must
//! return fmi3Error with a logged message naming the function and the reason, and change nothing.

use std::ptr;

use auv::plant::{Plant, PlantConfig};
use auv::thrusters::ThrusterFault;
use fmi3::types::*;
use fmu_plant::variables::*;

use fmi3::testing::Instance as Fmu;

/// The instantiationToken the binary expects (modelDescription.xml carries the same: tests/model_description_fmi3.rs).
fn token() -> String {
    fmi3::interface::<fmu_plant::AuvPlant>()
        .unwrap()
        .token()
        .to_owned()
}

fn new_fmu() -> Fmu {
    Fmu::new(fmi3::api3!(fmu_plant), "plant", &token())
}

/// The command at step k: varying, some beyond the thrust limits (saturation).
fn command(k: usize) -> [f64; 8] {
    std::array::from_fn(|i| {
        30.0 * ((k as f64) * 0.07 + i as f64).sin() + if i == 1 { 40.0 } else { 0.0 }
    })
}

/// eta, nu, thrust, tau in one fmi3GetFloat64 of four arrays (26 values).
fn outputs(f: &Fmu) -> Vec<u64> {
    f.get_f64(&[ETA.first, NU.first, THRUST.first, TAU.first], 26)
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

/// `f`'s last message, which must name `function` and contain `reason`.
#[track_caller]
fn assert_logged(f: &Fmu, function: &str, reason: &str) {
    let m = f.last_message();
    assert!(
        m.starts_with(&format!("{function}: ")),
        "{m:?} does not name {function}"
    );
    assert!(m.contains(reason), "{m:?} does not say {reason:?}");
}

#[test]
fn outputs_equal_direct_plant_calls_bit_for_bit() {
    let f = new_fmu();
    let fault = ThrusterFault {
        thruster: 3,
        time: 0.455,
        effectiveness: 0.3,
    };
    assert_eq!(f.set_i32(&[FAULT_THRUSTER], &[3]), fmi3OK);
    assert_eq!(
        f.set_f64(
            &[FAULT_TIME.first, FAULT_EFFECTIVENESS.first],
            &[0.455, 0.3]
        ),
        fmi3OK
    );
    let eta0 = [0.5, -0.2, 1.0, 0.05, -0.03, 0.4];
    assert_eq!(
        f.set_f64(&[ETA0.first], &eta0),
        fmi3OK,
        "{:?}",
        f.messages()
    );
    assert_eq!(f.enter_initialization(0.0, None), fmi3OK);
    assert_eq!(f.get_f64(&[ETA.first], 6), eta0);
    assert_eq!(f.exit_initialization(), fmi3OK);
    let config = PlantConfig {
        fault,
        eta0: auv::Vector6::from_column_slice(&eta0),
        ..Default::default()
    };
    let mut plant = Plant::new(&config, 0.0).unwrap();
    assert_eq!(outputs(&f), direct_outputs(&plant));
    let mut t = 0.0;
    for k in 0..200 {
        let cmd = command(k);
        assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &cmd), fmi3OK);
        let h = if k % 3 == 0 { 0.01 } else { 0.005 };
        let (status, last) = f.step(t, h);
        assert_eq!(status, fmi3OK, "{}", f.last_message());
        plant.step(&cmd, h).unwrap();
        t += h;
        assert_eq!(last, t, "lastSuccessfulTime");
        assert_eq!(outputs(&f), direct_outputs(&plant), "step {k}");
    }
    assert!(plant.state().fault_active, "the run must cross fault_time");
    // time is the independent variable.
    let time_vr = fmi3::interface::<fmu_plant::AuvPlant>()
        .unwrap()
        .time()
        .value_reference;
    assert_eq!(f.get_f64(&[time_vr], 1), [t]);
}

/// The same run through fmi2* and fmi3* of the same binary, side by side: equal bit for bit.
#[test]
fn fmi3_and_fmi2_instances_of_one_binary_agree() {
    let f3 = new_fmu();
    let f2 = fmi2::testing::Instance::new(
        fmi2::api!(fmu_plant),
        "plant2",
        &fmu_plant::model_description().guid,
    );
    f3.initialize();
    f2.initialize();
    let mut t = 0.0;
    for k in 0..100 {
        let cmd = command(k);
        assert_eq!(f3.set_f64(&[THRUSTER_CMD.first], &cmd), fmi3OK);
        f2.set_all(THRUSTER_CMD.first, &cmd);
        assert_eq!(f3.step(t, 0.01).0, fmi3OK);
        assert_eq!(f2.step(t, 0.01), fmi2::types::fmi2OK);
        t += 0.01;
        let two: Vec<u64> = [
            f2.get(ETA.first, 6),
            f2.get(NU.first, 6),
            f2.get(THRUST.first, 8),
            f2.get(TAU.first, 6),
        ]
        .concat()
        .iter()
        .map(|x| x.to_bits())
        .collect();
        assert_eq!(outputs(&f3), two, "step {k}");
    }
}

#[test]
fn instantiation_misuse_returns_null_with_a_message() {
    let api = fmi3::api3!(fmu_plant);
    let e = Fmu::try_new(api, "plant", "{not-the-token}", false)
        .err()
        .unwrap();
    assert!(
        e.iter()
            .any(|m| m.contains("instantiationToken {not-the-token} does not match")),
        "{e:?}"
    );
    let e = Fmu::try_new(api, "", &token(), false).err().unwrap();
    assert!(
        e.iter()
            .any(|m| m.contains("instanceName is NULL or empty")),
        "{e:?}"
    );
    // eventModeUsed and required intermediate variables: capabilities this FMU does not have.
    let log = Box::new(fmi3::testing::Log::default());
    let name = c"plant";
    let tok = std::ffi::CString::new(token()).unwrap();
    let vrs = [ETA.first];
    for (event_mode, n) in [(true, 0usize), (false, 1)] {
        // SAFETY: valid strings, a valid array for `n`, no logger (the message has nowhere to go: the
        // NULL return is the check here; with a logger the reason is logged, as below).
        let c = unsafe {
            fmu_plant::fmi3InstantiateCoSimulation(
                name.as_ptr(),
                tok.as_ptr(),
                ptr::null(),
                false,
                false,
                event_mode,
                false,
                vrs.as_ptr(),
                n,
                ptr::null_mut(),
                None,
                None,
            )
        };
        assert!(
            c.is_null(),
            "eventModeUsed={event_mode}, nRequiredIntermediateVariables={n}"
        );
    }
    drop(log);
    let records = std::sync::Mutex::new(Vec::<String>::new());
    unsafe extern "C" fn keep(
        env: fmi3InstanceEnvironment,
        _s: fmi3Status,
        _c: fmi3String,
        m: fmi3String,
    ) {
        // SAFETY: env is the &Mutex<Vec<String>> passed below; m is NUL-terminated for this call.
        unsafe {
            let records = &*(env as *const std::sync::Mutex<Vec<String>>);
            records
                .lock()
                .unwrap()
                .push(std::ffi::CStr::from_ptr(m).to_string_lossy().into_owned());
        }
    }
    let env = (&records as *const std::sync::Mutex<Vec<String>>)
        .cast_mut()
        .cast();
    // SAFETY: valid strings, the logger and its environment, which outlives the calls.
    unsafe {
        let c = fmu_plant::fmi3InstantiateCoSimulation(
            name.as_ptr(),
            tok.as_ptr(),
            ptr::null(),
            false,
            false,
            true,
            false,
            ptr::null(),
            0,
            env,
            Some(keep),
            None,
        );
        assert!(c.is_null());
        let c = fmu_plant::fmi3InstantiateModelExchange(
            name.as_ptr(),
            tok.as_ptr(),
            ptr::null(),
            false,
            false,
            env,
            Some(keep),
        );
        assert!(c.is_null());
        let c = fmu_plant::fmi3InstantiateScheduledExecution(
            name.as_ptr(),
            tok.as_ptr(),
            ptr::null(),
            false,
            false,
            env,
            Some(keep),
            None,
            None,
            None,
        );
        assert!(c.is_null());
    }
    let m = records.lock().unwrap().clone();
    assert_eq!(m.len(), 3, "{m:?}");
    assert!(
        m[0].contains("eventModeUsed is true, but this FMU has no Event Mode"),
        "{m:?}"
    );
    assert!(
        m[1].starts_with("fmi3InstantiateModelExchange: AuvPlant implements co-simulation only"),
        "{m:?}"
    );
    assert!(
        m[2].starts_with(
            "fmi3InstantiateScheduledExecution: AuvPlant implements co-simulation only"
        ),
        "{m:?}"
    );
}

#[test]
fn calls_out_of_state_are_refused_and_change_nothing() {
    let f = new_fmu();
    // Instantiated: no step, no exit, no terminate, no get.
    assert_eq!(f.step(0.0, 0.01).0, fmi3Error);
    assert_logged(&f, "fmi3DoStep", "illegal call in state Instantiated");
    assert_eq!(f.exit_initialization(), fmi3Error);
    assert_logged(
        &f,
        "fmi3ExitInitializationMode",
        "illegal call in state Instantiated",
    );
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmu_plant::fmi3Terminate(f.c) }, fmi3Error);
    assert_logged(&f, "fmi3Terminate", "illegal call in state Instantiated");
    assert_eq!(f.try_get_f64(&[ETA.first], 6).0, fmi3Error);
    assert_logged(&f, "fmi3GetFloat64", "illegal call in state Instantiated");
    // Initialization Mode: no second enter, no step.
    assert_eq!(f.enter_initialization(0.0, None), fmi3OK);
    assert_eq!(f.enter_initialization(0.0, None), fmi3Error);
    assert_logged(
        &f,
        "fmi3EnterInitializationMode",
        "illegal call in state Initialization Mode",
    );
    assert_eq!(f.step(0.0, 0.01).0, fmi3Error);
    assert_logged(&f, "fmi3DoStep", "in state Initialization Mode");
    assert_eq!(f.exit_initialization(), fmi3OK);
    // Step Mode: fmi3EnterStepMode belongs to Event Mode, which this FMU does not have.
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmu_plant::fmi3EnterStepMode(f.c) }, fmi3Error);
    assert_logged(&f, "fmi3EnterStepMode", "no Event Mode");
    // Terminated: only reads, reset, free and FMU states.
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmu_plant::fmi3Terminate(f.c) }, fmi3OK);
    assert_eq!(f.step(0.0, 0.01).0, fmi3Error);
    assert_logged(&f, "fmi3DoStep", "in state Terminated");
    assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &[0.0; 8]), fmi3Error);
    assert_logged(&f, "fmi3SetFloat64", "illegal call in state Terminated");
    assert_eq!(f.get_f64(&[ETA.first], 6), [0.0; 6]);
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmu_plant::fmi3Reset(f.c) }, fmi3OK);
    f.initialize();
}

#[test]
fn bad_arguments_are_refused_with_the_reason() {
    let f = new_fmu();
    f.initialize();
    let before = outputs(&f);
    let mut values = [0.0f64; 8];
    // SAFETY: each call passes arrays valid for the counts it gives, or NULL where the FMU must notice.
    unsafe {
        assert_eq!(
            fmu_plant::fmi3SetFloat64(f.c, ptr::null(), 1, values.as_ptr(), 8),
            fmi3Error
        );
        assert_logged(
            &f,
            "fmi3SetFloat64",
            "valueReferences[] is NULL but its length is 1",
        );
        assert_eq!(
            fmu_plant::fmi3GetFloat64(f.c, [ETA.first].as_ptr(), 1, ptr::null_mut(), 6),
            fmi3Error
        );
        assert_logged(&f, "fmi3GetFloat64", "values[] is NULL but its length is 6");
        assert_eq!(
            fmu_plant::fmi3GetFloat64(
                ptr::null_mut(),
                [ETA.first].as_ptr(),
                1,
                values.as_mut_ptr(),
                6
            ),
            fmi3Error
        );
        let (mut a, mut b, mut c, mut last) = (false, false, false, 0.0);
        assert_eq!(
            fmu_plant::fmi3DoStep(
                f.c,
                0.0,
                0.01,
                false,
                ptr::null_mut(),
                &mut b,
                &mut c,
                &mut last
            ),
            fmi3Error
        );
        assert_logged(&f, "fmi3DoStep", "eventHandlingNeeded is NULL");
        assert_eq!(
            fmu_plant::fmi3DoStep(
                f.c,
                0.0,
                0.01,
                false,
                &mut a,
                &mut b,
                &mut c,
                ptr::null_mut()
            ),
            fmi3Error
        );
        assert_logged(&f, "fmi3DoStep", "lastSuccessfulTime is NULL");
    }
    // nValues against the arrays' sizes.
    assert_eq!(f.try_get_f64(&[ETA.first], 5).0, fmi3Error);
    assert_logged(
        &f,
        "fmi3GetFloat64",
        "nValues = 5, but the 1 value references hold 6 values",
    );
    assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &values[..7]), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "nValues = 7, but the 1 value references hold 8 values",
    );
    // More values than the references hold is as wrong (FMI 3.0: nValues is the number of values of
    // all the referenced variables, arrays counted whole): refused, not read or written in part.
    assert_eq!(f.try_get_f64(&[ETA.first], 7).0, fmi3Error);
    assert_logged(
        &f,
        "fmi3GetFloat64",
        "nValues = 7, but the 1 value references hold 6 values",
    );
    assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &[0.5; 9]), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "nValues = 9, but the 1 value references hold 8 values",
    );
    // Unknown references, elements of arrays, wrong types.
    assert_eq!(f.try_get_f64(&[99_999], 1).0, fmi3Error);
    assert_logged(&f, "fmi3GetFloat64", "unknown value reference 99999");
    assert_eq!(f.try_get_f64(&[ETA.first + 2], 1).0, fmi3Error);
    assert_logged(
        &f,
        "fmi3GetFloat64",
        "value reference 102 is element 3 of array 'eta' (valueReference 100)",
    );
    assert_eq!(f.set_i32(&[ETA.first], &[1; 6]), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetInt32",
        "'eta' (valueReference 100) is of type Float64, not Int32",
    );
    assert_eq!(f.set_i64(&[FAULT_THRUSTER], &[1]), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetInt64",
        "'fault_thruster' (valueReference 280) is of type Int32, not Int64",
    );
    // NaN inputs, outputs, fixed parameters after initialization, the independent variable.
    let mut cmd = [1.0; 8];
    cmd[4] = f64::NAN;
    assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &cmd), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "value NaN for element 5 of 'thruster_cmd' (valueReference 0) is outside its range",
    );
    cmd[4] = f64::INFINITY;
    assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &cmd), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "element 5 of 'thruster_cmd' (valueReference 0): value inf is not finite",
    );
    assert_eq!(
        f.get_f64(&[THRUSTER_CMD.first], 8),
        [0.0; 8],
        "nothing of a refused call is set"
    );
    assert_eq!(f.set_f64(&[ETA.first], &[0.0; 6]), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "cannot set 'eta' (valueReference 100) in state Step Mode: it is an output",
    );
    assert_eq!(f.set_f64(&[MASS.first], &[20.0]), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "cannot set 'mass' (valueReference 200) in state Step Mode: it is a fixed parameter",
    );
    assert_eq!(f.set_i32(&[FAULT_THRUSTER], &[2]), fmi3Error);
    assert_logged(&f, "fmi3SetInt32", "cannot set 'fault_thruster'");
    let time_vr = fmi3::interface::<fmu_plant::AuvPlant>()
        .unwrap()
        .time()
        .value_reference;
    assert_eq!(f.set_f64(&[time_vr], &[1.0]), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "cannot set 'time' (valueReference 316): it is the independent variable",
    );
    // Steps: size, communication point, stop time.
    assert_eq!(f.step(0.0, 0.0).0, fmi3Error);
    assert_logged(
        &f,
        "fmi3DoStep",
        "communicationStepSize must be finite and > 0, got 0",
    );
    assert_eq!(f.step(0.5, 0.01).0, fmi3Error);
    assert_logged(
        &f,
        "fmi3DoStep",
        "currentCommunicationPoint 0.5 is not the FMU's current time 0",
    );
    assert_eq!(outputs(&f), before, "the refused calls changed nothing");
    assert_eq!(f.step(0.0, 0.01).0, fmi3OK, "the instance is still usable");
}

/// A call that repeats the list of variables of the call before (which the layer then does not check
/// again, reference by reference) is still checked for everything that can differ between the two
/// calls: the state, nValues and every value. The refusals are those of a first call.
#[test]
fn a_repeated_list_is_checked_as_a_new_one() {
    let f = new_fmu();
    // A fixed parameter without bounds, set twice before initialization (kept as checked)…
    let bias = [0.5, -0.5, 0.25, 0.0, 0.0, 0.125];
    assert_eq!(f.set_f64(&[DISTURBANCE_BIAS.first], &bias), fmi3OK);
    assert_eq!(f.set_f64(&[DISTURBANCE_BIAS.first], &bias), fmi3OK);
    f.initialize();
    // … is refused in Step Mode: the state is part of what was checked.
    assert_eq!(f.set_f64(&[DISTURBANCE_BIAS.first], &bias), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "cannot set 'disturbance_bias' (valueReference 285) in state Step Mode: it is a fixed parameter",
    );
    assert_eq!(f.get_f64(&[DISTURBANCE_BIAS.first], 6), bias);
    // The input, set twice with valid values, then with a NaN, a wrong nValues and an infinity.
    let cmd = command(3);
    assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &cmd), fmi3OK);
    assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &cmd), fmi3OK);
    let mut bad = cmd;
    bad[6] = f64::NAN;
    assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &bad), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "value NaN for element 7 of 'thruster_cmd' (valueReference 0) is outside its range",
    );
    assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &cmd[..7]), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "nValues = 7, but the 1 value references hold 8 values",
    );
    bad[6] = f64::NEG_INFINITY;
    assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &bad), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "element 7 of 'thruster_cmd' (valueReference 0): value -inf is not finite",
    );
    assert_eq!(
        f.get_f64(&[THRUSTER_CMD.first], 8),
        cmd,
        "nothing of a refused call is set"
    );
    // The outputs, read twice, then with one value too few and one too many.
    let before = outputs(&f);
    assert_eq!(outputs(&f), before);
    let list = [ETA.first, NU.first, THRUST.first, TAU.first];
    for n in [25, 27] {
        assert_eq!(f.try_get_f64(&list, n).0, fmi3Error);
        assert_logged(
            &f,
            "fmi3GetFloat64",
            &format!("nValues = {n}, but the 4 value references hold 26 values"),
        );
    }
    assert_eq!(f.step(0.0, 0.01).0, fmi3OK);
    assert_ne!(outputs(&f), before, "a repeated list reads the new values");
}

#[test]
fn out_of_range_parameters_are_refused_before_initialization() {
    let f = new_fmu();
    assert_eq!(f.set_i32(&[FAULT_THRUSTER], &[9]), fmi3Error);
    assert_logged(
        &f,
        "fmi3SetInt32",
        "value 9 for 'fault_thruster' (valueReference 280) is outside its range [0, 8]",
    );
    assert_eq!(f.set_f64(&[FAULT_EFFECTIVENESS.first], &[1.5]), fmi3Error);
    assert_logged(&f, "fmi3SetFloat64", "is outside its range [0, 1]");
    assert_eq!(
        f.set_f64(&[ADDED_MASS.first], &[1.0, 1.0, -1.0, 1.0, 1.0, 1.0]),
        fmi3Error
    );
    assert_logged(
        &f,
        "fmi3SetFloat64",
        "value -1 for element 3 of 'added_mass' (valueReference 212) is outside its range [0, inf]",
    );
}

/// Getters and setters of the types this FMU has no variables of check like the others.
#[test]
fn types_without_variables_refuse_every_reference() {
    let f = new_fmu();
    f.initialize();
    let mut x32 = [0f32; 6];
    let mut sizes = [0usize; 1];
    let mut bins: [fmi3Binary; 1] = [ptr::null()];
    // SAFETY: arrays valid for the counts given.
    unsafe {
        assert_eq!(
            fmu_plant::fmi3GetFloat32(f.c, [ETA.first].as_ptr(), 1, x32.as_mut_ptr(), 6),
            fmi3Error
        );
        assert_logged(
            &f,
            "fmi3GetFloat32",
            "'eta' (valueReference 100) is of type Float64, not Float32",
        );
        assert_eq!(
            fmu_plant::fmi3GetFloat32(f.c, ptr::null(), 0, ptr::null_mut(), 0),
            fmi3OK
        );
        assert_eq!(
            fmu_plant::fmi3GetUInt64(f.c, [7u32].as_ptr(), 1, [0u64].as_mut_ptr(), 1),
            fmi3Error
        );
        assert_logged(
            &f,
            "fmi3GetUInt64",
            "value reference 7 is element 8 of array 'thruster_cmd'",
        );
        assert_eq!(
            fmu_plant::fmi3GetBinary(
                f.c,
                [FAULT_THRUSTER].as_ptr(),
                1,
                sizes.as_mut_ptr(),
                bins.as_mut_ptr(),
                1
            ),
            fmi3Error
        );
        assert_logged(&f, "fmi3GetBinary", "is of type Int32, not Binary");
        assert_eq!(
            fmu_plant::fmi3SetClock(f.c, [ETA.first].as_ptr(), 1, [true].as_ptr()),
            fmi3Error
        );
        assert_logged(&f, "fmi3SetClock", "is of type Float64, not Clock");
        assert_eq!(
            fmu_plant::fmi3SetInt8(f.c, [ETA.first].as_ptr(), 1, ptr::null(), 6),
            fmi3Error
        );
        assert_logged(&f, "fmi3SetInt8", "values[] is NULL but its length is 6");
    }
}

/// Every function of an interface or capability the FMU does not offer says why.
#[test]
fn unsupported_functions_say_so() {
    let f = new_fmu();
    f.initialize();
    // SAFETY: every pointer argument is NULL with a zero count, or a valid out-pointer.
    unsafe {
        let c = f.c;
        let mut n = 0usize;
        let mut b = false;
        let mut x = 0.0;
        let cases: Vec<(&str, fmi3Status, &str)> = vec![
            (
                "fmi3EnterEventMode",
                fmu_plant::fmi3EnterEventMode(c),
                "no Event Mode",
            ),
            (
                "fmi3EvaluateDiscreteStates",
                fmu_plant::fmi3EvaluateDiscreteStates(c),
                "no Event Mode",
            ),
            (
                "fmi3UpdateDiscreteStates",
                fmu_plant::fmi3UpdateDiscreteStates(
                    c, &mut b, &mut b, &mut b, &mut b, &mut b, &mut x,
                ),
                "no Event Mode",
            ),
            (
                "fmi3GetDirectionalDerivative",
                fmu_plant::fmi3GetDirectionalDerivative(
                    c,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null_mut(),
                    0,
                ),
                "providesDirectionalDerivatives=\"false\"",
            ),
            (
                "fmi3GetAdjointDerivative",
                fmu_plant::fmi3GetAdjointDerivative(
                    c,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null_mut(),
                    0,
                ),
                "providesAdjointDerivatives=\"false\"",
            ),
            (
                "fmi3EnterConfigurationMode",
                fmu_plant::fmi3EnterConfigurationMode(c),
                "no structural parameters",
            ),
            (
                "fmi3ExitConfigurationMode",
                fmu_plant::fmi3ExitConfigurationMode(c),
                "no structural parameters",
            ),
            (
                "fmi3GetIntervalDecimal",
                fmu_plant::fmi3GetIntervalDecimal(
                    c,
                    ptr::null(),
                    0,
                    ptr::null_mut(),
                    ptr::null_mut(),
                ),
                "no clocks",
            ),
            (
                "fmi3SetShiftFraction",
                fmu_plant::fmi3SetShiftFraction(c, ptr::null(), 0, ptr::null(), ptr::null()),
                "no clocks",
            ),
            (
                "fmi3EnterContinuousTimeMode",
                fmu_plant::fmi3EnterContinuousTimeMode(c),
                "Model Exchange is not supported",
            ),
            (
                "fmi3SetTime",
                fmu_plant::fmi3SetTime(c, 0.0),
                "Model Exchange is not supported",
            ),
            (
                "fmi3GetNumberOfContinuousStates",
                fmu_plant::fmi3GetNumberOfContinuousStates(c, &mut n),
                "Model Exchange is not supported",
            ),
            (
                "fmi3GetOutputDerivatives",
                fmu_plant::fmi3GetOutputDerivatives(
                    c,
                    ptr::null(),
                    0,
                    ptr::null(),
                    ptr::null_mut(),
                    0,
                ),
                "maxOutputDerivativeOrder=\"0\"",
            ),
            (
                "fmi3ActivateModelPartition",
                fmu_plant::fmi3ActivateModelPartition(c, 0, 0.0),
                "Scheduled Execution is not supported",
            ),
        ];
        for (name, status, reason) in cases {
            assert_eq!(status, fmi3Error, "{name}");
            let logged = f.messages();
            assert!(
                logged
                    .iter()
                    .any(|m| m.starts_with(&format!("{name}: ")) && m.contains(reason)),
                "{name}: {logged:?}"
            );
        }
    }
    assert_eq!(
        f.step(0.0, 0.01).0,
        fmi3OK,
        "refusals leave the instance usable"
    );
}

/// FMU state get/set and serialize/deserialize continue bit for bit, also in a fresh instance; states of
/// another instance, freed ones, FMI 2.0 ones and damaged bytes are refused.
#[test]
fn fmu_states_round_trip_and_foreign_ones_are_refused() {
    let f = new_fmu();
    f.initialize();
    let mut t = 0.0;
    for k in 0..30 {
        assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &command(k)), fmi3OK);
        assert_eq!(f.step(t, 0.01).0, fmi3OK);
        t += 0.01;
    }
    let state = f.get_state();
    let continue_run = |f: &Fmu, t0: f64| {
        let mut t = t0;
        (30..80)
            .map(|k| {
                if k > 30 {
                    assert_eq!(f.set_f64(&[THRUSTER_CMD.first], &command(k)), fmi3OK);
                }
                assert_eq!(f.step(t, 0.01).0, fmi3OK);
                t += 0.01;
                outputs(f)
            })
            .collect::<Vec<_>>()
    };
    let first = continue_run(&f, t);
    assert_eq!(f.set_state(state), fmi3OK);
    assert_eq!(continue_run(&f, t), first);
    let bytes = f.serialize(state);
    assert_eq!(&bytes[..8], b"FMI3RSST");
    let g = new_fmu();
    let (status, restored) = g.deserialize(&bytes);
    assert_eq!(status, fmi3OK, "{:?}", g.messages());
    assert_eq!(g.set_state(restored), fmi3OK);
    assert_eq!(
        continue_run(&g, t),
        first,
        "a fresh instance continues the same"
    );
    // Another instance's state, a freed one, damaged and FMI 2.0 bytes.
    assert_eq!(g.set_state(state), fmi3Error);
    assert_logged(
        &g,
        "fmi3SetFMUState",
        "was not created by this instance or was already freed",
    );
    let (status, _) = g.deserialize(&bytes[..bytes.len() - 1]);
    assert_eq!(status, fmi3Error);
    assert_logged(&g, "fmi3DeserializeFMUState", "truncated");
    let f2 = fmi2::testing::Instance::new(
        fmi2::api!(fmu_plant),
        "plant2",
        &fmu_plant::model_description().guid,
    );
    f2.initialize();
    let fmi2_bytes = f2.serialize(f2.get_state());
    let (status, _) = g.deserialize(&fmi2_bytes);
    assert_eq!(status, fmi3Error);
    assert_logged(
        &g,
        "fmi3DeserializeFMUState",
        "this is an FMI 2.0 FMU state",
    );
    let mut s = state;
    // SAFETY: a live instance and a pointer to its state.
    unsafe {
        assert_eq!(fmu_plant::fmi3FreeFMUState(f.c, &mut s), fmi3OK);
        assert!(s.is_null());
    }
    assert_eq!(f.set_state(state), fmi3Error, "a freed state");
}

/// The plant's outputs do not feed through (ModelStructure `dependencies=""`): no dependency per element.
#[test]
fn variable_dependencies_of_the_plant_are_empty() {
    let f = new_fmu();
    let mut n = 99usize;
    // SAFETY: a live instance and a valid out-pointer.
    unsafe {
        assert_eq!(
            fmu_plant::fmi3GetNumberOfVariableDependencies(f.c, ETA.first, &mut n),
            fmi3OK
        );
        assert_eq!(n, 0);
        assert_eq!(
            fmu_plant::fmi3GetNumberOfVariableDependencies(f.c, MASS.first, &mut n),
            fmi3Error
        );
    }
    assert_logged(
        &f,
        "fmi3GetNumberOfVariableDependencies",
        "'mass' (valueReference 200) is not an output",
    );
}
