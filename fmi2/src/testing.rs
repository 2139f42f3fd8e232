//! Driving an exported FMU through its C ABI in its crate's tests, as an importer calls it (feature
//! `testing`): the entry points the harness needs, as a table ([`api!`](crate::api) fills it from an FMU
//! crate's `fmi2*` functions), a logger that keeps the messages, and an instance freed on drop.
//! The tests call further entry points directly, as `fmu_crate::fmi2Xxx`.

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

use crate::types::*;

/// The entry points [`Instance`] calls, by the standard's function types.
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
        assert!(!c.is_null(), "fmi2Instantiate failed");
        Instance {
            api,
            c,
            log,
            _callbacks: callbacks,
        }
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
        // SAFETY: live instance, arrays of equal length.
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
