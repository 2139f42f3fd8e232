//! The FMU's FMI 3.0 C ABI: arbitrary sequences of `fmi3*` calls with arbitrary arguments — value
//! references of arrays and scalars, element references that are not variables, unknown ones, `nValues`
//! right and wrong, NaN and infinities, NULL pointers, FMU states live, freed and forged, serialized
//! blobs cut, grown and flipped (FMI 2.0 ones too), calls of interfaces the FMU does not offer — against one
//! FMU through [`fmi3::testing`]'s entry-point table. The rule is that of the FMI 2.0 target
//! ([`mod@crate::c_abi`]): every call returns a status of the enumeration, never a crash, a hang or a panic
//! across the boundary; a successful fmi3DoStep reports its lastSuccessfulTime and never asks to terminate.

use std::ffi::{c_char, CString};
use std::ptr;

use fmi3::testing::{Api, Instance};
use fmi3::types::*;
use model_description::fmi3::{ModelDescription, VariableKind};

use crate::bytes::Bytes;
// The argument pickers of the FMI 2.0 target (an FMU state is a `void*` in both APIs).
use crate::c_abi::{maybe_null, maybe_null_mut, pick_state, STRINGS};

const MAX_CALLS: usize = 200;
/// The largest list of value references one call passes.
const MAX_ARRAY: usize = 12;

/// The FMU's variables: (value reference, number of values), per function family.
#[derive(Default)]
struct References {
    float64: Vec<(u32, usize)>,
    int32: Vec<(u32, usize)>,
    int64: Vec<(u32, usize)>,
    all: Vec<(u32, usize)>,
}

impl References {
    fn of(md: &ModelDescription) -> References {
        let mut r = References::default();
        for v in &md.model_variables {
            let n: usize = v
                .dimensions
                .iter()
                .map(|d| d.start.unwrap_or(1) as usize)
                .product();
            let entry = (v.value_reference, n);
            match v.kind {
                VariableKind::Float64(_) => r.float64.push(entry),
                VariableKind::Int32(_) => r.int32.push(entry),
                VariableKind::Enumeration(_) | VariableKind::Int64(_) => r.int64.push(entry),
                _ => {}
            }
            r.all.push(entry);
        }
        r
    }
}

/// Value references (mostly the FMU's own of the family, sometimes an array element, any variable or a
/// number) and the `nValues` to pass: their total size, or off by a little.
fn vrs(input: &mut Bytes, own: &[(u32, usize)], all: &[(u32, usize)]) -> (Vec<u32>, usize) {
    let n = input.u8() as usize % (MAX_ARRAY + 1);
    let mut total = 0;
    let v = (0..n)
        .map(|_| match input.u8() % 8 {
            0 => input.u32(),
            1 if !all.is_empty() => {
                let (vr, len) = all[input.u8() as usize % all.len()];
                total += len;
                vr.wrapping_add(input.u8() as u32 % 3)
            }
            _ if !own.is_empty() => {
                let (vr, len) = own[input.u8() as usize % own.len()];
                total += len;
                vr
            }
            _ => input.u16() as u32,
        })
        .collect();
    let n_values = match input.u8() % 8 {
        0 => total.saturating_sub(1),
        1 => total + 1,
        2 => input.u8() as usize,
        _ => total,
    };
    (v, n_values.min(4096))
}

/// A status of the enumeration.
fn check(status: fmi3Status, call: &str) -> fmi3Status {
    assert!(status.0 <= fmi3Fatal.0, "{call} returned {}", status.0);
    status
}

/// Runs one fuzz input against the FMU whose FMI 3.0 entry points are `api` and whose FMI 3.0 model
/// description is `md` (its instantiationToken instantiates).
pub fn c_abi3(api: Api, md: &ModelDescription, fmi2_state: &[u8], data: &[u8]) {
    let mut input = Bytes::new(data);
    let refs = References::of(md);
    let how = input.u8();
    let instance = match how % 8 {
        6 => {
            let foreign = Instance::try_new(api, "fuzz", "{not-the-token}", true);
            assert!(
                foreign.is_err(),
                "a foreign instantiationToken was instantiated"
            );
            return;
        }
        7 => {
            bad_instantiate(api, md, &mut input);
            return;
        }
        _ => Instance::try_new(api, "fuzz", &md.instantiation_token, how & 8 != 0)
            .unwrap_or_else(|e| panic!("the FMU's own token instantiates: {e:?}")),
    };
    let c = instance.c;
    let mut time = 0.0;
    let mut states: Vec<fmi3FMUState> = Vec::new();
    let mut freed: Vec<fmi3FMUState> = Vec::new();
    let mut blobs: Vec<Vec<u8>> = vec![fmi2_state.to_vec()];
    let mut calls = 0;
    // SAFETY (every call below): `c` is the live instance; every pointer is NULL on purpose or points to a
    // local array at least as long as the size passed with it.
    unsafe {
        while !input.is_empty() && calls < MAX_CALLS {
            calls += 1;
            match input.u8() % 22 {
                0 => {
                    let tol_defined = input.bool();
                    let (tol, start) = (input.f64(), input.f64());
                    let stop_defined = input.bool();
                    let stop = input.f64();
                    let s = (api.enter_initialization_mode)(
                        c,
                        tol_defined,
                        tol,
                        start,
                        stop_defined,
                        stop,
                    );
                    if check(s, "fmi3EnterInitializationMode") == fmi3OK {
                        time = start;
                    }
                }
                1 => {
                    check(
                        (api.exit_initialization_mode)(c),
                        "fmi3ExitInitializationMode",
                    );
                }
                2 => {
                    check((api.terminate)(c), "fmi3Terminate");
                }
                3 => {
                    if check((api.reset)(c), "fmi3Reset") == fmi3OK {
                        time = 0.0;
                    }
                }
                4 | 5 => {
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
                    let (mut event, mut terminate, mut early, mut last) =
                        (true, true, true, f64::NAN);
                    let null = input.u8() % 16;
                    let s = (api.do_step)(
                        c,
                        t,
                        h,
                        input.bool(),
                        if null == 0 {
                            ptr::null_mut()
                        } else {
                            &mut event
                        },
                        if null == 1 {
                            ptr::null_mut()
                        } else {
                            &mut terminate
                        },
                        if null == 2 {
                            ptr::null_mut()
                        } else {
                            &mut early
                        },
                        if null == 3 {
                            ptr::null_mut()
                        } else {
                            &mut last
                        },
                    );
                    let s = check(s, "fmi3DoStep");
                    if s == fmi3OK || s == fmi3Warning {
                        assert!(!event && !terminate && !early, "fmi3DoStep out-arguments");
                        assert_eq!(last.to_bits(), (t + h).to_bits(), "lastSuccessfulTime");
                        time = t + h;
                    }
                }
                6 => {
                    let (v, n) = vrs(&mut input, &refs.float64, &refs.all);
                    let mut out = vec![0.0; n];
                    let (pv, po) = (
                        maybe_null(&mut input, &v),
                        maybe_null_mut(&mut input, &mut out),
                    );
                    check((api.get_float64)(c, pv, v.len(), po, n), "fmi3GetFloat64");
                }
                7 | 8 => {
                    let (v, n) = vrs(&mut input, &refs.float64, &refs.all);
                    let values: Vec<f64> = (0..n).map(|_| input.f64()).collect();
                    let (pv, px) = (maybe_null(&mut input, &v), maybe_null(&mut input, &values));
                    check((api.set_float64)(c, pv, v.len(), px, n), "fmi3SetFloat64");
                }
                9 => {
                    let (v, n) = vrs(&mut input, &refs.int32, &refs.all);
                    if input.bool() {
                        let mut out = vec![0; n];
                        let (pv, po) = (
                            maybe_null(&mut input, &v),
                            maybe_null_mut(&mut input, &mut out),
                        );
                        check((api.get_int32)(c, pv, v.len(), po, n), "fmi3GetInt32");
                    } else {
                        let values: Vec<i32> =
                            (0..n).map(|_| i32::from(input.u8() as i8)).collect();
                        let (pv, px) =
                            (maybe_null(&mut input, &v), maybe_null(&mut input, &values));
                        check((api.set_int32)(c, pv, v.len(), px, n), "fmi3SetInt32");
                    }
                }
                10 => {
                    let (v, n) = vrs(&mut input, &refs.int64, &refs.all);
                    if input.bool() {
                        let mut out = vec![0; n];
                        let (pv, po) = (
                            maybe_null(&mut input, &v),
                            maybe_null_mut(&mut input, &mut out),
                        );
                        check((api.get_int64)(c, pv, v.len(), po, n), "fmi3GetInt64");
                    } else {
                        let values: Vec<i64> = (0..n)
                            .map(|_| match input.u8() % 3 {
                                0 => i64::from(input.u32()) << 16,
                                _ => i64::from(input.u8() as i8),
                            })
                            .collect();
                        let (pv, px) =
                            (maybe_null(&mut input, &v), maybe_null(&mut input, &values));
                        check((api.set_int64)(c, pv, v.len(), px, n), "fmi3SetInt64");
                    }
                }
                11 => {
                    // Booleans and strings: this FMU has none, every reference must be refused.
                    let (v, n) = vrs(&mut input, &[], &refs.all);
                    let s = match input.u8() % 4 {
                        0 => {
                            let mut out = vec![false; n];
                            (api.get_boolean)(
                                c,
                                maybe_null(&mut input, &v),
                                v.len(),
                                maybe_null_mut(&mut input, &mut out),
                                n,
                            )
                        }
                        1 => {
                            // Bytes other than 0 and 1, as a C caller may pass in a `bool` array.
                            let raw: Vec<u8> = (0..n).map(|_| input.u8()).collect();
                            (api.set_boolean)(
                                c,
                                maybe_null(&mut input, &v),
                                v.len(),
                                maybe_null(&mut input, &raw).cast(),
                                n,
                            )
                        }
                        2 => {
                            let mut out: Vec<fmi3String> = vec![ptr::null(); n];
                            (api.get_string)(
                                c,
                                maybe_null(&mut input, &v),
                                v.len(),
                                maybe_null_mut(&mut input, &mut out),
                                n,
                            )
                        }
                        _ => {
                            let values: Vec<fmi3String> = (0..n)
                                .map(|_| match input.u8() as usize % (STRINGS.len() + 1) {
                                    i if i < STRINGS.len() => STRINGS[i].as_ptr(),
                                    _ => ptr::null(),
                                })
                                .collect();
                            (api.set_string)(
                                c,
                                maybe_null(&mut input, &v),
                                v.len(),
                                maybe_null(&mut input, &values),
                                n,
                            )
                        }
                    };
                    check(s, "fmi3Get/SetBoolean/String");
                }
                12 => {
                    // The types without variables.
                    let (v, n) = vrs(&mut input, &[], &refs.all);
                    let s = match input.u8() % 4 {
                        0 => {
                            let mut out = vec![0f32; n];
                            (api.get_float32)(
                                c,
                                maybe_null(&mut input, &v),
                                v.len(),
                                maybe_null_mut(&mut input, &mut out),
                                n,
                            )
                        }
                        1 => {
                            let values = vec![7u8; n];
                            (api.set_uint8)(
                                c,
                                maybe_null(&mut input, &v),
                                v.len(),
                                maybe_null(&mut input, &values),
                                n,
                            )
                        }
                        2 => {
                            let mut sizes = vec![0usize; n];
                            let mut out: Vec<fmi3Binary> = vec![ptr::null(); n];
                            (api.get_binary)(
                                c,
                                maybe_null(&mut input, &v),
                                v.len(),
                                maybe_null_mut(&mut input, &mut sizes),
                                maybe_null_mut(&mut input, &mut out),
                                n,
                            )
                        }
                        _ => {
                            let clocks = vec![true; v.len()];
                            (api.set_clock)(
                                c,
                                maybe_null(&mut input, &v),
                                v.len(),
                                maybe_null(&mut input, &clocks),
                            )
                        }
                    };
                    check(s, "a getter/setter of a type without variables");
                }
                13 => {
                    let vr = match input.u8() % 4 {
                        0 => input.u32(),
                        _ if !refs.all.is_empty() => {
                            refs.all[input.u8() as usize % refs.all.len()].0
                        }
                        _ => 0,
                    };
                    let mut n = usize::MAX;
                    let s = (api.get_number_of_variable_dependencies)(
                        c,
                        vr,
                        if input.u8().is_multiple_of(16) {
                            ptr::null_mut()
                        } else {
                            &mut n
                        },
                    );
                    if check(s, "fmi3GetNumberOfVariableDependencies") == fmi3OK {
                        assert!(n < 1 << 16, "{n} dependencies");
                        let told = match input.u8() % 4 {
                            0 => n.saturating_sub(1),
                            1 => n + 1,
                            _ => n,
                        };
                        let (mut a, mut b, mut e) =
                            (vec![0usize; told], vec![0u32; told], vec![0usize; told]);
                        let mut k = vec![fmi3Independent; told];
                        let s = (api.get_variable_dependencies)(
                            c,
                            vr,
                            maybe_null_mut(&mut input, &mut a),
                            b.as_mut_ptr(),
                            e.as_mut_ptr(),
                            k.as_mut_ptr(),
                            told,
                        );
                        check(s, "fmi3GetVariableDependencies");
                    }
                }
                14 => {
                    let reuse = input.u8();
                    if reuse.is_multiple_of(16) {
                        check((api.get_fmu_state)(c, ptr::null_mut()), "GetFMUState(NULL)");
                    } else if reuse.is_multiple_of(4) && !states.is_empty() {
                        let i = input.u8() as usize % states.len();
                        let mut s = states[i];
                        if check((api.get_fmu_state)(c, &mut s), "fmi3GetFMUState") == fmi3OK {
                            states[i] = s;
                        }
                    } else {
                        let mut s: fmi3FMUState = ptr::null_mut();
                        if check((api.get_fmu_state)(c, &mut s), "fmi3GetFMUState") == fmi3OK {
                            assert!(!s.is_null(), "fmi3OK without a state");
                            states.push(s);
                        }
                    }
                }
                15 => {
                    let s = pick_state(&mut input, &states, &freed);
                    check((api.set_fmu_state)(c, s), "fmi3SetFMUState");
                }
                16 => {
                    if input.u8().is_multiple_of(8) {
                        check(
                            (api.free_fmu_state)(c, ptr::null_mut()),
                            "FreeFMUState(NULL)",
                        );
                        let mut none: fmi3FMUState = ptr::null_mut();
                        check((api.free_fmu_state)(c, &mut none), "FreeFMUState(&NULL)");
                    } else if !states.is_empty() {
                        let i = input.u8() as usize % states.len();
                        let mut s = states[i];
                        if check((api.free_fmu_state)(c, &mut s), "fmi3FreeFMUState") == fmi3OK {
                            assert!(s.is_null(), "the freed state pointer is not set to NULL");
                            freed.push(states.swap_remove(i));
                        }
                    }
                }
                17 => {
                    let s = pick_state(&mut input, &states, &freed);
                    let mut size = usize::MAX;
                    if check(
                        (api.serialized_fmu_state_size)(c, s, &mut size),
                        "fmi3SerializedFMUStateSize",
                    ) != fmi3OK
                    {
                        continue;
                    }
                    assert!(size < 1 << 24, "a serialized state of {size} bytes");
                    let told = match input.u8() % 4 {
                        0 => size.saturating_sub(1 + input.u8() as usize),
                        1 => size + input.u8() as usize,
                        _ => size,
                    };
                    let mut blob = vec![0u8; told];
                    let st = (api.serialize_fmu_state)(c, s, blob.as_mut_ptr(), told);
                    if check(st, "fmi3SerializeFMUState") == fmi3OK && told == size {
                        blobs.push(blob);
                    }
                }
                18 => {
                    let mut blob = if !input.u8().is_multiple_of(4) {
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
                    let mut s: fmi3FMUState = ptr::null_mut();
                    let st = (api.deserialize_fmu_state)(c, blob.as_ptr(), blob.len(), &mut s);
                    if check(st, "fmi3DeserializeFMUState") == fmi3OK {
                        assert!(!s.is_null());
                        states.push(s);
                    }
                }
                19 => {
                    let names: Vec<String> =
                        md.log_categories.iter().map(|c| c.name.clone()).collect();
                    let n = input.u8() as usize % 6;
                    let owned: Vec<CString> = (0..n)
                        .map(|_| {
                            let i = input.u8() as usize;
                            match names.get(i % (names.len() + 2)) {
                                Some(name) => CString::new(name.as_str()).unwrap(),
                                None => CString::new(format!("logNope{i}")).unwrap(),
                            }
                        })
                        .collect();
                    let mut pointers: Vec<fmi3String> = owned.iter().map(|s| s.as_ptr()).collect();
                    if !pointers.is_empty() && input.u8().is_multiple_of(8) {
                        let at = input.u8() as usize % pointers.len();
                        pointers[at] = ptr::null();
                    }
                    let p = maybe_null(&mut input, &pointers);
                    check(
                        (api.set_debug_logging)(c, input.bool(), pointers.len(), p),
                        "fmi3SetDebugLogging",
                    );
                }
                _ => {
                    let (v, _) = vrs(&mut input, &refs.float64, &refs.all);
                    let mut out = vec![0.0; v.len()];
                    let s = match input.u8() % 5 {
                        0 => (api.enter_event_mode)(c),
                        1 => (api.enter_step_mode)(c),
                        2 => (api.get_directional_derivative)(
                            c,
                            v.as_ptr(),
                            v.len(),
                            v.as_ptr(),
                            v.len(),
                            out.as_ptr(),
                            out.len(),
                            out.as_mut_ptr(),
                            out.len(),
                        ),
                        3 => (api.set_time)(c, input.f64()),
                        _ => {
                            let s = (api.get_float64)(
                                ptr::null_mut(),
                                v.as_ptr(),
                                v.len(),
                                out.as_mut_ptr(),
                                out.len(),
                            );
                            assert_eq!(s, fmi3Error, "a call on the NULL instance");
                            s
                        }
                    };
                    assert_eq!(
                        check(s, "an unsupported call"),
                        fmi3Error,
                        "an unsupported call succeeded"
                    );
                }
            }
        }
    }
    drop(instance);
}

/// fmi3InstantiateCoSimulation with what the FMU must refuse: NULL name or token, Event Mode, required
/// intermediate variables; no logger; fmi3InstantiateModelExchange. NULL or an instance that frees.
fn bad_instantiate(api: Api, md: &ModelDescription, input: &mut Bytes) {
    let token = CString::new(md.instantiation_token.as_str()).unwrap();
    let which = input.u8();
    let name: *const c_char = if which & 1 != 0 {
        ptr::null()
    } else {
        c"bad".as_ptr()
    };
    let t: *const c_char = if which & 2 != 0 {
        ptr::null()
    } else {
        token.as_ptr()
    };
    let required = [input.u32()];
    let n_required = usize::from(which & 4 != 0);
    let path: *const c_char = if which & 8 != 0 {
        ptr::null()
    } else {
        c"/nowhere/".as_ptr()
    };
    // SAFETY: every pointer is NULL or valid for the call.
    unsafe {
        let c = if which & 64 != 0 {
            (api.instantiate_model_exchange)(name, t, path, false, true, ptr::null_mut(), None)
        } else {
            (api.instantiate)(
                name,
                t,
                path,
                false,
                which & 32 != 0,
                which & 16 != 0,
                false,
                required.as_ptr(),
                n_required,
                ptr::null_mut(),
                None,
                None,
            )
        };
        let must_fail = which & (1 | 2 | 4 | 16 | 64) != 0;
        assert!(
            !must_fail || c.is_null(),
            "instantiated with bad arguments ({which:#x})"
        );
        if !c.is_null() {
            (api.free_instance)(c);
        }
    }
}

/// A serialized FMI 2.0 FMU state of the same FMU (its `fmi2*` API), which the FMI 3.0 interface must
/// refuse: a blob the FMI 3.0 target starts from.
pub fn fmi2_state(api: fmi2::testing::Api, guid: &str) -> Vec<u8> {
    let f = fmi2::testing::Instance::new(api, "fmi2", guid);
    f.initialize();
    f.serialize(f.get_state())
}
