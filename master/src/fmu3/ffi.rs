//! The FMI 3.0 C types and function pointer types a co-simulation master calls (transcribed from
//! `fmi3PlatformTypes.h` and `fmi3FunctionTypes.h` of the standard). `fmi3Boolean` is C's `bool`,
//! which Rust's `bool` matches; statuses are decoded from the raw `int` an FMU may return.
#![allow(non_camel_case_types)]

use std::ffi::{c_char, c_int, c_void};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3String = *const c_char;
pub type fmi3Binary = *const u8;
/// `fmi3Status` as the FMU returned it: 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal.
pub type fmi3StatusRaw = c_int;

/// The name of a status for messages and the call log (`fmi3OK`, ...; anything else is reported as
/// what it is, and treated as fmi3Fatal).
pub fn status_name(raw: fmi3StatusRaw) -> &'static str {
    match raw {
        0 => "fmi3OK",
        1 => "fmi3Warning",
        2 => "fmi3Discard",
        3 => "fmi3Error",
        4 => "fmi3Fatal",
        _ => "fmi3Status(?)",
    }
}

pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3StatusRaw, fmi3String, fmi3String)>;
/// Passed as NULL: this master asks for no intermediate updates.
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(fmi3InstanceEnvironment, f64, bool, bool, bool, bool, *mut bool, *mut f64),
>;

pub type fmi3GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi3SetDebugLoggingTYPE =
    unsafe extern "C" fn(fmi3Instance, bool, usize, *const fmi3String) -> fmi3StatusRaw;
pub type fmi3InstantiateCoSimulationTYPE = unsafe extern "C" fn(
    fmi3String,
    fmi3String,
    fmi3String,
    bool,
    bool,
    bool,
    bool,
    *const fmi3ValueReference,
    usize,
    fmi3InstanceEnvironment,
    fmi3LogMessageCallback,
    fmi3IntermediateUpdateCallback,
) -> fmi3Instance;
pub type fmi3FreeInstanceTYPE = unsafe extern "C" fn(fmi3Instance);
pub type fmi3EnterInitializationModeTYPE =
    unsafe extern "C" fn(fmi3Instance, bool, f64, f64, bool, f64) -> fmi3StatusRaw;
pub type fmi3InstanceFnTYPE = unsafe extern "C" fn(fmi3Instance) -> fmi3StatusRaw;
/// `fmi3Get<Type>` of the numeric types and Boolean: instance, vrs, nvr, values, nValues.
pub type fmi3GetTYPE<T> = unsafe extern "C" fn(
    fmi3Instance,
    *const fmi3ValueReference,
    usize,
    *mut T,
    usize,
) -> fmi3StatusRaw;
/// `fmi3Set<Type>` of the numeric types and Boolean.
pub type fmi3SetTYPE<T> = unsafe extern "C" fn(
    fmi3Instance,
    *const fmi3ValueReference,
    usize,
    *const T,
    usize,
) -> fmi3StatusRaw;
pub type fmi3GetBinaryTYPE = unsafe extern "C" fn(
    fmi3Instance,
    *const fmi3ValueReference,
    usize,
    *mut usize,
    *mut fmi3Binary,
    usize,
) -> fmi3StatusRaw;
pub type fmi3SetBinaryTYPE = unsafe extern "C" fn(
    fmi3Instance,
    *const fmi3ValueReference,
    usize,
    *const usize,
    *const fmi3Binary,
    usize,
) -> fmi3StatusRaw;
pub type fmi3DoStepTYPE = unsafe extern "C" fn(
    fmi3Instance,
    f64,
    f64,
    bool,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut f64,
) -> fmi3StatusRaw;
pub type fmi3GetFMUStateTYPE =
    unsafe extern "C" fn(fmi3Instance, *mut fmi3FMUState) -> fmi3StatusRaw;
pub type fmi3SetFMUStateTYPE = unsafe extern "C" fn(fmi3Instance, fmi3FMUState) -> fmi3StatusRaw;
