//! Driving an FMU's FMI 3.0 interface through its C ABI in its crate's tests, as an importer calls it
//! (feature `testing`): the entry points the harness needs, as a table ([`api3!`](crate::api3) fills it
//! from an FMU crate's `fmi3*` functions), a logger that keeps the messages, and an instance freed on
//! drop. Tests call further entry points directly, as `fmu_crate::fmi3Xxx`.

use std::ffi::{CStr, CString};
use std::sync::Mutex;

use crate::types::*;

/// The entry points [`Instance`] calls, and a representative of each other kind for the C-ABI fuzz target
/// (the other types, dependencies, an unsupported interface).
#[derive(Clone, Copy)]
pub struct Api {
    pub instantiate: fmi3InstantiateCoSimulationTYPE,
    pub free_instance: fmi3FreeInstanceTYPE,
    pub set_debug_logging: fmi3SetDebugLoggingTYPE,
    pub enter_initialization_mode: fmi3EnterInitializationModeTYPE,
    pub exit_initialization_mode: fmi3ExitInitializationModeTYPE,
    pub get_float64: fmi3GetFloat64TYPE,
    pub set_float64: fmi3SetFloat64TYPE,
    pub get_int32: fmi3GetInt32TYPE,
    pub set_int32: fmi3SetInt32TYPE,
    pub get_int64: fmi3GetInt64TYPE,
    pub set_int64: fmi3SetInt64TYPE,
    pub do_step: fmi3DoStepTYPE,
    pub terminate: fmi3TerminateTYPE,
    pub reset: fmi3ResetTYPE,
    pub get_fmu_state: fmi3GetFMUStateTYPE,
    pub set_fmu_state: fmi3SetFMUStateTYPE,
    pub free_fmu_state: fmi3FreeFMUStateTYPE,
    pub serialized_fmu_state_size: fmi3SerializedFMUStateSizeTYPE,
    pub serialize_fmu_state: fmi3SerializeFMUStateTYPE,
    pub deserialize_fmu_state: fmi3DeserializeFMUStateTYPE,
    pub get_boolean: fmi3GetBooleanTYPE,
    pub set_boolean: fmi3SetBooleanTYPE,
    pub get_string: fmi3GetStringTYPE,
    pub set_string: fmi3SetStringTYPE,
    pub get_float32: fmi3GetFloat32TYPE,
    pub set_uint8: fmi3SetUInt8TYPE,
    pub get_binary: fmi3GetBinaryTYPE,
    pub set_clock: fmi3SetClockTYPE,
    pub get_number_of_variable_dependencies: fmi3GetNumberOfVariableDependenciesTYPE,
    pub get_variable_dependencies: fmi3GetVariableDependenciesTYPE,
    pub enter_event_mode: fmi3EnterEventModeTYPE,
    pub enter_step_mode: fmi3EnterStepModeTYPE,
    pub get_directional_derivative: fmi3GetDirectionalDerivativeTYPE,
    pub set_time: fmi3SetTimeTYPE,
    pub instantiate_model_exchange: fmi3InstantiateModelExchangeTYPE,
}

/// The [`Api`] of an FMU crate (the crate's name, which has invoked [`crate::export_fmu3!`]).
#[macro_export]
macro_rules! api3 {
    ($fmu:ident) => {
        $crate::testing::Api {
            instantiate: $fmu::fmi3InstantiateCoSimulation,
            free_instance: $fmu::fmi3FreeInstance,
            set_debug_logging: $fmu::fmi3SetDebugLogging,
            enter_initialization_mode: $fmu::fmi3EnterInitializationMode,
            exit_initialization_mode: $fmu::fmi3ExitInitializationMode,
            get_float64: $fmu::fmi3GetFloat64,
            set_float64: $fmu::fmi3SetFloat64,
            get_int32: $fmu::fmi3GetInt32,
            set_int32: $fmu::fmi3SetInt32,
            get_int64: $fmu::fmi3GetInt64,
            set_int64: $fmu::fmi3SetInt64,
            do_step: $fmu::fmi3DoStep,
            terminate: $fmu::fmi3Terminate,
            reset: $fmu::fmi3Reset,
            get_fmu_state: $fmu::fmi3GetFMUState,
            set_fmu_state: $fmu::fmi3SetFMUState,
            free_fmu_state: $fmu::fmi3FreeFMUState,
            serialized_fmu_state_size: $fmu::fmi3SerializedFMUStateSize,
            serialize_fmu_state: $fmu::fmi3SerializeFMUState,
            deserialize_fmu_state: $fmu::fmi3DeserializeFMUState,
            get_boolean: $fmu::fmi3GetBoolean,
            set_boolean: $fmu::fmi3SetBoolean,
            get_string: $fmu::fmi3GetString,
            set_string: $fmu::fmi3SetString,
            get_float32: $fmu::fmi3GetFloat32,
            set_uint8: $fmu::fmi3SetUInt8,
            get_binary: $fmu::fmi3GetBinary,
            set_clock: $fmu::fmi3SetClock,
            get_number_of_variable_dependencies: $fmu::fmi3GetNumberOfVariableDependencies,
            get_variable_dependencies: $fmu::fmi3GetVariableDependencies,
            enter_event_mode: $fmu::fmi3EnterEventMode,
            enter_step_mode: $fmu::fmi3EnterStepMode,
            get_directional_derivative: $fmu::fmi3GetDirectionalDerivative,
            set_time: $fmu::fmi3SetTime,
            instantiate_model_exchange: $fmu::fmi3InstantiateModelExchange,
        }
    };
}

/// The messages an instance logged, in order, with their status and category.
#[derive(Default)]
pub struct Log {
    messages: Mutex<Vec<(fmi3Status, String, String)>>,
}

unsafe extern "C" fn logger(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: env is the &Log registered by `Instance::try_new`, alive while the instance is; category and
    // message are NUL-terminated for this call.
    unsafe {
        let log = &*(env as *const Log);
        let category = CStr::from_ptr(category).to_string_lossy().into_owned();
        let text = CStr::from_ptr(message).to_string_lossy().into_owned();
        log.messages.lock().unwrap().push((status, category, text));
    }
}

/// An FMI 3.0 co-simulation instance, freed on drop.
pub struct Instance {
    pub api: Api,
    pub c: fmi3Instance,
    log: Box<Log>,
}

impl Instance {
    /// Instantiates with logging on; panics if the FMU refuses (with its messages).
    pub fn new(api: Api, name: &str, token: &str) -> Instance {
        match Instance::try_new(api, name, token, true) {
            Ok(i) => i,
            Err(messages) => panic!("fmi3InstantiateCoSimulation failed: {messages:?}"),
        }
    }

    /// Instantiates; `Err` holds the messages the FMU logged when it returned NULL.
    pub fn try_new(
        api: Api,
        name: &str,
        token: &str,
        logging_on: bool,
    ) -> Result<Instance, Vec<String>> {
        let log = Box::new(Log::default());
        let name = CString::new(name).unwrap();
        let token = CString::new(token).unwrap();
        // SAFETY: valid NUL-terminated strings, a logger and the environment it expects (the boxed Log,
        // which outlives the instance: it is dropped after fmi3FreeInstance).
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                logging_on,
                false,
                false,
                std::ptr::null(),
                0,
                (&*log as *const Log).cast_mut().cast(),
                Some(logger),
                None,
            )
        };
        if c.is_null() {
            return Err(log
                .messages
                .lock()
                .unwrap()
                .iter()
                .map(|m| m.2.clone())
                .collect());
        }
        Ok(Instance { api, c, log })
    }

    /// Every message so far.
    pub fn messages(&self) -> Vec<String> {
        self.log
            .messages
            .lock()
            .unwrap()
            .iter()
            .map(|m| m.2.clone())
            .collect()
    }

    /// Every message so far, with status and category.
    pub fn records(&self) -> Vec<(fmi3Status, String, String)> {
        self.log.messages.lock().unwrap().clone()
    }

    /// The last message (empty if none).
    pub fn last_message(&self) -> String {
        self.messages().pop().unwrap_or_default()
    }

    pub fn set_f64(&self, vrs: &[u32], values: &[f64]) -> fmi3Status {
        // SAFETY: the slices are valid for their lengths.
        unsafe {
            (self.api.set_float64)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    /// The `n` values of the variables `vrs` (panics unless the call returns fmi3OK).
    pub fn get_f64(&self, vrs: &[u32], n: usize) -> Vec<f64> {
        let mut out = vec![f64::NAN; n];
        // SAFETY: the slices are valid for their lengths.
        let s =
            unsafe { (self.api.get_float64)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n) };
        assert_eq!(s, fmi3OK, "fmi3GetFloat64: {:?}", self.messages());
        out
    }

    pub fn try_get_f64(&self, vrs: &[u32], n: usize) -> (fmi3Status, Vec<f64>) {
        let mut out = vec![f64::NAN; n];
        // SAFETY: the slices are valid for their lengths.
        let s =
            unsafe { (self.api.get_float64)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n) };
        (s, out)
    }

    pub fn set_i32(&self, vrs: &[u32], values: &[i32]) -> fmi3Status {
        // SAFETY: the slices are valid for their lengths.
        unsafe {
            (self.api.set_int32)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn set_i64(&self, vrs: &[u32], values: &[i64]) -> fmi3Status {
        // SAFETY: the slices are valid for their lengths.
        unsafe {
            (self.api.set_int64)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn enter_initialization(&self, start: f64, stop: Option<f64>) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe {
            (self.api.enter_initialization_mode)(
                self.c,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn exit_initialization(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }

    /// Enter and exit Initialization Mode at t = 0 (panics unless both return fmi3OK).
    pub fn initialize(&self) {
        assert_eq!(
            self.enter_initialization(0.0, None),
            fmi3OK,
            "{:?}",
            self.messages()
        );
        assert_eq!(self.exit_initialization(), fmi3OK, "{:?}", self.messages());
    }

    /// One fmi3DoStep; returns its status and lastSuccessfulTime (after a successful step, the other
    /// out-arguments must say: no event, no termination, no early return).
    pub fn step(&self, t: f64, h: f64) -> (fmi3Status, f64) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: a live instance and four valid out-pointers.
        let s = unsafe {
            (self.api.do_step)(
                self.c,
                t,
                h,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        if s == fmi3OK || s == fmi3Warning {
            assert!(!event && !terminate && !early, "fmi3DoStep out-arguments");
        }
        (s, last)
    }

    pub fn get_state(&self) -> fmi3FMUState {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: a live instance and a valid out-pointer.
        assert_eq!(unsafe { (self.api.get_fmu_state)(self.c, &mut s) }, fmi3OK);
        s
    }

    /// The FMU checks the state pointer (it must be one of this instance's).
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_state(&self, s: fmi3FMUState) -> fmi3Status {
        // SAFETY: a live instance; the state is checked by the FMU.
        unsafe { (self.api.set_fmu_state)(self.c, s) }
    }

    /// The FMU checks the state pointer (it must be one of this instance's).
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&self, s: fmi3FMUState) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: a live instance and valid out-pointers/buffers of the reported size.
        unsafe {
            assert_eq!(
                (self.api.serialized_fmu_state_size)(self.c, s, &mut n),
                fmi3OK
            );
            let mut bytes = vec![0u8; n];
            assert_eq!(
                (self.api.serialize_fmu_state)(self.c, s, bytes.as_mut_ptr(), n),
                fmi3OK
            );
            bytes
        }
    }

    pub fn deserialize(&self, bytes: &[u8]) -> (fmi3Status, fmi3FMUState) {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: a live instance, a valid buffer and out-pointer.
        let status = unsafe {
            (self.api.deserialize_fmu_state)(self.c, bytes.as_ptr(), bytes.len(), &mut s)
        };
        (status, s)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the instance is live and not used after this.
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// Checks an FMU's FMI 3.0 description against its FMI 2.0 one, which states the same interface element by
/// element: every FMI 2.0 scalar is exactly one element of one FMI 3.0 variable (`eta[3]` is element 3 of
/// `eta`, `p[i,j]` element (i−1)·columns + j of `p`) with the same value reference offset, causality,
/// variability and start value; `<Output>` and `<InitialUnknown>` name the arrays whose elements the FMI
/// 2.0 lists name, with the union of their dependencies; the only variable FMI 2.0 lacks is `time`. Also:
/// the token is [`model_description::fmi3::instantiation_token`] of the description, which has no
/// violations and reads back as written. Panics with the first difference.
pub fn check_description(
    md2: &model_description::ModelDescription,
    md3: &model_description::fmi3::ModelDescription,
) {
    use model_description::fmi3::{instantiation_token, ModelDescription, VariableKind as K3};
    use model_description::VariableKind as K2;
    assert_eq!(
        md3.instantiation_token,
        instantiation_token(md3),
        "the token is the interface's hash"
    );
    let violations = md3.validate();
    assert!(violations.is_empty(), "{violations:?}");
    assert_eq!(
        &ModelDescription::from_xml(&md3.to_xml()).unwrap(),
        md3,
        "round trip"
    );
    // name of an FMI 2.0 scalar -> (FMI 3.0 variable, 0-based element)
    let element_of = |name: &str| -> (&model_description::fmi3::Variable, usize) {
        let (base, index) = match name.split_once('[') {
            Some((b, rest)) => (b, Some(rest.trim_end_matches(']'))),
            None => (name, None),
        };
        let v = md3
            .variable_by_name(base)
            .unwrap_or_else(|| panic!("no FMI 3.0 variable for {name}"));
        let shape = md3.shape(v).unwrap();
        let k = match index {
            None => 0,
            Some(i) => {
                let idx: Vec<u64> = i.split(',').map(|x| x.parse().unwrap()).collect();
                assert_eq!(idx.len(), shape.len(), "{name}");
                idx.iter()
                    .zip(&shape)
                    .fold(0u64, |acc, (i, n)| acc * n + (i - 1)) as usize
            }
        };
        (v, k)
    };
    let mut covered = std::collections::BTreeMap::<String, usize>::new();
    for s in &md2.model_variables {
        let (v, k) = element_of(&s.name);
        *covered.entry(v.name.clone()).or_default() += 1;
        assert_eq!(
            v.value_reference + k as u32,
            s.value_reference,
            "{}",
            s.name
        );
        assert_eq!(v.causality.as_str(), s.causality.as_str(), "{}", s.name);
        assert_eq!(v.effective_variability(), s.variability, "{}", s.name);
        assert_eq!(v.initial, s.initial, "{}", s.name);
        match (&s.kind, &v.kind) {
            (K2::Real(r), K3::Float64(f)) => {
                assert_eq!(r.start, f.start.as_ref().map(|xs| xs[k]), "{}", s.name);
                if let Some(unit) = &f.attributes.unit {
                    assert_eq!(r.unit.as_ref(), Some(unit), "{}", s.name);
                }
            }
            (K2::Integer(i), K3::Int32(j)) => {
                assert_eq!(i.start, j.start.as_ref().map(|xs| xs[k]), "{}", s.name)
            }
            (K2::Enumeration(e), K3::Enumeration(j)) => {
                assert_eq!(
                    e.start.map(i64::from),
                    j.start.as_ref().map(|xs| xs[k]),
                    "{}",
                    s.name
                );
                assert_eq!(
                    Some(&e.declared_type),
                    v.declared_type.as_ref(),
                    "{}",
                    s.name
                );
            }
            (a, b) => panic!("{}: FMI 2.0 {a:?} became {b:?}", s.name),
        }
    }
    for v in &md3.model_variables {
        let n: u64 = md3.shape(v).unwrap().iter().product();
        if v.name == "time" {
            assert_eq!(v.causality.as_str(), "independent");
            assert!(
                !covered.contains_key("time"),
                "the FMI 2.0 description has a 'time'"
            );
            continue;
        }
        assert_eq!(
            covered.get(&v.name).copied(),
            Some(n as usize),
            "{}: elements",
            v.name
        );
    }
    // ModelStructure: the FMI 2.0 lists (by 1-based index) mapped to FMI 3.0 value references.
    let owner = |index: u32| {
        element_of(&md2.model_variables[index as usize - 1].name)
            .0
            .value_reference
    };
    let lift = |unknowns: &[model_description::Unknown]| {
        let mut out =
            std::collections::BTreeMap::<u32, Option<std::collections::BTreeSet<u32>>>::new();
        for u in unknowns {
            let entry = out
                .entry(owner(u.index))
                .or_insert_with(|| Some(Default::default()));
            match (&u.dependencies, entry.as_mut()) {
                (Some(deps), Some(set)) => set.extend(deps.iter().map(|d| owner(*d))),
                _ => *entry = None,
            }
        }
        out
    };
    let listed = |unknowns: &[model_description::fmi3::Unknown]| {
        unknowns
            .iter()
            .map(|u| {
                (
                    u.value_reference,
                    u.dependencies.as_ref().map(|d| d.iter().copied().collect()),
                )
            })
            .collect::<std::collections::BTreeMap<_, _>>()
    };
    assert_eq!(
        listed(&md3.model_structure.outputs),
        lift(&md2.model_structure.outputs),
        "Outputs"
    );
    assert_eq!(
        listed(&md3.model_structure.initial_unknowns),
        lift(&md2.model_structure.initial_unknowns),
        "InitialUnknowns"
    );
}
