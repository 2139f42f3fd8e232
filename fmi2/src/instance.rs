//! One FMU instance: the model, the state machine, time, logging and the FMU states it owns.
//! Safe Rust; the raw-pointer handling lives in `entry`.

use std::collections::HashSet;
use std::ffi::CString;

use crate::checked::CheckedList;
use crate::logging::{Category, Logger};
use crate::model::{Environment, Model, StepError};
use crate::serialize::{self, Header};
use crate::state_machine::{Function, Phase};
use crate::table::Table;
use crate::types::*;

/// Written at the start of every live instance; catches a pointer that is not an instance of
/// this FMU (e.g. an FMU state passed as component) before it is used.
pub(crate) const INSTANCE_MAGIC: u64 = 0x4155_5646_4d55_3249; // "AUVFMU2I"

/// Largest allowed |currentCommunicationPoint − FMU time|, relative to max(1, |time|): masters
/// accumulate t += h in floating point, which drifts by a few ulps per step (≈ 1e-12 relative
/// after 10^4 steps), while a real mismatch is a whole step.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// A failed call: the message is logged as "`fmi2Xxx`: message"; `phase` is the state entered
/// (`None`: misuse such as an illegal call or bad argument, the instance is unchanged).
#[derive(Debug)]
pub(crate) struct Failure {
    pub status: fmi2Status,
    pub message: String,
    pub phase: Option<Phase>,
}

impl Failure {
    /// Misuse: returns fmi2Error, nothing changes.
    #[cold]
    pub fn rejected(message: impl Into<String>) -> Self {
        Failure {
            status: fmi2Error,
            message: message.into(),
            phase: None,
        }
    }
    /// The model failed: fmi2Error and the `error` state.
    #[cold]
    pub fn error(message: impl Into<String>) -> Self {
        Failure {
            status: fmi2Error,
            message: message.into(),
            phase: Some(Phase::Error),
        }
    }
}

pub(crate) type Outcome = Result<fmi2Status, Failure>;

/// An FMU state owned by an instance (`fmi2FMUstate` points to one of these).
pub(crate) struct Snapshot<M: Model> {
    pub header: Header,
    pub model: M::State,
}

pub(crate) struct Instance<M: Model> {
    pub magic: u64,
    /// Shared with the binary's other live instances; freed with the last one.
    pub table: Table,
    pub env: Environment,
    pub log: Logger,
    pub phase: Phase,
    pub model: M,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub last_successful_time: f64,
    /// Results of the last fmi2GetString, valid until the next call (as the standard asks).
    pub strings: Vec<CString>,
    /// Addresses of the `Box<Snapshot<M>>`s this instance handed out and has not freed; all are
    /// freed with the instance (masters that never call fmi2FreeFMUstate do not leak).
    pub states: HashSet<usize>,
    /// The last checked lists of fmi2GetReal and fmi2SetReal (see [`CheckedList`]).
    pub checked_get_real: CheckedList,
    pub checked_set_real: CheckedList,
}

impl<M: Model> Instance<M> {
    pub fn new(table: Table, env: Environment, log: Logger, model: M) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
            table,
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
            checked_get_real: CheckedList::default(),
            checked_set_real: CheckedList::default(),
        }
    }

    /// The list of value references `function` remembers as checked, for the functions that keep one
    /// (fmi2GetReal and fmi2SetReal: a master calls them at every communication point).
    #[inline]
    pub fn checked_list(&mut self, function: Function) -> Option<&mut CheckedList> {
        match function {
            Function::GetReal => Some(&mut self.checked_get_real),
            Function::SetReal => Some(&mut self.checked_set_real),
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
            Function::CancelStep => {
                " (only while an asynchronous step is in progress; this FMU steps synchronously)"
            }
            Function::SetupExperiment => " (only before fmi2EnterInitializationMode)",
            Function::DoStep => " (only after fmi2ExitInitializationMode, in stepComplete)",
            _ => "",
        };
        Failure::rejected(format!("illegal call in state {}{hint}", self.phase))
    }

    /// Logs a finished call and applies a failure's state change; returns the C status.
    #[inline]
    pub fn finish(&mut self, function: Function, outcome: Outcome) -> fmi2Status {
        let warned = self.log.take_warned();
        match outcome {
            Ok(status) => {
                if warned && status == fmi2OK {
                    fmi2Warning
                } else {
                    status
                }
            }
            Err(f) => self.fail(function, f),
        }
    }

    #[cold]
    fn fail(&mut self, function: Function, f: Failure) -> fmi2Status {
        if let Some(p) = f.phase {
            self.phase = p;
        }
        let message = format!("{}: {}", function.name(), f.message);
        self.log
            .log(f.status, Category::of_status(f.status), &message);
        f.status
    }

    pub fn setup_experiment(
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
        self.start_time = start;
        self.time = start;
        self.last_successful_time = start;
        self.stop_time = stop;
        Ok(fmi2OK)
    }

    pub fn enter_initialization(&mut self) -> Outcome {
        self.model
            .enter_initialization(self.start_time, &self.log)
            .map_err(Failure::error)?;
        self.phase = Phase::InitializationMode;
        Ok(fmi2OK)
    }

    pub fn exit_initialization(&mut self) -> Outcome {
        self.model
            .exit_initialization(&self.log)
            .map_err(Failure::error)?;
        self.phase = Phase::StepComplete;
        Ok(fmi2OK)
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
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
                Ok(fmi2OK)
            }
            Err(StepError::Discard(message)) => {
                self.last_successful_time = t;
                Err(Failure {
                    status: fmi2Discard,
                    message,
                    phase: Some(Phase::StepFailed),
                })
            }
            Err(StepError::Error(message)) => Err(Failure::error(message)),
        }
    }

    pub fn terminate(&mut self) -> Outcome {
        self.phase = Phase::Terminated;
        Ok(fmi2OK)
    }

    /// Back to `instantiated` with start values; if the model cannot reset, the instance is
    /// unusable (`fatal`, only fmi2FreeInstance remains).
    pub fn reset(&mut self) -> Outcome {
        match self.model.reset(&self.env) {
            Ok(()) => {
                self.phase = Phase::Instantiated;
                self.time = 0.0;
                self.start_time = 0.0;
                self.stop_time = None;
                self.last_successful_time = 0.0;
                self.strings.clear();
                Ok(fmi2OK)
            }
            Err(message) => Err(Failure {
                status: fmi2Fatal,
                message: format!("reset failed, the instance is unusable: {message}"),
                phase: Some(Phase::Fatal),
            }),
        }
    }

    pub fn header(&self) -> Header {
        Header {
            phase: self.phase,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
        }
    }

    pub fn take_snapshot(&self) -> Snapshot<M> {
        Snapshot {
            header: self.header(),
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
        serialize::encode(self.table.guid(), &s.header, &payload)
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot<M>, String> {
        let (header, payload) = serialize::decode(self.table.guid(), bytes)?;
        let model = M::deserialize_state(payload).map_err(|e| format!("model payload: {e}"))?;
        Ok(Snapshot { header, model })
    }
}
