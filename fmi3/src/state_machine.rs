//! The FMI 3.0 co-simulation state machine (standard §4.2, "State Machine for Co-Simulation") for an FMU
//! with `hasEventMode="false"`, `providesIntermediateUpdate="false"` and no clocks or structural
//! parameters: `fmi3ExitInitializationMode` enters Step Mode directly, and Event Mode, Configuration Mode,
//! Reconfiguration Mode and Intermediate Update Mode are never entered, so they are not states here. A
//! `fmi3DoStep` that returns `fmi3Discard` leaves the instance in `stepDiscarded` (as the Reference FMUs do):
//! values can be read, the state restored or the simulation terminated, but not stepped on.

use std::fmt;

/// A state of the co-simulation instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepMode,
    StepDiscarded,
    Terminated,
    Error,
    Fatal,
}

impl Phase {
    pub const ALL: [Phase; 7] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepMode,
        Phase::StepDiscarded,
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
            Phase::Instantiated => "Instantiated",
            Phase::InitializationMode => "Initialization Mode",
            Phase::StepMode => "Step Mode",
            Phase::StepDiscarded => "Step Discarded",
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
            Phase::Fatal => "Fatal",
        }
    }

    /// Encoding in serialized FMU states (stable: part of the format).
    pub(crate) fn code(self) -> u8 {
        self as u8
    }

    pub(crate) fn from_code(code: u8) -> Option<Phase> {
        Phase::ALL.get(code as usize).copied()
    }

    /// The FMI 2.0 state whose set rules are this state's (the variable table's `set_forbidden` is written
    /// in FMI 2.0 states): Step Mode sets like `stepComplete`; no variable is settable in the others.
    pub(crate) fn as_fmi2(self) -> fmi2::Phase {
        match self {
            Phase::Instantiated => fmi2::Phase::Instantiated,
            Phase::InitializationMode => fmi2::Phase::InitializationMode,
            Phase::StepMode => fmi2::Phase::StepComplete,
            Phase::StepDiscarded => fmi2::Phase::StepFailed,
            Phase::Terminated => fmi2::Phase::Terminated,
            Phase::Error => fmi2::Phase::Error,
            Phase::Fatal => fmi2::Phase::Fatal,
        }
    }
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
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

const ALL: u16 = mask(&Phase::ALL);
/// Everything but `Fatal` (where only fmi3FreeInstance remains).
const ANY_BUT_FATAL: u16 = ALL & !Fatal.bit();
/// Where values may be read (in `Error` and `Step Discarded`: for debugging).
const READABLE: u16 = mask(&[
    InitializationMode,
    StepMode,
    StepDiscarded,
    Terminated,
    Error,
]);
/// Where some variable may be set (which ones: the variable table's rules).
const SETTABLE: u16 = mask(&[Instantiated, InitializationMode, StepMode]);

/// Declares [`Function`] from one row per entry point: variant, C name, states in which it is allowed.
macro_rules! functions {
    ($($variant:ident => $name:literal, $allowed:expr;)+) => {
        /// Every FMI 3.0 entry point that takes an instance.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Function {
            $($variant,)+
        }

        impl Function {
            /// Every function, in `fmi3Functions.h` order.
            pub const ALL: &'static [Function] = &[$(Function::$variant,)+];

            /// The bit set of states in which the call is allowed.
            const fn allowed_mask(self) -> u16 {
                match self {
                    $(Function::$variant => $allowed,)+
                }
            }

            /// The C name, e.g. `fmi3DoStep`.
            pub fn name(self) -> &'static str {
                match self {
                    $(Function::$variant => $name,)+
                }
            }
        }
    };
}

// Functions of interfaces this FMU does not offer are "allowed" in every state but Fatal: their body
// answers fmi3Error with the reason, which says more than "illegal call".
functions! {
    SetDebugLogging => "fmi3SetDebugLogging", ANY_BUT_FATAL;
    FreeInstance => "fmi3FreeInstance", ALL;
    EnterInitializationMode => "fmi3EnterInitializationMode", Instantiated.bit();
    ExitInitializationMode => "fmi3ExitInitializationMode", InitializationMode.bit();
    EnterEventMode => "fmi3EnterEventMode", ANY_BUT_FATAL;
    Terminate => "fmi3Terminate", mask(&[StepMode, StepDiscarded]);
    Reset => "fmi3Reset", ANY_BUT_FATAL;
    GetFloat32 => "fmi3GetFloat32", READABLE;
    GetFloat64 => "fmi3GetFloat64", READABLE;
    GetInt8 => "fmi3GetInt8", READABLE;
    GetUInt8 => "fmi3GetUInt8", READABLE;
    GetInt16 => "fmi3GetInt16", READABLE;
    GetUInt16 => "fmi3GetUInt16", READABLE;
    GetInt32 => "fmi3GetInt32", READABLE;
    GetUInt32 => "fmi3GetUInt32", READABLE;
    GetInt64 => "fmi3GetInt64", READABLE;
    GetUInt64 => "fmi3GetUInt64", READABLE;
    GetBoolean => "fmi3GetBoolean", READABLE;
    GetString => "fmi3GetString", READABLE;
    GetBinary => "fmi3GetBinary", READABLE;
    GetClock => "fmi3GetClock", READABLE;
    SetFloat32 => "fmi3SetFloat32", SETTABLE;
    SetFloat64 => "fmi3SetFloat64", SETTABLE;
    SetInt8 => "fmi3SetInt8", SETTABLE;
    SetUInt8 => "fmi3SetUInt8", SETTABLE;
    SetInt16 => "fmi3SetInt16", SETTABLE;
    SetUInt16 => "fmi3SetUInt16", SETTABLE;
    SetInt32 => "fmi3SetInt32", SETTABLE;
    SetUInt32 => "fmi3SetUInt32", SETTABLE;
    SetInt64 => "fmi3SetInt64", SETTABLE;
    SetUInt64 => "fmi3SetUInt64", SETTABLE;
    SetBoolean => "fmi3SetBoolean", SETTABLE;
    SetString => "fmi3SetString", SETTABLE;
    SetBinary => "fmi3SetBinary", SETTABLE;
    SetClock => "fmi3SetClock", SETTABLE;
    GetNumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies", ANY_BUT_FATAL;
    GetVariableDependencies => "fmi3GetVariableDependencies", ANY_BUT_FATAL;
    GetFMUState => "fmi3GetFMUState", ANY_BUT_FATAL;
    SetFMUState => "fmi3SetFMUState", ANY_BUT_FATAL;
    FreeFMUState => "fmi3FreeFMUState", ANY_BUT_FATAL;
    SerializedFMUStateSize => "fmi3SerializedFMUStateSize", ANY_BUT_FATAL;
    SerializeFMUState => "fmi3SerializeFMUState", ANY_BUT_FATAL;
    DeserializeFMUState => "fmi3DeserializeFMUState", ANY_BUT_FATAL;
    GetDirectionalDerivative => "fmi3GetDirectionalDerivative", ANY_BUT_FATAL;
    GetAdjointDerivative => "fmi3GetAdjointDerivative", ANY_BUT_FATAL;
    EnterConfigurationMode => "fmi3EnterConfigurationMode", ANY_BUT_FATAL;
    ExitConfigurationMode => "fmi3ExitConfigurationMode", ANY_BUT_FATAL;
    GetIntervalDecimal => "fmi3GetIntervalDecimal", READABLE;
    GetIntervalFraction => "fmi3GetIntervalFraction", READABLE;
    GetShiftDecimal => "fmi3GetShiftDecimal", ANY_BUT_FATAL;
    GetShiftFraction => "fmi3GetShiftFraction", ANY_BUT_FATAL;
    SetIntervalDecimal => "fmi3SetIntervalDecimal", SETTABLE;
    SetIntervalFraction => "fmi3SetIntervalFraction", SETTABLE;
    SetShiftDecimal => "fmi3SetShiftDecimal", ANY_BUT_FATAL;
    SetShiftFraction => "fmi3SetShiftFraction", ANY_BUT_FATAL;
    EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates", ANY_BUT_FATAL;
    UpdateDiscreteStates => "fmi3UpdateDiscreteStates", ANY_BUT_FATAL;
    EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode", ANY_BUT_FATAL;
    CompletedIntegratorStep => "fmi3CompletedIntegratorStep", ANY_BUT_FATAL;
    SetTime => "fmi3SetTime", ANY_BUT_FATAL;
    SetContinuousStates => "fmi3SetContinuousStates", ANY_BUT_FATAL;
    GetContinuousStateDerivatives => "fmi3GetContinuousStateDerivatives", ANY_BUT_FATAL;
    GetEventIndicators => "fmi3GetEventIndicators", ANY_BUT_FATAL;
    GetContinuousStates => "fmi3GetContinuousStates", ANY_BUT_FATAL;
    GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates", ANY_BUT_FATAL;
    GetNumberOfEventIndicators => "fmi3GetNumberOfEventIndicators", ANY_BUT_FATAL;
    GetNumberOfContinuousStates => "fmi3GetNumberOfContinuousStates", ANY_BUT_FATAL;
    EnterStepMode => "fmi3EnterStepMode", ANY_BUT_FATAL;
    GetOutputDerivatives => "fmi3GetOutputDerivatives", ANY_BUT_FATAL;
    DoStep => "fmi3DoStep", StepMode.bit();
    ActivateModelPartition => "fmi3ActivateModelPartition", ANY_BUT_FATAL;
}

impl Function {
    /// Whether the call is allowed in `phase`.
    #[inline]
    pub fn allowed_in(self, phase: Phase) -> bool {
        self.allowed_mask() & phase.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rows that differ from "anything but Fatal", against the standard's table as written out here.
    #[test]
    fn the_table_reads_like_the_standard() {
        let allowed = |f: Function| -> Vec<Phase> {
            Phase::ALL
                .into_iter()
                .filter(|p| f.allowed_in(*p))
                .collect()
        };
        assert_eq!(allowed(Function::EnterInitializationMode), [Instantiated]);
        assert_eq!(
            allowed(Function::ExitInitializationMode),
            [InitializationMode]
        );
        assert_eq!(allowed(Function::DoStep), [StepMode]);
        assert_eq!(allowed(Function::Terminate), [StepMode, StepDiscarded]);
        assert_eq!(
            allowed(Function::GetFloat64),
            [
                InitializationMode,
                StepMode,
                StepDiscarded,
                Terminated,
                Error
            ]
        );
        assert_eq!(
            allowed(Function::SetFloat64),
            [Instantiated, InitializationMode, StepMode]
        );
        assert_eq!(allowed(Function::FreeInstance), Phase::ALL);
        assert!(!Function::Reset.allowed_in(Fatal));
        assert_eq!(Function::ALL.len(), 71);
        for f in Function::ALL {
            assert!(f.name().starts_with("fmi3"), "{f:?}");
            assert!(!allowed(*f).is_empty(), "{f:?} is never allowed");
        }
    }

    #[test]
    fn state_codes_round_trip() {
        for p in Phase::ALL {
            assert_eq!(Phase::from_code(p.code()), Some(p));
        }
        assert_eq!(Phase::from_code(7), None);
    }
}
