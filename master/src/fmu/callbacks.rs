//! The `fmi2CallbackFunctions` the master hands to every instance: a logger that prints instance,
//! status, category and the expanded message; `calloc`/`free` for memory; and a per-instance
//! `componentEnvironment` (no globals: every instance gets its own, so many run side by side).

use std::ffi::{c_char, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

use super::ffi::*;

extern "C" {
    /// logger.c: expands the printf-style message and calls the environment's sink.
    fn fmu_master_logger(
        environment: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2StatusRaw,
        category: fmi2String,
        message: fmi2String,
        ...
    );
}

type Sink = unsafe extern "C" fn(
    *const InstanceEnvironment,
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
);

/// What the FMU's `componentEnvironment` points to. `repr(C)` with the sink first: logger.c reads it.
#[repr(C)]
pub struct InstanceEnvironment {
    sink: Sink,
    /// The scenario's unit name (the instance name the master gave), printed with every message.
    unit: String,
    /// The last message logged with a status of Warning or worse, reported when a call fails.
    last_problem: Mutex<Option<String>>,
    /// Print messages with status OK too (otherwise only Warning and worse are printed).
    verbose: bool,
}

impl InstanceEnvironment {
    pub fn new(unit: &str, verbose: bool) -> Box<Self> {
        Box::new(InstanceEnvironment {
            sink: log_sink,
            unit: unit.to_owned(),
            last_problem: Mutex::new(None),
            verbose,
        })
    }

    /// The unit name the environment was made for.
    pub(crate) fn unit(&self) -> &str {
        &self.unit
    }

    /// Takes (and clears) the last Warning-or-worse message.
    pub fn take_last_problem(&self) -> Option<String> {
        self.last_problem
            .lock()
            .map(|mut last| last.take())
            .unwrap_or(None)
    }

    /// Prints a message the FMU logged (Warning or worse always, OK ones when verbose) and keeps the
    /// last problem. `status` is the status as named by the FMU's FMI version (`fmi2Warning`,
    /// `fmi3Error`, ...): the FMI 3.0 instances log through this too.
    pub(crate) fn record(
        &self,
        instance: &str,
        status: &str,
        problem: bool,
        category: &str,
        message: &str,
    ) {
        if problem || self.verbose {
            eprintln!(
                "[{}] instance `{instance}` {status} [{category}]: {message}",
                self.unit
            );
        }
        if problem {
            if let Ok(mut last) = self.last_problem.lock() {
                *last = Some(message.to_owned());
            }
        }
    }
}

/// A C string as text; NULL as "".
///
/// # Safety
/// `text` is NULL or a NUL-terminated string valid for the call.
pub(crate) unsafe fn text<'a>(text: *const c_char) -> std::borrow::Cow<'a, str> {
    if text.is_null() {
        "".into()
    } else {
        // SAFETY: per the caller's contract.
        unsafe { CStr::from_ptr(text) }.to_string_lossy()
    }
}

unsafe extern "C" fn log_sink(
    environment: *const InstanceEnvironment,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // Never unwind into the FMU's C frames.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `environment` is the Box<InstanceEnvironment> the master passed to fmi2Instantiate
        // (logger.c checked it is not NULL), alive until after fmi2FreeInstance; the strings are the
        // FMU's (valid for the duration of the callback) or logger.c's buffer.
        unsafe {
            let environment = &*environment;
            environment.record(
                &text(instance),
                Status::name_of_raw(status),
                status >= 1,
                &text(category),
                &text(message),
            );
        }
    }));
}

/// The callback table for one instance. `environment` must outlive the instance.
pub fn callback_functions(environment: &InstanceEnvironment) -> Box<fmi2CallbackFunctions> {
    Box::new(fmi2CallbackFunctions {
        logger: Some(fmu_master_logger),
        allocate_memory: Some(allocate_memory),
        free_memory: Some(free_memory),
        step_finished: None,
        component_environment: environment as *const InstanceEnvironment as *mut c_void,
    })
}

/// `allocateMemory`: zero-initialised, as the standard requires (calloc).
unsafe extern "C" fn allocate_memory(count: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc accepts any sizes and returns NULL on failure or overflow.
    unsafe { libc::calloc(count, size) }
}

/// `freeMemory`: the FMU passes back what `allocate_memory` returned, or NULL.
unsafe extern "C" fn free_memory(object: *mut c_void) {
    // SAFETY: the FMU passes a pointer from calloc above or NULL, both valid for free.
    unsafe { libc::free(object) }
}
