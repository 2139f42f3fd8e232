//! Every argument check of the layer: each misuse returns fmi2Error, logs a message naming the
//! function and the problem, and leaves the instance usable and its values unchanged.

mod support;
fmi2::export_fmu!(support::integrator::Integrator);

use std::ffi::CString;
use std::ptr;

use fmi2::types::*;
use support::integrator::*;
use support::{callbacks, guid, Fmu, Log};

fn instantiate(
    name: Option<&str>,
    kind: fmi2Type,
    guid: Option<&CString>,
    log: &Log,
) -> fmi2Component {
    let cb = callbacks(log);
    let name = name.map(|n| CString::new(n).unwrap());
    // SAFETY: valid or NULL strings, callbacks valid for the call.
    unsafe {
        crate::fmi2Instantiate(
            name.as_ref().map_or(ptr::null(), |n| n.as_ptr()),
            kind,
            guid.map_or(ptr::null(), |g| g.as_ptr()),
            ptr::null(),
            &cb,
            fmi2False,
            fmi2False,
        )
    }
}

fn last_error(log: &Log) -> String {
    let e = log.last().expect("nothing logged");
    assert_eq!(e.status, fmi2Error);
    assert_eq!(e.category, "logStatusError");
    e.message
}

#[test]
fn instantiate_rejects_bad_guid_type_name_and_null_callbacks() {
    let log = Log::default();
    let g = guid();
    let bad = CString::new("{00000000-0000-8000-8000-000000000000}").unwrap();
    assert!(instantiate(Some("a"), fmi2CoSimulation, Some(&bad), &log).is_null());
    let m = last_error(&log);
    assert!(
        m.starts_with("fmi2Instantiate: fmuGUID {00000000") && m.contains("does not match"),
        "{m}"
    );
    assert!(instantiate(Some("a"), fmi2ModelExchange, Some(&g), &log).is_null());
    assert!(last_error(&log).contains("not fmi2CoSimulation"));
    assert!(instantiate(Some("a"), fmi2Type(7), Some(&g), &log).is_null());
    assert!(last_error(&log).contains("fmuType 7"));
    assert!(instantiate(None, fmi2CoSimulation, Some(&g), &log).is_null());
    assert!(last_error(&log).contains("instanceName is NULL or empty"));
    assert!(instantiate(Some(""), fmi2CoSimulation, Some(&g), &log).is_null());
    assert!(instantiate(Some("a"), fmi2CoSimulation, None, &log).is_null());
    assert!(last_error(&log).contains("fmuGUID is NULL"));
    // SAFETY: NULL callbacks must be rejected without a dereference.
    let c = unsafe {
        crate::fmi2Instantiate(
            c"a".as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            ptr::null(),
            ptr::null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
    let c = instantiate(Some("ok"), fmi2CoSimulation, Some(&g), &log);
    assert!(!c.is_null());
    // SAFETY: the live instance just created.
    unsafe { crate::fmi2FreeInstance(c) };
}

#[test]
fn instantiate_without_a_logger_still_works() {
    let g = guid();
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    // SAFETY: valid strings and callbacks.
    unsafe {
        let c = crate::fmi2Instantiate(
            c"nolog".as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            ptr::null(),
            &cb,
            1,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(crate::fmi2DoStep(c, 0.0, 1.0, 0), fmi2Error); // illegal, nothing to log to
        crate::fmi2FreeInstance(c);
    }
}

#[test]
fn null_arrays_with_n_greater_than_zero() {
    let f = Fmu::new("nulls");
    f.initialize();
    let mut v = 0.0;
    // SAFETY: live instance; NULL arrays must be detected before use.
    unsafe {
        assert_eq!(crate::fmi2GetReal(f.c, ptr::null(), 1, &mut v), fmi2Error);
        assert!(f
            .errors()
            .last()
            .unwrap()
            .starts_with("fmi2GetReal: vr[] is NULL but n = 1"));
        assert_eq!(
            crate::fmi2GetReal(f.c, &ANGLE, 1, ptr::null_mut()),
            fmi2Error
        );
        assert!(f.errors().last().unwrap().contains("value[] is NULL"));
        assert_eq!(crate::fmi2SetReal(f.c, &RATE, 1, ptr::null()), fmi2Error);
        assert_eq!(
            crate::fmi2GetInteger(f.c, ptr::null(), 2, ptr::null_mut()),
            fmi2Error
        );
        assert_eq!(
            crate::fmi2SetString(f.c, &LABEL, 1, &ptr::null()),
            fmi2Error
        );
        assert!(f.errors().last().unwrap().contains("value[0] is NULL"));
        assert_eq!(
            crate::fmi2SetDebugLogging(f.c, 1, 2, ptr::null()),
            fmi2Error
        );
        // n = 0 with NULL arrays is a valid no-op.
        assert_eq!(
            crate::fmi2GetReal(f.c, ptr::null(), 0, ptr::null_mut()),
            fmi2OK
        );
        assert_eq!(crate::fmi2SetReal(f.c, ptr::null(), 0, ptr::null()), fmi2OK);
        assert_eq!(crate::fmi2GetFMUstate(f.c, ptr::null_mut()), fmi2Error);
        assert_eq!(
            crate::fmi2SerializedFMUstateSize(f.c, ptr::null_mut(), ptr::null_mut()),
            fmi2Error
        );
        let mut st = fmi2OK;
        assert_eq!(
            crate::fmi2GetStatus(f.c, fmi2DoStepStatus, ptr::null_mut()),
            fmi2Error
        );
        assert_eq!(
            crate::fmi2GetStatus(f.c, fmi2StatusKind(9), &mut st),
            fmi2Error
        );
    }
    assert_eq!(f.step(0.0, 0.5), fmi2OK, "the instance stays usable");
}

#[test]
fn unknown_value_references_and_wrong_types() {
    let f = Fmu::new("vr");
    f.initialize();
    assert_eq!(f.get_real(99), Err(fmi2Error));
    assert_eq!(
        f.errors().last().unwrap(),
        "fmi2GetReal: unknown value reference 99"
    );
    assert_eq!(f.get_real(u32::MAX), Err(fmi2Error));
    assert_eq!(f.set_real(12345, 1.0), fmi2Error);
    assert_eq!(f.get_real(FAULT), Err(fmi2Error));
    assert!(f
        .errors()
        .last()
        .unwrap()
        .contains("'fault' (valueReference 5) is of type Integer, not Real"));
    assert_eq!(f.get_integer(RATE), Err(fmi2Error));
    assert_eq!(f.get_boolean(LABEL), Err(fmi2Error));
    assert_eq!(f.get_string(FROZEN), Err(fmi2Error));
    assert_eq!(f.set_integer(FROZEN, 1), fmi2Error);
    // Enumerations are accessed as Integer.
    assert_eq!(f.get_integer(DIRECTION), Ok(1));
}

#[test]
fn sets_forbidden_by_causality_and_variability() {
    let f = Fmu::new("set");
    // Before initialization: parameters (fixed and tunable) and inputs are settable.
    assert_eq!(f.set_real(GAIN, 2.0), fmi2OK);
    assert_eq!(f.set_real(ANGLE0, 1.0), fmi2OK);
    assert_eq!(f.set_real(RATE, 3.0), fmi2OK);
    assert_eq!(f.set_integer(DIRECTION, 2), fmi2OK);
    // An output, ever.
    assert_eq!(f.set_real(ANGLE, 1.0), fmi2Error);
    assert!(f.errors().last().unwrap().contains("it is an output"));
    assert_eq!(f.set_integer(STEPS, 1), fmi2Error);
    f.initialize();
    assert_eq!(f.set_real(ANGLE, 1.0), fmi2Error);
    assert_eq!(f.set_real(RATE_OUT, 1.0), fmi2Error);
    // A fixed parameter after initialization.
    assert_eq!(f.set_real(GAIN, 5.0), fmi2Error);
    let m = f.errors().last().unwrap().clone();
    assert!(
        m.starts_with("fmi2SetReal: cannot set 'gain' (valueReference 2) in state stepComplete")
            && m.contains("fixed"),
        "{m}"
    );
    assert_eq!(f.set_integer(DIRECTION, 1), fmi2Error);
    assert_eq!(f.real(GAIN), 2.0, "the rejected value was not applied");
    // Tunable parameters and inputs remain settable.
    assert_eq!(f.set_boolean(FROZEN, true), fmi2OK);
    assert_eq!(f.set_string(LABEL, "tuned"), fmi2OK);
    assert_eq!(f.get_string(LABEL).unwrap(), "tuned");
    assert_eq!(f.set_real(RATE, -1.0), fmi2OK);
}

#[test]
fn values_outside_their_range_and_bad_enumeration_items() {
    let f = Fmu::new("range");
    assert_eq!(f.set_real(GAIN, 100.5), fmi2Error);
    assert!(f
        .errors()
        .last()
        .unwrap()
        .contains("outside its range [-100, 100]"));
    assert_eq!(f.set_real(GAIN, f64::NAN), fmi2Error);
    assert_eq!(f.set_integer(FAULT, 5), fmi2Error);
    assert_eq!(f.set_integer(DIRECTION, 3), fmi2Error);
    assert!(f
        .errors()
        .last()
        .unwrap()
        .contains("not an item of its enumeration"));
    f.initialize();
    assert_eq!(f.real(GAIN), 1.0);
    // A multi-element set is validated as a whole before anything is applied.
    let vrs = [RATE, ANGLE];
    // SAFETY: live instance, arrays of two.
    let s = unsafe { crate::fmi2SetReal(f.c, vrs.as_ptr(), 2, [7.0, 8.0].as_ptr()) };
    assert_eq!(s, fmi2Error);
    assert_eq!(
        f.real(RATE),
        0.0,
        "the valid first element was not applied either"
    );
}

#[test]
fn step_size_and_communication_point_checks() {
    let f = Fmu::new("step");
    assert_eq!(f.setup(1.0), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    assert_eq!(f.step(1.0, 0.0), fmi2Error);
    assert!(f
        .errors()
        .last()
        .unwrap()
        .contains("must be finite and > 0, got 0"));
    assert_eq!(f.step(1.0, -0.1), fmi2Error);
    assert_eq!(f.step(1.0, f64::NAN), fmi2Error);
    assert_eq!(f.step(1.0, f64::INFINITY), fmi2Error);
    assert_eq!(f.step(0.0, 0.1), fmi2Error);
    assert!(f
        .errors()
        .last()
        .unwrap()
        .contains("is not the FMU's current time 1"));
    assert_eq!(f.step(f64::NAN, 0.1), fmi2Error);
    assert_eq!(f.step(1.0, 0.1), fmi2OK);
    // Accumulated rounding (t += h) within the documented tolerance is accepted ...
    let t = 1.0 + 0.1 + 3.0 * f64::EPSILON;
    assert_eq!(f.step(t, 0.1), fmi2OK);
    // ... a real mismatch is not.
    assert_eq!(f.step(1.2 + 1e-6, 0.1), fmi2Error);
    assert_eq!(f.last_successful_time(), Ok(t + 0.1));
}

#[test]
fn setup_experiment_checks_and_stop_time() {
    let f = Fmu::new("setup");
    // SAFETY: live instance.
    unsafe {
        assert_eq!(
            crate::fmi2SetupExperiment(f.c, 0, 0.0, f64::NAN, 0, 0.0),
            fmi2Error
        );
        assert_eq!(
            crate::fmi2SetupExperiment(f.c, 0, 0.0, 2.0, 1, 1.0),
            fmi2Error
        );
        assert!(f.errors().last().unwrap().contains("before startTime"));
        assert_eq!(
            crate::fmi2SetupExperiment(f.c, 1, 1e-4, 0.0, 1, 1.0),
            fmi2OK
        );
    }
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    assert_eq!(f.step(0.0, 0.5), fmi2OK);
    assert_eq!(f.step(0.5, 0.6), fmi2Error);
    assert!(f.errors().last().unwrap().contains("passes stopTime 1"));
    assert_eq!(f.step(0.5, 0.5), fmi2OK);
}

#[test]
fn unknown_log_category_is_rejected() {
    let f = Fmu::new("cat");
    assert_eq!(f.debug_logging(true, &["logNonsense"]), fmi2Error);
    assert!(f
        .errors()
        .last()
        .unwrap()
        .contains("unknown log category 'logNonsense'"));
    assert_eq!(
        f.debug_logging(true, &["logStatusWarning", "logCalls"]),
        fmi2OK
    );
}

#[test]
fn foreign_and_freed_fmu_states_are_rejected() {
    let a = Fmu::new("a");
    let b = Fmu::new("b");
    let sa = a.get_state().unwrap();
    assert_eq!(b.set_state(sa), fmi2Error, "a state of another instance");
    assert!(b
        .errors()
        .last()
        .unwrap()
        .contains("was not created by this instance"));
    let mut garbage = 0x1234usize as fmi2FMUstate;
    assert_eq!(a.set_state(garbage), fmi2Error);
    assert_eq!(a.free_state(&mut garbage), fmi2Error);
    let mut s = sa;
    assert_eq!(a.free_state(&mut s), fmi2OK);
    assert!(s.is_null());
    assert_eq!(a.set_state(sa), fmi2Error, "freed");
    assert_eq!(a.free_state(&mut s), fmi2OK, "freeing NULL is ignored");
    // GetFMUstate into a non-NULL pointer that is not ours.
    let mut g = 0x40usize as fmi2FMUstate;
    // SAFETY: live instance, pointer to a local.
    assert_eq!(unsafe { crate::fmi2GetFMUstate(a.c, &mut g) }, fmi2Error);
}

#[test]
fn serialized_state_is_checked() {
    let f = Fmu::new("ser");
    f.initialize();
    let s = f.get_state().unwrap();
    let bytes = f.serialize(s).unwrap();
    let mut wrong_size = vec![0u8; bytes.len() + 1];
    // SAFETY: live instance, buffer of the given size.
    let st = unsafe {
        crate::fmi2SerializeFMUstate(f.c, s, wrong_size.as_mut_ptr().cast(), wrong_size.len())
    };
    assert_eq!(st, fmi2Error);
    assert!(f
        .errors()
        .last()
        .unwrap()
        .contains("differs from fmi2SerializedFMUstateSize"));

    let mut bad_magic = bytes.clone();
    bad_magic[0] ^= 0xff;
    assert_eq!(f.deserialize(&bad_magic), Err(fmi2Error));
    assert!(f.errors().last().unwrap().contains("magic"));
    let mut bad_version = bytes.clone();
    bad_version[8] = 9;
    assert_eq!(f.deserialize(&bad_version), Err(fmi2Error));
    assert!(f
        .errors()
        .last()
        .unwrap()
        .contains("format version 9; this FMU reads version 1"));
    let mut bad_guid = bytes.clone();
    bad_guid[13] ^= 0x01;
    assert_eq!(f.deserialize(&bad_guid), Err(fmi2Error));
    assert!(f.errors().last().unwrap().contains("belongs to GUID"));
    assert_eq!(f.deserialize(&bytes[..bytes.len() - 1]), Err(fmi2Error));
    assert!(f.errors().last().unwrap().contains("truncated"));
    let mut longer = bytes.clone();
    longer.push(0);
    assert_eq!(f.deserialize(&longer), Err(fmi2Error));
    assert!(f.errors().last().unwrap().contains("trailing"));
    assert_eq!(f.deserialize(&[]), Err(fmi2Error));
    assert!(f.deserialize(&bytes).is_ok());
}

#[test]
fn unsupported_functions_say_so() {
    let f = Fmu::new("unsup");
    f.initialize();
    let mut v = 0.0;
    // SAFETY: live instance, valid locals.
    unsafe {
        assert_eq!(
            crate::fmi2GetDirectionalDerivative(f.c, &ANGLE, 1, &RATE, 1, &1.0, &mut v),
            fmi2Error
        );
        assert!(f
            .errors()
            .last()
            .unwrap()
            .contains("providesDirectionalDerivative"));
        assert_eq!(
            crate::fmi2SetRealInputDerivatives(f.c, &RATE, 1, &1, &1.0),
            fmi2Error
        );
        assert!(f.errors().last().unwrap().contains("canInterpolateInputs"));
        assert_eq!(
            crate::fmi2GetRealOutputDerivatives(f.c, &ANGLE, 1, &1, &mut v),
            fmi2Error
        );
        assert!(f
            .errors()
            .last()
            .unwrap()
            .contains("maxOutputDerivativeOrder"));
        assert_eq!(crate::fmi2CancelStep(f.c), fmi2Error);
        assert!(f.errors().last().unwrap().contains("steps synchronously"));
        let mut b = 1;
        assert_eq!(
            crate::fmi2GetBooleanStatus(f.c, fmi2Terminated, &mut b),
            fmi2OK
        );
        assert_eq!(b, fmi2False);
    }
    assert_eq!(f.status(fmi2DoStepStatus), fmi2Discard);
}

#[test]
fn model_failures_and_panics_become_error_states_never_aborts() {
    let f = Fmu::new("fail");
    f.initialize();
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    assert_eq!(f.set_integer(FAULT, 3), fmi2OK);
    assert_eq!(f.step(0.1, 0.1), fmi2Error);
    let m = f.errors().last().unwrap().clone();
    assert!(
        m.starts_with("fmi2DoStep: the model panicked: fault 3: panic in doStep at t=0.1"),
        "{m}"
    );
    assert_eq!(
        f.step(0.1, 0.1),
        fmi2Error,
        "error state: DoStep is illegal"
    );
    // Reset recovers.
    assert_eq!(f.reset(), fmi2OK);
    f.initialize();
    assert_eq!(f.step(0.0, 0.1), fmi2OK);
    // Discard: stepFailed, the model kept its state, last successful time = start of the step.
    assert_eq!(f.set_real(RATE, 1.0), fmi2OK);
    let before = f.real(ANGLE);
    assert_eq!(f.set_integer(FAULT, 1), fmi2OK);
    assert_eq!(f.step(0.1, 0.1), fmi2Discard);
    assert_eq!(f.real(ANGLE), before);
    assert_eq!(f.last_successful_time(), Ok(0.1));
    assert_eq!(f.terminate(), fmi2OK);
}

/// fmi2GetReal/fmi2SetReal remember the last list of references that passed their checks; a
/// remembered list is still refused where the state forbids it, values are still checked, and a
/// different list is checked afresh.
#[test]
fn remembered_reference_lists_are_checked_again_where_it_matters() {
    let f = Fmu::new("memo");
    let set = |vrs: &[u32], values: &[f64]| {
        // SAFETY: live instance; arrays of the same length.
        unsafe { crate::fmi2SetReal(f.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    };
    let free = [RATE, ANGLE0];
    // Remembered in `instantiated`, where the fixed parameter angle0 is settable…
    assert_eq!(set(&free, &[1.0, 0.5]), fmi2OK);
    assert_eq!(set(&free, &[2.0, 0.25]), fmi2OK);
    f.initialize();
    assert_eq!(f.real(ANGLE0), 0.25);
    // …but not in `stepComplete`: the same list is refused, and nothing is applied.
    assert_eq!(set(&free, &[3.0, 0.75]), fmi2Error);
    let m = f.errors().last().unwrap().clone();
    assert!(
        m.contains("cannot set 'angle0'") && m.contains("fixed"),
        "{m}"
    );
    assert_eq!((f.real(RATE), f.real(ANGLE0)), (2.0, 0.25));
    // A list that passes in stepComplete, remembered, still has its values checked.
    assert_eq!(set(&[RATE], &[4.0]), fmi2OK);
    assert_eq!(set(&[RATE], &[5.0]), fmi2OK);
    assert_eq!(set(&[RATE], &[f64::NAN]), fmi2Error);
    assert!(f.errors().last().unwrap().contains("value NaN"));
    assert_eq!(f.real(RATE), 5.0);
    // Reads: the remembered list, then one that differs in its last reference.
    let get = |vrs: &[u32]| {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: live instance; arrays of the same length.
        let s = unsafe { crate::fmi2GetReal(f.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    };
    assert_eq!(get(&[RATE, ANGLE0]), (fmi2OK, vec![5.0, 0.25]));
    assert_eq!(get(&[RATE, ANGLE0]).0, fmi2OK);
    assert_eq!(get(&[RATE, 99]).0, fmi2Error);
    assert_eq!(
        f.errors().last().unwrap(),
        "fmi2GetReal: unknown value reference 99"
    );
    assert_eq!(get(&[RATE, FAULT]).0, fmi2Error);
    assert_eq!(get(&[RATE]), (fmi2OK, vec![5.0]));
}
