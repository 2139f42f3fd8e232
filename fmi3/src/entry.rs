//! The body of every `fmi3*` entry point, generic over the model. [`crate::export_fmu3!`] emits thin
//! `#[no_mangle] extern "C"` wrappers around these.
//!
//! Every function that takes an instance: checks the instance pointer, logs the call (category
//! `logCalls`), checks the state machine, checks its arguments, runs inside `catch_unwind` (a panic becomes
//! `fmi3Error` and the `Error` state — `fmi3Fatal`/`Fatal` during Reset — with the panic message logged),
//! and logs a failure as "`fmi3Xxx`: reason" under the category of the returned status. These are the
//! checks of the FMI 2.0 layer (`fmi2::entry`), in FMI 3.0 terms: a get or set names FMI 3.0 variables,
//! `nValues` must equal the number of values they hold (an array counts all its elements), an element of
//! an array is not a variable of its own.
//!
//! # Safety (for every function here)
//! The importer's side of the FMI contract: `instance` is NULL or an instance this FMU returned from
//! `fmi3InstantiateCoSimulation` and has not freed; an array pointer is NULL or valid for the count the
//! standard gives it; strings are NUL-terminated. Every other misuse — wrong state, NULL arrays, unknown
//! value references, counts that do not match, FMU-state pointers this instance does not own — is detected
//! and rejected.
#![allow(clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::any::Any;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::ptr;

use fmi2::{set_forbidden, Category, Environment, Logger, Model, Slot};

use crate::instance::{as_fmi2, Failure, Instance, Outcome, Snapshot, INSTANCE_MAGIC};
use crate::interface::{Interface, Variable3, VariableType};
use crate::state_machine::{Function, Phase};
use crate::types::*;

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic with a non-string payload".to_owned()
    }
}

/// The instance behind `c`, or `None` for NULL or a pointer without the instance magic.
unsafe fn instance<'a, M: Model>(c: fmi3Instance) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: by the importer's contract a non-NULL `c` is a live instance this FMU created (a
    // `Box<Instance<M>>`, properly aligned); the magic check catches the common mix-ups.
    let inst = unsafe { &mut *c.cast::<Instance<M>>() };
    (inst.magic == INSTANCE_MAGIC).then_some(inst)
}

/// Runs one entry point: instance check, call logging, state machine, panic guard, failure logging.
#[inline]
unsafe fn call<M: Model>(
    c: fmi3Instance,
    function: Function,
    args: impl FnOnce() -> String,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi3Status {
    // SAFETY: see the module's safety contract.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return fmi3Error;
    };
    if inst.log.enabled(Category::Calls) {
        inst.log.log(
            as_fmi2(fmi3OK),
            Category::Calls,
            &format!("{}({})", function.name(), args()),
        );
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        inst.check_phase(function)?;
        body(&mut *inst)
    }));
    let outcome = match result {
        Ok(outcome) => outcome,
        Err(payload) => {
            let fatal = function == Function::Reset;
            Err(Failure {
                status: if fatal { fmi3Fatal } else { fmi3Error },
                message: format!("the model panicked: {}", panic_message(payload.as_ref())),
                phase: Some(if fatal { Phase::Fatal } else { Phase::Error }),
            })
        }
    };
    inst.finish(function, outcome)
}

/// `p[..n]`, with NULL allowed only for `n == 0`.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Failure::rejected(format!(
            "{what} is NULL but its length is {n}"
        )));
    }
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Failure::rejected(format!(
            "length {n} of {what} is too large"
        )));
    }
    // SAFETY: non-NULL, and by the importer's contract valid for n elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Failure::rejected(format!(
            "{what} is NULL but its length is {n}"
        )));
    }
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Failure::rejected(format!(
            "length {n} of {what} is too large"
        )));
    }
    // SAFETY: non-NULL, and by the importer's contract valid for n elements and not aliased.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

fn name_of(v: &Variable3) -> String {
    format!("'{}' (valueReference {})", v.name, v.value_reference)
}

/// Why `vr` is not a variable of type `access`.
#[cold]
fn not_accessible(iface: &Interface, vr: fmi3ValueReference, access: VariableType) -> Failure {
    match iface.variable(vr) {
        Some(v) => Failure::rejected(format!(
            "{} is of type {}, not {access}",
            name_of(v),
            v.variable_type
        )),
        None => match iface.owner(vr) {
            Some((v, e)) => Failure::rejected(format!(
                "value reference {vr} is element {} of array {}, not a variable: FMI 3.0 reads and writes arrays whole",
                e + 1,
                name_of(v)
            )),
            None => Failure::rejected(format!("unknown value reference {vr}")),
        },
    }
}

/// Checks that every value reference of a get/set is a variable accessed by the `access` functions and
/// that `n_values` is the number of values they hold.
#[inline]
fn check_values(
    iface: &Interface,
    vrs: &[fmi3ValueReference],
    access: VariableType,
    n_values: usize,
) -> Result<(), Failure> {
    let mut total = 0usize;
    for &vr in vrs {
        match iface.variable(vr) {
            Some(v) if v.variable_type.access() == access => total += v.len(),
            _ => return Err(not_accessible(iface, vr, access)),
        }
    }
    if total != n_values {
        return Err(Failure::rejected(format!(
            "nValues = {n_values}, but the {} value references hold {total} values",
            vrs.len()
        )));
    }
    Ok(())
}

/// Validates element `k` (0-based) of variable `v` for a set of `value` (its number, for the range and
/// NaN checks) in the instance's state: one table read in the common case.
#[inline]
fn check_set(
    inst: &Instance<impl Model>,
    v: &Variable3,
    k: usize,
    number: Option<f64>,
) -> Result<(), Failure> {
    let Some(range) = &v.elements else {
        return Err(Failure::rejected(format!(
            "cannot set {}: it is the independent variable",
            name_of(v)
        )));
    };
    let vr = v.value_reference + k as u32;
    let family = inst.interface.table().definition().variables[range.start]
        .base_type
        .family();
    let free = inst
        .interface
        .table()
        .access(vr)
        .freely_settable(family, inst.phase.as_fmi2());
    if free && number.is_none_or(|x| !x.is_nan()) {
        return Ok(());
    }
    explain_set(inst, v, k, number)
}

/// The full check of one set element, with the reason of a refusal.
#[inline(never)]
fn explain_set(
    inst: &Instance<impl Model>,
    v: &Variable3,
    k: usize,
    number: Option<f64>,
) -> Result<(), Failure> {
    let vr = v.value_reference + k as u32;
    let Some(slot): Option<&Slot> = inst.interface.table().slot(vr) else {
        return Err(Failure::rejected(format!("unknown value reference {vr}")));
    };
    let what = if v.is_array() {
        format!("element {} of {}", k + 1, name_of(v))
    } else {
        name_of(v)
    };
    if let Some(reason) = set_forbidden(slot, inst.phase.as_fmi2()) {
        return Err(Failure::rejected(format!(
            "cannot set {} in state {}: {reason}",
            name_of(v),
            inst.phase
        )));
    }
    if let Some(x) = number {
        let below = slot.min.is_some_and(|m| x < m);
        let above = slot.max.is_some_and(|m| x > m);
        if x.is_nan() || below || above {
            return Err(Failure::rejected(format!(
                "value {x} for {what} is outside its range [{}, {}]",
                slot.min.map_or("-inf".into(), |m| m.to_string()),
                slot.max.map_or("inf".into(), |m| m.to_string())
            )));
        }
        if let Some(items) = &slot.items {
            if !items.contains(&(x as i32)) {
                return Err(Failure::rejected(format!(
                    "value {x} for {what} is not an item of its enumeration ({})",
                    items
                        .iter()
                        .map(i32::to_string)
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
        }
    }
    Ok(())
}

/// The model refused FMI 2.0 element `vr`.
fn model_rejected(iface: &Interface, vr: fmi3ValueReference, e: String) -> Failure {
    match iface.owner(vr) {
        Some((v, k)) if v.is_array() => {
            Failure::rejected(format!("element {} of {}: {e}", k + 1, name_of(v)))
        }
        Some((v, _)) => Failure::rejected(format!("{}: {e}", name_of(v))),
        None => Failure::rejected(format!("value reference {vr}: {e}")),
    }
}

// ---- Common functions -------------------------------------------------------------------------

pub fn get_version() -> *const c_char {
    fmi3Version.as_ptr()
}

pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: module contract (`categories` NULL or valid for `n` elements).
    unsafe {
        call::<M>(
            c,
            Function::SetDebugLogging,
            || format!("loggingOn={logging_on}, nCategories={n}"),
            |inst| {
                let names = slice(categories, n, "categories[]")?;
                let mut selected = Vec::new();
                for (i, &p) in names.iter().enumerate() {
                    if p.is_null() {
                        return Err(Failure::rejected(format!("categories[{i}] is NULL")));
                    }
                    // SAFETY: non-NULL, NUL-terminated by contract.
                    let name = CStr::from_ptr(p).to_string_lossy();
                    match Category::parse(&name) {
                        Some(cs) => selected.extend(cs),
                        None => {
                            let known: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
                            return Err(Failure::rejected(format!(
                                "unknown log category '{name}' (this FMU has {} and {})",
                                known.join(", "),
                                fmi2::logging::LOG_ALL
                            )));
                        }
                    }
                }
                inst.log.set_debug_logging(logging_on, &selected);
                Ok(fmi3OK)
            },
        )
    }
}

/// The callback in the type the shared [`Logger`] takes (same C signature; statuses number alike).
fn log_callback(callback: fmi3LogMessageCallback) -> fmi2::logging::LogMessageCallback {
    // SAFETY: `fmi3Status` and `fmi2Status` are both `repr(transparent)` over `u32`, so the two function
    // pointer types have the same ABI; the pointer is only ever called with that signature.
    callback.map(|f| unsafe {
        std::mem::transmute::<
            unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String),
            unsafe extern "C" fn(
                *mut std::ffi::c_void,
                fmi2::types::fmi2Status,
                *const c_char,
                *const c_char,
            ),
        >(f)
    })
}

/// Text of an optional C string argument.
unsafe fn text(p: fmi3String) -> Option<String> {
    // SAFETY: non-NULL arguments of fmi3Instantiate* are NUL-terminated by the importer's contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// A logger for a failed instantiation (the instance name as given, empty if NULL).
unsafe fn instantiation_logger(
    name: fmi3String,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> Logger {
    // SAFETY: module contract.
    let name = unsafe { text(name) }.unwrap_or_default();
    Logger::fmi3(
        log_callback(log_message),
        env,
        CString::new(name.replace('\0', "")).unwrap_or_default(),
        false,
    )
}

pub unsafe fn instantiate_model_exchange<M: Model>(
    instance_name: fmi3String,
    _token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: module contract.
        let log = unsafe { instantiation_logger(instance_name, env, log_message) };
        log.error(&format!(
            "fmi3InstantiateModelExchange: {} implements co-simulation only (no <ModelExchange> in modelDescription.xml); use fmi3InstantiateCoSimulation",
            M::definition().model_identifier
        ));
    }));
    ptr::null_mut()
}

pub unsafe fn instantiate_scheduled_execution<M: Model>(
    instance_name: fmi3String,
    _token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock: fmi3LockPreemptionCallback,
    _unlock: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: module contract.
        let log = unsafe { instantiation_logger(instance_name, env, log_message) };
        log.error(&format!(
            "fmi3InstantiateScheduledExecution: {} implements co-simulation only (no <ScheduledExecution> in modelDescription.xml); use fmi3InstantiateCoSimulation",
            M::definition().model_identifier
        ));
    }));
    ptr::null_mut()
}

pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    required_intermediate: *const fmi3ValueReference,
    n_required_intermediate: usize,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: module contract.
        unsafe {
            instantiate_checked::<M>(
                instance_name,
                token,
                resource_path,
                visible,
                logging_on,
                event_mode_used,
                early_return_allowed,
                required_intermediate,
                n_required_intermediate,
                env,
                log_message,
                intermediate_update,
            )
        }
    }));
    result.unwrap_or(ptr::null_mut())
}

unsafe fn instantiate_checked<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate: *const fmi3ValueReference,
    n_required_intermediate: usize,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    // SAFETY: module contract (strings NUL-terminated or NULL).
    let name = unsafe { text(instance_name) };
    let log = Logger::fmi3(
        log_callback(log_message),
        env,
        CString::new(name.clone().unwrap_or_default()).unwrap_or_default(),
        logging_on,
    );
    let fail = |message: String| {
        log.error(&format!("fmi3InstantiateCoSimulation: {message}"));
        ptr::null_mut()
    };
    let interface = match fmi2::Table::build(M::definition()).and_then(Interface::build) {
        Ok(i) => i,
        Err(e) => return fail(format!("the model definition is invalid: {e}")),
    };
    let Some(name) = name.filter(|n| !n.is_empty()) else {
        return fail("instanceName is NULL or empty".into());
    };
    if event_mode_used {
        return fail(
            "eventModeUsed is true, but this FMU has no Event Mode (hasEventMode=\"false\")".into(),
        );
    }
    if n_required_intermediate > 0 {
        return fail(format!(
            "{n_required_intermediate} requiredIntermediateVariables given, but this FMU provides no intermediate update (providesIntermediateUpdate=\"false\")"
        ));
    }
    // SAFETY: module contract.
    let Some(token) = (unsafe { text(token) }) else {
        return fail("instantiationToken is NULL".into());
    };
    if token.as_bytes() != interface.token_c().to_bytes() {
        return fail(format!(
            "instantiationToken {token} does not match this binary's {} (modelDescription.xml from another build?)",
            interface.token()
        ));
    }
    // FMI 3.0 passes the resources directory as a native path (ending in a separator), not a URI.
    // SAFETY: module contract.
    let resource_dir = unsafe { text(resource_path) }
        .filter(|p| !p.is_empty())
        .map(PathBuf::from);
    let env = Environment {
        instance_name: name,
        resource_dir,
    };
    let model = match catch_unwind(AssertUnwindSafe(|| M::instantiate(&env))) {
        Ok(Ok(m)) => m,
        Ok(Err(e)) => return fail(e),
        Err(p) => return fail(format!("the model panicked: {}", panic_message(p.as_ref()))),
    };
    Box::into_raw(Box::new(Instance::new(interface, env, log, model))).cast()
}

pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    // SAFETY: module contract; `c` is not used again after this call.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return;
    };
    if inst.log.enabled(Category::Calls) {
        inst.log
            .log(as_fmi2(fmi3OK), Category::Calls, "fmi3FreeInstance()");
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        inst.magic = 0;
        for p in inst.states.drain() {
            // SAFETY: every address in `states` is a live Box<Snapshot<M>> this instance leaked.
            drop(unsafe { Box::from_raw(p as *mut Snapshot<M>) });
        }
        // SAFETY: `c` is the Box<Instance<M>> fmi3InstantiateCoSimulation leaked; not used after this.
        drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
    }));
}

pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(
            c,
            Function::EnterInitializationMode,
            || {
                format!("toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time}")
            },
            |inst| {
                inst.enter_initialization(
                    tolerance_defined.then_some(tolerance),
                    start_time,
                    stop_time_defined.then_some(stop_time),
                )
            },
        )
    }
}

pub unsafe fn exit_initialization_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(c, Function::ExitInitializationMode, String::new, |i| {
            i.exit_initialization()
        })
    }
}

pub unsafe fn terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: module contract.
    unsafe { call::<M>(c, Function::Terminate, String::new, |i| i.terminate()) }
}

pub unsafe fn reset<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: module contract.
    unsafe { call::<M>(c, Function::Reset, String::new, |i| i.reset()) }
}

// ---- Getting and setting values -------------------------------------------------------------------

/// The body of the numeric and Boolean getters: every value reference and `nValues` checked first
/// (skipped when the call repeats the list [`Instance::checked`] keeps for `function` in the same
/// state), then `read` fills the values from the variables' FMI 2.0 elements, all at once
/// (`Err((i, reason))`: the model refused element `i`); `time` gives the value of the independent
/// variable, which a list holding it reads variable by variable.
#[inline]
unsafe fn get_values<M: Model, T>(
    c: fmi3Instance,
    function: Function,
    access: VariableType,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut T,
    n_values: usize,
    time: impl Fn(f64) -> T,
    read: impl Fn(&M, &[fmi3ValueReference], &mut [T]) -> Result<(), (usize, String)>,
) -> fmi3Status {
    // SAFETY: module contract (`vr` valid for `nvr`, `value` for `n_values` elements).
    unsafe {
        call::<M>(
            c,
            function,
            || format!("nValueReferences={nvr}, nValues={n_values}"),
            |inst| {
                let vrs = slice(vr, nvr, "valueReferences[]")?;
                let out = slice_mut(value, n_values, "values[]")?;
                let phase = inst.phase;
                let slot = Instance::<M>::checked_slot(function);
                if let Some(s) = slot {
                    let checked = &inst.checked[s];
                    if checked.list.matches(vrs, phase) && checked.elements.len() == n_values {
                        return read_elements(inst, &inst.checked[s].elements, out, &read);
                    }
                }
                check_values(&inst.interface, vrs, access, n_values)?;
                if !holds_time(&inst.interface, vrs) {
                    let elements = match slot {
                        Some(s) => {
                            inst.checked[s].list.remember(vrs, phase);
                            &mut inst.checked[s].elements
                        }
                        None => &mut inst.elements,
                    };
                    expand(&inst.interface, vrs, elements);
                    let elements = match slot {
                        Some(s) => &inst.checked[s].elements,
                        None => &inst.elements,
                    };
                    return read_elements(inst, elements, out, &read);
                }
                let mut at = 0;
                for &r in vrs {
                    let Some(v) = inst.interface.variable(r) else {
                        continue; // checked above
                    };
                    let n = v.len();
                    if v.elements.is_none() {
                        out[at] = time(inst.time);
                    } else {
                        inst.elements.clear();
                        inst.elements.extend(v.element_vrs());
                        read(&inst.model, &inst.elements, &mut out[at..at + n]).map_err(
                            |(i, e)| model_rejected(&inst.interface, inst.elements[i], e),
                        )?;
                    }
                    at += n;
                }
                Ok(fmi3OK)
            },
        )
    }
}

/// `read` of FMI 2.0 `elements` into `out` (as long), a refusal named by its variable.
#[inline]
fn read_elements<M: Model, T>(
    inst: &Instance<M>,
    elements: &[fmi3ValueReference],
    out: &mut [T],
    read: &impl Fn(&M, &[fmi3ValueReference], &mut [T]) -> Result<(), (usize, String)>,
) -> Outcome {
    read(&inst.model, elements, out)
        .map_err(|(i, e)| model_rejected(&inst.interface, elements[i], e))?;
    Ok(fmi3OK)
}

/// Whether the checked list `vrs` names the independent variable (which has no FMI 2.0 element).
fn holds_time(iface: &Interface, vrs: &[fmi3ValueReference]) -> bool {
    vrs.iter()
        .any(|&r| iface.variable(r).is_some_and(|v| v.elements.is_none()))
}

/// `elements` = the FMI 2.0 element value references of the variables `vrs`, in order.
fn expand(iface: &Interface, vrs: &[fmi3ValueReference], elements: &mut Vec<fmi3ValueReference>) {
    elements.clear();
    for &r in vrs {
        if let Some(v) = iface.variable(r) {
            elements.extend(v.element_vrs());
        }
    }
}

/// `out[i] = read(vrs[i])`, stopping at the first refusal.
#[inline]
fn each<T>(
    vrs: &[fmi3ValueReference],
    out: &mut [T],
    read: impl Fn(fmi3ValueReference) -> Result<T, String>,
) -> Result<(), (usize, String)> {
    for (i, (r, o)) in vrs.iter().zip(out.iter_mut()).enumerate() {
        *o = read(*r).map_err(|e| (i, e))?;
    }
    Ok(())
}

/// The body of the numeric and Boolean setters: every value reference, `nValues` and every element
/// validated before any is applied, so a refused call changes nothing the layer can check; `write` then
/// applies all elements of the call at once (`Err((i, reason))`: the model refused element `i`). A call
/// that repeats the list [`Instance::checked`] keeps for `function` (kept only when every element is
/// freely settable in that state) checks only its values.
#[inline]
unsafe fn set_values<M: Model, T: Copy>(
    c: fmi3Instance,
    function: Function,
    access: VariableType,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const T,
    n_values: usize,
    number: impl Fn(T) -> Result<Option<f64>, String>,
    write: impl FnOnce(&mut M, &[fmi3ValueReference], &[T]) -> Result<(), (usize, String)>,
) -> fmi3Status {
    // SAFETY: module contract (`vr` valid for `nvr`, `value` for `n_values` elements).
    unsafe {
        call::<M>(
            c,
            function,
            || format!("nValueReferences={nvr}, nValues={n_values}"),
            |inst| {
                let vrs = slice(vr, nvr, "valueReferences[]")?;
                let vals = slice(value, n_values, "values[]")?;
                let phase = inst.phase;
                let slot = Instance::<M>::checked_slot(function);
                let remembered = slot.is_some_and(|s| {
                    inst.checked[s].list.matches(vrs, phase)
                        && inst.checked[s].elements.len() == n_values
                });
                if remembered {
                    // Every element freely settable in this state: only the values are left to check.
                    let refused = vals
                        .iter()
                        .any(|&x| number(x).map_or(true, |x| x.is_some_and(f64::is_nan)));
                    if refused {
                        validate_set(inst, vrs, vals, &number)?;
                    }
                } else {
                    check_values(&inst.interface, vrs, access, n_values)?;
                    validate_set(inst, vrs, vals, &number)?;
                    let elements = match slot {
                        Some(s) => {
                            if freely_settable(inst, vrs) {
                                inst.checked[s].list.remember(vrs, phase);
                            } else {
                                inst.checked[s].list.forget();
                            }
                            &mut inst.checked[s].elements
                        }
                        None => &mut inst.elements,
                    };
                    expand(&inst.interface, vrs, elements);
                }
                let elements = match slot {
                    Some(s) => &inst.checked[s].elements,
                    None => &inst.elements,
                };
                write(&mut inst.model, elements, vals)
                    .map_err(|(i, e)| model_rejected(&inst.interface, elements[i], e))?;
                Ok(fmi3OK)
            },
        )
    }
}

/// Validates every value of a set of the (checked) variables `vrs`: its number, then its element
/// ([`check_set`]).
fn validate_set<T: Copy>(
    inst: &Instance<impl Model>,
    vrs: &[fmi3ValueReference],
    vals: &[T],
    number: &impl Fn(T) -> Result<Option<f64>, String>,
) -> Result<(), Failure> {
    let mut at = 0;
    for &r in vrs {
        let Some(v) = inst.interface.variable(r) else {
            continue; // checked by check_values
        };
        for k in 0..v.len() {
            let x = number(vals[at + k]).map_err(|e| {
                Failure::rejected(format!("value {} for {}: {e}", at + k, name_of(v)))
            })?;
            check_set(inst, v, k, x)?;
        }
        at += v.len();
    }
    Ok(())
}

/// Whether every element of the (checked) variables `vrs` is freely settable in the instance's state
/// (settable now and without bounds: [`fmi2::Table::access`]).
fn freely_settable(inst: &Instance<impl Model>, vrs: &[fmi3ValueReference]) -> bool {
    let table = inst.interface.table();
    let phase = inst.phase.as_fmi2();
    vrs.iter().all(|&r| {
        inst.interface.variable(r).is_some_and(|v| {
            let Some(range) = &v.elements else {
                return false;
            };
            let family = table.definition().variables[range.start].base_type.family();
            v.element_vrs()
                .all(|e| table.access(e).freely_settable(family, phase))
        })
    })
}

/// `write(vrs[i], vals[i])`, stopping at the first refusal.
#[inline]
fn apply<T: Copy>(
    vrs: &[fmi3ValueReference],
    vals: &[T],
    mut write: impl FnMut(fmi3ValueReference, T) -> Result<(), String>,
) -> Result<(), (usize, String)> {
    for (i, (r, v)) in vrs.iter().zip(vals).enumerate() {
        write(*r, *v).map_err(|e| (i, e))?;
    }
    Ok(())
}

pub unsafe fn get_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        get_values::<M, _>(
            c,
            Function::GetFloat64,
            VariableType::Float64,
            vr,
            nvr,
            value,
            n_values,
            |t| t,
            |m, vrs, out| {
                m.get_reals(vrs, out);
                Ok(())
            },
        )
    }
}

pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        set_values::<M, _>(
            c,
            Function::SetFloat64,
            VariableType::Float64,
            vr,
            nvr,
            value,
            n_values,
            |x| Ok(Some(x)),
            |m, vrs, vals| m.set_reals(vrs, vals),
        )
    }
}

pub unsafe fn get_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        get_values::<M, _>(
            c,
            Function::GetInt32,
            VariableType::Int32,
            vr,
            nvr,
            value,
            n_values,
            |_| 0,
            |m, vrs, out| each(vrs, out, |r| m.get_integer(r)),
        )
    }
}

pub unsafe fn set_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        set_values::<M, _>(
            c,
            Function::SetInt32,
            VariableType::Int32,
            vr,
            nvr,
            value,
            n_values,
            |x| Ok(Some(f64::from(x))),
            |m, vrs, vals| apply(vrs, vals, |r, x| m.set_integer(r, x)),
        )
    }
}

/// Enumerations (FMI 3.0 accesses them as Int64; the model keeps them as FMI 2.0 Integers).
pub unsafe fn get_int64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        get_values::<M, _>(
            c,
            Function::GetInt64,
            VariableType::Int64,
            vr,
            nvr,
            value,
            n_values,
            |_| 0,
            |m, vrs, out| each(vrs, out, |r| m.get_integer(r).map(i64::from)),
        )
    }
}

pub unsafe fn set_int64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        set_values::<M, _>(
            c,
            Function::SetInt64,
            VariableType::Int64,
            vr,
            nvr,
            value,
            n_values,
            |x| match i32::try_from(x) {
                Ok(i) => Ok(Some(f64::from(i))),
                Err(_) => Err(format!("{x} is not an item of the enumeration")),
            },
            |m, vrs, vals| apply(vrs, vals, |r, x| m.set_integer(r, x as i32)),
        )
    }
}

pub unsafe fn get_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        get_values::<M, _>(
            c,
            Function::GetBoolean,
            VariableType::Boolean,
            vr,
            nvr,
            value,
            n_values,
            |_| false,
            |m, vrs, out| each(vrs, out, |r| m.get_boolean(r)),
        )
    }
}

pub unsafe fn set_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract. The values are read as bytes (C's `bool` may hold any byte).
    unsafe {
        set_values::<M, u8>(
            c,
            Function::SetBoolean,
            VariableType::Boolean,
            vr,
            nvr,
            value.cast::<u8>(),
            n_values,
            |_| Ok(None),
            |m, vrs, vals| apply(vrs, vals, |r, b| m.set_boolean(r, b != 0)),
        )
    }
}

pub unsafe fn get_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut fmi3String,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(
            c,
            Function::GetString,
            || format!("nValueReferences={nvr}, nValues={n_values}"),
            |inst| {
                let vrs = slice(vr, nvr, "valueReferences[]")?;
                let out = slice_mut(value, n_values, "values[]")?;
                check_values(&inst.interface, vrs, VariableType::String, n_values)?;
                let mut strings = Vec::with_capacity(n_values);
                for &r in vrs {
                    let Some(v) = inst.interface.variable(r) else {
                        continue;
                    };
                    for e in v.element_vrs() {
                        let s = inst
                            .model
                            .get_string(e)
                            .map_err(|m| model_rejected(&inst.interface, e, m))?;
                        strings.push(CString::new(s).map_err(|_| {
                            model_rejected(&inst.interface, e, "value contains a NUL byte".into())
                        })?);
                    }
                }
                // The previous call's strings stay valid until now, as the standard requires.
                inst.strings = strings;
                for (o, s) in out.iter_mut().zip(&inst.strings) {
                    *o = s.as_ptr();
                }
                Ok(fmi3OK)
            },
        )
    }
}

pub unsafe fn set_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const fmi3String,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(
            c,
            Function::SetString,
            || format!("nValueReferences={nvr}, nValues={n_values}"),
            |inst| {
                let vrs = slice(vr, nvr, "valueReferences[]")?;
                let vals = slice(value, n_values, "values[]")?;
                check_values(&inst.interface, vrs, VariableType::String, n_values)?;
                let mut texts = Vec::with_capacity(n_values);
                let mut at = 0;
                for &r in vrs {
                    let Some(v) = inst.interface.variable(r) else {
                        continue;
                    };
                    for k in 0..v.len() {
                        check_set(inst, v, k, None)?;
                        let p = vals[at];
                        if p.is_null() {
                            return Err(Failure::rejected(format!("values[{at}] is NULL")));
                        }
                        // SAFETY: non-NULL, NUL-terminated by contract; copied before returning.
                        let s = CStr::from_ptr(p).to_str().map_err(|e| {
                            Failure::rejected(format!("values[{at}] is not UTF-8: {e}"))
                        })?;
                        texts.push((v.value_reference + k as u32, s));
                        at += 1;
                    }
                }
                for (e, s) in texts {
                    inst.model
                        .set_string(e, s)
                        .map_err(|m| model_rejected(&inst.interface, e, m))?;
                }
                Ok(fmi3OK)
            },
        )
    }
}

/// The getters and setters of types this FMU has no variables of (Float32, the 8-, 16- and unsigned
/// integers, Binary, Clock): the same checks as for the others — pointers against their counts, every
/// value reference a variable of the type, which none is — so a call with references fails and names
/// them, and a call without is fmi3OK.
pub unsafe fn absent_type<M: Model>(
    c: fmi3Instance,
    function: Function,
    access: VariableType,
    vr: *const fmi3ValueReference,
    nvr: usize,
    sizes_null: bool,
    values_null: bool,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(
            c,
            function,
            || format!("nValueReferences={nvr}, nValues={n_values}"),
            |inst| {
                let vrs = slice(vr, nvr, "valueReferences[]")?;
                if n_values > 0 && values_null {
                    return Err(Failure::rejected(format!(
                        "values[] is NULL but its length is {n_values}"
                    )));
                }
                if n_values > 0 && sizes_null {
                    return Err(Failure::rejected(format!(
                        "valueSizes[] is NULL but its length is {n_values}"
                    )));
                }
                check_values(&inst.interface, vrs, access, n_values)?;
                Ok(fmi3OK)
            },
        )
    }
}

// ---- Variable dependencies ------------------------------------------------------------------------

/// The output whose dependencies are asked for.
fn dependent(iface: &Interface, vr: fmi3ValueReference) -> Result<&Variable3, Failure> {
    let Some(v) = iface.variable(vr) else {
        return Err(not_accessible(iface, vr, VariableType::Float64));
    };
    if v.causality != fmi2::Causality::Output {
        return Err(Failure::rejected(format!(
            "{} is not an output: only outputs have dependencies here (<ModelStructure><Output>)",
            name_of(v)
        )));
    }
    Ok(v)
}

/// Every (element of dependent, independent variable, element of independent) triple of `v`, with FMI
/// 3.0's element indices: 0 for a scalar, 1-based serialized index for an array element.
fn dependency_triples(iface: &Interface, v: &Variable3) -> Vec<(usize, fmi3ValueReference, usize)> {
    let index = |x: &Variable3, k: usize| if x.is_array() { k + 1 } else { 0 };
    (0..v.len())
        .flat_map(|k| {
            iface
                .dependencies(v, k)
                .into_iter()
                .map(move |(u, e)| (index(v, k), u.value_reference, index(u, e)))
        })
        .collect()
}

/// The dependencies of `<ModelStructure><Output>` (valid in Step Mode; the initialization dependencies
/// are in modelDescription.xml's `<InitialUnknown>`s).
pub unsafe fn get_number_of_variable_dependencies<M: Model>(
    c: fmi3Instance,
    vr: fmi3ValueReference,
    n: *mut usize,
) -> fmi3Status {
    // SAFETY: module contract (`n` NULL or valid to write).
    unsafe {
        call::<M>(
            c,
            Function::GetNumberOfVariableDependencies,
            || format!("valueReference={vr}"),
            |inst| {
                if n.is_null() {
                    return Err(Failure::rejected("nDependencies is NULL"));
                }
                let v = dependent(&inst.interface, vr)?;
                *n = dependency_triples(&inst.interface, v).len();
                Ok(fmi3OK)
            },
        )
    }
}

pub unsafe fn get_variable_dependencies<M: Model>(
    c: fmi3Instance,
    vr: fmi3ValueReference,
    element_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_of_independent: *mut usize,
    kinds: *mut fmi3DependencyKind,
    n: usize,
) -> fmi3Status {
    // SAFETY: module contract (each array NULL or valid for `n` elements).
    unsafe {
        call::<M>(
            c,
            Function::GetVariableDependencies,
            || format!("dependent={vr}, nDependencies={n}"),
            |inst| {
                let v = dependent(&inst.interface, vr)?;
                let triples = dependency_triples(&inst.interface, v);
                if n != triples.len() {
                    return Err(Failure::rejected(format!(
                        "nDependencies = {n}, but {} has {} (fmi3GetNumberOfVariableDependencies)",
                        name_of(v),
                        triples.len()
                    )));
                }
                let a = slice_mut(element_of_dependent, n, "elementIndicesOfDependent[]")?;
                let b = slice_mut(independents, n, "independents[]")?;
                let e = slice_mut(element_of_independent, n, "elementIndicesOfIndependents[]")?;
                let k = slice_mut(kinds, n, "dependencyKinds[]")?;
                for (i, (d, u, ue)) in triples.into_iter().enumerate() {
                    a[i] = d;
                    b[i] = u;
                    e[i] = ue;
                    // No linearity information: the FMI 2.0 table knows only that there is a dependency.
                    k[i] = fmi3Dependent;
                }
                Ok(fmi3OK)
            },
        )
    }
}

// ---- FMU state -------------------------------------------------------------------------------

/// The snapshot behind `p` if this instance created it and has not freed it.
fn owned_state<'a, M: Model>(
    inst: &Instance<M>,
    p: fmi3FMUState,
) -> Result<&'a mut Snapshot<M>, Failure> {
    if p.is_null() {
        return Err(Failure::rejected("FMUState is NULL"));
    }
    if !inst.states.contains(&(p as usize)) {
        return Err(Failure::rejected(format!(
            "FMUState {p:p} was not created by this instance or was already freed"
        )));
    }
    // SAFETY: addresses in `states` are live Box<Snapshot<M>>s owned by this instance.
    Ok(unsafe { &mut *p.cast::<Snapshot<M>>() })
}

/// Stores `snapshot` in `*slot`: into the state already there (which must be ours) or a new one.
unsafe fn store_state<M: Model>(
    inst: &mut Instance<M>,
    slot: *mut fmi3FMUState,
    snapshot: Snapshot<M>,
) -> Outcome {
    if slot.is_null() {
        return Err(Failure::rejected(
            "FMUState (the pointer to the state) is NULL",
        ));
    }
    // SAFETY: non-NULL pointer to the importer's fmi3FMUState variable.
    let existing = unsafe { *slot };
    if existing.is_null() {
        let p = Box::into_raw(Box::new(snapshot));
        inst.states.insert(p as usize);
        // SAFETY: as above.
        unsafe { *slot = p.cast() };
    } else {
        *owned_state(inst, existing)? = snapshot;
    }
    Ok(fmi3OK)
}

pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(c, Function::GetFMUState, String::new, |inst| {
            let snapshot = inst.take_snapshot();
            store_state(inst, state, snapshot)
        })
    }
}

pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(
            c,
            Function::SetFMUState,
            || format!("FMUState={state:p}"),
            |inst| {
                let s = owned_state(inst, state)?;
                inst.restore(s);
                Ok(fmi3OK)
            },
        )
    }
}

pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(c, Function::FreeFMUState, String::new, |inst| {
            if state.is_null() {
                return Err(Failure::rejected(
                    "FMUState (the pointer to the state) is NULL",
                ));
            }
            let p = *state;
            if p.is_null() {
                return Ok(fmi3OK); // the standard: freeing a NULL state is ignored
            }
            owned_state(inst, p)?;
            inst.states.remove(&(p as usize));
            // SAFETY: it was in `states`, so it is our live Box; removed from the set first.
            drop(Box::from_raw(p.cast::<Snapshot<M>>()));
            *state = ptr::null_mut();
            Ok(fmi3OK)
        })
    }
}

pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(c, Function::SerializedFMUStateSize, String::new, |inst| {
            if size.is_null() {
                return Err(Failure::rejected("size is NULL"));
            }
            let s = owned_state(inst, state)?;
            *size = inst.serialize(s).len();
            Ok(fmi3OK)
        })
    }
}

pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(
            c,
            Function::SerializeFMUState,
            || format!("size={size}"),
            |inst| {
                let s = owned_state(inst, state)?;
                let data = inst.serialize(s);
                if size != data.len() {
                    return Err(Failure::rejected(format!(
                        "size {size} differs from fmi3SerializedFMUStateSize = {}",
                        data.len()
                    )));
                }
                slice_mut(bytes, size, "serializedState[]")?.copy_from_slice(&data);
                Ok(fmi3OK)
            },
        )
    }
}

pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(
            c,
            Function::DeserializeFMUState,
            || format!("size={size}"),
            |inst| {
                let data = slice(bytes, size, "serializedState[]")?;
                let snapshot = inst.deserialize(data).map_err(Failure::rejected)?;
                store_state(inst, state, snapshot)
            },
        )
    }
}

// ---- Co-simulation ---------------------------------------------------------------------------

pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: module contract (each out-pointer NULL or valid to write).
    unsafe {
        call::<M>(
            c,
            Function::DoStep,
            || {
                format!("currentCommunicationPoint={t}, communicationStepSize={h}, noSetFMUStatePriorToCurrentPoint={no_set_prior}")
            },
            |inst| {
                let outs = [
                    (event_handling_needed.is_null(), "eventHandlingNeeded"),
                    (terminate_simulation.is_null(), "terminateSimulation"),
                    (early_return.is_null(), "earlyReturn"),
                    (last_successful_time.is_null(), "lastSuccessfulTime"),
                ];
                if let Some((_, name)) = outs.iter().find(|(null, _)| *null) {
                    return Err(Failure::rejected(format!("{name} is NULL")));
                }
                let result = inst.do_step(t, h);
                // The out-arguments are written whatever the outcome (the master reads lastSuccessfulTime
                // after a discard); this FMU never needs event handling, never ends the simulation and
                // never returns early.
                *event_handling_needed = false;
                *terminate_simulation = false;
                *early_return = false;
                *last_successful_time = inst.last_successful_time;
                result.map(|(status, report)| {
                    debug_assert_eq!(report.last_successful_time, inst.last_successful_time);
                    status
                })
            },
        )
    }
}

/// Why a function of an interface or capability this FMU does not offer is refused.
fn unsupported_reason(function: Function) -> &'static str {
    use Function as F;
    match function {
        F::EnterEventMode | F::EvaluateDiscreteStates | F::UpdateDiscreteStates => {
            "this FMU has no Event Mode (hasEventMode=\"false\")"
        }
        F::EnterStepMode => {
            "this FMU has no Event Mode (hasEventMode=\"false\"): fmi3ExitInitializationMode enters Step Mode directly"
        }
        F::GetDirectionalDerivative | F::GetAdjointDerivative => {
            "not supported by this FMU (providesDirectionalDerivatives=\"false\", providesAdjointDerivatives=\"false\")"
        }
        F::EnterConfigurationMode | F::ExitConfigurationMode => {
            "this FMU has no structural parameters, so no Configuration Mode"
        }
        F::GetIntervalDecimal
        | F::GetIntervalFraction
        | F::GetShiftDecimal
        | F::GetShiftFraction
        | F::SetIntervalDecimal
        | F::SetIntervalFraction
        | F::SetShiftDecimal
        | F::SetShiftFraction => "this FMU has no clocks",
        F::GetOutputDerivatives => "not supported (maxOutputDerivativeOrder=\"0\")",
        F::ActivateModelPartition => {
            "Scheduled Execution is not supported: this FMU implements co-simulation only"
        }
        _ => "Model Exchange is not supported: this FMU implements co-simulation only",
    }
}

/// The body of every function this FMU does not support (see `unsupported_reason`).
pub unsafe fn unsupported<M: Model>(c: fmi3Instance, function: Function) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        call::<M>(c, function, String::new, |_| {
            Err(Failure::rejected(unsupported_reason(function)))
        })
    }
}
