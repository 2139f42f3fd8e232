//! Test harness: drives the test model's exported `fmi2*` functions through the C ABI, as an
//! importer would, and records what the FMU logs.
//!
//! Each test file does `mod support;` and `fmi2::export_fmu!(support::integrator::Integrator);`
//! so `crate::fmi2Instantiate` etc. are the macro-generated `extern "C"` entry points.
#![allow(dead_code)]

#[path = "../../examples/integrator_model/mod.rs"]
pub mod integrator;

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr;
use std::sync::Mutex;

use fmi2::types::*;

/// One message the FMU sent to the logger.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// What the logger received (the logger's componentEnvironment points here).
#[derive(Debug, Default)]
pub struct Log {
    pub entries: Mutex<Vec<Entry>>,
}

impl Log {
    pub fn take(&self) -> Vec<Entry> {
        std::mem::take(&mut *self.entries.lock().unwrap())
    }
    pub fn last(&self) -> Option<Entry> {
        self.entries.lock().unwrap().last().cloned()
    }
}

/// The test logger. The layer always calls the logger as `(env, name, status, category, "%s",
/// message)`: six pointer/integer-class arguments, which the x86-64 System V and AArch64 Linux
/// ABIs pass in the same registers whether the callee is variadic or not, so this non-variadic
/// function (stable Rust cannot define a variadic one) receives `message` as its sixth argument.
unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    _instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    message: *const c_char,
) {
    // SAFETY: env is the &Log we registered; the strings are NUL-terminated for this call.
    unsafe {
        assert_eq!(
            CStr::from_ptr(format).to_bytes(),
            b"%s",
            "the layer must use a fixed format"
        );
        let log = &*(env as *const Log);
        log.entries.lock().unwrap().push(Entry {
            status,
            category: CStr::from_ptr(category).to_string_lossy().into_owned(),
            message: CStr::from_ptr(message).to_string_lossy().into_owned(),
        });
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

pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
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
    fmi2CallbackFunctions {
        logger: Some(variadic),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

/// The test model's GUID, as its modelDescription.xml states it.
pub fn guid() -> CString {
    CString::new(crate::model_description().guid).unwrap()
}

/// One instance, freed on drop (unless the test freed it).
pub struct Fmu {
    pub c: fmi2Component,
    pub log: Box<Log>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

// SAFETY: the layer's instances hold no thread-bound state (no global mutable state, design.md §3),
// and every method takes `&self` of one owner: the tests never call one instance from two threads at once.
unsafe impl Send for Fmu {}

impl Fmu {
    pub fn new(name: &str) -> Fmu {
        Self::try_new(name, true).expect("fmi2Instantiate returned NULL")
    }

    pub fn try_new(name: &str, logging_on: bool) -> Option<Fmu> {
        let log = Box::new(Log::default());
        let cb = Box::new(callbacks(&log));
        let name = CString::new(name).unwrap();
        let guid = guid();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            crate::fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                c"file:///tmp/resources".as_ptr(),
                &*cb,
                fmi2False,
                logging_on as fmi2Boolean,
            )
        };
        (!c.is_null()).then_some(Fmu {
            c,
            log,
            _callbacks: cb,
        })
    }

    /// SetupExperiment(0, no stop) + Enter + Exit.
    pub fn initialize(&self) {
        assert_eq!(self.setup(0.0), fmi2OK);
        assert_eq!(self.enter(), fmi2OK);
        assert_eq!(self.exit(), fmi2OK);
    }

    pub fn setup(&self, start: f64) -> fmi2Status {
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); the rest are plain values.
        unsafe { crate::fmi2SetupExperiment(self.c, fmi2True, 1e-6, start, fmi2False, 0.0) }
    }
    pub fn enter(&self) -> fmi2Status {
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); the function takes nothing else.
        unsafe { crate::fmi2EnterInitializationMode(self.c) }
    }
    pub fn exit(&self) -> fmi2Status {
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); the function takes nothing else.
        unsafe { crate::fmi2ExitInitializationMode(self.c) }
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); the rest are plain values.
        unsafe { crate::fmi2DoStep(self.c, t, h, fmi2True) }
    }
    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); the function takes nothing else.
        unsafe { crate::fmi2Terminate(self.c) }
    }
    pub fn reset(&self) -> fmi2Status {
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); the function takes nothing else.
        unsafe { crate::fmi2Reset(self.c) }
    }
    pub fn get_real(&self, vr: u32) -> Result<f64, fmi2Status> {
        let mut v = f64::NAN;
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `vr` and `v` are locals of one element each, nvr = 1.
        let s = unsafe { crate::fmi2GetReal(self.c, &vr, 1, &mut v) };
        if s == fmi2OK {
            Ok(v)
        } else {
            Err(s)
        }
    }
    pub fn real(&self, vr: u32) -> f64 {
        self.get_real(vr).expect("fmi2GetReal failed")
    }
    pub fn set_real(&self, vr: u32, v: f64) -> fmi2Status {
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `vr` and `v` are one element each, nvr = 1.
        unsafe { crate::fmi2SetReal(self.c, &vr, 1, &v) }
    }
    pub fn get_integer(&self, vr: u32) -> Result<i32, fmi2Status> {
        let mut v = 0;
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `vr` and `v` are locals of one element each, nvr = 1.
        let s = unsafe { crate::fmi2GetInteger(self.c, &vr, 1, &mut v) };
        if s == fmi2OK {
            Ok(v)
        } else {
            Err(s)
        }
    }
    pub fn set_integer(&self, vr: u32, v: i32) -> fmi2Status {
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `vr` and `v` are one element each, nvr = 1.
        unsafe { crate::fmi2SetInteger(self.c, &vr, 1, &v) }
    }
    pub fn set_boolean(&self, vr: u32, v: bool) -> fmi2Status {
        let b = v as fmi2Boolean;
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `vr` and `b` are one element each, nvr = 1.
        unsafe { crate::fmi2SetBoolean(self.c, &vr, 1, &b) }
    }
    pub fn get_boolean(&self, vr: u32) -> Result<bool, fmi2Status> {
        let mut b = 7;
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `vr` and `b` are locals of one element each, nvr = 1.
        let s = unsafe { crate::fmi2GetBoolean(self.c, &vr, 1, &mut b) };
        if s == fmi2OK {
            Ok(b != 0)
        } else {
            Err(s)
        }
    }
    pub fn get_string(&self, vr: u32) -> Result<String, fmi2Status> {
        let mut p: fmi2String = ptr::null();
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `vr` and `p` are locals of one element each, nvr = 1.
        let s = unsafe { crate::fmi2GetString(self.c, &vr, 1, &mut p) };
        if s == fmi2OK {
            // SAFETY: fmi2GetString returned fmi2OK, so `p` points to a NUL-terminated string the FMU keeps
            // until its next call on this instance (none before this copy).
            Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
        } else {
            Err(s)
        }
    }
    pub fn set_string(&self, vr: u32, v: &str) -> fmi2Status {
        let c = CString::new(v).unwrap();
        let p = c.as_ptr();
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `p` points to the NUL-terminated `c`, alive across the call, nvr = 1.
        unsafe { crate::fmi2SetString(self.c, &vr, 1, &p) }
    }
    pub fn debug_logging(&self, on: bool, categories: &[&str]) -> fmi2Status {
        let cs: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let ps: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        let p = if ps.is_empty() {
            ptr::null()
        } else {
            ps.as_ptr()
        };
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `p` is null with 0 categories or holds `ps.len()` pointers into `cs`, alive across the call.
        unsafe { crate::fmi2SetDebugLogging(self.c, on as fmi2Boolean, ps.len(), p) }
    }
    pub fn get_state(&self) -> Result<fmi2FMUstate, fmi2Status> {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `s` is a local the FMU writes the new state to.
        let st = unsafe { crate::fmi2GetFMUstate(self.c, &mut s) };
        if st == fmi2OK {
            Ok(s)
        } else {
            Err(st)
        }
    }
    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); the layer looks `s` up among the states it handed out before touching it.
        unsafe { crate::fmi2SetFMUstate(self.c, s) }
    }
    pub fn free_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `s` is the caller's state variable, which the FMU reads and sets to null.
        unsafe { crate::fmi2FreeFMUstate(self.c, s) }
    }
    pub fn serialize(&self, s: fmi2FMUstate) -> Result<Vec<u8>, fmi2Status> {
        let mut n = 0usize;
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `s` is looked up by the layer, `n` is a local it writes the size to.
        let st = unsafe { crate::fmi2SerializedFMUstateSize(self.c, s, &mut n) };
        if st != fmi2OK {
            return Err(st);
        }
        let mut buf = vec![0u8; n];
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `buf` holds the `n` bytes fmi2SerializedFMUstateSize asked for.
        let st = unsafe { crate::fmi2SerializeFMUstate(self.c, s, buf.as_mut_ptr().cast(), n) };
        if st == fmi2OK {
            Ok(buf)
        } else {
            Err(st)
        }
    }
    pub fn deserialize(&self, bytes: &[u8]) -> Result<fmi2FMUstate, fmi2Status> {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `bytes` is valid for `bytes.len()` bytes (fmi2Byte is a byte), `s` a local the FMU writes to.
        let st = unsafe {
            crate::fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        };
        if st == fmi2OK {
            Ok(s)
        } else {
            Err(st)
        }
    }
    pub fn status(&self, kind: fmi2StatusKind) -> fmi2Status {
        let mut v = fmi2OK;
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `v` is a local the FMU writes the status to.
        unsafe { crate::fmi2GetStatus(self.c, kind, &mut v) }
    }
    pub fn last_successful_time(&self) -> Result<f64, fmi2Status> {
        let mut v = f64::NAN;
        // SAFETY: `self.c` is the component `try_new` got (the layer refuses any other); `v` is a local the FMU writes the time to.
        let s = unsafe { crate::fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut v) };
        if s == fmi2OK {
            Ok(v)
        } else {
            Err(s)
        }
    }
    /// Frees now (FreeInstance); further use of `c` is a test bug. Returns what was logged from the
    /// last `log.take()` to the end of the call.
    pub fn free(mut self) -> Vec<Entry> {
        // SAFETY: `self.c` is the component `try_new` got, freed here once: it is nulled right after,
        // so Drop (which skips a null component) does not free it again.
        unsafe { crate::fmi2FreeInstance(self.c) };
        self.c = ptr::null_mut();
        self.log.take()
    }
    /// Messages logged so far with status fmi2Error.
    pub fn errors(&self) -> Vec<String> {
        self.log
            .entries
            .lock()
            .unwrap()
            .iter()
            .filter(|e| e.status == fmi2Error)
            .map(|e| e.message.clone())
            .collect()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        if !self.c.is_null() {
            // SAFETY: `self.c` is the non-null component `try_new` got and `free` did not take (it consumes
            // `self` before Drop could run), so it is freed exactly once; the callbacks in `self` are still alive.
            unsafe { crate::fmi2FreeInstance(self.c) };
        }
    }
}

/// The standard's table (FMI 2.0.4 §4.2.4), written out independently of `fmi2::state_machine`.
/// Columns: instantiated, initializationMode, stepComplete, stepFailed, terminated, error, fatal
/// (x = allowed). stepInProgress/stepCanceled are never entered (no asynchronous steps).
const TABLE: &str = "
fmi2SetDebugLogging            x x x x x x .
fmi2FreeInstance               x x x x x x .
fmi2SetupExperiment            x . . . . . .
fmi2EnterInitializationMode    x . . . . . .
fmi2ExitInitializationMode     . x . . . . .
fmi2Terminate                  . . x x . . .
fmi2Reset                      x x x x x x .
fmi2GetReal                    . x x x x x .
fmi2GetInteger                 . x x x x x .
fmi2GetBoolean                 . x x x x x .
fmi2GetString                  . x x x x x .
fmi2SetReal                    x x x . . . .
fmi2SetInteger                 x x x . . . .
fmi2SetBoolean                 x x x . . . .
fmi2SetString                  x x x . . . .
fmi2GetFMUstate                x x x x x x .
fmi2SetFMUstate                x x x x x x .
fmi2FreeFMUstate               x x x x x x .
fmi2SerializedFMUstateSize     x x x x x x .
fmi2SerializeFMUstate          x x x x x x .
fmi2DeSerializeFMUstate        x x x x x x .
fmi2GetDirectionalDerivative   . x x x x x .
fmi2SetRealInputDerivatives    x x x . . . .
fmi2GetRealOutputDerivatives   . . x x x x .
fmi2DoStep                     . . x . . . .
fmi2CancelStep                 . . . . . . .
fmi2GetStatus                  . . x x x . .
fmi2GetRealStatus              . . x x x . .
fmi2GetIntegerStatus           . . x x x . .
fmi2GetBooleanStatus           . . x x x . .
fmi2GetStringStatus            . . x x x . .
";

/// The table as (function, allowed per state).
pub fn standard_table() -> Vec<(&'static str, [bool; 7])> {
    TABLE
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut it = l.split_whitespace();
            let name = it.next().unwrap();
            let marks: Vec<bool> = it.map(|m| m == "x").collect();
            (name, marks.try_into().unwrap())
        })
        .collect()
}
