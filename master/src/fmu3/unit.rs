//! An FMI 3.0 instance as a unit of the scenario core: the [`ExternalUnit`] calls (FMI 2.0-shaped,
//! on the view's element value references) turned into FMI 3.0 calls on whole variables.
//!
//! A Get reads every variable an element of which is asked for, whole, one `fmi3Get<Type>` per type;
//! a Set writes whole variables too, so elements the scenario does not set keep the value last set
//! (or the start value): the unit keeps each variable's current values ([`Fmi3Unit`]'s stores),
//! which is also what makes connecting `plant.eta[3]` alone correct. `fmi3DoStep`'s
//! `terminateSimulation` ends the run at `lastSuccessfulTime` ([`ExternalUnit::stopped_at`]).

use std::ops::Range;
use std::sync::Arc;

use model_description::fmi3::{self, VariableKind as K, VariableType as T};

use super::instance::{Fmi3CallError, Fmi3Value, Instance3};
use super::view::View;
use crate::unit::{ExternalUnit, UnitError};

/// An integer-like FMI 3.0 type as the view's Integer/Boolean (held as i128, which holds all).
trait Int: Fmi3Value {
    fn to_i128(self) -> i128;
    fn from_i128(x: i128) -> Option<Self>;
}

macro_rules! int {
    ($($t:ty),+) => {$(
        impl Int for $t {
            fn to_i128(self) -> i128 {
                i128::from(self)
            }
            fn from_i128(x: i128) -> Option<Self> {
                <$t>::try_from(x).ok()
            }
        }
    )+};
}
int!(i8, u8, i16, u16, i32, u32, i64, u64);

impl Int for bool {
    fn to_i128(self) -> i128 {
        i128::from(self)
    }
    fn from_i128(x: i128) -> Option<Self> {
        Some(x != 0)
    }
}

/// A float FMI 3.0 type as the view's Real.
trait Float: Fmi3Value {
    fn to_f64(self) -> f64;
    fn from_f64(x: f64) -> Self;
    /// The group's reused buffer of this type.
    fn buffer(buffers: &mut Buffers) -> &mut Vec<Self>;
    /// `to[i] = from[i].to_f64()` (a copy for Float64).
    fn widen(from: &[Self], to: &mut [f64]) {
        for (slot, &x) in to.iter_mut().zip(from) {
            *slot = x.to_f64();
        }
    }
    /// Appends `from` to `to`, each value as `Self::from_f64` (a copy for Float64).
    fn narrow(from: &[f64], to: &mut Vec<Self>) {
        to.extend(from.iter().map(|&x| Self::from_f64(x)));
    }
}

impl Float for f64 {
    fn to_f64(self) -> f64 {
        self
    }
    fn from_f64(x: f64) -> Self {
        x
    }
    fn buffer(buffers: &mut Buffers) -> &mut Vec<Self> {
        &mut buffers.float64
    }
    fn widen(from: &[Self], to: &mut [f64]) {
        to.copy_from_slice(from);
    }
    fn narrow(from: &[f64], to: &mut Vec<Self>) {
        to.extend_from_slice(from);
    }
}

impl Float for f32 {
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    /// Rounds to nearest: what a Float32 input receives from a Real connection.
    fn from_f64(x: f64) -> Self {
        x as f32
    }
    fn buffer(buffers: &mut Buffers) -> &mut Vec<Self> {
        &mut buffers.float32
    }
}

/// An FMI 3.0 instance behind the scenario's unit interface.
pub struct Fmi3Unit {
    instance: Instance3,
    view: Arc<View>,
    /// Current values of the float variables, all in one array (a Real Get or Set of a request
    /// is then a copy of a few runs of elements, [`Plan::runs`]); `float_at[k]` is exchanged variable
    /// `k`'s range in it ([`super::view::Element::variable`]), empty for a variable of another
    /// type. Integers, enumerations and booleans are in `ints`, strings in `strings` (empty for a
    /// variable of another type).
    floats: Vec<f64>,
    float_at: Vec<Range<usize>>,
    ints: Vec<Vec<i128>>,
    strings: Vec<Vec<String>>,
    /// FMI 3.0 value reference and type of each exchanged variable.
    variables: Vec<(u32, T)>,
    /// The FMI calls of each distinct request seen (the loop repeats the same few every step).
    plans: Vec<Plan>,
    /// fmi2SetupExperiment's arguments, passed on with fmi3EnterInitializationMode.
    experiment: Option<(Option<f64>, f64, Option<f64>)>,
    stopped_at: Option<f64>,
    /// The values right after instantiation (the start values), which fmi3Reset brings back.
    started: Started,
    /// The debug-logging categories set on the instance, set again after fmi3Reset.
    log_categories: Vec<String>,
}

/// `floats`, `ints` and `strings` as instantiated.
struct Started {
    floats: Vec<f64>,
    ints: Vec<Vec<i128>>,
    strings: Vec<Vec<String>>,
}

/// The FMI calls for one list of view value references: one Get or Set per type.
struct Plan {
    request: Vec<u32>,
    groups: Vec<Group>,
    /// The request as runs of consecutive elements of [`Fmi3Unit::floats`].
    runs: Vec<Run>,
}

/// Requested elements `at..at + len` are [`Fmi3Unit::floats`]`[from..from + len]`, or not floats
/// (`from: None`).
struct Run {
    at: usize,
    from: Option<usize>,
    len: usize,
}

/// The store range of `ranges` (variables' ranges in the float store, in a group's order) if each
/// starts where the one before it ends.
fn span<'a>(mut ranges: impl Iterator<Item = &'a Range<usize>>) -> Option<Range<usize>> {
    let first = ranges.next()?.clone();
    ranges.try_fold(first, |span, r| {
        (r.start == span.end).then_some(span.start..r.end)
    })
}

/// `positions` (per requested element, its index in the float store, `None`: not a float) as runs.
fn runs(positions: &[Option<usize>]) -> Vec<Run> {
    let mut runs: Vec<Run> = Vec::new();
    for (at, &from) in positions.iter().enumerate() {
        if let Some(last) = runs.last_mut() {
            let next = last.from.map(|f| f + last.len);
            if (from.is_none() && last.from.is_none()) || (from.is_some() && from == next) {
                last.len += 1;
                continue;
            }
        }
        runs.push(Run { at, from, len: 1 });
    }
    runs
}

/// The variables of one type in a request, whole.
struct Group {
    variable_type: T,
    vrs: Vec<u32>,
    variables: Vec<usize>,
    /// The values of the group's last Get or Set (reused: no allocation per call).
    buffers: Buffers,
    /// For Float64 variables that lie one after the other in [`Fmi3Unit::floats`] (the outputs of a
    /// description that declares them together), their values there: the Get writes into the store
    /// and the Set reads from it, no buffer between.
    span: Option<Range<usize>>,
}

/// A float group's value buffer, of its FMI 3.0 type.
#[derive(Default)]
struct Buffers {
    float64: Vec<f64>,
    float32: Vec<f32>,
}

impl Fmi3Unit {
    pub(super) fn new(instance: Instance3, view: Arc<View>, md: &fmi3::ModelDescription) -> Self {
        fn filled<A: Copy, B: Default + Clone>(
            start: &Option<Vec<A>>,
            n: usize,
            f: impl Fn(A) -> B,
        ) -> Vec<B> {
            match start {
                Some(s) if s.len() == n => s.iter().map(|&x| f(x)).collect(),
                _ => vec![B::default(); n],
            }
        }
        let count = view.elements.last().map_or(0, |e| e.variable + 1);
        let mut floats = Vec::new();
        let mut float_at = vec![0..0; count];
        let mut ints = vec![Vec::new(); count];
        let mut strings = vec![Vec::new(); count];
        let mut variables = vec![(0, T::Float64); count];
        for e in view.elements.iter().filter(|e| e.offset == 0) {
            let v = md
                .variable_by_value_reference(e.vr)
                .expect("the view was made from this description");
            let (n, k) = (e.count, e.variable);
            variables[k] = (e.vr, e.variable_type);
            match &v.kind {
                K::Float32(f) => {
                    float_at[k] = floats.len()..floats.len() + n;
                    floats.extend(filled(&f.start, n, f64::from));
                }
                K::Float64(f) => {
                    float_at[k] = floats.len()..floats.len() + n;
                    floats.extend(filled(&f.start, n, |x| x));
                }
                K::Int8(i) => ints[k] = filled(&i.start, n, i128::from),
                K::UInt8(i) => ints[k] = filled(&i.start, n, i128::from),
                K::Int16(i) => ints[k] = filled(&i.start, n, i128::from),
                K::UInt16(i) => ints[k] = filled(&i.start, n, i128::from),
                K::Int32(i) => ints[k] = filled(&i.start, n, i128::from),
                K::UInt32(i) => ints[k] = filled(&i.start, n, i128::from),
                K::Int64(i) => ints[k] = filled(&i.start, n, i128::from),
                K::UInt64(i) => ints[k] = filled(&i.start, n, i128::from),
                K::Enumeration(i) => ints[k] = filled(&i.start, n, i128::from),
                K::Boolean { start } => ints[k] = filled(start, n, i128::from),
                K::String { start } => {
                    let mut s = start.clone();
                    s.resize(n, String::new());
                    strings[k] = s;
                }
                K::Binary { .. } | K::Clock(_) => {}
            }
        }
        let started = Started {
            floats: floats.clone(),
            ints: ints.clone(),
            strings: strings.clone(),
        };
        Fmi3Unit {
            instance,
            view,
            floats,
            float_at,
            ints,
            strings,
            variables,
            plans: Vec::new(),
            experiment: None,
            stopped_at: None,
            started,
            log_categories: Vec::new(),
        }
    }

    /// The FMI 3.0 instance, for calls the scenario interface does not have (Binary, String Gets).
    pub fn instance(&mut self) -> &mut Instance3 {
        &mut self.instance
    }

    /// fmi3SetDebugLogging on for `categories` (none: nothing is called), kept for after a reset.
    pub fn set_log_categories(&mut self, categories: &[String]) -> Result<(), UnitError> {
        self.log_categories = categories.to_vec();
        self.apply_log_categories()
    }

    fn apply_log_categories(&mut self) -> Result<(), UnitError> {
        if self.log_categories.is_empty() {
            return Ok(());
        }
        let categories: Vec<&str> = self.log_categories.iter().map(String::as_str).collect();
        self.instance
            .set_debug_logging(true, &categories)
            .map_err(call)
    }

    /// The plan of the request `vrs` (made the first time it is seen); an unknown value reference
    /// is an error naming it.
    fn plan(&mut self, function: &'static str, vrs: &[u32]) -> Result<usize, UnitError> {
        if let Some(i) = self.plans.iter().position(|p| p.request == vrs) {
            return Ok(i);
        }
        let mut distinct: Vec<usize> = Vec::new();
        let mut positions = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let Some(e) = self.view.elements.get(vr as usize) else {
                return Err(refused(
                    &self.instance,
                    function,
                    format!("unknown value reference {vr}"),
                ));
            };
            if !distinct.contains(&e.variable) {
                distinct.push(e.variable);
            }
            let range = &self.float_at[e.variable];
            positions.push((e.offset < range.len()).then(|| range.start + e.offset));
        }
        let mut groups: Vec<Group> = Vec::new();
        for k in distinct {
            let (vr, t) = self.variables[k];
            match groups.iter_mut().find(|g| g.variable_type == t) {
                Some(g) => {
                    g.vrs.push(vr);
                    g.variables.push(k);
                }
                None => groups.push(Group {
                    variable_type: t,
                    vrs: vec![vr],
                    variables: vec![k],
                    buffers: Buffers::default(),
                    span: None,
                }),
            }
        }
        for g in groups.iter_mut().filter(|g| g.variable_type == T::Float64) {
            g.span = span(g.variables.iter().map(|&k| &self.float_at[k]));
        }
        self.plans.push(Plan {
            request: vrs.to_vec(),
            groups,
            runs: runs(&positions),
        });
        Ok(self.plans.len() - 1)
    }

    /// Refreshes the stores of the variables of plan `p` from the FMU: one Get per type.
    fn fetch(&mut self, p: usize) -> Result<(), UnitError> {
        let mut plans = std::mem::take(&mut self.plans);
        let result = plans[p]
            .groups
            .iter_mut()
            .try_for_each(|g| match g.variable_type {
                T::Float32 => self.get_floats::<f32>(g),
                T::Float64 => match g.span.clone() {
                    Some(span) => (self.instance)
                        .get(&g.vrs, &mut self.floats[span])
                        .map_err(call),
                    None => self.get_floats::<f64>(g),
                },
                T::Int8 => self.get_ints::<i8>(g),
                T::UInt8 => self.get_ints::<u8>(g),
                T::Int16 => self.get_ints::<i16>(g),
                T::UInt16 => self.get_ints::<u16>(g),
                T::Int32 => self.get_ints::<i32>(g),
                T::UInt32 => self.get_ints::<u32>(g),
                // FMI 3.0 reads and writes enumerations as Int64 (§2.2.6.2).
                T::Int64 | T::Enumeration => self.get_ints::<i64>(g),
                T::UInt64 => self.get_ints::<u64>(g),
                T::Boolean => self.get_ints::<bool>(g),
                T::String => {
                    let n = g.variables.iter().map(|&k| self.strings[k].len()).sum();
                    let values = self.instance.get_string(&g.vrs, n).map_err(call)?;
                    let mut it = values.into_iter();
                    for &k in &g.variables {
                        for slot in &mut self.strings[k] {
                            *slot = it.next().unwrap_or_default();
                        }
                    }
                    Ok(())
                }
                T::Binary | T::Clock => Ok(()),
            });
        self.plans = plans;
        result
    }

    /// Writes the variables of plan `p` whole from the stores: one Set per type.
    fn store(&mut self, function: &'static str, p: usize) -> Result<(), UnitError> {
        let mut plans = std::mem::take(&mut self.plans);
        let result = plans[p]
            .groups
            .iter_mut()
            .try_for_each(|g| match g.variable_type {
                T::Float32 => self.set_floats::<f32>(g),
                T::Float64 => match g.span.clone() {
                    Some(span) => (self.instance)
                        .set(&g.vrs, &self.floats[span])
                        .map_err(call),
                    None => self.set_floats::<f64>(g),
                },
                T::Int8 => self.set_ints::<i8>(function, g),
                T::UInt8 => self.set_ints::<u8>(function, g),
                T::Int16 => self.set_ints::<i16>(function, g),
                T::UInt16 => self.set_ints::<u16>(function, g),
                T::Int32 => self.set_ints::<i32>(function, g),
                T::UInt32 => self.set_ints::<u32>(function, g),
                T::Int64 | T::Enumeration => self.set_ints::<i64>(function, g),
                T::UInt64 => self.set_ints::<u64>(function, g),
                T::Boolean => self.set_ints::<bool>(function, g),
                T::String => {
                    let values: Vec<&str> = g
                        .variables
                        .iter()
                        .flat_map(|&k| self.strings[k].iter().map(String::as_str))
                        .collect();
                    self.instance.set_string(&g.vrs, &values).map_err(call)
                }
                T::Binary | T::Clock => Ok(()),
            });
        self.plans = plans;
        result
    }

    fn get_floats<F: Float>(&mut self, g: &mut Group) -> Result<(), UnitError> {
        let n = g.variables.iter().map(|&k| self.float_at[k].len()).sum();
        let buffer = F::buffer(&mut g.buffers);
        buffer.resize(n, F::default());
        self.instance.get(&g.vrs, buffer).map_err(call)?;
        let mut at = 0;
        for &k in &g.variables {
            let range = self.float_at[k].clone();
            let n = range.len();
            F::widen(&buffer[at..at + n], &mut self.floats[range]);
            at += n;
        }
        Ok(())
    }

    fn get_ints<I: Int>(&mut self, g: &mut Group) -> Result<(), UnitError> {
        let n = g.variables.iter().map(|&k| self.ints[k].len()).sum();
        let mut buffer = vec![I::default(); n];
        self.instance.get(&g.vrs, &mut buffer).map_err(call)?;
        let mut it = buffer.into_iter();
        for &k in &g.variables {
            for slot in &mut self.ints[k] {
                *slot = it.next().map_or(0, I::to_i128);
            }
        }
        Ok(())
    }

    fn set_floats<F: Float>(&mut self, g: &mut Group) -> Result<(), UnitError> {
        let buffer = F::buffer(&mut g.buffers);
        buffer.clear();
        for &k in &g.variables {
            F::narrow(&self.floats[self.float_at[k].clone()], buffer);
        }
        self.instance.set(&g.vrs, buffer).map_err(call)
    }

    fn set_ints<I: Int>(&mut self, function: &'static str, g: &mut Group) -> Result<(), UnitError> {
        let mut values = Vec::new();
        for (&k, &vr) in g.variables.iter().zip(&g.vrs) {
            for &x in &self.ints[k] {
                values.push(I::from_i128(x).ok_or_else(|| {
                    refused(
                        &self.instance,
                        function,
                        format!(
                            "{x} is outside the range of {} (value reference {vr})",
                            I::NAME
                        ),
                    )
                })?);
            }
        }
        self.instance.set(&g.vrs, &values).map_err(call)
    }
}

fn call(error: Fmi3CallError) -> UnitError {
    UnitError::external(error)
}

fn refused(instance: &Instance3, function: &'static str, message: String) -> UnitError {
    UnitError::external(Fmi3CallError {
        unit: instance.name().to_owned(),
        function,
        status: -1,
        time: instance.time(),
        message: Some(message),
    })
}

impl ExternalUnit for Fmi3Unit {
    fn name(&self) -> &str {
        self.instance.name()
    }

    fn link_report(&self) -> Option<String> {
        None
    }

    fn real_only(&self, what: &str) -> UnitError {
        refused(
            &self.instance,
            "fmu-master",
            format!("{what} has no FMI 3.0 counterpart for this unit"),
        )
    }

    /// FMI 3.0 has no fmi2SetupExperiment: the times go to fmi3EnterInitializationMode.
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), UnitError> {
        self.experiment = Some((tolerance, start, stop));
        Ok(())
    }

    fn enter_initialization_mode(&mut self) -> Result<(), UnitError> {
        let (tolerance, start, stop) = self.experiment.unwrap_or((None, 0.0, None));
        self.instance
            .enter_initialization_mode(tolerance, start, stop)
            .map_err(call)
    }

    fn exit_initialization_mode(&mut self) -> Result<(), UnitError> {
        self.instance.exit_initialization_mode().map_err(call)
    }

    fn communication_point(&mut self, _time: f64, _step: f64) {}

    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), UnitError> {
        let p = self.plan("fmi3GetFloat64", vrs)?;
        self.fetch(p)?;
        for run in &self.plans[p].runs {
            let values = &mut values[run.at..run.at + run.len];
            match run.from {
                Some(from) => values.copy_from_slice(&self.floats[from..from + run.len]),
                None => values.fill(f64::NAN),
            }
        }
        Ok(())
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), UnitError> {
        let p = self.plan("fmi3SetFloat64", vrs)?;
        for run in &self.plans[p].runs {
            let Some(from) = run.from else {
                return Err(self.real_only("a Real Set of a non-float variable"));
            };
            self.floats[from..from + run.len].copy_from_slice(&values[run.at..run.at + run.len]);
        }
        self.store("fmi3SetFloat64", p)
    }

    fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), UnitError> {
        let p = self.plan("fmi3GetInt32", vrs)?;
        self.fetch(p)?;
        for (&vr, value) in vrs.iter().zip(values.iter_mut()) {
            let e = self.view.elements[vr as usize];
            let x = self.ints[e.variable].get(e.offset).copied().unwrap_or(0);
            *value = i32::try_from(x).map_err(|_| {
                refused(
                    &self.instance,
                    "fmi3Get",
                    format!(
                        "value {x} of value reference {} does not fit the scenario's 32-bit Integer",
                        e.vr
                    ),
                )
            })?;
        }
        Ok(())
    }

    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), UnitError> {
        self.set_int_elements("fmi3SetInt32", vrs, values)
    }

    fn get_boolean(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), UnitError> {
        let p = self.plan("fmi3GetBoolean", vrs)?;
        self.fetch(p)?;
        for (&vr, value) in vrs.iter().zip(values.iter_mut()) {
            let e = self.view.elements[vr as usize];
            *value = i32::from(self.ints[e.variable].get(e.offset).is_some_and(|&x| x != 0));
        }
        Ok(())
    }

    fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), UnitError> {
        self.set_int_elements("fmi3SetBoolean", vrs, values)
    }

    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), UnitError> {
        let p = self.plan("fmi3SetString", vrs)?;
        for (&vr, &value) in vrs.iter().zip(values) {
            let e = self.view.elements[vr as usize];
            match self.strings[e.variable].get_mut(e.offset) {
                Some(slot) => *slot = value.to_owned(),
                None => return Err(self.real_only("a String Set of a non-string variable")),
            }
        }
        self.store("fmi3SetString", p)
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), UnitError> {
        let outcome = self.instance.do_step(time, step).map_err(call)?;
        if outcome.terminate_simulation {
            self.stopped_at = Some(outcome.last_successful_time);
        }
        Ok(())
    }

    fn stopped_at(&self) -> Option<f64> {
        self.stopped_at
    }

    fn terminate(&mut self) -> Result<(), UnitError> {
        self.instance.terminate().map_err(call)
    }

    fn can_reset(&self) -> bool {
        true
    }

    /// fmi3Reset (FMI 3.0 §3.2.4: back to the state after instantiation, every variable at its start
    /// value), and with it the values this unit keeps of each array.
    fn reset(&mut self) -> Result<(), UnitError> {
        self.instance.reset().map_err(call)?;
        self.floats.clone_from(&self.started.floats);
        self.ints.clone_from(&self.started.ints);
        self.strings.clone_from(&self.started.strings);
        self.experiment = None;
        self.stopped_at = None;
        self.apply_log_categories()
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

impl Fmi3Unit {
    fn set_int_elements(
        &mut self,
        function: &'static str,
        vrs: &[u32],
        values: &[i32],
    ) -> Result<(), UnitError> {
        let p = self.plan(function, vrs)?;
        for (&vr, &value) in vrs.iter().zip(values) {
            let e = self.view.elements[vr as usize];
            match self.ints[e.variable].get_mut(e.offset) {
                Some(slot) => *slot = i128::from(value),
                None => return Err(self.real_only("an Integer or Boolean Set of a float variable")),
            }
        }
        self.store(function, p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scenario's 32-bit integers reach an FMI 3.0 integer variable only within its type's range
    /// (the C types of fmi3PlatformTypes.h, int8_t … uint64_t: Int8 −2^7 … 2^7−1, …, UInt64 0 … 2^64−1): one past either
    /// end is refused (`None`, which `set_ints` reports naming the value and type), never wrapped.
    /// A request's float elements become runs of consecutive store indices: a run breaks where the
    /// next index is not the last plus one (another variable, a gap, a step back) and where floats
    /// and non-floats alternate; consecutive non-floats are one run.
    #[test]
    fn a_request_is_copied_as_runs_of_consecutive_elements() {
        let got: Vec<(usize, Option<usize>, usize)> = runs(&[
            Some(4),
            Some(5),
            Some(6),
            Some(0),
            Some(1),
            None,
            None,
            Some(2),
            Some(9),
            Some(9),
        ])
        .iter()
        .map(|r| (r.at, r.from, r.len))
        .collect();
        assert_eq!(
            got,
            [
                (0, Some(4), 3),
                (3, Some(0), 2),
                (5, None, 2),
                (7, Some(2), 1),
                (8, Some(9), 1),
                (9, Some(9), 1),
            ]
        );
        assert!(runs(&[]).is_empty());
    }

    /// A group is moved in place only if its variables' store ranges follow each other in its order.
    #[test]
    fn a_group_is_in_place_only_if_its_variables_are_adjacent_in_order() {
        let span_of = |ranges: &[Range<usize>]| span(ranges.iter());
        assert_eq!(span_of(&[2..8, 8..14, 14..15]), Some(2..15));
        assert_eq!(span(std::iter::once(&(2..8))), Some(2..8));
        assert_eq!(
            span_of(&[8..14, 2..8]),
            None,
            "adjacent, but in the other order"
        );
        assert_eq!(span_of(&[2..8, 9..14]), None, "a gap");
        assert_eq!(span_of(&[]), None);
    }

    #[test]
    fn integers_outside_the_types_range_are_refused_not_wrapped() {
        fn ends<I: Int + PartialEq + std::fmt::Debug>(min: i128, max: i128) {
            assert_eq!(I::from_i128(min).map(I::to_i128), Some(min), "{}", I::NAME);
            assert_eq!(I::from_i128(max).map(I::to_i128), Some(max), "{}", I::NAME);
            assert_eq!(I::from_i128(min - 1), None, "{} below {min}", I::NAME);
            assert_eq!(I::from_i128(max + 1), None, "{} above {max}", I::NAME);
        }
        ends::<i8>(-128, 127);
        ends::<u8>(0, 255);
        ends::<i16>(-32_768, 32_767);
        ends::<u16>(0, 65_535);
        ends::<i32>(-2_147_483_648, 2_147_483_647);
        ends::<u32>(0, 4_294_967_295);
        ends::<i64>(-9_223_372_036_854_775_808, 9_223_372_036_854_775_807);
        ends::<u64>(0, 18_446_744_073_709_551_615);
        // A Boolean takes any integer: 0 is false, every other value true (as fmi2Boolean does).
        assert_eq!(bool::from_i128(0), Some(false));
        assert_eq!(bool::from_i128(-3), Some(true));
    }
}
