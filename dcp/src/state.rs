//! The slave's states (§3.2.4, Table 13) and the PDUs each may receive (§3.3.6, Table 63).

// 22 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use crate::pdu::{OpMode, PduType};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum State {
    Alive = 0x00,
    Configuration = 0x01,
    Preparing = 0x02,
    Prepared = 0x03,
    Configuring = 0x04,
    Configured = 0x05,
    Initializing = 0x06,
    Initialized = 0x07,
    SendingI = 0x08,
    Synchronizing = 0x09,
    Synchronized = 0x0A,
    Running = 0x0B,
    Computing = 0x0C,
    Computed = 0x0D,
    SendingD = 0x0E,
    Stopping = 0x0F,
    Stopped = 0x10,
    ErrorHandling = 0x11,
    ErrorResolved = 0x12,
}

impl State {
    pub const ALL: [State; 19] = [
        State::Alive,
        State::Configuration,
        State::Preparing,
        State::Prepared,
        State::Configuring,
        State::Configured,
        State::Initializing,
        State::Initialized,
        State::SendingI,
        State::Synchronizing,
        State::Synchronized,
        State::Running,
        State::Computing,
        State::Computed,
        State::SendingD,
        State::Stopping,
        State::Stopped,
        State::ErrorHandling,
        State::ErrorResolved,
    ];

    pub fn from_id(id: u8) -> Option<State> {
        State::ALL.get(id as usize).copied()
    }

    /// The spec's name.
    pub fn name(self) -> &'static str {
        match self {
            State::Alive => "ALIVE",
            State::Configuration => "CONFIGURATION",
            State::Preparing => "PREPARING",
            State::Prepared => "PREPARED",
            State::Configuring => "CONFIGURING",
            State::Configured => "CONFIGURED",
            State::Initializing => "INITIALIZING",
            State::Initialized => "INITIALIZED",
            State::SendingI => "SENDING_I",
            State::Synchronizing => "SYNCHRONIZING",
            State::Synchronized => "SYNCHRONIZED",
            State::Running => "RUNNING",
            State::Computing => "COMPUTING",
            State::Computed => "COMPUTED",
            State::SendingD => "SENDING_D",
            State::Stopping => "STOPPING",
            State::Stopped => "STOPPED",
            State::ErrorHandling => "ERRORHANDLING",
            State::ErrorResolved => "ERRORRESOLVED",
        }
    }

    /// The Run superstate (§3.2.3.4): simulation time may elapse.
    pub fn is_run(self) -> bool {
        matches!(
            self,
            State::Synchronizing | State::Synchronized | State::Running
        )
    }

    /// The Error superstate (§3.2.3.2).
    pub fn is_error(self) -> bool {
        matches!(self, State::ErrorHandling | State::ErrorResolved)
    }
}

impl std::fmt::Display for State {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What Table 63 says about receiving a PDU in a state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reception {
    /// "R" (or a numbered note whose condition holds): process it.
    Process,
    /// Note 4 (data PDUs in STOPPING … ERRORRESOLVED): received, but the data is not considered.
    Ignore,
    /// Empty cell, or a note whose condition fails (e.g. STC_do_step outside NRT):
    /// PROTOCOL_ERROR_PDU_NOT_ALLOWED_IN_THIS_STATE for a request; a data PDU is dropped.
    NotAllowed,
}

/// Table 63 for the PDUs a slave receives, in operating mode `mode` (note 1 depends on it; the
/// others concern how data is used, not whether it is accepted). PDUs a slave only sends (RSP, NTF)
/// are never received: `NotAllowed`.
///
/// Where the spec speaks twice, this follows the transition tables and the PDU texts, as DCPLib
/// does, and Table 63 only where they agree:
/// - STC_run is received in CONFIGURED (→ SYNCHRONIZING, Table 52) and in SYNCHRONIZED (→ RUNNING,
///   §3.3.7.6 "SYNCHRONIZING → RUNNING: the actual simulation experiment must start"); Table 63
///   lists CONFIGURED only, and Table 44 a direct CONFIGURED → RUNNING.
/// - STC_do_step is received in SYNCHRONIZING, SYNCHRONIZED and RUNNING (Table 47); Table 63 lists
///   RUNNING only.
/// - CFG_steps is received in CONFIGURATION in every mode: Table 105 (INCOMPLETE_CONFIG_STEPS)
///   requires one for every output data_id, whatever the mode, and a master following it (DCPLib's)
///   sends it in NRT too; Table 63 note 2 says real-time modes only. In NRT the slave checks it
///   (steps ≥ 1) and keeps it, but the steps of each STC_do_step are what count (§3.1.17).
pub fn reception(kind: PduType, state: State, mode: OpMode) -> Reception {
    use State::*;
    let nrt = mode == OpMode::Nrt;
    let yes = |b: bool| {
        if b {
            Reception::Process
        } else {
            Reception::NotAllowed
        }
    };
    match kind {
        PduType::StcRegister => yes(state == Alive),
        PduType::StcDeregister => yes(matches!(state, Configuration | Stopped | ErrorResolved)),
        PduType::StcPrepare => yes(state == Configuration),
        PduType::StcConfigure => yes(state == Prepared),
        PduType::StcInitialize => yes(state == Configured),
        PduType::StcRun => yes(matches!(state, Configured | Synchronized)),
        // Note 1: only in NRT; from every state of the Run superstate (Table 47).
        PduType::StcDoStep => yes(state.is_run() && nrt),
        PduType::StcSendOutputs => yes(state == Initialized || (state == Computed && nrt)),
        PduType::StcStop => yes(matches!(
            state,
            Preparing
                | Prepared
                | Configuring
                | Configured
                | Initializing
                | Initialized
                | SendingI
                | Synchronizing
                | Synchronized
                | Running
                | Computing
                | Computed
                | SendingD
        )),
        PduType::StcReset => yes(matches!(state, Stopped | ErrorResolved)),
        PduType::InfState => Reception::Process,
        PduType::InfError => yes(state.is_error()),
        PduType::InfLog => yes(state != Alive),
        PduType::CfgSteps
        | PduType::CfgTimeRes
        | PduType::CfgInput
        | PduType::CfgOutput
        | PduType::CfgClear
        | PduType::CfgTargetNetworkInformation
        | PduType::CfgSourceNetworkInformation
        | PduType::CfgTunableParameter
        | PduType::CfgParameter
        | PduType::CfgParamNetworkInformation
        | PduType::CfgLogging
        | PduType::CfgScope => yes(state == Configuration),
        PduType::DatInputOutput | PduType::DatParameter => match state {
            Configured | Initializing | Initialized | SendingI | Synchronizing | Synchronized
            | Running | Computing | Computed | SendingD => Reception::Process,
            Stopping | Stopped | ErrorHandling | ErrorResolved => Reception::Ignore,
            _ => Reception::NotAllowed,
        },
        PduType::RspAck
        | PduType::RspNack
        | PduType::RspStateAck
        | PduType::RspErrorAck
        | PduType::RspLogAck
        | PduType::NtfStateChanged
        | PduType::NtfLog => Reception::NotAllowed,
    }
}
