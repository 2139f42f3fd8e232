//! Driving an exported FMU through its C ABI in its crate's tests, as an importer calls it (feature
//! `testing`): the entry points the harness needs, as a table ([`api!`](crate::api) fills it from an FMU
//! crate's `fmi2*` functions), a logger that keeps the messages, and an instance freed on drop.
//! The tests call further entry points directly, as `fmu_crate::fmi2Xxx`.

// 34 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

use crate::types::*;

/// Every co-simulation entry point, by the standard's function types ([`Instance`] calls some, the
/// tests and the C-ABI fuzz target call the rest).
#[derive(Clone, Copy)]
pub struct Api {
    pub instantiate: fmi2InstantiateTYPE,
    pub free_instance: fmi2FreeInstanceTYPE,
    pub set_debug_logging: fmi2SetDebugLoggingTYPE,
    pub setup_experiment: fmi2SetupExperimentTYPE,
    pub enter_initialization_mode: fmi2EnterInitializationModeTYPE,
    pub exit_initialization_mode: fmi2ExitInitializationModeTYPE,
    pub get_real: fmi2GetRealTYPE,
    pub set_real: fmi2SetRealTYPE,
    pub set_integer: fmi2SetIntegerTYPE,
    pub do_step: fmi2DoStepTYPE,
    pub get_fmu_state: fmi2GetFMUstateTYPE,
    pub set_fmu_state: fmi2SetFMUstateTYPE,
    pub serialized_fmu_state_size: fmi2SerializedFMUstateSizeTYPE,
    pub serialize_fmu_state: fmi2SerializeFMUstateTYPE,
    pub de_serialize_fmu_state: fmi2DeSerializeFMUstateTYPE,
    pub terminate: fmi2TerminateTYPE,
    pub reset: fmi2ResetTYPE,
    pub get_integer: fmi2GetIntegerTYPE,
    pub get_boolean: fmi2GetBooleanTYPE,
    pub get_string: fmi2GetStringTYPE,
    pub set_boolean: fmi2SetBooleanTYPE,
    pub set_string: fmi2SetStringTYPE,
    pub free_fmu_state: fmi2FreeFMUstateTYPE,
    pub get_directional_derivative: fmi2GetDirectionalDerivativeTYPE,
    pub set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE,
    pub get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE,
    pub cancel_step: fmi2CancelStepTYPE,
    pub get_status: fmi2GetStatusTYPE,
    pub get_real_status: fmi2GetRealStatusTYPE,
    pub get_integer_status: fmi2GetIntegerStatusTYPE,
    pub get_boolean_status: fmi2GetBooleanStatusTYPE,
    pub get_string_status: fmi2GetStringStatusTYPE,
}

/// The [`Api`] of an FMU crate (the crate's name, which has invoked [`crate::export_fmu!`]).
#[macro_export]
macro_rules! api {
    ($fmu:ident) => {
        $crate::testing::Api {
            instantiate: $fmu::fmi2Instantiate,
            free_instance: $fmu::fmi2FreeInstance,
            set_debug_logging: $fmu::fmi2SetDebugLogging,
            setup_experiment: $fmu::fmi2SetupExperiment,
            enter_initialization_mode: $fmu::fmi2EnterInitializationMode,
            exit_initialization_mode: $fmu::fmi2ExitInitializationMode,
            get_real: $fmu::fmi2GetReal,
            set_real: $fmu::fmi2SetReal,
            set_integer: $fmu::fmi2SetInteger,
            do_step: $fmu::fmi2DoStep,
            get_fmu_state: $fmu::fmi2GetFMUstate,
            set_fmu_state: $fmu::fmi2SetFMUstate,
            serialized_fmu_state_size: $fmu::fmi2SerializedFMUstateSize,
            serialize_fmu_state: $fmu::fmi2SerializeFMUstate,
            de_serialize_fmu_state: $fmu::fmi2DeSerializeFMUstate,
            terminate: $fmu::fmi2Terminate,
            reset: $fmu::fmi2Reset,
            get_integer: $fmu::fmi2GetInteger,
            get_boolean: $fmu::fmi2GetBoolean,
            get_string: $fmu::fmi2GetString,
            set_boolean: $fmu::fmi2SetBoolean,
            set_string: $fmu::fmi2SetString,
            free_fmu_state: $fmu::fmi2FreeFMUstate,
            get_directional_derivative: $fmu::fmi2GetDirectionalDerivative,
            set_real_input_derivatives: $fmu::fmi2SetRealInputDerivatives,
            get_real_output_derivatives: $fmu::fmi2GetRealOutputDerivatives,
            cancel_step: $fmu::fmi2CancelStep,
            get_status: $fmu::fmi2GetStatus,
            get_real_status: $fmu::fmi2GetRealStatus,
            get_integer_status: $fmu::fmi2GetIntegerStatus,
            get_boolean_status: $fmu::fmi2GetBooleanStatus,
            get_string_status: $fmu::fmi2GetStringStatus,
        }
    };
}

/// The messages an instance logged, in order (none kept when `discard`: a master that formats and drops
/// them, as OMSimulator does, for benchmarks).
#[derive(Default)]
struct Log {
    messages: Mutex<Vec<String>>,
    discard: bool,
}

/// The layer calls the logger as `(env, name, status, category, "%s", message)`; on x86-64 / AArch64 Linux a
/// non-variadic function with six pointer/integer arguments receives that call unchanged.
unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    _status: fmi2Status,
    _category: fmi2String,
    _format: fmi2String,
    message: *const c_char,
) {
    // SAFETY: env is the &Log registered by `Instance::new`; message is NUL-terminated for this call.
    unsafe {
        let log = &*(env as *const Log);
        let text = CStr::from_ptr(message).to_string_lossy();
        if !log.discard {
            log.messages.lock().unwrap().push(text.into_owned());
        }
    }
}

#[cfg(not(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
)))]
compile_error!("the test logger relies on the Linux x86-64/AArch64 calling convention");

type Logger6 = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);

/// One co-simulation instance, with `loggingOn = fmi2True` (and no fmi2SetDebugLogging), freed on drop.
pub struct Instance {
    pub api: Api,
    /// The component, for calls the harness does not wrap.
    pub c: fmi2Component,
    log: Box<Log>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Instance {
    /// `fmi2Instantiate(name, fmi2CoSimulation, guid, "file:///tmp/resources", …)`; panics if it fails.
    pub fn new(api: Api, name: &str, guid: &str) -> Instance {
        Self::with_logging(api, name, guid, true, false)
    }

    /// An instance instantiated with `logging_on`; with `discard` its logger reads every message and
    /// keeps none (a master that drops what it is sent, for benchmarks).
    pub fn with_logging(
        api: Api,
        name: &str,
        guid: &str,
        logging_on: bool,
        discard: bool,
    ) -> Instance {
        Self::try_with_logging(api, name, guid, logging_on, discard)
            .expect("fmi2Instantiate failed")
    }

    /// [`Instance::with_logging`], or `None` when fmi2Instantiate returns NULL (a foreign GUID, say).
    pub fn try_with_logging(
        api: Api,
        name: &str,
        guid: &str,
        logging_on: bool,
        discard: bool,
    ) -> Option<Instance> {
        let log = Box::new(Log {
            messages: Mutex::new(Vec::new()),
            discard,
        });
        // SAFETY: same size and, for the calls the layer makes, the same ABI (see `logger`).
        let variadic = unsafe {
            std::mem::transmute::<
                Logger6,
                unsafe extern "C" fn(
                    fmi2ComponentEnvironment,
                    fmi2String,
                    fmi2Status,
                    fmi2String,
                    fmi2String,
                    ...
                ),
            >(logger)
        };
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(variadic),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const Log as *mut c_void,
        });
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                c"file:///tmp/resources".as_ptr(),
                &*callbacks,
                fmi2False,
                if logging_on { fmi2True } else { fmi2False },
            )
        };
        (!c.is_null()).then_some(Instance {
            api,
            c,
            log,
            _callbacks: callbacks,
        })
    }

    /// The messages logged so far (none if the logger discards them).
    pub fn messages(&self) -> Vec<String> {
        self.log.messages.lock().unwrap().clone()
    }

    /// fmi2SetDebugLogging(on, categories).
    pub fn debug_logging(&self, on: bool, categories: &[&str]) -> fmi2Status {
        let names: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let pointers: Vec<fmi2String> = names.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live instance; `pointers` holds valid strings for the call.
        unsafe {
            (self.api.set_debug_logging)(
                self.c,
                if on { fmi2True } else { fmi2False },
                pointers.len(),
                pointers.as_ptr(),
            )
        }
    }

    /// fmi2SetReal of one value.
    pub fn set(&self, vr: u32, v: f64) -> fmi2Status {
        // SAFETY: live instance, one value.
        unsafe { (self.api.set_real)(self.c, &vr, 1, &v) }
    }

    /// fmi2SetInteger of one value.
    pub fn set_int(&self, vr: u32, v: i32) -> fmi2Status {
        // SAFETY: live instance, one value.
        unsafe { (self.api.set_integer)(self.c, &vr, 1, &v) }
    }

    /// fmi2SetReal of `values` to `first`, `first + 1`, …
    pub fn set_all_status(&self, first: u32, values: &[f64]) -> fmi2Status {
        let vrs: Vec<u32> = (first..first + values.len() as u32).collect();
        // SAFETY: live instance, arrays of equal length.
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// [`Instance::set_all_status`], which must succeed.
    pub fn set_all(&self, first: u32, values: &[f64]) {
        assert_eq!(
            self.set_all_status(first, values),
            fmi2OK,
            "{}",
            self.last_message()
        );
    }

    /// fmi2GetReal of `first`, `first + 1`, … (`n` values), which must succeed.
    pub fn get(&self, first: u32, n: usize) -> Vec<f64> {
        let vrs: Vec<u32> = (first..first + n as u32).collect();
        self.get_list(&vrs)
    }

    /// fmi2GetReal of `vrs` in one call, which must succeed.
    pub fn get_list(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: `self.c` is the live instance `new` created (freed only on drop); `vrs` and `out`
        // both hold vrs.len() elements.
        let status =
            unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        assert_eq!(status, fmi2OK, "{}", self.last_message());
        out
    }

    /// fmi2SetupExperiment(start 0, no tolerance, no stop time) and fmi2EnterInitializationMode.
    pub fn enter_initialization(&self) {
        // SAFETY: live instance.
        unsafe {
            assert_eq!(
                (self.api.setup_experiment)(self.c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
                fmi2OK
            );
            assert_eq!((self.api.enter_initialization_mode)(self.c), fmi2OK);
        }
    }

    pub fn exit_initialization(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }

    /// Setup, enter and exit initialization, which must succeed.
    pub fn initialize(&self) {
        self.enter_initialization();
        assert_eq!(
            self.exit_initialization(),
            fmi2OK,
            "{}",
            self.last_message()
        );
    }

    /// fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true).
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api.do_step)(self.c, t, h, fmi2True) }
    }

    /// `steps` communication steps of `h` from `t0`, each as a master makes it: fmi2SetReal of `inputs` to
    /// `input_first`…, fmi2DoStep, fmi2GetReal of `n_outputs` values from `output_first`. Every call must
    /// succeed; returns the last outputs (for benchmarks and long-run tests).
    pub fn run_steps(
        &self,
        (input_first, inputs): (u32, &[f64]),
        (output_first, n_outputs): (u32, usize),
        t0: f64,
        h: f64,
        steps: usize,
    ) -> Vec<f64> {
        let in_vrs: Vec<u32> = (input_first..input_first + inputs.len() as u32).collect();
        let out_vrs: Vec<u32> = (output_first..output_first + n_outputs as u32).collect();
        let mut out = vec![f64::NAN; n_outputs];
        for k in 0..steps {
            // SAFETY: live instance, arrays of equal length.
            unsafe {
                let set =
                    (self.api.set_real)(self.c, in_vrs.as_ptr(), inputs.len(), inputs.as_ptr());
                let step = (self.api.do_step)(self.c, t0 + k as f64 * h, h, fmi2True);
                let get =
                    (self.api.get_real)(self.c, out_vrs.as_ptr(), n_outputs, out.as_mut_ptr());
                assert!(
                    set == fmi2OK && step == fmi2OK && get == fmi2OK,
                    "step {k}: {}",
                    self.last_message()
                );
            }
        }
        out
    }

    /// fmi2GetFMUstate into a new state (owned by the instance), which must succeed.
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: live instance; the state pointer is written by the call.
        let status = unsafe { (self.api.get_fmu_state)(self.c, &mut state) };
        assert_eq!(status, fmi2OK, "{}", self.last_message());
        state
    }

    /// fmi2SetFMUstate.
    // Not `unsafe`: the layer looks a state up among those it handed out before it touches it.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        // SAFETY: live instance; the layer checks that it owns `state`.
        unsafe { (self.api.set_fmu_state)(self.c, state) }
    }

    /// fmi2SerializedFMUstateSize and fmi2SerializeFMUstate of `state`, which must succeed.
    // Not `unsafe`: the layer looks a state up among those it handed out before it touches it.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&self, state: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0;
        // SAFETY: live instance; the buffer has the size the FMU asked for.
        unsafe {
            assert_eq!(
                (self.api.serialized_fmu_state_size)(self.c, state, &mut size),
                fmi2OK
            );
            let mut bytes = vec![0 as fmi2Byte; size];
            assert_eq!(
                (self.api.serialize_fmu_state)(self.c, state, bytes.as_mut_ptr(), size),
                fmi2OK
            );
            bytes.iter().map(|&b| b as u8).collect()
        }
    }

    /// fmi2DeSerializeFMUstate of `bytes` into a new state, which must succeed.
    pub fn deserialize(&self, bytes: &[u8]) -> fmi2FMUstate {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: live instance; `bytes` is valid for its length (fmi2Byte is a byte).
        let status = unsafe {
            (self.api.de_serialize_fmu_state)(
                self.c,
                bytes.as_ptr().cast::<fmi2Byte>(),
                bytes.len(),
                &mut state,
            )
        };
        assert_eq!(status, fmi2OK, "{}", self.last_message());
        state
    }

    /// The last message logged (empty if none).
    pub fn last_message(&self) -> String {
        self.log
            .messages
            .lock()
            .unwrap()
            .last()
            .cloned()
            .unwrap_or_default()
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed once.
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// What an FMU's initial unknowns really depend on, measured through its C ABI (to check the
/// `ModelStructure/InitialUnknowns` an importer reads against the model, not against a copy of the declared
/// lists). For every known of initialization — every input and every parameter with initial exact, Real,
/// Integer or Enumeration — a fresh instance in which only that known is changed (a Real by 1e-6 relative,
/// within min/max; an Integer by one; an Enumeration to another item) after fmi2EnterInitializationMode,
/// at `operating_point` (Real values set first in every instance, by value reference; a generic point, so
/// that dependencies that vanish at zero — a rotation times a zero velocity — show).
/// An initial unknown depends on the known if its value in Initialization Mode or right after
/// fmi2ExitInitializationMode differs in any bit from an unchanged instance's.
///
/// Returns, per initial unknown's ScalarVariable index, the indexes of the knowns that changed it. A zero
/// effect at this one operating point (a saturated output, say) is not seen: the measurement shows
/// dependencies that must be declared, not that a declared one is needed.
///
/// # Panics
/// If an initial unknown is not a Real, or any call fails (a perturbation the FMU refuses is a harness bug).
pub fn measured_initial_dependencies(
    api: Api,
    md: &model_description::ModelDescription,
    operating_point: &[(u32, f64)],
) -> std::collections::BTreeMap<u32, std::collections::BTreeSet<u32>> {
    use model_description::{Causality, Initial, VariableKind};
    let index_vr = |index: u32| md.model_variables[index as usize - 1].value_reference;
    let unknown_vrs: Vec<u32> = md
        .model_structure
        .initial_unknowns
        .iter()
        .map(|u| {
            let v = &md.model_variables[u.index as usize - 1];
            assert!(
                matches!(v.kind, VariableKind::Real(_)),
                "{}: only Real initial unknowns are measured",
                v.name
            );
            index_vr(u.index)
        })
        .collect();
    // In Initialization Mode and after fmi2ExitInitializationMode, with `change` applied before.
    let read = |change: &dyn Fn(&Instance)| {
        let f = Instance::new(api, "measured", &md.guid);
        f.enter_initialization();
        for &(vr, value) in operating_point {
            assert_eq!(f.set(vr, value), fmi2OK, "{}", f.last_message());
        }
        change(&f);
        let during = f.get_list(&unknown_vrs);
        assert_eq!(f.exit_initialization(), fmi2OK, "{}", f.last_message());
        let after = f.get_list(&unknown_vrs);
        (during, after)
    };
    let (base_during, base_after) = read(&|_| {});
    let mut measured: std::collections::BTreeMap<u32, std::collections::BTreeSet<u32>> = md
        .model_structure
        .initial_unknowns
        .iter()
        .map(|u| (u.index, Default::default()))
        .collect();
    for (i, v) in md.model_variables.iter().enumerate() {
        let known = v.causality == Causality::Input
            || (v.causality == Causality::Parameter
                && v.effective_initial() == Some(Initial::Exact));
        if !known {
            continue;
        }
        let vr = v.value_reference;
        let (during, after) = match &v.kind {
            VariableKind::Real(r) => {
                let x = operating_point
                    .iter()
                    .find(|(p, _)| *p == vr)
                    .map(|(_, x)| *x)
                    .or(r.start)
                    .expect("inputs and exact parameters have a start value");
                let delta = 1e-6 * x.abs().max(1.0);
                let up = x + delta;
                let value = if r.max.is_some_and(|m| up > m) {
                    x - delta
                } else {
                    up
                };
                read(&|f| assert_eq!(f.set(vr, value), fmi2OK, "{}: {}", v.name, f.last_message()))
            }
            VariableKind::Integer(n) => {
                let x = n
                    .start
                    .expect("inputs and exact parameters have a start value");
                let value = if n.max.is_some_and(|m| x + 1 > m) {
                    x - 1
                } else {
                    x + 1
                };
                read(&|f| {
                    assert_eq!(
                        f.set_int(vr, value),
                        fmi2OK,
                        "{}: {}",
                        v.name,
                        f.last_message()
                    )
                })
            }
            VariableKind::Enumeration(e) => {
                let x = e
                    .start
                    .expect("inputs and exact parameters have a start value");
                let items = md
                    .type_definitions
                    .iter()
                    .find(|t| t.name == e.declared_type)
                    .and_then(|t| match &t.kind {
                        model_description::SimpleTypeKind::Enumeration { items, .. } => Some(items),
                        _ => None,
                    })
                    .expect("an enumeration's declared type");
                let Some(other) = items.iter().find(|item| item.value != x) else {
                    continue;
                };
                read(&|f| {
                    assert_eq!(
                        f.set_int(vr, other.value),
                        fmi2OK,
                        "{}: {}",
                        v.name,
                        f.last_message()
                    )
                })
            }
            _ => continue,
        };
        for (k, u) in md.model_structure.initial_unknowns.iter().enumerate() {
            let differs = |a: f64, b: f64| a.to_bits() != b.to_bits();
            if differs(during[k], base_during[k]) || differs(after[k], base_after[k]) {
                measured.get_mut(&u.index).unwrap().insert(i as u32 + 1);
            }
        }
    }
    measured
}

/// Checks an FMU's `ModelStructure/InitialUnknowns` against [`measured_initial_dependencies`]: every
/// initial unknown declares its dependencies (an omitted list means "all knowns", and masters then see
/// algebraic loops at initialization that are not there); every measured dependency is declared; and every
/// declared input is measured (a false input dependency is a false loop). Declared parameters need not show
/// an effect at this operating point. Returns the measured dependencies (ScalarVariable indexes).
pub fn check_initial_unknowns(
    api: Api,
    md: &model_description::ModelDescription,
    operating_point: &[(u32, f64)],
) -> std::collections::BTreeMap<u32, std::collections::BTreeSet<u32>> {
    let measured = measured_initial_dependencies(api, md, operating_point);
    let name = |index: u32| md.model_variables[index as usize - 1].name.clone();
    let mut problems = Vec::new();
    for u in &md.model_structure.initial_unknowns {
        let Some(declared) = &u.dependencies else {
            problems.push(format!("{}: no dependencies declared", name(u.index)));
            continue;
        };
        let real = &measured[&u.index];
        for k in real.iter().filter(|k| !declared.contains(k)) {
            problems.push(format!(
                "{} changes with {} but does not declare it",
                name(u.index),
                name(*k)
            ));
        }
        for k in declared.iter().filter(|k| {
            md.model_variables[**k as usize - 1].causality == model_description::Causality::Input
                && !real.contains(k)
        }) {
            problems.push(format!(
                "{} declares the input {} but does not change with it",
                name(u.index),
                name(*k)
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    measured
}
