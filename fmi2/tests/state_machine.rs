//! Table-driven test of the FMI 2.0 co-simulation state machine: every function that takes an
//! instance, called with valid arguments in every reachable state, against the standard's table
//! (FMI 2.0.4 §4.2.4, "State Machine of Calling Sequence from Master to Slave"), which is written
//! out again below, independently of `fmi2::state_machine`.
//!
//! States reached: instantiated, initializationMode, stepComplete, stepFailed (a step returned
//! fmi2Discard), terminated, error (a step returned fmi2Error), fatal (fmi2Reset failed).
//! stepInProgress/stepCanceled need asynchronous steps, which this FMU never does, so CancelStep
//! is illegal everywhere. For each case the test checks the returned status, that a rejected call
//! logged "fmi2Xxx: illegal call in state S", and — with a probe of five calls whose legality
//! differs per state — which state the instance is in afterwards.

mod support;
fmi2::export_fmu!(support::integrator::Integrator);

use std::ptr;

use fmi2::types::*;
use support::integrator::*;
use support::Fmu;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum S {
    Instantiated,
    Init,
    Complete,
    Failed,
    Terminated,
    Error,
    Fatal,
}
const STATES: [S; 7] = [
    S::Instantiated,
    S::Init,
    S::Complete,
    S::Failed,
    S::Terminated,
    S::Error,
    S::Fatal,
];
/// The standard's names of the states, as the layer logs them.
const STATE_NAMES: [&str; 7] = [
    "instantiated",
    "initializationMode",
    "stepComplete",
    "stepFailed",
    "terminated",
    "error",
    "fatal",
];

fn table() -> Vec<(&'static str, [bool; 7])> {
    support::standard_table()
}

/// A fresh instance in `state`, plus an FMU state and its serialization taken right after
/// fmi2Instantiate (phase instantiated).
fn drive(state: S) -> (Fmu, fmi2FMUstate, Vec<u8>) {
    let f = Fmu::new("sm");
    let snap = f.get_state().unwrap();
    let bytes = f.serialize(snap).unwrap();
    if state != S::Instantiated {
        assert_eq!(f.setup(0.0), fmi2OK);
        assert_eq!(f.enter(), fmi2OK);
    }
    if !matches!(state, S::Instantiated | S::Init) {
        assert_eq!(f.exit(), fmi2OK);
    }
    match state {
        S::Failed => {
            assert_eq!(f.set_integer(FAULT, 1), fmi2OK);
            assert_eq!(f.step(0.0, 0.1), fmi2Discard);
        }
        S::Terminated => assert_eq!(f.terminate(), fmi2OK),
        S::Error => {
            assert_eq!(f.set_integer(FAULT, 2), fmi2OK);
            assert_eq!(f.step(0.0, 0.1), fmi2Error);
        }
        S::Fatal => {
            assert_eq!(f.set_integer(FAULT, 4), fmi2OK);
            assert_eq!(f.reset(), fmi2Fatal);
        }
        _ => {}
    }
    f.log.take();
    (f, snap, bytes)
}

/// Which state the instance is in, from five calls whose legality differs per state.
fn probe(f: &Fmu) -> S {
    let logging = f.debug_logging(false, &[]) == fmi2OK;
    let get = f.get_real(ANGLE).is_ok();
    let set = f.set_real(RATE, 0.5) == fmi2OK;
    let status = f.status(fmi2DoStepStatus) != fmi2Error;
    let terminate = f.terminate() == fmi2OK;
    match (logging, get, set, status, terminate) {
        (true, false, true, false, false) => S::Instantiated,
        (true, true, true, false, false) => S::Init,
        (true, true, true, true, true) => S::Complete,
        (true, true, false, true, true) => S::Failed,
        (true, true, false, true, false) => S::Terminated,
        (true, true, false, false, false) => S::Error,
        (false, false, false, false, false) => S::Fatal,
        other => panic!("probe signature {other:?} matches no state"),
    }
}

/// Calls `name` with valid arguments; returns its status.
fn call(name: &str, f: &Fmu, snap: fmi2FMUstate, bytes: &[u8]) -> fmi2Status {
    let c = f.c;
    let mut real = 0.0;
    let mut int = 0;
    let mut boolean = 0;
    let mut string: fmi2String = ptr::null();
    let mut status = fmi2OK;
    // SAFETY: `c` is a live instance; every pointer refers to a local valid for the call.
    unsafe {
        match name {
            "fmi2SetDebugLogging" => crate::fmi2SetDebugLogging(c, fmi2True, 0, ptr::null()),
            "fmi2SetupExperiment" => {
                crate::fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0)
            }
            "fmi2EnterInitializationMode" => crate::fmi2EnterInitializationMode(c),
            "fmi2ExitInitializationMode" => crate::fmi2ExitInitializationMode(c),
            "fmi2Terminate" => crate::fmi2Terminate(c),
            "fmi2Reset" => crate::fmi2Reset(c),
            "fmi2GetReal" => crate::fmi2GetReal(c, &ANGLE, 1, &mut real),
            "fmi2GetInteger" => crate::fmi2GetInteger(c, &STEPS, 1, &mut int),
            "fmi2GetBoolean" => crate::fmi2GetBoolean(c, &FROZEN, 1, &mut boolean),
            "fmi2GetString" => crate::fmi2GetString(c, &LABEL, 1, &mut string),
            "fmi2SetReal" => crate::fmi2SetReal(c, &RATE, 1, &0.25),
            "fmi2SetInteger" => crate::fmi2SetInteger(c, &FAULT, 1, &0),
            "fmi2SetBoolean" => crate::fmi2SetBoolean(c, &FROZEN, 1, &fmi2False),
            "fmi2SetString" => crate::fmi2SetString(c, &LABEL, 1, &c"x".as_ptr()),
            "fmi2GetFMUstate" => {
                let mut s = ptr::null_mut();
                crate::fmi2GetFMUstate(c, &mut s)
            }
            "fmi2SetFMUstate" => crate::fmi2SetFMUstate(c, snap),
            "fmi2FreeFMUstate" => {
                let mut s = snap;
                crate::fmi2FreeFMUstate(c, &mut s)
            }
            "fmi2SerializedFMUstateSize" => {
                let mut n = 0;
                crate::fmi2SerializedFMUstateSize(c, snap, &mut n)
            }
            "fmi2SerializeFMUstate" => {
                let mut buf = vec![0u8; bytes.len()];
                crate::fmi2SerializeFMUstate(c, snap, buf.as_mut_ptr().cast(), buf.len())
            }
            "fmi2DeSerializeFMUstate" => {
                let mut s = ptr::null_mut();
                crate::fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut s)
            }
            "fmi2GetDirectionalDerivative" => {
                crate::fmi2GetDirectionalDerivative(c, &ANGLE, 1, &RATE, 1, &1.0, &mut real)
            }
            "fmi2SetRealInputDerivatives" => {
                crate::fmi2SetRealInputDerivatives(c, &RATE, 1, &1, &1.0)
            }
            "fmi2GetRealOutputDerivatives" => {
                crate::fmi2GetRealOutputDerivatives(c, &ANGLE, 1, &1, &mut real)
            }
            "fmi2DoStep" => crate::fmi2DoStep(c, 0.0, 0.1, fmi2False),
            "fmi2CancelStep" => crate::fmi2CancelStep(c),
            "fmi2GetStatus" => crate::fmi2GetStatus(c, fmi2DoStepStatus, &mut status),
            "fmi2GetRealStatus" => crate::fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut real),
            "fmi2GetIntegerStatus" => crate::fmi2GetIntegerStatus(c, fmi2DoStepStatus, &mut int),
            "fmi2GetBooleanStatus" => crate::fmi2GetBooleanStatus(c, fmi2Terminated, &mut boolean),
            "fmi2GetStringStatus" => crate::fmi2GetStringStatus(c, fmi2PendingStatus, &mut string),
            other => panic!("no call for {other}"),
        }
    }
}

/// The status of an allowed call with valid arguments, per the standard and this FMU's
/// capabilities (no directional or input/output derivatives, no asynchronous steps).
fn allowed_status(name: &str) -> fmi2Status {
    match name {
        "fmi2GetDirectionalDerivative"
        | "fmi2SetRealInputDerivatives"
        | "fmi2GetRealOutputDerivatives" => fmi2Error,
        "fmi2GetStatus" | "fmi2GetIntegerStatus" | "fmi2GetStringStatus" => fmi2Discard,
        _ => fmi2OK,
    }
}

/// The state after an allowed call made in `state`.
fn next_state(name: &str, state: S) -> S {
    match name {
        "fmi2EnterInitializationMode" => S::Init,
        "fmi2ExitInitializationMode" | "fmi2DoStep" => S::Complete,
        "fmi2Terminate" => S::Terminated,
        "fmi2Reset" | "fmi2SetFMUstate" => S::Instantiated, // the FMU state was taken in instantiated
        _ => state,
    }
}

#[test]
fn every_function_in_every_state() {
    let table = table();
    assert_eq!(table.len(), 31, "31 functions take an instance");
    let mut cases = 0;
    for (name, marks) in &table {
        for (col, &state) in STATES.iter().enumerate() {
            let (f, snap, bytes) = drive(state);
            if *name == "fmi2FreeInstance" {
                // void: frees in every state; where the table forbids it (fatal) it logs the illegal
                // call and frees anyway, elsewhere it logs no error.
                let errors: Vec<String> = f
                    .free()
                    .into_iter()
                    .filter(|e| e.status == fmi2Error)
                    .map(|e| e.message)
                    .collect();
                if marks[col] {
                    assert!(errors.is_empty(), "{name} in {state:?} logged {errors:?}");
                } else {
                    assert_eq!(
                        errors,
                        [format!(
                            "fmi2FreeInstance: illegal call in state {}; freeing anyway",
                            STATE_NAMES[col]
                        )],
                        "{name} in {state:?}"
                    );
                }
                cases += 1;
                continue;
            }
            let status = call(name, &f, snap, &bytes);
            let allowed = marks[col];
            let expected = if allowed {
                allowed_status(name)
            } else {
                fmi2Error
            };
            assert_eq!(status, expected, "{name} in {state:?}");
            let errors = f.errors();
            if !allowed {
                let wanted = format!("{name}: illegal call in state");
                assert!(
                    errors.iter().any(|m| m.starts_with(&wanted)),
                    "{name} in {state:?}: logged {errors:?}"
                );
            } else if expected == fmi2Error {
                assert!(
                    errors
                        .iter()
                        .any(|m| m.starts_with(name) && m.contains("not supported")),
                    "{errors:?}"
                );
            } else {
                assert!(
                    errors.is_empty(),
                    "{name} in {state:?} logged errors {errors:?}"
                );
            }
            let after = if allowed {
                next_state(name, state)
            } else {
                state
            };
            assert_eq!(probe(&f), after, "state after {name} in {state:?}");
            cases += 1;
        }
    }
    assert_eq!(cases, 31 * 7);
    println!("state-machine cases: {cases}");
}

#[test]
fn null_instance_is_rejected_by_every_function() {
    // SAFETY: NULL instance; the other pointers are valid locals.
    unsafe {
        let n = ptr::null_mut();
        let mut r = 0.0;
        let mut i = 0;
        let mut s: fmi2FMUstate = ptr::null_mut();
        let mut st = fmi2OK;
        let mut size = 0;
        let mut b = 0;
        let mut string: fmi2String = ptr::null();
        let results = [
            crate::fmi2SetDebugLogging(n, fmi2True, 0, ptr::null()),
            crate::fmi2SetupExperiment(n, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            crate::fmi2EnterInitializationMode(n),
            crate::fmi2ExitInitializationMode(n),
            crate::fmi2Terminate(n),
            crate::fmi2Reset(n),
            crate::fmi2GetReal(n, &ANGLE, 1, &mut r),
            crate::fmi2GetInteger(n, &STEPS, 1, &mut i),
            crate::fmi2GetBoolean(n, &FROZEN, 1, &mut b),
            crate::fmi2GetString(n, &LABEL, 1, &mut string),
            crate::fmi2SetReal(n, &RATE, 1, &1.0),
            crate::fmi2SetInteger(n, &FAULT, 1, &0),
            crate::fmi2SetBoolean(n, &FROZEN, 1, &0),
            crate::fmi2SetString(n, &LABEL, 1, &c"x".as_ptr()),
            crate::fmi2GetFMUstate(n, &mut s),
            crate::fmi2SetFMUstate(n, s),
            crate::fmi2FreeFMUstate(n, &mut s),
            crate::fmi2SerializedFMUstateSize(n, s, &mut size),
            crate::fmi2SerializeFMUstate(n, s, ptr::null_mut(), 0),
            crate::fmi2DeSerializeFMUstate(n, ptr::null(), 0, &mut s),
            crate::fmi2GetDirectionalDerivative(
                n,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut(),
            ),
            crate::fmi2SetRealInputDerivatives(n, ptr::null(), 0, ptr::null(), ptr::null()),
            crate::fmi2GetRealOutputDerivatives(n, ptr::null(), 0, ptr::null(), ptr::null_mut()),
            crate::fmi2DoStep(n, 0.0, 0.1, fmi2False),
            crate::fmi2CancelStep(n),
            crate::fmi2GetStatus(n, fmi2DoStepStatus, &mut st),
            crate::fmi2GetRealStatus(n, fmi2LastSuccessfulTime, &mut r),
            crate::fmi2GetIntegerStatus(n, fmi2DoStepStatus, &mut i),
            crate::fmi2GetBooleanStatus(n, fmi2Terminated, &mut b),
            crate::fmi2GetStringStatus(n, fmi2PendingStatus, &mut string),
        ];
        assert_eq!(results.len(), 30);
        assert!(results.iter().all(|s| *s == fmi2Error), "{results:?}");
        crate::fmi2FreeInstance(n); // ignored
    }
}

#[test]
fn functions_without_an_instance() {
    // SAFETY: no arguments; static strings returned.
    unsafe {
        assert_eq!(
            std::ffi::CStr::from_ptr(crate::fmi2GetVersion())
                .to_str()
                .unwrap(),
            "2.0"
        );
        assert_eq!(
            std::ffi::CStr::from_ptr(crate::fmi2GetTypesPlatform())
                .to_str()
                .unwrap(),
            "default"
        );
    }
    // fmi2Instantiate from start/end: covered by every case above; its failures in `arguments.rs`.
}
