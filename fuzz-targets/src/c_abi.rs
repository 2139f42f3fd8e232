//! The FMU C ABI: arbitrary sequences of `fmi2*` calls with arbitrary arguments — value references
//! known and unknown, array sizes, NaN and infinities, NULL pointers where the standard allows them (and
//! where it does not: the layer must refuse them), FMU states live, freed and forged, serialized
//! blobs cut, grown and flipped — against one FMU through [`fmi2::testing`]'s entry-point table. The
//! rule is the misuse tests': every call returns a status of the enumeration, never a crash, a hang or a
//! panic across the boundary. Memory errors and leaks are the sanitizers' to see (the fuzz build runs
//! under AddressSanitizer and LeakSanitizer).

use std::ffi::{c_char, CStr};
use std::ptr;

use fmi2::testing::{Api, Instance};
use fmi2::types::*;
use model_description::{ModelDescription, VariableKind};

use crate::bytes::Bytes;

/// The calls one input may make (a bound on the time one input takes).
const MAX_CALLS: usize = 200;
/// The largest array one call passes.
const MAX_ARRAY: usize = 40;

/// The FMU's value references, per C API type.
struct References {
    real: Vec<u32>,
    integer: Vec<u32>,
    boolean: Vec<u32>,
    string: Vec<u32>,
}

impl References {
    fn of(md: &ModelDescription) -> References {
        let mut r = References {
            real: Vec::new(),
            integer: Vec::new(),
            boolean: Vec::new(),
            string: Vec::new(),
        };
        for v in &md.model_variables {
            match v.kind {
                VariableKind::Real(_) => r.real.push(v.value_reference),
                VariableKind::Integer(_) | VariableKind::Enumeration(_) => {
                    r.integer.push(v.value_reference)
                }
                VariableKind::Boolean { .. } => r.boolean.push(v.value_reference),
                VariableKind::String { .. } => r.string.push(v.value_reference),
            }
        }
        r
    }
}

/// One decoded argument list: value references (mostly the FMU's own of the right type).
fn vrs(input: &mut Bytes, own: &[u32], all: &References) -> Vec<u32> {
    let n = input.u8() as usize % (MAX_ARRAY + 1);
    (0..n)
        .map(|_| match input.u8() % 8 {
            0 => input.u32(),
            1 => all
                .real
                .first()
                .copied()
                .unwrap_or(0)
                .wrapping_add(input.u8() as u32),
            _ if !own.is_empty() => own[input.u8() as usize % own.len()],
            _ => input.u16() as u32,
        })
        .collect()
}

/// NULL or the array (the standard allows NULL only with a size of 0; the layer must refuse the rest).
pub(crate) fn maybe_null<T>(input: &mut Bytes, v: &[T]) -> *const T {
    if input.u8().is_multiple_of(16) {
        ptr::null()
    } else {
        v.as_ptr()
    }
}

pub(crate) fn maybe_null_mut<T>(input: &mut Bytes, v: &mut [T]) -> *mut T {
    if input.u8().is_multiple_of(16) {
        ptr::null_mut()
    } else {
        v.as_mut_ptr()
    }
}

pub(crate) const STRINGS: [&CStr; 5] = [c"", c"label", c"%s%n%x", c"\xc3\x28 not UTF-8", c"logAll"];

/// A status of the enumeration (a synchronous FMU never says fmi2Pending).
fn check(status: fmi2Status, call: &str) -> fmi2Status {
    assert!(status.0 <= fmi2Fatal.0, "{call} returned {}", status.0);
    status
}

/// Runs one fuzz input against the FMU whose entry points are `api` and whose model description is
/// `md` (its GUID instantiates).
pub fn c_abi(api: Api, md: &ModelDescription, data: &[u8]) {
    let mut input = Bytes::new(data);
    let refs = References::of(md);
    let how = input.u8();
    let instance = match how % 8 {
        6 => {
            let foreign = Instance::try_with_logging(api, "fuzz", "{not-the-guid}", true, true);
            assert!(foreign.is_none(), "a foreign GUID was instantiated");
            return;
        }
        7 => {
            bad_instantiate(api, md, &mut input);
            return;
        }
        _ => Instance::try_with_logging(api, "fuzz", &md.guid, how & 8 != 0, true)
            .expect("the FMU's own GUID instantiates"),
    };
    let c = instance.c;
    let mut time = 0.0;
    let mut states: Vec<fmi2FMUstate> = Vec::new();
    let mut freed: Vec<fmi2FMUstate> = Vec::new();
    let mut blobs: Vec<Vec<u8>> = Vec::new();
    let mut calls = 0;
    // SAFETY (every call below): `c` is the live instance; every pointer is NULL on purpose or points
    // to a local array at least as long as the size passed with it.
    unsafe {
        while !input.is_empty() && calls < MAX_CALLS {
            calls += 1;
            match input.u8() % 24 {
                0 => {
                    let tol_defined = input.bool() as fmi2Boolean;
                    let (tol, start) = (input.f64(), input.f64());
                    let stop_defined = input.bool() as fmi2Boolean;
                    let stop = input.f64();
                    let s = (api.setup_experiment)(c, tol_defined, tol, start, stop_defined, stop);
                    if check(s, "fmi2SetupExperiment") == fmi2OK {
                        time = start;
                    }
                }
                1 => {
                    check(
                        (api.enter_initialization_mode)(c),
                        "EnterInitializationMode",
                    );
                }
                2 => {
                    check((api.exit_initialization_mode)(c), "ExitInitializationMode");
                }
                3 => {
                    check((api.terminate)(c), "fmi2Terminate");
                }
                4 => {
                    if check((api.reset)(c), "fmi2Reset") == fmi2OK {
                        time = 0.0;
                    }
                }
                5 | 6 => {
                    let t = if input.u8().is_multiple_of(4) {
                        input.f64()
                    } else {
                        time
                    };
                    let h = if input.bool() {
                        input.f64()
                    } else {
                        [0.01, 0.1, 0.001, 1.0][input.u8() as usize % 4]
                    };
                    let s = (api.do_step)(c, t, h, input.bool() as fmi2Boolean);
                    let s = check(s, "fmi2DoStep");
                    if s == fmi2OK || s == fmi2Warning {
                        time = t + h;
                    }
                }
                7 => {
                    let v = vrs(&mut input, &refs.real, &refs);
                    let mut out = vec![0.0; v.len()];
                    let (pv, po) = (
                        maybe_null(&mut input, &v),
                        maybe_null_mut(&mut input, &mut out),
                    );
                    check((api.get_real)(c, pv, v.len(), po), "fmi2GetReal");
                }
                8 | 9 => {
                    let v = vrs(&mut input, &refs.real, &refs);
                    let values: Vec<f64> = v.iter().map(|_| input.f64()).collect();
                    let (pv, px) = (maybe_null(&mut input, &v), maybe_null(&mut input, &values));
                    check((api.set_real)(c, pv, v.len(), px), "fmi2SetReal");
                }
                10 => {
                    let v = vrs(&mut input, &refs.integer, &refs);
                    let mut out = vec![0; v.len()];
                    let (pv, po) = (
                        maybe_null(&mut input, &v),
                        maybe_null_mut(&mut input, &mut out),
                    );
                    check((api.get_integer)(c, pv, v.len(), po), "fmi2GetInteger");
                }
                11 => {
                    let v = vrs(&mut input, &refs.integer, &refs);
                    let values: Vec<i32> = v
                        .iter()
                        .map(|_| match input.u8() % 3 {
                            0 => input.u32() as i32,
                            _ => i32::from(input.u8() as i8),
                        })
                        .collect();
                    let (pv, px) = (maybe_null(&mut input, &v), maybe_null(&mut input, &values));
                    check((api.set_integer)(c, pv, v.len(), px), "fmi2SetInteger");
                }
                12 => {
                    let v = vrs(&mut input, &refs.boolean, &refs);
                    let mut out = vec![7; v.len()];
                    let (pv, po) = (
                        maybe_null(&mut input, &v),
                        maybe_null_mut(&mut input, &mut out),
                    );
                    check((api.get_boolean)(c, pv, v.len(), po), "fmi2GetBoolean");
                }
                13 => {
                    let v = vrs(&mut input, &refs.boolean, &refs);
                    let values: Vec<i32> = v.iter().map(|_| i32::from(input.u8() as i8)).collect();
                    let (pv, px) = (maybe_null(&mut input, &v), maybe_null(&mut input, &values));
                    check((api.set_boolean)(c, pv, v.len(), px), "fmi2SetBoolean");
                }
                14 => {
                    let v = vrs(&mut input, &refs.string, &refs);
                    let mut out: Vec<fmi2String> = vec![ptr::null(); v.len()];
                    let (pv, po) = (
                        maybe_null(&mut input, &v),
                        maybe_null_mut(&mut input, &mut out),
                    );
                    if check((api.get_string)(c, pv, v.len(), po), "fmi2GetString") == fmi2OK {
                        for s in out.iter().filter(|s| !s.is_null()) {
                            let _ = CStr::from_ptr(*s).to_bytes().len();
                        }
                    }
                }
                15 => {
                    let v = vrs(&mut input, &refs.string, &refs);
                    let values: Vec<fmi2String> = v
                        .iter()
                        .map(|_| match input.u8() as usize % (STRINGS.len() + 1) {
                            i if i < STRINGS.len() => STRINGS[i].as_ptr(),
                            _ => ptr::null(),
                        })
                        .collect();
                    let (pv, px) = (maybe_null(&mut input, &v), maybe_null(&mut input, &values));
                    check((api.set_string)(c, pv, v.len(), px), "fmi2SetString");
                }
                16 => {
                    // Into a new state, over a live one (the standard's update), or a NULL out pointer.
                    let reuse = input.u8();
                    if reuse.is_multiple_of(16) {
                        check((api.get_fmu_state)(c, ptr::null_mut()), "GetFMUstate(NULL)");
                    } else if reuse.is_multiple_of(4) && !states.is_empty() {
                        let i = input.u8() as usize % states.len();
                        let mut s = states[i];
                        if check((api.get_fmu_state)(c, &mut s), "fmi2GetFMUstate") == fmi2OK {
                            states[i] = s;
                        }
                    } else {
                        let mut s: fmi2FMUstate = ptr::null_mut();
                        if check((api.get_fmu_state)(c, &mut s), "fmi2GetFMUstate") == fmi2OK {
                            assert!(!s.is_null(), "fmi2OK without a state");
                            states.push(s);
                        }
                    }
                }
                17 => {
                    let s = pick_state(&mut input, &states, &freed);
                    check((api.set_fmu_state)(c, s), "fmi2SetFMUstate");
                }
                18 => {
                    if input.u8().is_multiple_of(8) {
                        check(
                            (api.free_fmu_state)(c, ptr::null_mut()),
                            "FreeFMUstate(NULL)",
                        );
                        let mut none: fmi2FMUstate = ptr::null_mut();
                        check((api.free_fmu_state)(c, &mut none), "FreeFMUstate(&NULL)");
                    } else if !states.is_empty() {
                        let i = input.u8() as usize % states.len();
                        let mut s = states[i];
                        if check((api.free_fmu_state)(c, &mut s), "fmi2FreeFMUstate") == fmi2OK {
                            assert!(s.is_null(), "the freed state pointer is not set to NULL");
                            freed.push(states.swap_remove(i));
                        }
                    }
                }
                19 => {
                    let s = pick_state(&mut input, &states, &freed);
                    let mut size = usize::MAX;
                    let st = (api.serialized_fmu_state_size)(c, s, &mut size);
                    if check(st, "fmi2SerializedFMUstateSize") != fmi2OK {
                        continue;
                    }
                    assert!(size < 1 << 24, "a serialized state of {size} bytes");
                    // The buffer passed is exactly the size the call is told (shorter or longer than
                    // the state's, as the input says).
                    let told = match input.u8() % 4 {
                        0 => size.saturating_sub(1 + input.u8() as usize),
                        1 => size + input.u8() as usize,
                        _ => size,
                    };
                    let mut blob = vec![0u8; told];
                    let st =
                        (api.serialize_fmu_state)(c, s, blob.as_mut_ptr() as *mut fmi2Byte, told);
                    if check(st, "fmi2SerializeFMUstate") == fmi2OK && told == size {
                        blobs.push(blob);
                    }
                }
                20 => {
                    // A blob the FMU wrote, cut, grown or with bytes flipped; or raw input bytes.
                    let mut blob = if !blobs.is_empty() && !input.u8().is_multiple_of(4) {
                        blobs[input.u8() as usize % blobs.len()].clone()
                    } else {
                        input.frame().to_vec()
                    };
                    match input.u8() % 4 {
                        0 if !blob.is_empty() => {
                            let at = input.u16() as usize % blob.len();
                            blob[at] ^= input.u8() | 1;
                        }
                        1 => blob.truncate(input.u16() as usize % (blob.len() + 1)),
                        2 => blob.extend_from_slice(input.frame()),
                        _ => {}
                    }
                    let mut s: fmi2FMUstate = ptr::null_mut();
                    let st = (api.de_serialize_fmu_state)(
                        c,
                        blob.as_ptr() as *const fmi2Byte,
                        blob.len(),
                        &mut s,
                    );
                    if check(st, "fmi2DeSerializeFMUstate") == fmi2OK {
                        assert!(!s.is_null());
                        states.push(s);
                    }
                }
                21 => {
                    let kind = fmi2StatusKind(match input.u8() % 3 {
                        0 => input.u32(),
                        _ => u32::from(input.u8() % 4),
                    });
                    let null = input.u8().is_multiple_of(8);
                    let (mut st, mut r, mut i, mut b) = (fmi2OK, 0.0, 0, 0);
                    let mut sp: fmi2String = ptr::null();
                    let status = match input.u8() % 5 {
                        0 => {
                            (api.get_status)(c, kind, if null { ptr::null_mut() } else { &mut st })
                        }
                        1 => (api.get_real_status)(
                            c,
                            kind,
                            if null { ptr::null_mut() } else { &mut r },
                        ),
                        2 => (api.get_integer_status)(
                            c,
                            kind,
                            if null { ptr::null_mut() } else { &mut i },
                        ),
                        3 => (api.get_boolean_status)(
                            c,
                            kind,
                            if null { ptr::null_mut() } else { &mut b },
                        ),
                        _ => (api.get_string_status)(
                            c,
                            kind,
                            if null { ptr::null_mut() } else { &mut sp },
                        ),
                    };
                    if check(status, "fmi2Get*Status") == fmi2OK && !sp.is_null() {
                        let _ = CStr::from_ptr(sp).to_bytes().len();
                    }
                }
                22 => {
                    let names: Vec<String> =
                        md.log_categories.iter().map(|c| c.name.clone()).collect();
                    let n = input.u8() as usize % 6;
                    let owned: Vec<std::ffi::CString> = (0..n)
                        .map(|_| {
                            let i = input.u8() as usize;
                            match names.get(i % (names.len() + 2)) {
                                Some(name) => std::ffi::CString::new(name.as_str()).unwrap(),
                                None => std::ffi::CString::new(format!("logNope{i}")).unwrap(),
                            }
                        })
                        .collect();
                    let mut pointers: Vec<fmi2String> = owned.iter().map(|s| s.as_ptr()).collect();
                    if !pointers.is_empty() && input.u8().is_multiple_of(8) {
                        let at = input.u8() as usize % pointers.len();
                        pointers[at] = ptr::null();
                    }
                    let p = maybe_null(&mut input, &pointers);
                    let on = i32::from(input.u8() as i8);
                    check(
                        (api.set_debug_logging)(c, on, pointers.len(), p),
                        "fmi2SetDebugLogging",
                    );
                }
                _ => {
                    let v = vrs(&mut input, &refs.real, &refs);
                    let mut out = vec![0.0; v.len()];
                    let orders: Vec<i32> = v.iter().map(|_| i32::from(input.u8() as i8)).collect();
                    let s = match input.u8() % 5 {
                        0 => (api.get_directional_derivative)(
                            c,
                            v.as_ptr(),
                            v.len(),
                            v.as_ptr(),
                            v.len(),
                            out.as_ptr(),
                            out.as_mut_ptr(),
                        ),
                        1 => (api.set_real_input_derivatives)(
                            c,
                            v.as_ptr(),
                            v.len(),
                            orders.as_ptr(),
                            out.as_ptr(),
                        ),
                        2 => (api.get_real_output_derivatives)(
                            c,
                            v.as_ptr(),
                            v.len(),
                            orders.as_ptr(),
                            out.as_mut_ptr(),
                        ),
                        3 => (api.cancel_step)(c),
                        _ => {
                            let s = (api.do_step)(ptr::null_mut(), time, 0.1, 0);
                            assert_eq!(s, fmi2Error, "a call on the NULL instance");
                            s
                        }
                    };
                    check(s, "an unsupported call");
                }
            }
        }
    }
    // Whatever happened, fmi2FreeInstance (on drop) releases the instance and its unfreed states.
    drop(instance);
}

/// A live state, a freed one, NULL, or a forged address.
pub(crate) fn pick_state(
    input: &mut Bytes,
    live: &[fmi2FMUstate],
    freed: &[fmi2FMUstate],
) -> fmi2FMUstate {
    match input.u8() % 8 {
        0 => ptr::null_mut(),
        1 if !freed.is_empty() => freed[input.u8() as usize % freed.len()],
        2 => 0xdead_0000usize as fmi2FMUstate,
        _ if !live.is_empty() => live[input.u8() as usize % live.len()],
        _ => ptr::null_mut(),
    }
}

/// fmi2Instantiate with the arguments the standard forbids: NULL name, GUID or callbacks, no logger,
/// Model Exchange (which these FMUs do not provide). NULL or an instance that frees.
fn bad_instantiate(api: Api, md: &ModelDescription, input: &mut Bytes) {
    let guid = std::ffi::CString::new(md.guid.as_str()).unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    let which = input.u8();
    let name: *const c_char = if which & 1 != 0 {
        ptr::null()
    } else {
        c"bad".as_ptr()
    };
    let g: *const c_char = if which & 2 != 0 {
        ptr::null()
    } else {
        guid.as_ptr()
    };
    let cb: *const fmi2CallbackFunctions = if which & 4 != 0 {
        ptr::null()
    } else {
        &callbacks
    };
    let kind = if which & 8 != 0 {
        fmi2ModelExchange
    } else {
        fmi2CoSimulation
    };
    let location: *const c_char = if which & 16 != 0 {
        ptr::null()
    } else {
        c"file:///nowhere".as_ptr()
    };
    // SAFETY: every pointer is NULL or valid for the call; the callbacks outlive the instance.
    unsafe {
        let c = (api.instantiate)(name, kind, g, location, cb, 0, (which & 32 != 0) as i32);
        if !c.is_null() {
            (api.free_instance)(c);
        }
    }
}
