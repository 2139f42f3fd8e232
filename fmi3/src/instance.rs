//! One FMI 3.0 instance: the model, the state machine, time, logging and the FMU states it owns. Safe
//! Rust; the raw-pointer handling lives in `entry`.

use std::collections::HashSet;
use std::ffi::CString;

use fmi2::{Category, CheckedList, Environment, Logger, Model, StepError, TIME_TOLERANCE};

use crate::interface::Interface;
use crate::serialize::{self, Header};
use crate::state_machine::{Function, Phase};
use crate::types::*;

/// Written at the start of every live instance; catches a pointer that is not an instance of this FMU's
/// FMI 3.0 layer (an FMU state, or an FMI 2.0 instance of the same binary) before it is used.
pub(crate) const INSTANCE_MAGIC: u64 = 0x4155_5646_4d55_3349; // "AUVFMU3I"

/// A failed call: logged as "`fmi3Xxx`: message"; `phase` is the state entered (`None`: misuse such as an
/// illegal call or a bad argument, the instance is unchanged).
#[derive(Debug)]
pub(crate) struct Failure {
    pub status: fmi3Status,
    pub message: String,
    pub phase: Option<Phase>,
}

impl Failure {
    /// Misuse: fmi3Error, nothing changes.
    #[cold]
    pub fn rejected(message: impl Into<String>) -> Self {
        Failure {
            status: fmi3Error,
            message: message.into(),
            phase: None,
        }
    }
    /// The model failed: fmi3Error and the `Error` state.
    #[cold]
    pub fn error(message: impl Into<String>) -> Self {
        Failure {
            status: fmi3Error,
            message: message.into(),
            phase: Some(Phase::Error),
        }
    }
}

pub(crate) type Outcome = Result<fmi3Status, Failure>;

/// The FMI 2.0 status of the same value (the logger's argument type; both enums number alike).
pub(crate) fn as_fmi2(status: fmi3Status) -> fmi2::types::fmi2Status {
    fmi2::types::fmi2Status(status.0)
}

/// An FMU state owned by an instance (`fmi3FMUState` points to one of these).
pub(crate) struct Snapshot<M: Model> {
    pub header: Header,
    pub model: M::State,
}

/// What fmi3DoStep reports besides its status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepReport {
    pub last_successful_time: f64,
}

/// The last list of variables a getter or setter checked ([`CheckedList`]) and the FMI 2.0 element
/// value references of those variables, in order (one per value: lists with the independent variable
/// are never kept). A call that repeats the list is served by one model call over `elements`.
#[derive(Debug, Default)]
pub(crate) struct CheckedVariables {
    pub list: CheckedList<Phase>,
    pub elements: Vec<fmi3ValueReference>,
}

pub(crate) struct Instance<M: Model> {
    pub magic: u64,
    /// The FMI 3.0 variables over the model's FMI 2.0 table (each instance builds its own, as the FMI 2.0
    /// layer does: nothing process-wide to leave behind when the importer unloads the binary).
    pub interface: Interface,
    pub env: Environment,
    pub log: Logger,
    pub phase: Phase,
    pub model: M,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub last_successful_time: f64,
    /// Results of the last fmi3GetString, valid until the next call (as the standard asks).
    pub strings: Vec<CString>,
    /// Addresses of the `Box<Snapshot<M>>`s handed out and not freed; all are freed with the instance.
    pub states: HashSet<usize>,
    /// The FMI 2.0 element value references of the current get/set (reused: no allocation per call once
    /// it has grown to the longest list).
    pub elements: Vec<fmi3ValueReference>,
    /// The last checked lists of fmi3GetFloat64 and fmi3SetFloat64 (a master calls them at every
    /// communication point), indexed by [`Instance::checked_slot`].
    pub checked: [CheckedVariables; 2],
}

impl<M: Model> Instance<M> {
    pub fn new(interface: Interface, env: Environment, log: Logger, model: M) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
            interface,
            env,
            log,
            phase: Phase::Instantiated,
            model,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            strings: Vec::new(),
            states: HashSet::new(),
            elements: Vec::new(),
            checked: Default::default(),
        }
    }

    /// Where in [`Instance::checked`] `function` keeps its last checked list, for the functions
    /// that keep one.
    #[inline]
    pub fn checked_slot(function: Function) -> Option<usize> {
        match function {
            Function::GetFloat64 => Some(0),
            Function::SetFloat64 => Some(1),
            _ => None,
        }
    }

    /// Checks the state machine for `function`.
    #[inline]
    pub fn check_phase(&self, function: Function) -> Result<(), Failure> {
        if function.allowed_in(self.phase) {
            return Ok(());
        }
        Err(self.illegal_call(function))
    }

    #[cold]
    fn illegal_call(&self, function: Function) -> Failure {
        let hint = match function {
            Function::EnterInitializationMode => " (only in Instantiated, once per run)",
            Function::DoStep => " (only in Step Mode, after fmi3ExitInitializationMode)",
            Function::Terminate => " (only in Step Mode)",
            _ => "",
        };
        Failure::rejected(format!("illegal call in state {}{hint}", self.phase))
    }

    /// Logs a finished call and applies a failure's state change; returns the C status.
    #[inline]
    pub fn finish(&mut self, function: Function, outcome: Outcome) -> fmi3Status {
        let warned = self.log.take_warned();
        match outcome {
            Ok(status) if warned && status == fmi3OK => fmi3Warning,
            Ok(status) => status,
            Err(f) => self.fail(function, f),
        }
    }

    #[cold]
    fn fail(&mut self, function: Function, f: Failure) -> fmi3Status {
        if let Some(p) = f.phase {
            self.phase = p;
        }
        let message = format!("{}: {}", function.name(), f.message);
        let status = as_fmi2(f.status);
        self.log.log(status, Category::of_status(status), &message);
        f.status
    }

    /// fmi3EnterInitializationMode: the experiment (as fmi2SetupExperiment) and the model's hook.
    pub fn enter_initialization(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome {
        if !start.is_finite() {
            return Err(Failure::rejected(format!(
                "startTime {start} is not finite"
            )));
        }
        if let Some(stop) = stop {
            if stop.is_nan() || stop < start {
                return Err(Failure::rejected(format!(
                    "stopTime {stop} is before startTime {start}"
                )));
            }
        }
        if let Some(tol) = tolerance {
            if self.log.enabled(Category::Info) {
                self.log.info(&format!(
                    "tolerance {tol} ignored: the model uses fixed-step integration"
                ));
            }
        }
        self.model
            .enter_initialization(start, &self.log)
            .map_err(Failure::error)?;
        self.start_time = start;
        self.time = start;
        self.last_successful_time = start;
        self.stop_time = stop;
        self.phase = Phase::InitializationMode;
        Ok(fmi3OK)
    }

    pub fn exit_initialization(&mut self) -> Outcome {
        self.model
            .exit_initialization(&self.log)
            .map_err(Failure::error)?;
        self.phase = Phase::StepMode;
        Ok(fmi3OK)
    }

    /// One communication step; the same checks as the FMI 2.0 layer's fmi2DoStep.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(fmi3Status, StepReport), Failure> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Failure::rejected(format!(
                "communicationStepSize must be finite and > 0, got {h}"
            )));
        }
        if !t.is_finite() {
            return Err(Failure::rejected(format!(
                "currentCommunicationPoint {t} is not finite"
            )));
        }
        let tol = TIME_TOLERANCE * self.time.abs().max(1.0);
        if (t - self.time).abs() > tol {
            return Err(Failure::rejected(format!(
                "currentCommunicationPoint {t} is not the FMU's current time {} (tolerance {tol:e})",
                self.time
            )));
        }
        if let Some(stop) = self.stop_time {
            let end = t + h;
            if end > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                return Err(Failure::rejected(format!(
                    "step to {end} passes stopTime {stop}"
                )));
            }
        }
        match self.model.do_step(t, h, &self.log) {
            Ok(()) => {
                self.time = t + h;
                self.last_successful_time = self.time;
                Ok((
                    fmi3OK,
                    StepReport {
                        last_successful_time: self.time,
                    },
                ))
            }
            Err(StepError::Discard(message)) => {
                self.last_successful_time = t;
                Err(Failure {
                    status: fmi3Discard,
                    message,
                    phase: Some(Phase::StepDiscarded),
                })
            }
            Err(StepError::Error(message)) => Err(Failure::error(message)),
        }
    }

    pub fn terminate(&mut self) -> Outcome {
        self.phase = Phase::Terminated;
        Ok(fmi3OK)
    }

    /// Back to `Instantiated` with start values; if the model cannot reset, the instance is unusable
    /// (`Fatal`, only fmi3FreeInstance remains).
    pub fn reset(&mut self) -> Outcome {
        match self.model.reset(&self.env) {
            Ok(()) => {
                self.phase = Phase::Instantiated;
                self.time = 0.0;
                self.start_time = 0.0;
                self.stop_time = None;
                self.last_successful_time = 0.0;
                self.strings.clear();
                Ok(fmi3OK)
            }
            Err(message) => Err(Failure {
                status: fmi3Fatal,
                message: format!("reset failed, the instance is unusable: {message}"),
                phase: Some(Phase::Fatal),
            }),
        }
    }

    pub fn take_snapshot(&self) -> Snapshot<M> {
        Snapshot {
            header: Header {
                phase: self.phase,
                time: self.time,
                start_time: self.start_time,
                stop_time: self.stop_time,
            },
            model: self.model.snapshot(),
        }
    }

    pub fn restore(&mut self, s: &Snapshot<M>) {
        self.model.restore(&s.model);
        self.phase = s.header.phase;
        self.time = s.header.time;
        self.start_time = s.header.start_time;
        self.stop_time = s.header.stop_time;
        self.last_successful_time = s.header.time;
    }

    pub fn serialize(&self, s: &Snapshot<M>) -> Vec<u8> {
        let mut payload = Vec::new();
        M::serialize_state(&s.model, &mut payload);
        serialize::encode(self.interface.token(), &s.header, &payload)
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot<M>, String> {
        let (header, payload) = serialize::decode(self.interface.token(), bytes)?;
        let model = M::deserialize_state(payload).map_err(|e| format!("model payload: {e}"))?;
        Ok(Snapshot { header, model })
    }
}
