//! One instantiated FMI 3.0 co-simulation FMU: the typed, checked wrapper around the `fmi3*` calls,
//! with the FMI 2.0 wrapper's policy ([`crate::fmu::instance`]): fmi3OK passes; fmi3Warning is
//! printed with the unit, time and the FMU's last logged message and the run goes on; fmi3Discard,
//! fmi3Error and fmi3Fatal become a [`Fmi3CallError`]; after fmi3Fatal nothing is called again,
//! not even fmi3FreeInstance. With a [`CallLog`] every call is one line in the FMI 2.0 log's shape,
//! `[unit] fmi3DoStep(currentCommunicationPoint=0, ...) -> fmi3OK`, out-arguments as returned.
//!
//! Values are exchanged per variable, whole: a Get or Set of an array variable reads or writes all of
//! its elements (`nValues` is the sum of the element counts), so the caller passes the variables'
//! value references and a buffer of exactly that many values.

use std::ffi::{c_char, CString};
use std::fmt::Debug;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Arc;

use super::ffi::*;
use super::library::Fmi3Functions;
use super::Binary3;
use crate::fmu::callbacks::{text, InstanceEnvironment};
use crate::fmu::{CallLog, FmuError};

/// A failed FMI 3.0 call: which unit, which function, when, what the FMU said.
#[derive(Debug, Clone, thiserror::Error)]
#[error("unit `{unit}` at t = {time} s: {function} {}{}", if *status >= 0 { format!("returned {}", status_name(*status)) } else { "refused".to_string() }, message.as_deref().map(|m| format!(": {m}")).unwrap_or_default())]
pub struct Fmi3CallError {
    /// The unit's instance name.
    pub unit: String,
    /// The FMI function called (`fmi3DoStep`).
    pub function: &'static str,
    /// The raw status; negative when the master refused the call before making it.
    pub status: fmi3StatusRaw,
    /// The unit's time at the call (s).
    pub time: f64,
    /// The last message the FMU logged during the call, or the master's reason for refusing it.
    pub message: Option<String>,
}

/// What `fmi3DoStep` reported besides its status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome {
    /// The FMU needs Event Mode before the next step (`eventHandlingNeeded`).
    pub event_handling_needed: bool,
    /// The FMU asks the master to end the simulation (at `last_successful_time`).
    pub terminate_simulation: bool,
    /// The step ended before its end time (`earlyReturn`).
    pub early_return: bool,
    /// The time the FMU reached (`lastSuccessfulTime`, s).
    pub last_successful_time: f64,
}

/// A value type of the `fmi3Get*`/`fmi3Set*` families this wrapper carries as plain arrays.
pub trait Fmi3Value: Copy + Default + Debug {
    /// The C type's name in the standard (`Float64`), for function names in messages.
    const NAME: &'static str;
    /// The getter's name (`fmi3GetFloat64`), for messages.
    const GET: &'static str;
    /// The setter's name (`fmi3SetFloat64`), for messages.
    const SET: &'static str;
    /// The FMU's getter for this type.
    fn get_fn(f: &Fmi3Functions) -> fmi3GetTYPE<Self>;
    /// The FMU's setter for this type.
    fn set_fn(f: &Fmi3Functions) -> fmi3SetTYPE<Self>;
}

macro_rules! value {
    ($($t:ty => $name:literal, $get:ident, $set:ident);+ $(;)?) => {$(
        impl Fmi3Value for $t {
            const NAME: &'static str = $name;
            const GET: &'static str = concat!("fmi3Get", $name);
            const SET: &'static str = concat!("fmi3Set", $name);
            fn get_fn(f: &Fmi3Functions) -> fmi3GetTYPE<Self> {
                f.$get
            }
            fn set_fn(f: &Fmi3Functions) -> fmi3SetTYPE<Self> {
                f.$set
            }
        }
    )+};
}

value!(
    f32 => "Float32", get_float32, set_float32;
    f64 => "Float64", get_float64, set_float64;
    i8 => "Int8", get_int8, set_int8;
    u8 => "UInt8", get_uint8, set_uint8;
    i16 => "Int16", get_int16, set_int16;
    u16 => "UInt16", get_uint16, set_uint16;
    i32 => "Int32", get_int32, set_int32;
    u32 => "UInt32", get_uint32, set_uint32;
    i64 => "Int64", get_int64, set_int64;
    u64 => "UInt64", get_uint64, set_uint64;
    bool => "Boolean", get_boolean, set_boolean;
);

fn boolean(b: bool) -> &'static str {
    if b {
        "fmi3True"
    } else {
        "fmi3False"
    }
}

/// The FMI 3.0 log callback: no printf expansion (FMI 3.0 passes the finished message), so it is
/// Rust, unlike the FMI 2.0 logger. Never unwinds into the FMU.
unsafe extern "C" fn log_message(
    environment: fmi3InstanceEnvironment,
    status: fmi3StatusRaw,
    category: fmi3String,
    message: fmi3String,
) {
    if environment.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `environment` is the Box<InstanceEnvironment> passed to
        // fmi3InstantiateCoSimulation, alive until after fmi3FreeInstance; the strings are the FMU's,
        // NUL-terminated and valid during the callback (or NULL, which `text` maps to "").
        unsafe {
            let environment = &*(environment as *const InstanceEnvironment);
            environment.record(
                environment.unit(),
                status_name(status),
                status >= 1,
                &text(category),
                &text(message),
            );
        }
    }));
}

/// A live FMI 3.0 instance; `fmi3FreeInstance` on drop (unless it returned fmi3Fatal).
pub struct Instance3 {
    instance: fmi3Instance,
    functions: Fmi3Functions,
    name: String,
    time: f64,
    fatal: bool,
    call_log: Option<CallLog>,
    // Dropped after Drop::drop freed the instance, which may log until then.
    environment: Box<InstanceEnvironment>,
    _binary: Arc<Binary3>,
}

// SAFETY: an FMI 3.0 instance may be used from any thread as long as calls to it are not concurrent
// (FMI 3.0 §2.2.1), which `&mut self` on every call guarantees; the environment is Sync.
unsafe impl Send for Instance3 {}

impl Instance3 {
    /// `fmi3InstantiateCoSimulation(name, token, resourcePath, visible=false, loggingOn,
    /// eventModeUsed=false, earlyReturnAllowed=false, no intermediate variables, environment,
    /// logMessage, intermediateUpdate=NULL)`.
    pub(super) fn new(
        binary: Arc<Binary3>,
        fmu_path: &std::path::Path,
        name: &str,
        token: &str,
        resource_path: &str,
        logging_on: bool,
        call_log: Option<CallLog>,
    ) -> Result<Self, FmuError> {
        let c_string = |value: &str, what: &str| {
            CString::new(value).map_err(|_| FmuError::Instantiate {
                fmu: fmu_path.to_owned(),
                instance: name.to_owned(),
                message: format!("{what} contains a NUL byte"),
            })
        };
        let c_name = c_string(name, "the instance name")?;
        let c_token = c_string(token, "the instantiation token")?;
        let c_resources = c_string(resource_path, "the resource path")?;
        let environment = InstanceEnvironment::new(name, logging_on);
        let functions = binary.library.functions;
        // SAFETY: the function was resolved from this library (kept alive by `binary`); the strings
        // are NUL-terminated and outlive the call; the environment is boxed and moved into the
        // Instance3, so its address stays valid for the instance's life; the callback never unwinds.
        let instance = unsafe {
            (functions.instantiate_co_simulation)(
                c_name.as_ptr(),
                c_token.as_ptr(),
                c_resources.as_ptr(),
                false,
                logging_on,
                false,
                false,
                std::ptr::null(),
                0,
                &*environment as *const InstanceEnvironment as fmi3InstanceEnvironment,
                Some(log_message),
                None,
            )
        };
        if let Some(log) = &call_log {
            log.write(&format!(
                "[{name}] fmi3InstantiateCoSimulation(instanceName=\"{name}\", \
                 instantiationToken=\"{token}\", resourcePath=\"{resource_path}\", visible=fmi3False, \
                 loggingOn={}, eventModeUsed=fmi3False, earlyReturnAllowed=fmi3False, \
                 nRequiredIntermediateVariables=0) -> {instance:?}",
                boolean(logging_on)
            ));
        }
        if instance.is_null() {
            return Err(FmuError::Instantiate {
                fmu: fmu_path.to_owned(),
                instance: name.to_owned(),
                message: format!(
                    "fmi3InstantiateCoSimulation returned NULL{}",
                    environment
                        .take_last_problem()
                        .map(|m| format!(": {m}"))
                        .unwrap_or_default()
                ),
            });
        }
        Ok(Instance3 {
            instance,
            functions,
            name: name.to_owned(),
            time: 0.0,
            fatal: false,
            call_log,
            environment,
            _binary: binary,
        })
    }

    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The time of the last communication point reached.
    pub fn time(&self) -> f64 {
        self.time
    }

    fn error(
        &self,
        function: &'static str,
        status: fmi3StatusRaw,
        message: Option<String>,
    ) -> Fmi3CallError {
        Fmi3CallError {
            unit: self.name.clone(),
            function,
            status,
            time: self.time,
            message,
        }
    }

    /// A call refused by the master before it reached the FMU (wrong buffer size, NUL in a string).
    fn refused(&self, function: &'static str, message: String) -> Fmi3CallError {
        self.error(function, -1, Some(message))
    }

    /// The one path of every call: refused after fmi3Fatal, then `f`, then the log line (arguments
    /// formatted after the call, so out-arguments show what the FMU wrote), then the status policy.
    fn call(
        &mut self,
        function: &'static str,
        f: impl FnOnce(fmi3Instance) -> fmi3StatusRaw,
        arguments: impl FnOnce() -> String,
    ) -> Result<fmi3StatusRaw, Fmi3CallError> {
        if self.fatal {
            return Err(self.error(
                function,
                4,
                Some("not called: the instance returned fmi3Fatal before".into()),
            ));
        }
        let raw = f(self.instance);
        if let Some(log) = &self.call_log {
            log.write(&format!(
                "[{}] {function}({}) -> {}",
                self.name,
                arguments(),
                status_name(raw)
            ));
        }
        self.check(function, raw)
    }

    /// fmi3OK and fmi3Warning pass (the warning printed); fmi3Discard passes only for fmi3DoStep,
    /// whose out-arguments say what it means; anything else is an error.
    fn check(
        &mut self,
        function: &'static str,
        raw: fmi3StatusRaw,
    ) -> Result<fmi3StatusRaw, Fmi3CallError> {
        match raw {
            0 => Ok(raw),
            1 => {
                eprintln!(
                    "warning: unit `{}` at t = {} s: {function} returned fmi3Warning{}",
                    self.name,
                    self.time,
                    self.environment
                        .take_last_problem()
                        .map(|m| format!(": {m}"))
                        .unwrap_or_default()
                );
                Ok(raw)
            }
            2 if function == "fmi3DoStep" => Ok(raw),
            _ => {
                if !(0..=3).contains(&raw) {
                    self.fatal = true;
                }
                Err(self.error(function, raw, self.environment.take_last_problem()))
            }
        }
    }

    /// `fmi3SetDebugLogging(loggingOn, categories)`.
    pub fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[&str],
    ) -> Result<(), Fmi3CallError> {
        let owned = categories
            .iter()
            .map(|c| CString::new(*c))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|_| {
                self.refused(
                    "fmi3SetDebugLogging",
                    "a category contains a NUL byte".into(),
                )
            })?;
        let pointers: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let f = self.functions.set_debug_logging;
        self.call(
            "fmi3SetDebugLogging",
            // SAFETY: the live instance; `pointers` holds `len` NUL-terminated strings alive for the call.
            |i| unsafe { f(i, on, pointers.len(), pointers.as_ptr()) },
            || {
                format!(
                    "loggingOn={}, nCategories={}, categories={categories:?}",
                    boolean(on),
                    categories.len()
                )
            },
        )?;
        Ok(())
    }

    /// `fmi3EnterInitializationMode(toleranceDefined, tolerance, startTime, stopTimeDefined,
    /// stopTime)`: FMI 3.0 folds FMI 2.0's fmi2SetupExperiment into it.
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), Fmi3CallError> {
        self.time = start;
        let f = self.functions.enter_initialization_mode;
        self.call(
            "fmi3EnterInitializationMode",
            // SAFETY: the live instance and plain values.
            |i| unsafe {
                f(
                    i,
                    tolerance.is_some(),
                    tolerance.unwrap_or(0.0),
                    start,
                    stop.is_some(),
                    stop.unwrap_or(0.0),
                )
            },
            || {
                format!(
                    "toleranceDefined={}, tolerance={}, startTime={start}, stopTimeDefined={}, stopTime={}",
                    boolean(tolerance.is_some()),
                    tolerance.unwrap_or(0.0),
                    boolean(stop.is_some()),
                    stop.unwrap_or(0.0)
                )
            },
        )?;
        Ok(())
    }

    fn instance_fn(
        &mut self,
        function: &'static str,
        f: fmi3InstanceFnTYPE,
    ) -> Result<(), Fmi3CallError> {
        // SAFETY: the live instance is the only argument.
        self.call(function, |i| unsafe { f(i) }, String::new)?;
        Ok(())
    }

    /// `fmi3ExitInitializationMode`: without event mode the FMU is in Step Mode after it.
    pub fn exit_initialization_mode(&mut self) -> Result<(), Fmi3CallError> {
        self.instance_fn(
            "fmi3ExitInitializationMode",
            self.functions.exit_initialization_mode,
        )
    }

    /// `fmi3Terminate`: ends the simulation run (the instance may then be reset or freed).
    pub fn terminate(&mut self) -> Result<(), Fmi3CallError> {
        self.instance_fn("fmi3Terminate", self.functions.terminate)
    }

    /// `fmi3Reset`: back to the state right after instantiation, for another run.
    pub fn reset(&mut self) -> Result<(), Fmi3CallError> {
        self.instance_fn("fmi3Reset", self.functions.reset)
    }

    /// `fmi3Get<T>` of whole variables: `values.len()` must be the sum of their element counts.
    pub fn get<T: Fmi3Value>(
        &mut self,
        vrs: &[u32],
        values: &mut [T],
    ) -> Result<(), Fmi3CallError> {
        let f = T::get_fn(&self.functions);
        let n = values.len();
        let pointer = values.as_mut_ptr();
        self.call(
            T::GET,
            // SAFETY: the live instance; `vrs` and `values` are valid for their lengths, which are
            // passed as nValueReferences and nValues; the FMU writes at most nValues values.
            |i| unsafe { f(i, vrs.as_ptr(), vrs.len(), pointer, n) },
            || {
                format!(
                    "vr={vrs:?}, nValueReferences={}, values={:?}, nValues={n}",
                    vrs.len(),
                    &*values
                )
            },
        )?;
        Ok(())
    }

    /// `fmi3Set<T>` of whole variables.
    pub fn set<T: Fmi3Value>(&mut self, vrs: &[u32], values: &[T]) -> Result<(), Fmi3CallError> {
        let f = T::set_fn(&self.functions);
        self.call(
            T::SET,
            // SAFETY: the live instance; both slices are valid for the lengths passed.
            |i| unsafe { f(i, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) },
            || {
                format!(
                    "vr={vrs:?}, nValueReferences={}, values={values:?}, nValues={}",
                    vrs.len(),
                    values.len()
                )
            },
        )?;
        Ok(())
    }

    /// `fmi3GetString` of whole variables (`count` strings in all), copied out.
    pub fn get_string(&mut self, vrs: &[u32], count: usize) -> Result<Vec<String>, Fmi3CallError> {
        let mut pointers: Vec<fmi3String> = vec![std::ptr::null(); count];
        let f = self.functions.get_string;
        let out = pointers.as_mut_ptr();
        self.call(
            "fmi3GetString",
            // SAFETY: the live instance; `pointers` has room for `count` strings.
            |i| unsafe { f(i, vrs.as_ptr(), vrs.len(), out, count) },
            || {
                format!(
                    "vr={vrs:?}, nValueReferences={}, nValues={count}",
                    vrs.len()
                )
            },
        )?;
        Ok(pointers
            .iter()
            // SAFETY: the FMU returned NUL-terminated strings valid until its next call, or NULL.
            .map(|p| unsafe { text(*p) }.into_owned())
            .collect())
    }

    /// `fmi3SetString`; a value holding a NUL is refused before the call.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), Fmi3CallError> {
        let owned = values
            .iter()
            .map(|s| CString::new(*s))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|_| self.refused("fmi3SetString", "a value contains a NUL byte".into()))?;
        let pointers: Vec<fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
        let f = self.functions.set_string;
        self.call(
            "fmi3SetString",
            // SAFETY: the live instance; `pointers` holds NUL-terminated strings alive for the call.
            |i| unsafe {
                f(
                    i,
                    vrs.as_ptr(),
                    vrs.len(),
                    pointers.as_ptr(),
                    pointers.len(),
                )
            },
            || {
                format!(
                    "vr={vrs:?}, nValueReferences={}, values={values:?}, nValues={}",
                    vrs.len(),
                    values.len()
                )
            },
        )?;
        Ok(())
    }

    /// `fmi3GetBinary` of whole variables (`count` values in all), copied out.
    pub fn get_binary(&mut self, vrs: &[u32], count: usize) -> Result<Vec<Vec<u8>>, Fmi3CallError> {
        let mut sizes = vec![0usize; count];
        let mut pointers: Vec<fmi3Binary> = vec![std::ptr::null(); count];
        let f = self.functions.get_binary;
        let (size_out, value_out) = (sizes.as_mut_ptr(), pointers.as_mut_ptr());
        self.call(
            "fmi3GetBinary",
            // SAFETY: the live instance; `sizes` and `pointers` have room for `count` values.
            |i| unsafe { f(i, vrs.as_ptr(), vrs.len(), size_out, value_out, count) },
            || {
                format!(
                    "vr={vrs:?}, nValueReferences={}, nValues={count}",
                    vrs.len()
                )
            },
        )?;
        Ok(pointers
            .iter()
            .zip(&sizes)
            .map(|(p, &n)| {
                if p.is_null() || n == 0 {
                    Vec::new()
                } else {
                    // SAFETY: the FMU returned `n` readable bytes at `p`, valid until its next call.
                    unsafe { std::slice::from_raw_parts(*p, n) }.to_vec()
                }
            })
            .collect())
    }

    /// `fmi3SetBinary`, one byte slice per value reference (sizes passed alongside).
    pub fn set_binary(&mut self, vrs: &[u32], values: &[&[u8]]) -> Result<(), Fmi3CallError> {
        let sizes: Vec<usize> = values.iter().map(|v| v.len()).collect();
        let pointers: Vec<fmi3Binary> = values.iter().map(|v| v.as_ptr()).collect();
        let f = self.functions.set_binary;
        self.call(
            "fmi3SetBinary",
            // SAFETY: the live instance; sizes[k] bytes are readable at pointers[k] for the call.
            |i| unsafe {
                f(
                    i,
                    vrs.as_ptr(),
                    vrs.len(),
                    sizes.as_ptr(),
                    pointers.as_ptr(),
                    values.len(),
                )
            },
            || {
                format!(
                    "vr={vrs:?}, nValueReferences={}, valueSizes={sizes:?}, nValues={}",
                    vrs.len(),
                    values.len()
                )
            },
        )?;
        Ok(())
    }

    /// `fmi3DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)` and its out-arguments. fmi3Discard
    /// is an error unless the FMU also asks to terminate (then the step ended at
    /// `last_successful_time`, which the caller records as the final point).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, Fmi3CallError> {
        let f = self.functions.do_step;
        let mut out = (false, false, false, t);
        let raw = {
            let (e, term, early, last) = (
                &mut out.0 as *mut bool,
                &mut out.1 as *mut bool,
                &mut out.2 as *mut bool,
                &mut out.3 as *mut f64,
            );
            self.call(
                "fmi3DoStep",
                // SAFETY: the live instance, plain values and four out-pointers to locals.
                |i| unsafe { f(i, t, h, true, e, term, early, last) },
                // SAFETY: read after the call returned; the locals are alive.
                || unsafe {
                    format!(
                        "currentCommunicationPoint={t}, communicationStepSize={h}, \
                         noSetFMUStatePriorToCurrentPoint=fmi3True, eventHandlingNeeded={}, \
                         terminateSimulation={}, earlyReturn={}, lastSuccessfulTime={}",
                        boolean(*e),
                        boolean(*term),
                        boolean(*early),
                        *last
                    )
                },
            )?
        };
        let outcome = StepOutcome {
            event_handling_needed: out.0,
            terminate_simulation: out.1,
            early_return: out.2,
            last_successful_time: out.3,
        };
        if raw == 2 && !outcome.terminate_simulation {
            return Err(self.error(
                "fmi3DoStep",
                raw,
                Some(self.environment.take_last_problem().unwrap_or_else(|| {
                    "the step was not completed and the FMU did not ask to terminate".into()
                })),
            ));
        }
        if outcome.early_return && !outcome.terminate_simulation {
            return Err(self.refused(
                "fmi3DoStep",
                format!(
                    "returned early at t = {} s although earlyReturnAllowed was fmi3False",
                    outcome.last_successful_time
                ),
            ));
        }
        self.time = if outcome.terminate_simulation {
            outcome.last_successful_time
        } else {
            t + h
        };
        Ok(outcome)
    }
}

impl Drop for Instance3 {
    fn drop(&mut self) {
        if !self.fatal {
            // SAFETY: the instance came from fmi3InstantiateCoSimulation, did not return fmi3Fatal
            // and is freed here exactly once; the environment it may log to is still alive.
            unsafe { (self.functions.free_instance)(self.instance) };
            if let Some(log) = &self.call_log {
                log.write(&format!("[{}] fmi3FreeInstance()", self.name));
            }
        }
    }
}
