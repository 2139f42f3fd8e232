//! One instantiated co-simulation slave: the typed, checked wrapper around the `fmi2*` calls.
//!
//! Every call's status is checked the same way: fmi2OK passes; fmi2Warning is printed with the unit,
//! time and the FMU's last logged message, and the run goes on; fmi2Discard, fmi2Error and fmi2Fatal
//! become a [`CallError`] carrying the unit, the function, the time and that message. After
//! fmi2Fatal no further function is called (FMI 2.0 §2.1.3), not even fmi2FreeInstance.
//!
//! Every call goes through one private function (`Instance::call`): the fatal check, the call, the
//! optional [`CallLog`] line and the status check, in that order. The log (`fmu-master run
//! --log-fmi-calls`, like fmpy's `fmiCallLogger` and fmusim's `--log-fmi-calls`) prints each call
//! with its arguments and returned status; off, it costs one test of an `Option` per call.

// 9 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::ffi::{c_char, CStr, CString};
use std::fmt::{Debug, Write as _};
use std::sync::Arc;

use super::callbacks::{callback_functions, InstanceEnvironment};
use super::ffi::*;
use super::library::Fmi2Functions;
use super::{Binary, FmuError};

/// A failed FMI call: which unit, which function, when, what the FMU said.
#[derive(Debug, Clone, thiserror::Error)]
#[error("unit `{unit}` at t = {} s: {function} returned {}{}", display_time(*time), status.name(), message.as_deref().map(|m| format!(": {m}")).unwrap_or_default())]
pub struct CallError {
    pub unit: String,
    pub function: &'static str,
    pub status: Status,
    pub time: f64,
    pub message: Option<String>,
}

/// A time for messages: rounded to 15 significant digits (`DBL_DIG`, what every double holds
/// exactly in decimal) and then printed shortest, so that a grid point `t0 + k·h` reads as the
/// communication point it stands for (8.8, not 8.799999999999999).
pub fn display_time(time: f64) -> String {
    let rounded: f64 = format!("{time:.14e}").parse().unwrap_or(time);
    format!("{rounded}")
}

/// Where the call log goes: one line per FMI call, `[unit] fmi2DoStep(currentCommunicationPoint=0,
/// communicationStepSize=0.01, noSetFMUStatePriorToCurrentPoint=fmi2True) -> fmi2OK`, values of
/// fmi2Get* as the FMU returned them.
#[derive(Clone)]
pub struct CallLog(Arc<dyn Fn(&str) + Send + Sync>);

impl CallLog {
    /// Every line to `sink`.
    pub fn new(sink: impl Fn(&str) + Send + Sync + 'static) -> CallLog {
        CallLog(Arc::new(sink))
    }

    /// Every line to standard error, where the FMU's own log messages go (so the two interleave in
    /// the order they happened).
    pub fn stderr() -> CallLog {
        CallLog::new(|line| eprintln!("{line}"))
    }

    /// Writes one line (the FMI 3.0 instances log through the same sink).
    pub(crate) fn write(&self, line: &str) {
        (self.0)(line)
    }
}

impl Debug for CallLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("CallLog")
    }
}

/// `[a, b, c]` of a call's array argument.
fn list<T: Debug>(values: &[T]) -> String {
    format!("{values:?}")
}

fn boolean(b: bool) -> &'static str {
    if b {
        "fmi2True"
    } else {
        "fmi2False"
    }
}

/// A live instance; `fmi2FreeInstance` on drop (unless it returned fmi2Fatal), then the library may be
/// closed (it is shared through an `Arc`).
pub struct Instance {
    component: fmi2Component,
    functions: Fmi2Functions,
    name: String,
    /// The simulation time the instance is at (the start time, then advanced by every doStep).
    time: f64,
    fatal: bool,
    call_log: Option<CallLog>,
    // Field order matters for drop: the FMU may use the callbacks until fmi2FreeInstance (in Drop::drop,
    // which runs before any field is dropped).
    _callbacks: Box<fmi2CallbackFunctions>,
    environment: Box<InstanceEnvironment>,
    _binary: Arc<Binary>,
}

// SAFETY: an FMI 2.0 instance may be used from any thread as long as calls to it are not concurrent,
// which `&mut self` on every call guarantees; the environment is Sync (its mutable part is a Mutex).
unsafe impl Send for Instance {}

impl Instance {
    /// `fmi2Instantiate(name, fmi2CoSimulation, guid, resource_location, callbacks, visible=false,
    /// loggingOn)`; with a `call_log`, this and every later call of the instance is logged.
    pub(super) fn new(
        binary: Arc<Binary>,
        fmu_path: &std::path::Path,
        name: &str,
        guid: &str,
        resource_location: &str,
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
        let c_guid = c_string(guid, "the GUID")?;
        let c_resources = c_string(resource_location, "the resource location")?;
        let environment = InstanceEnvironment::new(name, logging_on);
        let callbacks = callback_functions(&environment);
        let functions = binary.library.functions;
        // SAFETY: `instantiate` was resolved from this library (kept alive by `binary`); the three
        // CStrings are NUL-terminated and outlive the call (the FMU copies them, FMI 2.0 §2.1.5);
        // `callbacks` and `environment` are boxed and moved into the Instance below, so their
        // addresses stay valid for the component's whole life.
        let component = unsafe {
            (functions.instantiate)(
                c_name.as_ptr(),
                FMI2_CO_SIMULATION,
                c_guid.as_ptr(),
                c_resources.as_ptr(),
                &*callbacks,
                FMI2_FALSE,
                if logging_on { FMI2_TRUE } else { FMI2_FALSE },
            )
        };
        if let Some(log) = &call_log {
            (log.0)(&format!(
                "[{name}] fmi2Instantiate(instanceName={name:?}, fmuType=fmi2CoSimulation, fmuGUID={guid:?}, \
                 fmuResourceLocation={resource_location:?}, functions=<callbacks>, visible=fmi2False, \
                 loggingOn={}) -> {component:?}",
                boolean(logging_on)
            ));
        }
        if component.is_null() {
            return Err(FmuError::Instantiate {
                fmu: fmu_path.to_owned(),
                instance: name.to_owned(),
                message: environment
                    .take_last_problem()
                    .unwrap_or_else(|| "fmi2Instantiate returned NULL".to_owned()),
            });
        }
        Ok(Instance {
            component,
            functions,
            name: name.to_owned(),
            time: 0.0,
            fatal: false,
            call_log,
            _callbacks: callbacks,
            environment,
            _binary: binary,
        })
    }

    /// The instance (unit) name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The time of the last communication point.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Turns a returned status into the module's policy (see the module doc).
    #[inline]
    fn check(&mut self, function: &'static str, raw: fmi2StatusRaw) -> Result<(), CallError> {
        if raw == 0 {
            return Ok(());
        }
        self.check_slow(function, raw)
    }

    #[cold]
    fn check_slow(&mut self, function: &'static str, raw: fmi2StatusRaw) -> Result<(), CallError> {
        let status = Status::from_raw(raw);
        let message = self.environment.take_last_problem();
        match status {
            Status::Ok => Ok(()),
            Status::Warning => {
                eprintln!(
                    "warning: unit `{}` at t = {} s: {function} returned fmi2Warning{}",
                    self.name,
                    display_time(self.time),
                    message.map(|m| format!(": {m}")).unwrap_or_default()
                );
                Ok(())
            }
            _ => {
                if status == Status::Fatal {
                    self.fatal = true;
                }
                Err(CallError {
                    unit: self.name.clone(),
                    function,
                    status,
                    time: self.time,
                    message,
                })
            }
        }
    }

    fn refuse_after_fatal(&self, function: &'static str) -> Result<(), CallError> {
        if self.fatal {
            return Err(CallError {
                unit: self.name.clone(),
                function,
                status: Status::Fatal,
                time: self.time,
                message: Some("not called: the instance returned fmi2Fatal before".into()),
            });
        }
        Ok(())
    }

    /// The one path of every FMI call after fmi2Instantiate: refused after fmi2Fatal, then `f` with the
    /// live component, then (with a call log) one line of `function(arguments) -> status`, `arguments`
    /// formatted after the call so that out-parameters show what the FMU wrote, then [`Self::check`].
    #[inline(always)]
    fn call(
        &mut self,
        function: &'static str,
        f: impl FnOnce(fmi2Component) -> fmi2StatusRaw,
        arguments: impl FnOnce() -> String,
    ) -> Result<(), CallError> {
        self.refuse_after_fatal(function)?;
        let raw = f(self.component);
        if self.call_log.is_some() {
            self.log_call(function, raw, arguments());
        }
        self.check(function, raw)
    }

    #[cold]
    #[inline(never)]
    fn log_call(&self, function: &str, raw: fmi2StatusRaw, arguments: String) {
        if let Some(log) = &self.call_log {
            let mut line = String::with_capacity(48 + arguments.len());
            let _ = write!(
                line,
                "[{}] {function}({arguments}) -> {}",
                self.name,
                Status::name_of_raw(raw)
            );
            (log.0)(&line);
        }
    }

    /// `fmi2SetDebugLogging(loggingOn, categories)`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), CallError> {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap_or_else(|_| CString::from(c"?")))
            .collect();
        let pointers: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let f = self.functions.set_debug_logging;
        self.call(
            "fmi2SetDebugLogging",
            // SAFETY: `call` passes the live component (not freed, no fmi2Fatal); `pointers` holds
            // `pointers.len()` pointers to the NUL-terminated strings of `owned`, which outlives the call.
            |c| unsafe {
                f(
                    c,
                    if on { FMI2_TRUE } else { FMI2_FALSE },
                    pointers.len(),
                    pointers.as_ptr(),
                )
            },
            || {
                format!(
                    "loggingOn={}, nCategories={}, categories={}",
                    boolean(on),
                    categories.len(),
                    list(categories)
                )
            },
        )
    }

    /// `fmi2SetupExperiment(tolerance?, start, stop?)`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), CallError> {
        let f = self.functions.setup_experiment;
        if !self.fatal {
            self.time = start;
        }
        self.call(
            "fmi2SetupExperiment",
            // SAFETY: `call` passes the live component; every other argument is a plain value.
            |c| unsafe {
                f(
                    c,
                    tolerance.is_some() as fmi2Boolean,
                    tolerance.unwrap_or(0.0),
                    start,
                    stop.is_some() as fmi2Boolean,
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
        )
    }

    fn call_component(
        &mut self,
        function: &'static str,
        f: fmi2ComponentFnTYPE,
    ) -> Result<(), CallError> {
        // SAFETY: `call` passes the live component; `f` is this library's `function`, which takes only
        // the component.
        self.call(function, |c| unsafe { f(c) }, String::new)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), CallError> {
        self.call_component(
            "fmi2EnterInitializationMode",
            self.functions.enter_initialization_mode,
        )
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), CallError> {
        self.call_component(
            "fmi2ExitInitializationMode",
            self.functions.exit_initialization_mode,
        )
    }

    pub fn terminate(&mut self) -> Result<(), CallError> {
        self.call_component("fmi2Terminate", self.functions.terminate)
    }

    pub fn reset(&mut self) -> Result<(), CallError> {
        self.call_component("fmi2Reset", self.functions.reset)
    }

    /// `fmi2GetReal` of `vrs` into `values` (same length).
    #[inline(always)]
    pub fn get_real(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &mut [f64],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        let n = vrs.len().min(values.len());
        let (f, out) = (self.functions.get_real, values.as_mut_ptr());
        self.call(
            "fmi2GetReal",
            // SAFETY: `call` passes the live component; `vrs` and `out` (= `values`) hold at least `n`
            // elements, and `values` is not otherwise borrowed until the call returns.
            |c| unsafe { f(c, vrs.as_ptr(), n, out) },
            || format!("vr={}, nvr={n}, value={}", list(vrs), list(&values[..n])),
        )
    }

    /// `fmi2SetReal` of `vrs` from `values` (same length).
    #[inline(always)]
    pub fn set_real(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &[f64],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        let n = vrs.len().min(values.len());
        let f = self.functions.set_real;
        self.call(
            "fmi2SetReal",
            // SAFETY: `call` passes the live component; `vrs` and `values` hold at least `n` elements.
            |c| unsafe { f(c, vrs.as_ptr(), n, values.as_ptr()) },
            || format!("vr={}, nvr={n}, value={}", list(vrs), list(&values[..n])),
        )
    }

    /// `fmi2GetInteger` (also enumerations).
    pub fn get_integer(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &mut [i32],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        let n = vrs.len().min(values.len());
        let (f, out) = (self.functions.get_integer, values.as_mut_ptr());
        self.call(
            "fmi2GetInteger",
            // SAFETY: `call` passes the live component; `vrs` and `out` (= `values`) hold at least `n`
            // elements, and `values` is not otherwise borrowed until the call returns.
            |c| unsafe { f(c, vrs.as_ptr(), n, out) },
            || format!("vr={}, nvr={n}, value={}", list(vrs), list(&values[..n])),
        )
    }

    /// `fmi2SetInteger` (also enumerations).
    pub fn set_integer(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &[i32],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        let n = vrs.len().min(values.len());
        let f = self.functions.set_integer;
        self.call(
            "fmi2SetInteger",
            // SAFETY: `call` passes the live component; `vrs` and `values` hold at least `n` elements.
            |c| unsafe { f(c, vrs.as_ptr(), n, values.as_ptr()) },
            || format!("vr={}, nvr={n}, value={}", list(vrs), list(&values[..n])),
        )
    }

    /// `fmi2GetBoolean`: fmi2Boolean is a C int, any non-zero value is true.
    pub fn get_boolean(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &mut [fmi2Boolean],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        let n = vrs.len().min(values.len());
        let (f, out) = (self.functions.get_boolean, values.as_mut_ptr());
        self.call(
            "fmi2GetBoolean",
            // SAFETY: `call` passes the live component; `vrs` and `out` (= `values`) hold at least `n`
            // elements, and `values` is not otherwise borrowed until the call returns.
            |c| unsafe { f(c, vrs.as_ptr(), n, out) },
            || format!("vr={}, nvr={n}, value={}", list(vrs), list(&values[..n])),
        )
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &[fmi2Boolean],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        let n = vrs.len().min(values.len());
        let f = self.functions.set_boolean;
        self.call(
            "fmi2SetBoolean",
            // SAFETY: `call` passes the live component; `vrs` and `values` hold at least `n` elements.
            |c| unsafe { f(c, vrs.as_ptr(), n, values.as_ptr()) },
            || format!("vr={}, nvr={n}, value={}", list(vrs), list(&values[..n])),
        )
    }

    /// `fmi2SetString` (strings are copied by the FMU during the call).
    pub fn set_string(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &[&str],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        self.refuse_after_fatal("fmi2SetString")?;
        let mut owned = Vec::with_capacity(values.len());
        for value in values {
            owned.push(CString::new(*value).map_err(|_| CallError {
                unit: self.name.clone(),
                function: "fmi2SetString",
                status: Status::Error,
                time: self.time,
                message: Some("the string contains a NUL byte".into()),
            })?);
        }
        let pointers: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let n = vrs.len().min(pointers.len());
        let f = self.functions.set_string;
        self.call(
            "fmi2SetString",
            // SAFETY: `call` passes the live component; `vrs` and `pointers` hold at least `n`
            // elements, each pointer to a NUL-terminated string of `owned`, alive until after the call.
            |c| unsafe { f(c, vrs.as_ptr(), n, pointers.as_ptr()) },
            || format!("vr={}, nvr={n}, value={}", list(vrs), list(&values[..n])),
        )
    }

    /// `fmi2GetString`: copied out at once (the FMU's pointers are valid only until its next call).
    pub fn get_string(&mut self, vrs: &[fmi2ValueReference]) -> Result<Vec<String>, CallError> {
        let mut pointers: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
        let (f, out) = (self.functions.get_string, pointers.as_mut_ptr());
        let copy = |pointers: &[fmi2String]| -> Vec<String> {
            pointers
                .iter()
                .map(|&p| {
                    if p.is_null() {
                        String::new()
                    } else {
                        // SAFETY: a non-null pointer the FMU returned from fmi2GetString, which points
                        // to a NUL-terminated string valid until the FMU's next call (none yet).
                        unsafe { CStr::from_ptr(p as *const c_char) }
                            .to_string_lossy()
                            .into_owned()
                    }
                })
                .collect()
        };
        self.call(
            "fmi2GetString",
            // SAFETY: `call` passes the live component; `vrs` and `out` (= `pointers`) hold vrs.len()
            // elements, and `pointers` is not otherwise borrowed until the call returns.
            |c| unsafe { f(c, vrs.as_ptr(), vrs.len(), out) },
            || {
                format!(
                    "vr={}, nvr={}, value={}",
                    list(vrs),
                    vrs.len(),
                    list(&copy(&pointers))
                )
            },
        )?;
        Ok(copy(&pointers))
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`; a failure is reported at `t`,
    /// the communication point the step starts from; on success the instance's time is `t + h`.
    #[inline(always)]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
        let f = self.functions.do_step;
        self.time = t;
        self.call(
            "fmi2DoStep",
            // SAFETY: `call` passes the live component; every other argument is a plain value.
            |c| unsafe { f(c, t, h, FMI2_TRUE) },
            || {
                format!(
                    "currentCommunicationPoint={t}, communicationStepSize={h}, \
                     noSetFMUStatePriorToCurrentPoint=fmi2True"
                )
            },
        )?;
        self.time = t + h;
        Ok(())
    }
}

impl Instance {
    /// After fmi2DoStep returned fmi2Discard (FMI 2.0 §4.2.3): `Some(last successful time)` if the
    /// slave says it has terminated (fmi2GetBooleanStatus(fmi2Terminated) is true, then
    /// fmi2GetRealStatus(fmi2LastSuccessfulTime)), `None` if it did not end itself or cannot say
    /// (a status function that fails: the discard is then reported as it is).
    pub fn ended_itself(&mut self) -> Option<f64> {
        let mut terminated: fmi2Boolean = FMI2_FALSE;
        let f = self.functions.get_boolean_status;
        let out: *mut fmi2Boolean = &mut terminated;
        self.call(
            "fmi2GetBooleanStatus",
            // SAFETY: `call` passes the live component; `out` points to `terminated`, alive and not
            // otherwise borrowed until the call returns.
            |c| unsafe { f(c, FMI2_TERMINATED, out) },
            || "s=fmi2Terminated".to_owned(),
        )
        .ok()?;
        if terminated == FMI2_FALSE {
            return None;
        }
        let mut time: f64 = self.time;
        let f = self.functions.get_real_status;
        let out: *mut f64 = &mut time;
        self.call(
            "fmi2GetRealStatus",
            // SAFETY: as above, `out` points to `time`.
            |c| unsafe { f(c, FMI2_LAST_SUCCESSFUL_TIME, out) },
            || "s=fmi2LastSuccessfulTime".to_owned(),
        )
        .ok()?;
        (time.is_finite() && time >= self.time).then(|| {
            self.time = time;
            time
        })
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if !self.fatal {
            // SAFETY: the component came from fmi2Instantiate, did not return fmi2Fatal and is freed
            // here exactly once; the callbacks and environment it may use during the call are still
            // alive (fields are dropped after this body).
            unsafe { (self.functions.free_instance)(self.component) };
            if let Some(log) = &self.call_log {
                (log.0)(&format!("[{}] fmi2FreeInstance()", self.name));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::display_time;

    /// Grid points as the loop computes them print as the decimal they stand for; a time that needs
    /// all 17 digits keeps 15 of them.
    #[test]
    fn times_print_as_communication_points() {
        assert_eq!(display_time(0.0 + 7.0 * 0.1), "0.7");
        assert_eq!(display_time(8.7 + 0.1), "8.8");
        assert_eq!(display_time(3.0 * 0.1), "0.3");
        assert_eq!(display_time(9.0), "9");
        assert_eq!(display_time(1.0 / 3.0), "0.333333333333333");
        assert_eq!(display_time(-2.5e-7), "-0.00000025");
    }
}
