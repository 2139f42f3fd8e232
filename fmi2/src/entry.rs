//! The body of every `fmi2*` entry point, generic over the model. [`crate::export_fmu!`] emits
//! thin `#[no_mangle] extern "C"` wrappers around these.
//!
//! Every function: checks the instance pointer, logs the call (category `logCalls`), checks the
//! state machine, checks its arguments, runs inside `catch_unwind` (a panic becomes `fmi2Error`
//! and the `error` state — `fmi2Fatal`/`fatal` during Reset — with the panic message logged), and
//! logs a failure as "`fmi2Xxx`: reason" under the category of the returned status.
//!
//! # Safety (for every function here)
//! The importer's side of the FMI contract: `c` is NULL or an instance this FMU returned from
//! `fmi2Instantiate` and has not freed; an array pointer is NULL or valid for the given count;
//! strings are NUL-terminated. Every other misuse — wrong state, NULL arrays, unknown value
//! references, FMU-state pointers this instance does not own — is detected and rejected.

// 34 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]
#![allow(clippy::missing_safety_doc, non_upper_case_globals)]

use std::any::Any;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use crate::instance::{Failure, Instance, Outcome, Snapshot, INSTANCE_MAGIC};
use crate::logging::{Category, Logger};
use crate::model::{Environment, Model};
use crate::resource::resource_dir_from_uri;
use crate::state_machine::{Function, Phase};
use crate::table::{set_forbidden, Slot, Table};
use crate::types::*;
use crate::variables::BaseType;

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic with a non-string payload".to_owned()
    }
}

/// An `fmi2Type` by its C name.
fn fmu_type_name(t: fmi2Type) -> String {
    match t {
        fmi2ModelExchange => "fmi2ModelExchange".to_owned(),
        fmi2CoSimulation => "fmi2CoSimulation".to_owned(),
        other => other.0.to_string(),
    }
}

/// The instance behind `c`, or `None` for NULL or a pointer without the instance magic.
unsafe fn instance<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: by the importer's contract a non-NULL `c` is a live instance this FMU created
    // (a `Box<Instance<M>>`, properly aligned); the magic check catches the common mix-ups.
    let inst = unsafe { &mut *c.cast::<Instance<M>>() };
    (inst.magic == INSTANCE_MAGIC).then_some(inst)
}

/// Runs one entry point: instance check, call logging, state machine, panic guard, failure logging.
#[inline]
unsafe fn call<M: Model>(
    c: fmi2Component,
    function: Function,
    args: impl FnOnce() -> String,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    // SAFETY: see the module's safety contract.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return fmi2Error;
    };
    if inst.log.enabled(Category::Calls) {
        inst.log.log(
            fmi2OK,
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
                status: if fatal { fmi2Fatal } else { fmi2Error },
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
        return Err(Failure::rejected(format!("{what} is NULL but n = {n}")));
    }
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Failure::rejected(format!("n = {n} is too large")));
    }
    // SAFETY: non-NULL, and by the importer's contract valid for n elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Failure::rejected(format!("{what} is NULL but n = {n}")));
    }
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Failure::rejected(format!("n = {n} is too large")));
    }
    // SAFETY: non-NULL, and by the importer's contract valid for n elements and not aliased.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// The slot of `vr`, checked to be accessed by the right function family.
#[inline]
fn lookup(table: &Table, vr: fmi2ValueReference, access: BaseType) -> Result<&Slot, Failure> {
    let Some(slot) = table.slot(vr) else {
        return Err(Failure::rejected(format!("unknown value reference {vr}")));
    };
    let ok = match access {
        BaseType::Integer => matches!(slot.base_type, BaseType::Integer | BaseType::Enumeration),
        other => slot.base_type == other,
    };
    if ok {
        Ok(slot)
    } else {
        let v = &table.definition().variables[slot.index];
        Err(Failure::rejected(format!(
            "'{}' (valueReference {vr}) is of type {}, not {}",
            v.name,
            slot.base_type,
            access.access_name()
        )))
    }
}

fn name_of(table: &Table, slot: &Slot) -> String {
    let v = &table.definition().variables[slot.index];
    format!("'{}' (valueReference {})", v.name, v.value_reference)
}

/// Checks that every element of an fmi2Get*/fmi2Set* call is declared and of the function's family,
/// before anything is read or written.
#[inline]
fn check_family(
    table: &Table,
    vrs: &[fmi2ValueReference],
    family: BaseType,
) -> Result<(), Failure> {
    for &vr in vrs {
        if !table.access(vr).is(family) {
            return Err(lookup(table, vr, family).err().unwrap_or_else(|| {
                Failure::rejected(format!("value reference {vr} cannot be accessed"))
            }));
        }
    }
    Ok(())
}

/// Validates one element of an fmi2Set* call before anything is applied. The common case (a
/// settable variable without bounds, a number that is not NaN) is one 16-bit table read; everything
/// else goes through [`explain_set`].
#[inline]
fn check_set(
    inst: &Instance<impl Model>,
    vr: fmi2ValueReference,
    family: BaseType,
    number: Option<f64>,
) -> Result<(), Failure> {
    let free = inst.table.access(vr).freely_settable(family, inst.phase);
    if free && number.is_none_or(|x| !x.is_nan()) {
        return Ok(());
    }
    explain_set(inst, vr, family, number)
}

/// The full check of one set element, with the reason of a refusal.
#[inline(never)]
fn explain_set(
    inst: &Instance<impl Model>,
    vr: fmi2ValueReference,
    family: BaseType,
    number: Option<f64>,
) -> Result<(), Failure> {
    let slot = lookup(&inst.table, vr, family)?;
    if let Some(reason) = set_forbidden(slot, inst.phase) {
        return Err(Failure::rejected(format!(
            "cannot set {} in state {}: {reason}",
            name_of(&inst.table, slot),
            inst.phase
        )));
    }
    if let Some(x) = number {
        let below = slot.min.is_some_and(|m| x < m);
        let above = slot.max.is_some_and(|m| x > m);
        if x.is_nan() || below || above {
            return Err(Failure::rejected(format!(
                "value {x} for {} is outside its range [{}, {}]",
                name_of(&inst.table, slot),
                slot.min.map_or("-inf".into(), |m| m.to_string()),
                slot.max.map_or("inf".into(), |m| m.to_string())
            )));
        }
        if let Some(items) = &slot.items {
            if !items.contains(&(x as i32)) {
                return Err(Failure::rejected(format!(
                    "value {x} for {} is not an item of its enumeration ({})",
                    name_of(&inst.table, slot),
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

fn model_rejected(inst: &Instance<impl Model>, vr: fmi2ValueReference, e: String) -> Failure {
    let name = inst
        .table
        .variable(vr)
        .map_or_else(|| "a variable".to_owned(), |v| format!("'{}'", v.name));
    Failure::rejected(format!("{name} (valueReference {vr}): {e}"))
}

// ---- Common functions -------------------------------------------------------------------------

pub fn get_types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr()
}

pub fn get_version() -> *const c_char {
    fmi2Version.as_ptr()
}

pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2SetDebugLogging: `c` is NULL or a live
    // instance of this FMU; `categories` is NULL or valid for `n` elements.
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
                                crate::logging::LOG_ALL
                            )));
                        }
                    }
                }
                inst.log
                    .set_debug_logging(logging_on != fmi2False, &selected);
                Ok(fmi2OK)
            },
        )
    }
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: module contract (strings NUL-terminated or NULL, functions NULL or valid).
        unsafe {
            instantiate_checked::<M>(
                instance_name,
                fmu_type,
                guid,
                resource_location,
                functions,
                visible,
                logging_on,
            )
        }
    }));
    result.unwrap_or(ptr::null_mut())
}

#[allow(clippy::too_many_arguments)]
unsafe fn instantiate_checked<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return ptr::null_mut(); // no logger to say why
    }
    // SAFETY: non-NULL and valid by contract; copied because the importer may free it.
    let callbacks = unsafe { *functions };
    let text = |p: fmi2String| {
        (!p.is_null()).then(|| {
            // SAFETY: `p` is non-null, and fmi2Instantiate's string arguments are NUL-terminated by
            // the importer's contract.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        })
    };
    let name = text(instance_name);
    let name_c = CString::new(name.clone().unwrap_or_default()).unwrap_or_default();
    let log = Logger::new(
        callbacks.logger,
        callbacks.componentEnvironment,
        name_c,
        logging_on != fmi2False,
    );
    let fail = |message: String| {
        log.error(&format!("fmi2Instantiate: {message}"));
        ptr::null_mut()
    };
    // Each instance builds and owns its table: nothing process-wide to share, lock or leave behind when
    // the importer unloads the binary (a process-wide table was lost at dlclose: valgrind's 219 kB
    // "definitely lost", issue 15). Building it costs 0.22 ms for the controller's 210 variables: the
    // GUID is hashed from the definition, the modelDescription is not built here.
    let table = match Table::build(M::definition()) {
        Ok(t) => t,
        Err(e) => return fail(format!("the model definition is invalid: {e}")),
    };
    let resource = text(resource_location);
    // No call trace here: logCalls is enabled only by fmi2SetDebugLogging, after this call.
    let Some(name) = name.filter(|n| !n.is_empty()) else {
        return fail("instanceName is NULL or empty".into());
    };
    if fmu_type != fmi2CoSimulation {
        return fail(format!(
            "fmuType {} is not fmi2CoSimulation: {} implements co-simulation only",
            fmu_type_name(fmu_type),
            table.definition().model_identifier
        ));
    }
    let Some(guid) = text(guid) else {
        return fail("fmuGUID is NULL".into());
    };
    if guid.as_bytes() != table.guid_c().to_bytes() {
        return fail(format!(
            "fmuGUID {guid} does not match this binary's {} (modelDescription.xml from another build?)",
            table.guid()
        ));
    }
    let resource_dir = resource.as_deref().and_then(resource_dir_from_uri);
    if let (Some(uri), None) = (&resource, &resource_dir) {
        log.info(&format!(
            "fmuResourceLocation '{uri}' is not a local file URI; no resource directory"
        ));
    }
    let env = Environment {
        instance_name: name,
        resource_dir,
    };
    let model = match catch_unwind(AssertUnwindSafe(|| M::instantiate(&env))) {
        Ok(Ok(m)) => m,
        Ok(Err(e)) => return fail(e),
        Err(p) => return fail(format!("the model panicked: {}", panic_message(p.as_ref()))),
    };
    let inst = Box::new(Instance::new(table, env, log, model));
    Box::into_raw(inst).cast()
}

pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: the importer's side of the contract for fmi2FreeInstance: `c` is NULL or a live
    // instance of this FMU, not used again after this call.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return;
    };
    if inst.log.enabled(Category::Calls) {
        inst.log.log(fmi2OK, Category::Calls, "fmi2FreeInstance()");
    }
    if !Function::FreeInstance.allowed_in(inst.phase) {
        inst.log.error(&format!(
            "fmi2FreeInstance: illegal call in state {}; freeing anyway",
            inst.phase
        ));
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        inst.magic = 0;
        for p in inst.states.drain() {
            // SAFETY: every address in `states` is a live Box<Snapshot<M>> this instance leaked.
            drop(unsafe { Box::from_raw(p as *mut Snapshot<M>) });
        }
        // SAFETY: `c` is the Box<Instance<M>> fmi2Instantiate leaked; not used after this.
        drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
    }));
}

pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2SetupExperiment: `c` is NULL or a live
    // instance of this FMU.
    unsafe {
        call::<M>(
            c,
            Function::SetupExperiment,
            || {
                format!("toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time}")
            },
            |inst| {
                inst.setup_experiment(
                    (tolerance_defined != fmi2False).then_some(tolerance),
                    start_time,
                    (stop_time_defined != fmi2False).then_some(stop_time),
                )
            },
        )
    }
}

pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2EnterInitializationMode: `c` is NULL or a
    // live instance of this FMU.
    unsafe {
        call::<M>(c, Function::EnterInitializationMode, String::new, |i| {
            i.enter_initialization()
        })
    }
}

pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2ExitInitializationMode: `c` is NULL or a
    // live instance of this FMU.
    unsafe {
        call::<M>(c, Function::ExitInitializationMode, String::new, |i| {
            i.exit_initialization()
        })
    }
}

pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2Terminate: `c` is NULL or a live instance
    // of this FMU.
    unsafe { call::<M>(c, Function::Terminate, String::new, |i| i.terminate()) }
}

pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2Reset: `c` is NULL or a live instance of
    // this FMU.
    unsafe { call::<M>(c, Function::Reset, String::new, |i| i.reset()) }
}

// ---- Getting and setting values -------------------------------------------------------------------

/// The body of fmi2GetReal/Integer/Boolean: all value references checked first, then `read` fills
/// the values (`Err((i, reason))`: the model refused element `i`).
#[inline]
#[allow(clippy::too_many_arguments)]
unsafe fn get_values<M: Model, T>(
    c: fmi2Component,
    function: Function,
    family: BaseType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    read: impl FnOnce(&M, &[fmi2ValueReference], &mut [T]) -> Result<(), (usize, String)>,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for the fmi2Get* functions: `c` is NULL or a live instance
    // of this FMU; `vr` is NULL or valid for `nvr` elements; `value` is NULL or valid to write.
    unsafe {
        call::<M>(
            c,
            function,
            || format!("nvr={nvr}"),
            |inst| {
                let vrs = slice(vr, nvr, "vr[]")?;
                let out = slice_mut(value, nvr, "value[]")?;
                let phase = inst.phase;
                let remembered = inst
                    .checked_list(function)
                    .is_some_and(|list| list.matches(vrs, phase));
                if !remembered {
                    check_family(&inst.table, vrs, family)?;
                    if let Some(list) = inst.checked_list(function) {
                        list.remember(vrs, phase);
                    }
                }
                read(&inst.model, vrs, out).map_err(|(i, e)| model_rejected(inst, vrs[i], e))?;
                Ok(fmi2OK)
            },
        )
    }
}

/// `out[i] = read(vrs[i])`, stopping at the first refusal.
#[inline]
fn each<T>(
    vrs: &[fmi2ValueReference],
    out: &mut [T],
    read: impl Fn(fmi2ValueReference) -> Result<T, String>,
) -> Result<(), (usize, String)> {
    for (i, (r, o)) in vrs.iter().zip(out.iter_mut()).enumerate() {
        *o = read(*r).map_err(|e| (i, e))?;
    }
    Ok(())
}

/// The body of fmi2SetReal/Integer/Boolean: every element validated before any is applied, so a
/// refused call changes nothing the layer can check; `write` applies them (`Err((i, reason))`: the
/// model refused element `i`).
#[inline]
#[allow(clippy::too_many_arguments)]
unsafe fn set_values<M: Model, T: Copy>(
    c: fmi2Component,
    function: Function,
    family: BaseType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    number: impl Fn(T) -> Option<f64>,
    write: impl FnOnce(&mut M, &[fmi2ValueReference], &[T]) -> Result<(), (usize, String)>,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for the fmi2Set* functions: `c` is NULL or a live instance
    // of this FMU; `vr` is NULL or valid for `nvr` elements; `value` is NULL or valid to read.
    unsafe {
        call::<M>(
            c,
            function,
            || format!("nvr={nvr}"),
            |inst| {
                let vrs = slice(vr, nvr, "vr[]")?;
                let vals = slice(value, nvr, "value[]")?;
                let phase = inst.phase;
                let remembered = inst
                    .checked_list(function)
                    .is_some_and(|list| list.matches(vrs, phase));
                if remembered {
                    // Every reference freely settable in this state: only the values are left to check.
                    for (r, v) in vrs.iter().zip(vals) {
                        if number(*v).is_some_and(f64::is_nan) {
                            explain_set(inst, *r, family, number(*v))?;
                        }
                    }
                } else {
                    for (r, v) in vrs.iter().zip(vals) {
                        check_set(inst, *r, family, number(*v))?;
                    }
                    let table = &inst.table;
                    let all_free = vrs
                        .iter()
                        .all(|r| table.access(*r).freely_settable(family, phase));
                    if all_free {
                        if let Some(list) = inst.checked_list(function) {
                            list.remember(vrs, phase);
                        }
                    }
                }
                write(&mut inst.model, vrs, vals)
                    .map_err(|(i, e)| model_rejected(inst, vrs[i], e))?;
                Ok(fmi2OK)
            },
        )
    }
}

/// `write(vrs[i], vals[i])`, stopping at the first refusal.
#[inline]
fn apply<T: Copy>(
    vrs: &[fmi2ValueReference],
    vals: &[T],
    mut write: impl FnMut(fmi2ValueReference, T) -> Result<(), String>,
) -> Result<(), (usize, String)> {
    for (i, (r, v)) in vrs.iter().zip(vals).enumerate() {
        write(*r, *v).map_err(|e| (i, e))?;
    }
    Ok(())
}

pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2GetReal: `c` is NULL or a live instance
    // of this FMU; `vr` is NULL or valid for `nvr` elements; `value` is NULL or valid for `nvr`
    // elements.
    unsafe {
        get_values::<M, _>(
            c,
            Function::GetReal,
            BaseType::Real,
            vr,
            nvr,
            value,
            |m, vrs, out| {
                m.get_reals(vrs, out);
                Ok(())
            },
        )
    }
}

pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2GetInteger: `c` is NULL or a live
    // instance of this FMU; `vr` is NULL or valid for `nvr` elements; `value` is NULL or valid for
    // `nvr` elements.
    unsafe {
        get_values::<M, _>(
            c,
            Function::GetInteger,
            BaseType::Integer,
            vr,
            nvr,
            value,
            |m, vrs, out| each(vrs, out, |r| m.get_integer(r)),
        )
    }
}

pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2GetBoolean: `c` is NULL or a live
    // instance of this FMU; `vr` is NULL or valid for `nvr` elements; `value` is NULL or valid for
    // `nvr` elements.
    unsafe {
        get_values::<M, _>(
            c,
            Function::GetBoolean,
            BaseType::Boolean,
            vr,
            nvr,
            value,
            |m, vrs, out| {
                each(vrs, out, |r| {
                    Ok(if m.get_boolean(r)? {
                        fmi2True
                    } else {
                        fmi2False
                    })
                })
            },
        )
    }
}

pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2GetString: `c` is NULL or a live instance
    // of this FMU; `vr` is NULL or valid for `nvr` elements; `value` is NULL or valid for `nvr`
    // elements.
    unsafe {
        call::<M>(
            c,
            Function::GetString,
            || format!("nvr={nvr}"),
            |inst| {
                let vrs = slice(vr, nvr, "vr[]")?;
                let out = slice_mut(value, nvr, "value[]")?;
                check_family(&inst.table, vrs, BaseType::String)?;
                let mut strings = Vec::with_capacity(vrs.len());
                for r in vrs {
                    let s = inst
                        .model
                        .get_string(*r)
                        .map_err(|e| model_rejected(inst, *r, e))?;
                    strings.push(CString::new(s).map_err(|_| {
                        model_rejected(inst, *r, "value contains a NUL byte".into())
                    })?);
                }
                // The previous call's strings stay valid until now, as the standard requires.
                inst.strings = strings;
                for (o, s) in out.iter_mut().zip(&inst.strings) {
                    *o = s.as_ptr();
                }
                Ok(fmi2OK)
            },
        )
    }
}

pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2SetReal: `c` is NULL or a live instance
    // of this FMU; `vr` is NULL or valid for `nvr` elements; `value` is NULL or valid for `nvr`
    // elements.
    unsafe {
        set_values::<M, _>(
            c,
            Function::SetReal,
            BaseType::Real,
            vr,
            nvr,
            value,
            Some,
            |m, vrs, vals| m.set_reals(vrs, vals),
        )
    }
}

pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2SetInteger: `c` is NULL or a live
    // instance of this FMU; `vr` is NULL or valid for `nvr` elements; `value` is NULL or valid for
    // `nvr` elements.
    unsafe {
        set_values::<M, _>(
            c,
            Function::SetInteger,
            BaseType::Integer,
            vr,
            nvr,
            value,
            |v| Some(f64::from(v)),
            |m, vrs, vals| apply(vrs, vals, |r, v| m.set_integer(r, v)),
        )
    }
}

pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2SetBoolean: `c` is NULL or a live
    // instance of this FMU; `vr` is NULL or valid for `nvr` elements; `value` is NULL or valid for
    // `nvr` elements.
    unsafe {
        set_values::<M, _>(
            c,
            Function::SetBoolean,
            BaseType::Boolean,
            vr,
            nvr,
            value,
            |_| None,
            |m, vrs, vals| apply(vrs, vals, |r, v| m.set_boolean(r, v != fmi2False)),
        )
    }
}

pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2SetString: `c` is NULL or a live instance
    // of this FMU; `vr` is NULL or valid for `nvr` elements; `value` is NULL or valid for `nvr`
    // elements.
    unsafe {
        call::<M>(
            c,
            Function::SetString,
            || format!("nvr={nvr}"),
            |inst| {
                let vrs = slice(vr, nvr, "vr[]")?;
                let vals = slice(value, nvr, "value[]")?;
                let mut texts = Vec::with_capacity(vrs.len());
                for (i, (r, p)) in vrs.iter().zip(vals).enumerate() {
                    check_set(inst, *r, BaseType::String, None)?;
                    if p.is_null() {
                        return Err(Failure::rejected(format!("value[{i}] is NULL")));
                    }
                    // SAFETY: non-NULL, NUL-terminated by contract; copied before returning.
                    let s = CStr::from_ptr(*p)
                        .to_str()
                        .map_err(|e| Failure::rejected(format!("value[{i}] is not UTF-8: {e}")))?;
                    texts.push(s);
                }
                for (r, s) in vrs.iter().zip(texts) {
                    inst.model
                        .set_string(*r, s)
                        .map_err(|e| model_rejected(inst, *r, e))?;
                }
                Ok(fmi2OK)
            },
        )
    }
}

// ---- FMU state -------------------------------------------------------------------------------

/// The snapshot behind `p` if this instance created it and has not freed it.
fn owned_state<'a, M: Model>(
    inst: &Instance<M>,
    p: fmi2FMUstate,
) -> Result<&'a mut Snapshot<M>, Failure> {
    if p.is_null() {
        return Err(Failure::rejected("FMUstate is NULL"));
    }
    if !inst.states.contains(&(p as usize)) {
        return Err(Failure::rejected(format!(
            "FMUstate {p:p} was not created by this instance or was already freed"
        )));
    }
    // SAFETY: addresses in `states` are live Box<Snapshot<M>>s owned by this instance, distinct
    // from the instance itself.
    Ok(unsafe { &mut *p.cast::<Snapshot<M>>() })
}

/// Stores `snapshot` in `*slot`: into the state already there (which must be ours) or a new one.
unsafe fn store_state<M: Model>(
    inst: &mut Instance<M>,
    slot: *mut fmi2FMUstate,
    snapshot: Snapshot<M>,
) -> Outcome {
    if slot.is_null() {
        return Err(Failure::rejected(
            "FMUstate (the pointer to the state) is NULL",
        ));
    }
    // SAFETY: non-NULL pointer to the importer's fmi2FMUstate variable.
    let existing = unsafe { *slot };
    if existing.is_null() {
        let p = Box::into_raw(Box::new(snapshot));
        inst.states.insert(p as usize);
        // SAFETY: as above.
        unsafe { *slot = p.cast() };
    } else {
        *owned_state(inst, existing)? = snapshot;
    }
    Ok(fmi2OK)
}

pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2GetFMUstate: `c` is NULL or a live
    // instance of this FMU; `state` is NULL or a state pointer (looked up among this instance's
    // before use).
    unsafe {
        call::<M>(c, Function::GetFMUstate, String::new, |inst| {
            let snapshot = inst.take_snapshot();
            store_state(inst, state, snapshot)
        })
    }
}

pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2SetFMUstate: `c` is NULL or a live
    // instance of this FMU; `state` is NULL or a state pointer (looked up among this instance's
    // before use).
    unsafe {
        call::<M>(
            c,
            Function::SetFMUstate,
            || format!("FMUstate={state:p}"),
            |inst| {
                let s = owned_state(inst, state)?;
                inst.restore(s);
                Ok(fmi2OK)
            },
        )
    }
}

pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2FreeFMUstate: `c` is NULL or a live
    // instance of this FMU; `state` is NULL or a state pointer (looked up among this instance's
    // before use).
    unsafe {
        call::<M>(c, Function::FreeFMUstate, String::new, |inst| {
            if state.is_null() {
                return Err(Failure::rejected(
                    "FMUstate (the pointer to the state) is NULL",
                ));
            }
            let p = *state;
            if p.is_null() {
                return Ok(fmi2OK); // the standard: freeing a NULL state is ignored
            }
            owned_state(inst, p)?;
            inst.states.remove(&(p as usize));
            // SAFETY: it was in `states`, so it is our live Box; removed from the set first.
            drop(Box::from_raw(p.cast::<Snapshot<M>>()));
            *state = ptr::null_mut();
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2SerializedFMUstateSize: `c` is NULL or a
    // live instance of this FMU; `state` is NULL or a state pointer (looked up among this
    // instance's before use); `size` is NULL or valid to write.
    unsafe {
        call::<M>(c, Function::SerializedFMUstateSize, String::new, |inst| {
            if size.is_null() {
                return Err(Failure::rejected("size is NULL"));
            }
            let s = owned_state(inst, state)?;
            *size = inst.serialize(s).len();
            Ok(fmi2OK)
        })
    }
}

pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2SerializeFMUstate: `c` is NULL or a live
    // instance of this FMU; `state` is NULL or a state pointer (looked up among this instance's
    // before use); `bytes` is NULL or valid for `size` elements.
    unsafe {
        call::<M>(
            c,
            Function::SerializeFMUstate,
            || format!("size={size}"),
            |inst| {
                let s = owned_state(inst, state)?;
                let data = inst.serialize(s);
                if size != data.len() {
                    return Err(Failure::rejected(format!(
                        "size {size} differs from fmi2SerializedFMUstateSize = {}",
                        data.len()
                    )));
                }
                let out = slice_mut(bytes.cast::<u8>(), size, "serializedState[]")?;
                out.copy_from_slice(&data);
                Ok(fmi2OK)
            },
        )
    }
}

pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2DeSerializeFMUstate: `c` is NULL or a
    // live instance of this FMU; `bytes` is NULL or valid for `size` elements; `state` is NULL or a
    // state pointer (looked up among this instance's before use).
    unsafe {
        call::<M>(
            c,
            Function::DeSerializeFMUstate,
            || format!("size={size}"),
            |inst| {
                let data = slice(bytes.cast::<u8>(), size, "serializedState[]")?;
                let snapshot = inst.deserialize(data).map_err(Failure::rejected)?;
                store_state(inst, state, snapshot)
            },
        )
    }
}

// ---- Not supported ----------------------------------------------------------------------------

#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2GetDirectionalDerivative: `c` is NULL or
    // a live instance of this FMU.
    unsafe {
        call::<M>(c, Function::GetDirectionalDerivative, String::new, |_| {
            Err(Failure::rejected(
                "not supported by this FMU (providesDirectionalDerivative=\"false\")",
            ))
        })
    }
}

pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2SetRealInputDerivatives: `c` is NULL or a
    // live instance of this FMU.
    unsafe {
        call::<M>(c, Function::SetRealInputDerivatives, String::new, |_| {
            Err(Failure::rejected("not supported: this FMU holds inputs constant over a step (canInterpolateInputs=\"false\")"))
        })
    }
}

pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2GetRealOutputDerivatives: `c` is NULL or
    // a live instance of this FMU.
    unsafe {
        call::<M>(c, Function::GetRealOutputDerivatives, String::new, |_| {
            Err(Failure::rejected(
                "not supported (maxOutputDerivativeOrder=\"0\")",
            ))
        })
    }
}

// ---- Co-simulation ---------------------------------------------------------------------------

pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    no_set_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2DoStep: `c` is NULL or a live instance of
    // this FMU.
    unsafe {
        call::<M>(
            c,
            Function::DoStep,
            || {
                format!("currentCommunicationPoint={t}, communicationStepSize={h}, noSetFMUStatePriorToCurrentPoint={no_set_prior}")
            },
            |inst| inst.do_step(t, h),
        )
    }
}

pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: module contract. Never allowed: stepInProgress is never entered.
    unsafe { call::<M>(c, Function::CancelStep, String::new, |_| Ok(fmi2OK)) }
}

fn status_kind(s: fmi2StatusKind) -> Result<fmi2StatusKind, Failure> {
    if s.0 <= fmi2Terminated.0 {
        Ok(s)
    } else {
        Err(Failure::rejected(format!("invalid fmi2StatusKind {}", s.0)))
    }
}

fn not_available(function: &str, s: fmi2StatusKind) -> Failure {
    let what = match s {
        fmi2DoStepStatus => "fmi2DoStepStatus (only defined while an asynchronous fmi2DoStep is pending; this FMU never returns fmi2Pending)",
        fmi2PendingStatus => "fmi2PendingStatus (this FMU never returns fmi2Pending)",
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime (ask fmi2GetRealStatus)",
        _ => "fmi2Terminated (ask fmi2GetBooleanStatus)",
    };
    Failure {
        status: fmi2Discard,
        message: format!("{function} cannot report {what}"),
        phase: None,
    }
}

unsafe fn status_query<M: Model, T>(
    c: fmi2Component,
    function: Function,
    s: fmi2StatusKind,
    value: *mut T,
    answer: impl FnOnce(&Instance<M>, fmi2StatusKind) -> Option<T>,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2StatusQuery: `c` is NULL or a live
    // instance of this FMU; `value` is NULL or valid to write.
    unsafe {
        call::<M>(
            c,
            function,
            || format!("s={}", s.0),
            |inst| {
                let s = status_kind(s)?;
                if value.is_null() {
                    return Err(Failure::rejected("value is NULL"));
                }
                match answer(inst, s) {
                    Some(v) => {
                        *value = v;
                        Ok(fmi2OK)
                    }
                    None => Err(not_available(function.name(), s)),
                }
            },
        )
    }
}

pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2GetStatus: `c` is NULL or a live instance
    // of this FMU; `value` is NULL or valid to write.
    unsafe { status_query::<M, _>(c, Function::GetStatus, s, value, |_, _| None) }
}

pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2GetRealStatus: `c` is NULL or a live
    // instance of this FMU; `value` is NULL or valid to write.
    unsafe {
        status_query::<M, _>(c, Function::GetRealStatus, s, value, |inst, s| {
            (s == fmi2LastSuccessfulTime).then_some(inst.last_successful_time)
        })
    }
}

pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2GetIntegerStatus: `c` is NULL or a live
    // instance of this FMU; `value` is NULL or valid to write.
    unsafe { status_query::<M, _>(c, Function::GetIntegerStatus, s, value, |_, _| None) }
}

pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: module contract. The slave never asks to end the simulation early.
    unsafe {
        status_query::<M, _>(c, Function::GetBooleanStatus, s, value, |_, s| {
            (s == fmi2Terminated).then_some(fmi2False)
        })
    }
}

pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: the importer's side of the contract for fmi2GetStringStatus: `c` is NULL or a live
    // instance of this FMU; `value` is NULL or valid to write.
    unsafe { status_query::<M, _>(c, Function::GetStringStatus, s, value, |_, _| None) }
}
