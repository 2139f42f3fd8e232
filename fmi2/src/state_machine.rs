//! The FMI 2.0 co-simulation state machine (standard §4.2.4, "State Machine of Calling Sequence
//! from Master to Slave"): which function may be called in which state.
//!
//! `stepInProgress` and `stepCanceled` exist only for asynchronous `fmi2DoStep` (which returns
//! `fmi2Pending`); this layer always steps synchronously, so they are never entered, but the
//! table keeps them so it reads like the standard's.

// 41 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::fmt;

/// A state of the co-simulation slave.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl Phase {
    pub const ALL: [Phase; 9] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::StepInProgress,
        Phase::StepFailed,
        Phase::StepCanceled,
        Phase::Terminated,
        Phase::Error,
        Phase::Fatal,
    ];

    pub(crate) const fn bit(self) -> u16 {
        1 << self as u16
    }

    /// The standard's name of the state.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "instantiated",
            Phase::InitializationMode => "initializationMode",
            Phase::StepComplete => "stepComplete",
            Phase::StepInProgress => "stepInProgress",
            Phase::StepFailed => "stepFailed",
            Phase::StepCanceled => "stepCanceled",
            Phase::Terminated => "terminated",
            Phase::Error => "error",
            Phase::Fatal => "fatal",
        }
    }

    /// Encoding in serialized FMU states (stable: part of the format).
    pub(crate) fn code(self) -> u8 {
        self as u8
    }

    pub(crate) fn from_code(code: u8) -> Option<Phase> {
        Phase::ALL.get(code as usize).copied()
    }
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Every co-simulation entry point that takes an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

use Phase::*;

const fn mask(phases: &[Phase]) -> u16 {
    let mut m = 0;
    let mut i = 0;
    while i < phases.len() {
        m |= phases[i].bit();
        i += 1;
    }
    m
}

/// All states but `fatal` and `stepInProgress` (FreeInstance, Reset, the FMU-state functions).
const ANY_STABLE: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// Where values may be read (in `error`, `stepFailed`, `stepCanceled`: for debugging only).
const READABLE: u16 = mask(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);

impl Function {
    /// The bit set of states in which the standard allows the call.
    const fn allowed_mask(self) -> u16 {
        match self {
            Function::SetDebugLogging => ANY_STABLE | StepInProgress.bit(),
            Function::FreeInstance | Function::Reset => ANY_STABLE,
            Function::SetupExperiment | Function::EnterInitializationMode => Instantiated.bit(),
            Function::ExitInitializationMode => InitializationMode.bit(),
            Function::Terminate => mask(&[StepComplete, StepFailed]),
            Function::GetReal
            | Function::GetInteger
            | Function::GetBoolean
            | Function::GetString => READABLE,
            Function::SetReal
            | Function::SetInteger
            | Function::SetBoolean
            | Function::SetString => mask(&[Instantiated, InitializationMode, StepComplete]),
            Function::GetFMUstate
            | Function::SetFMUstate
            | Function::FreeFMUstate
            | Function::SerializedFMUstateSize
            | Function::SerializeFMUstate
            | Function::DeSerializeFMUstate => ANY_STABLE,
            Function::GetDirectionalDerivative => READABLE,
            Function::SetRealInputDerivatives => {
                mask(&[Instantiated, InitializationMode, StepComplete])
            }
            Function::GetRealOutputDerivatives => {
                mask(&[StepComplete, StepFailed, StepCanceled, Terminated, Error])
            }
            Function::DoStep => StepComplete.bit(),
            Function::CancelStep => StepInProgress.bit(),
            Function::GetStatus
            | Function::GetRealStatus
            | Function::GetIntegerStatus
            | Function::GetBooleanStatus
            | Function::GetStringStatus => {
                mask(&[StepComplete, StepInProgress, StepFailed, Terminated])
            }
        }
    }

    /// Whether the standard allows calling this function in `phase`.
    #[inline]
    pub fn allowed_in(self, phase: Phase) -> bool {
        self.allowed_mask() & phase.bit() != 0
    }

    /// The C name, e.g. `fmi2DoStep`.
    pub fn name(self) -> &'static str {
        match self {
            Function::SetDebugLogging => "fmi2SetDebugLogging",
            Function::FreeInstance => "fmi2FreeInstance",
            Function::SetupExperiment => "fmi2SetupExperiment",
            Function::EnterInitializationMode => "fmi2EnterInitializationMode",
            Function::ExitInitializationMode => "fmi2ExitInitializationMode",
            Function::Terminate => "fmi2Terminate",
            Function::Reset => "fmi2Reset",
            Function::GetReal => "fmi2GetReal",
            Function::GetInteger => "fmi2GetInteger",
            Function::GetBoolean => "fmi2GetBoolean",
            Function::GetString => "fmi2GetString",
            Function::SetReal => "fmi2SetReal",
            Function::SetInteger => "fmi2SetInteger",
            Function::SetBoolean => "fmi2SetBoolean",
            Function::SetString => "fmi2SetString",
            Function::GetFMUstate => "fmi2GetFMUstate",
            Function::SetFMUstate => "fmi2SetFMUstate",
            Function::FreeFMUstate => "fmi2FreeFMUstate",
            Function::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Function::SerializeFMUstate => "fmi2SerializeFMUstate",
            Function::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Function::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Function::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Function::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Function::DoStep => "fmi2DoStep",
            Function::CancelStep => "fmi2CancelStep",
            Function::GetStatus => "fmi2GetStatus",
            Function::GetRealStatus => "fmi2GetRealStatus",
            Function::GetIntegerStatus => "fmi2GetIntegerStatus",
            Function::GetBooleanStatus => "fmi2GetBooleanStatus",
            Function::GetStringStatus => "fmi2GetStringStatus",
        }
    }
}
