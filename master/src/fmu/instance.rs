//! One instantiated co-simulation slave: the typed, checked wrapper around the `fmi2*` calls.
//!
//! Every call's status is checked the same way: fmi2OK passes; fmi2Warning is printed with the unit,
//! time and the FMU's last logged message, and the run goes on; fmi2Discard, fmi2Error and fmi2Fatal
//! become a [`CallError`] carrying the unit, the function, the time and that message. After
//! fmi2Fatal no further function is called (FMI 2.0 §2.1.3), not even fmi2FreeInstance.

use std::ffi::{c_char, CStr, CString};
use std::sync::Arc;

use super::callbacks::{callback_functions, InstanceEnvironment};
use super::ffi::*;
use super::library::Fmi2Functions;
use super::{Binary, FmuError};

/// A failed FMI call: which unit, which function, when, what the FMU said.
#[derive(Debug, Clone, thiserror::Error)]
#[error("unit `{unit}` at t = {time} s: {function} returned {}{}", status.name(), message.as_deref().map(|m| format!(": {m}")).unwrap_or_default())]
pub struct CallError {
    pub unit: String,
    pub function: &'static str,
    pub status: Status,
    pub time: f64,
    pub message: Option<String>,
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
    /// loggingOn)`.
    pub(super) fn new(
        binary: Arc<Binary>,
        fmu_path: &std::path::Path,
        name: &str,
        guid: &str,
        resource_location: &str,
        logging_on: bool,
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
        // SAFETY: all strings are NUL-terminated and live across the call (the standard says the FMU
        // copies them); `callbacks` and `environment` are boxed and kept in the Instance, so they outlive
        // the component.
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
                    self.time,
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

    /// `fmi2SetDebugLogging(loggingOn, categories)`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), CallError> {
        self.refuse_after_fatal("fmi2SetDebugLogging")?;
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap_or_else(|_| CString::from(c"?")))
            .collect();
        let pointers: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: component is live; `pointers` holds `pointers.len()` valid strings for the call.
        let raw = unsafe {
            (self.functions.set_debug_logging)(
                self.component,
                if on { FMI2_TRUE } else { FMI2_FALSE },
                pointers.len(),
                pointers.as_ptr(),
            )
        };
        self.check("fmi2SetDebugLogging", raw)
    }

    /// `fmi2SetupExperiment(tolerance?, start, stop?)`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), CallError> {
        self.refuse_after_fatal("fmi2SetupExperiment")?;
        self.time = start;
        // SAFETY: component is live; plain values.
        let raw = unsafe {
            (self.functions.setup_experiment)(
                self.component,
                tolerance.is_some() as fmi2Boolean,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", raw)
    }

    fn call_component(
        &mut self,
        function: &'static str,
        f: fmi2ComponentFnTYPE,
    ) -> Result<(), CallError> {
        self.refuse_after_fatal(function)?;
        // SAFETY: component is live; the function takes only the component.
        let raw = unsafe { f(self.component) };
        self.check(function, raw)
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
        self.refuse_after_fatal("fmi2GetReal")?;
        // SAFETY: component is live; both arrays have vrs.len() elements.
        let raw = unsafe {
            (self.functions.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.check("fmi2GetReal", raw)
    }

    /// `fmi2SetReal` of `vrs` from `values` (same length).
    #[inline(always)]
    pub fn set_real(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &[f64],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        self.refuse_after_fatal("fmi2SetReal")?;
        // SAFETY: component is live; both arrays have vrs.len() elements.
        let raw = unsafe {
            (self.functions.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetReal", raw)
    }

    /// `fmi2GetInteger` (also enumerations).
    pub fn get_integer(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &mut [i32],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        self.refuse_after_fatal("fmi2GetInteger")?;
        // SAFETY: component is live; both arrays have vrs.len() elements.
        let raw = unsafe {
            (self.functions.get_integer)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        };
        self.check("fmi2GetInteger", raw)
    }

    /// `fmi2SetInteger` (also enumerations).
    pub fn set_integer(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &[i32],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        self.refuse_after_fatal("fmi2SetInteger")?;
        // SAFETY: component is live; both arrays have vrs.len() elements.
        let raw = unsafe {
            (self.functions.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetInteger", raw)
    }

    /// `fmi2GetBoolean`: fmi2Boolean is a C int, any non-zero value is true.
    pub fn get_boolean(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &mut [fmi2Boolean],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        self.refuse_after_fatal("fmi2GetBoolean")?;
        // SAFETY: component is live; both arrays have vrs.len() elements.
        let raw = unsafe {
            (self.functions.get_boolean)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        };
        self.check("fmi2GetBoolean", raw)
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(
        &mut self,
        vrs: &[fmi2ValueReference],
        values: &[fmi2Boolean],
    ) -> Result<(), CallError> {
        debug_assert_eq!(vrs.len(), values.len());
        self.refuse_after_fatal("fmi2SetBoolean")?;
        // SAFETY: component is live; both arrays have vrs.len() elements.
        let raw = unsafe {
            (self.functions.set_boolean)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetBoolean", raw)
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
        // SAFETY: component is live; `pointers` holds vrs.len() valid strings for the call.
        let raw = unsafe {
            (self.functions.set_string)(self.component, vrs.as_ptr(), vrs.len(), pointers.as_ptr())
        };
        self.check("fmi2SetString", raw)
    }

    /// `fmi2GetString`: copied out at once (the FMU's pointers are valid only until its next call).
    pub fn get_string(&mut self, vrs: &[fmi2ValueReference]) -> Result<Vec<String>, CallError> {
        self.refuse_after_fatal("fmi2GetString")?;
        let mut pointers: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
        // SAFETY: component is live; both arrays have vrs.len() elements.
        let raw = unsafe {
            (self.functions.get_string)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                pointers.as_mut_ptr(),
            )
        };
        self.check("fmi2GetString", raw)?;
        Ok(pointers
            .iter()
            .map(|&p| {
                if p.is_null() {
                    String::new()
                } else {
                    // SAFETY: the FMU returned NUL-terminated strings valid until its next call.
                    unsafe { CStr::from_ptr(p as *const c_char) }
                        .to_string_lossy()
                        .into_owned()
                }
            })
            .collect())
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`; on success the instance's time is
    /// `t + h`.
    #[inline(always)]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
        self.refuse_after_fatal("fmi2DoStep")?;
        // SAFETY: component is live; plain values.
        let raw = unsafe { (self.functions.do_step)(self.component, t, h, FMI2_TRUE) };
        self.check("fmi2DoStep", raw)?;
        self.time = t + h;
        Ok(())
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if !self.fatal {
            // SAFETY: component is live and freed exactly once; the callbacks and environment it may use
            // during the call are still alive (fields are dropped after this).
            unsafe { (self.functions.free_instance)(self.component) };
        }
    }
}
