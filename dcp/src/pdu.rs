//! The PDUs of DCP 1.0 (§3.3.7, Tables 65–99), little-endian (§3.1.11), no padding.
//!
//! [`Pdu::encode`] writes exactly the bytes of the spec's table for the PDU; [`Pdu::decode`] reads
//! them back and refuses a datagram whose length is not the table's (or, for PDUs with a payload,
//! shorter than their fixed part). The transport-protocol-specific part of the three network
//! information PDUs is decoded for UDP/IPv4 (Tables 133–135: port, IPv4 address); for another
//! transport protocol it is kept as bytes (the receiver refuses it with INVALID_TRANSPORT_PROTOCOL).

use std::net::Ipv4Addr;

/// The PDU type identifiers (§3.3.5, Table 62).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum PduType {
    StcRegister = 0x01,
    StcDeregister = 0x02,
    StcPrepare = 0x03,
    StcConfigure = 0x04,
    StcInitialize = 0x05,
    StcRun = 0x06,
    StcDoStep = 0x07,
    StcSendOutputs = 0x08,
    StcStop = 0x09,
    StcReset = 0x0A,
    CfgTimeRes = 0x20,
    CfgSteps = 0x21,
    CfgInput = 0x22,
    CfgOutput = 0x23,
    CfgClear = 0x24,
    CfgTargetNetworkInformation = 0x25,
    CfgSourceNetworkInformation = 0x26,
    CfgParameter = 0x27,
    CfgTunableParameter = 0x28,
    CfgParamNetworkInformation = 0x29,
    CfgLogging = 0x2A,
    CfgScope = 0x2B,
    InfState = 0x80,
    InfError = 0x81,
    InfLog = 0x82,
    RspAck = 0xB0,
    RspNack = 0xB1,
    RspStateAck = 0xB2,
    RspErrorAck = 0xB3,
    RspLogAck = 0xB4,
    NtfStateChanged = 0xE0,
    NtfLog = 0xE1,
    DatInputOutput = 0xF0,
    DatParameter = 0xF1,
}

/// What a PDU is for (§3.3.1), which decides how a receiver checks it (Tables 107–109).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// STC, CFG, INF: master → slave, carry `pdu_seq_id` and `receiver`, answered with RSP.
    Request,
    Response,
    Notification,
    Data,
}

impl PduType {
    pub const ALL: [PduType; 34] = [
        PduType::StcRegister,
        PduType::StcDeregister,
        PduType::StcPrepare,
        PduType::StcConfigure,
        PduType::StcInitialize,
        PduType::StcRun,
        PduType::StcDoStep,
        PduType::StcSendOutputs,
        PduType::StcStop,
        PduType::StcReset,
        PduType::CfgTimeRes,
        PduType::CfgSteps,
        PduType::CfgInput,
        PduType::CfgOutput,
        PduType::CfgClear,
        PduType::CfgTargetNetworkInformation,
        PduType::CfgSourceNetworkInformation,
        PduType::CfgParameter,
        PduType::CfgTunableParameter,
        PduType::CfgParamNetworkInformation,
        PduType::CfgLogging,
        PduType::CfgScope,
        PduType::InfState,
        PduType::InfError,
        PduType::InfLog,
        PduType::RspAck,
        PduType::RspNack,
        PduType::RspStateAck,
        PduType::RspErrorAck,
        PduType::RspLogAck,
        PduType::NtfStateChanged,
        PduType::NtfLog,
        PduType::DatInputOutput,
        PduType::DatParameter,
    ];

    pub fn from_id(id: u8) -> Option<PduType> {
        PduType::ALL.iter().copied().find(|t| *t as u8 == id)
    }

    /// The spec's name (`STC_register`, …).
    pub fn name(self) -> &'static str {
        match self {
            PduType::StcRegister => "STC_register",
            PduType::StcDeregister => "STC_deregister",
            PduType::StcPrepare => "STC_prepare",
            PduType::StcConfigure => "STC_configure",
            PduType::StcInitialize => "STC_initialize",
            PduType::StcRun => "STC_run",
            PduType::StcDoStep => "STC_do_step",
            PduType::StcSendOutputs => "STC_send_outputs",
            PduType::StcStop => "STC_stop",
            PduType::StcReset => "STC_reset",
            PduType::CfgTimeRes => "CFG_time_res",
            PduType::CfgSteps => "CFG_steps",
            PduType::CfgInput => "CFG_input",
            PduType::CfgOutput => "CFG_output",
            PduType::CfgClear => "CFG_clear",
            PduType::CfgTargetNetworkInformation => "CFG_target_network_information",
            PduType::CfgSourceNetworkInformation => "CFG_source_network_information",
            PduType::CfgParameter => "CFG_parameter",
            PduType::CfgTunableParameter => "CFG_tunable_parameter",
            PduType::CfgParamNetworkInformation => "CFG_param_network_information",
            PduType::CfgLogging => "CFG_logging",
            PduType::CfgScope => "CFG_scope",
            PduType::InfState => "INF_state",
            PduType::InfError => "INF_error",
            PduType::InfLog => "INF_log",
            PduType::RspAck => "RSP_ack",
            PduType::RspNack => "RSP_nack",
            PduType::RspStateAck => "RSP_state_ack",
            PduType::RspErrorAck => "RSP_error_ack",
            PduType::RspLogAck => "RSP_log_ack",
            PduType::NtfStateChanged => "NTF_state_changed",
            PduType::NtfLog => "NTF_log",
            PduType::DatInputOutput => "DAT_input_output",
            PduType::DatParameter => "DAT_parameter",
        }
    }

    /// The family, from the type id ranges of Table 61.
    pub fn family(self) -> Family {
        match self as u8 {
            0x01..=0xAF => Family::Request,
            0xB0..=0xDF => Family::Response,
            0xE0..=0xEF => Family::Notification,
            _ => Family::Data,
        }
    }

    /// The length in bytes of a PDU of this type, `Exact(n)`, or `AtLeast(n)` for those with a
    /// payload (a fixed part of n bytes, then data).
    pub fn length(self) -> Length {
        use Length::{AtLeast, Exact};
        match self {
            PduType::StcRegister => Exact(24),
            PduType::StcRun => Exact(13),
            PduType::StcDoStep => Exact(9),
            PduType::StcDeregister
            | PduType::StcPrepare
            | PduType::StcConfigure
            | PduType::StcInitialize
            | PduType::StcSendOutputs
            | PduType::StcStop
            | PduType::StcReset => Exact(5),
            PduType::InfState | PduType::InfError | PduType::CfgClear => Exact(4),
            PduType::InfLog => Exact(6),
            PduType::CfgTimeRes => Exact(12),
            PduType::CfgSteps => Exact(10),
            PduType::CfgInput | PduType::CfgTunableParameter => Exact(17),
            PduType::CfgOutput => Exact(16),
            PduType::CfgTargetNetworkInformation
            | PduType::CfgSourceNetworkInformation
            | PduType::CfgParamNetworkInformation => AtLeast(7),
            PduType::CfgParameter => AtLeast(13),
            PduType::CfgLogging | PduType::CfgScope => Exact(7),
            PduType::RspAck => Exact(4),
            PduType::RspNack => Exact(8),
            PduType::RspStateAck => Exact(5),
            PduType::RspErrorAck => Exact(6),
            PduType::RspLogAck => AtLeast(4),
            PduType::NtfStateChanged => Exact(3),
            PduType::NtfLog => AtLeast(11),
            PduType::DatInputOutput | PduType::DatParameter => AtLeast(5),
        }
    }
}

impl std::fmt::Display for PduType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Length {
    Exact(usize),
    AtLeast(usize),
}

impl Length {
    pub fn accepts(self, length: usize) -> bool {
        match self {
            Length::Exact(n) => length == n,
            Length::AtLeast(n) => length >= n,
        }
    }
}

/// Operating modes (Table 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum OpMode {
    Hrt = 0x00,
    Srt = 0x01,
    Nrt = 0x02,
}

impl OpMode {
    pub fn from_id(id: u8) -> Option<OpMode> {
        [OpMode::Hrt, OpMode::Srt, OpMode::Nrt]
            .into_iter()
            .find(|m| *m as u8 == id)
    }

    pub fn name(self) -> &'static str {
        match self {
            OpMode::Hrt => "HRT",
            OpMode::Srt => "SRT",
            OpMode::Nrt => "NRT",
        }
    }
}

/// Data types (Table 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum DataType {
    Uint8 = 0x0,
    Uint16 = 0x1,
    Uint32 = 0x2,
    Uint64 = 0x3,
    Int8 = 0x4,
    Int16 = 0x5,
    Int32 = 0x6,
    Int64 = 0x7,
    Float32 = 0x8,
    Float64 = 0x9,
    String = 0xA,
    Binary = 0xB,
}

impl DataType {
    pub const ALL: [DataType; 12] = [
        DataType::Uint8,
        DataType::Uint16,
        DataType::Uint32,
        DataType::Uint64,
        DataType::Int8,
        DataType::Int16,
        DataType::Int32,
        DataType::Int64,
        DataType::Float32,
        DataType::Float64,
        DataType::String,
        DataType::Binary,
    ];

    pub fn from_id(id: u8) -> Option<DataType> {
        DataType::ALL.iter().copied().find(|t| *t as u8 == id)
    }

    /// Bytes of a value in a payload; None for string and binary (length-prefixed, §3.1.12.3).
    pub fn size(self) -> Option<usize> {
        match self {
            DataType::Uint8 | DataType::Int8 => Some(1),
            DataType::Uint16 | DataType::Int16 => Some(2),
            DataType::Uint32 | DataType::Int32 | DataType::Float32 => Some(4),
            DataType::Uint64 | DataType::Int64 | DataType::Float64 => Some(8),
            DataType::String | DataType::Binary => None,
        }
    }

    /// The element name in the slave description (`Float64`, `Int32`, …).
    pub fn element(self) -> &'static str {
        match self {
            DataType::Uint8 => "Uint8",
            DataType::Uint16 => "Uint16",
            DataType::Uint32 => "Uint32",
            DataType::Uint64 => "Uint64",
            DataType::Int8 => "Int8",
            DataType::Int16 => "Int16",
            DataType::Int32 => "Int32",
            DataType::Int64 => "Int64",
            DataType::Float32 => "Float32",
            DataType::Float64 => "Float64",
            DataType::String => "String",
            DataType::Binary => "Binary",
        }
    }

    pub fn from_element(name: &str) -> Option<DataType> {
        DataType::ALL.iter().copied().find(|t| t.element() == name)
    }
}

/// Error codes (Table 104).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u16)]
pub enum ErrorCode {
    None = 0x0000,
    ProtocolErrorGeneric = 0x1001,
    ProtocolErrorHeartbeatMissed = 0x1002,
    ProtocolErrorPduNotAllowedInThisState = 0x1003,
    ProtocolErrorPropertyViolated = 0x1004,
    ProtocolErrorStateTransitionInProgress = 0x1005,
    InvalidLength = 0x2001,
    InvalidLogCategory = 0x2002,
    InvalidLogLevel = 0x2003,
    InvalidLogMode = 0x2004,
    InvalidMajorVersion = 0x2005,
    InvalidMinorVersion = 0x2006,
    InvalidNetworkInformation = 0x2007,
    InvalidOpMode = 0x2008,
    InvalidPayload = 0x2009,
    InvalidScope = 0x200A,
    InvalidSourceDataType = 0x200B,
    InvalidStartTime = 0x200C,
    InvalidStateId = 0x200D,
    InvalidSteps = 0x200E,
    InvalidTimeResolution = 0x200F,
    InvalidTransportProtocol = 0x2010,
    InvalidUuid = 0x2011,
    InvalidValueReference = 0x2012,
    InvalidSequenceId = 0x2013,
    IncompleteConfigGapInputPos = 0x3001,
    IncompleteConfigGapOutputPos = 0x3002,
    IncompleteConfigGapTunablePos = 0x3003,
    IncompleteConfigNwInfoInput = 0x3004,
    IncompleteConfigNwInfoOutput = 0x3005,
    IncompleteConfigNwInfoTunable = 0x3006,
    IncompleteConfigScope = 0x3007,
    IncompleteConfigSteps = 0x3008,
    IncompleteConfigTimeResolution = 0x3009,
    IncompleteConfiguration = 0x300A,
    NotSupportedLogOnNotification = 0x4001,
    NotSupportedLogOnRequest = 0x4002,
    NotSupportedVariableSteps = 0x4003,
    NotSupportedTransportProtocol = 0x4004,
    NotSupportedPdu = 0x4005,
    NotSupportedPduSize = 0x4006,
}

impl ErrorCode {
    pub const ALL: [ErrorCode; 41] = [
        ErrorCode::None,
        ErrorCode::ProtocolErrorGeneric,
        ErrorCode::ProtocolErrorHeartbeatMissed,
        ErrorCode::ProtocolErrorPduNotAllowedInThisState,
        ErrorCode::ProtocolErrorPropertyViolated,
        ErrorCode::ProtocolErrorStateTransitionInProgress,
        ErrorCode::InvalidLength,
        ErrorCode::InvalidLogCategory,
        ErrorCode::InvalidLogLevel,
        ErrorCode::InvalidLogMode,
        ErrorCode::InvalidMajorVersion,
        ErrorCode::InvalidMinorVersion,
        ErrorCode::InvalidNetworkInformation,
        ErrorCode::InvalidOpMode,
        ErrorCode::InvalidPayload,
        ErrorCode::InvalidScope,
        ErrorCode::InvalidSourceDataType,
        ErrorCode::InvalidStartTime,
        ErrorCode::InvalidStateId,
        ErrorCode::InvalidSteps,
        ErrorCode::InvalidTimeResolution,
        ErrorCode::InvalidTransportProtocol,
        ErrorCode::InvalidUuid,
        ErrorCode::InvalidValueReference,
        ErrorCode::InvalidSequenceId,
        ErrorCode::IncompleteConfigGapInputPos,
        ErrorCode::IncompleteConfigGapOutputPos,
        ErrorCode::IncompleteConfigGapTunablePos,
        ErrorCode::IncompleteConfigNwInfoInput,
        ErrorCode::IncompleteConfigNwInfoOutput,
        ErrorCode::IncompleteConfigNwInfoTunable,
        ErrorCode::IncompleteConfigScope,
        ErrorCode::IncompleteConfigSteps,
        ErrorCode::IncompleteConfigTimeResolution,
        ErrorCode::IncompleteConfiguration,
        ErrorCode::NotSupportedLogOnNotification,
        ErrorCode::NotSupportedLogOnRequest,
        ErrorCode::NotSupportedVariableSteps,
        ErrorCode::NotSupportedTransportProtocol,
        ErrorCode::NotSupportedPdu,
        ErrorCode::NotSupportedPduSize,
    ];

    pub fn from_code(code: u16) -> Option<ErrorCode> {
        ErrorCode::ALL.iter().copied().find(|e| *e as u16 == code)
    }

    /// The spec's mnemonic.
    pub fn name(self) -> &'static str {
        match self {
            ErrorCode::None => "NONE",
            ErrorCode::ProtocolErrorGeneric => "PROTOCOL_ERROR_GENERIC",
            ErrorCode::ProtocolErrorHeartbeatMissed => "PROTOCOL_ERROR_HEARTBEAT_MISSED",
            ErrorCode::ProtocolErrorPduNotAllowedInThisState => {
                "PROTOCOL_ERROR_PDU_NOT_ALLOWED_IN_THIS_STATE"
            }
            ErrorCode::ProtocolErrorPropertyViolated => "PROTOCOL_ERROR_PROPERTY_VIOLATED",
            ErrorCode::ProtocolErrorStateTransitionInProgress => {
                "PROTOCOL_ERROR_STATE_TRANSITION_IN_PROGRESS"
            }
            ErrorCode::InvalidLength => "INVALID_LENGTH",
            ErrorCode::InvalidLogCategory => "INVALID_LOG_CATEGORY",
            ErrorCode::InvalidLogLevel => "INVALID_LOG_LEVEL",
            ErrorCode::InvalidLogMode => "INVALID_LOG_MODE",
            ErrorCode::InvalidMajorVersion => "INVALID_MAJOR_VERSION",
            ErrorCode::InvalidMinorVersion => "INVALID_MINOR_VERSION",
            ErrorCode::InvalidNetworkInformation => "INVALID_NETWORK_INFORMATION",
            ErrorCode::InvalidOpMode => "INVALID_OP_MODE",
            ErrorCode::InvalidPayload => "INVALID_PAYLOAD",
            ErrorCode::InvalidScope => "INVALID_SCOPE",
            ErrorCode::InvalidSourceDataType => "INVALID_SOURCE_DATA_TYPE",
            ErrorCode::InvalidStartTime => "INVALID_START_TIME",
            ErrorCode::InvalidStateId => "INVALID_STATE_ID",
            ErrorCode::InvalidSteps => "INVALID_STEPS",
            ErrorCode::InvalidTimeResolution => "INVALID_TIME_RESOLUTION",
            ErrorCode::InvalidTransportProtocol => "INVALID_TRANSPORT_PROTOCOL",
            ErrorCode::InvalidUuid => "INVALID_UUID",
            ErrorCode::InvalidValueReference => "INVALID_VALUE_REFERENCE",
            ErrorCode::InvalidSequenceId => "INVALID_SEQUENCE_ID",
            ErrorCode::IncompleteConfigGapInputPos => "INCOMPLETE_CONFIG_GAP_INPUT_POS",
            ErrorCode::IncompleteConfigGapOutputPos => "INCOMPLETE_CONFIG_GAP_OUTPUT_POS",
            ErrorCode::IncompleteConfigGapTunablePos => "INCOMPLETE_CONFIG_GAP_TUNABLE_POS",
            ErrorCode::IncompleteConfigNwInfoInput => "INCOMPLETE_CONFIG_NW_INFO_INPUT",
            ErrorCode::IncompleteConfigNwInfoOutput => "INCOMPLETE_CONFIG_NW_INFO_OUTPUT",
            ErrorCode::IncompleteConfigNwInfoTunable => "INCOMPLETE_CONFIG_NW_INFO_TUNABLE",
            ErrorCode::IncompleteConfigScope => "INCOMPLETE_CONFIG_SCOPE",
            ErrorCode::IncompleteConfigSteps => "INCOMPLETE_CONFIG_STEPS",
            ErrorCode::IncompleteConfigTimeResolution => "INCOMPLETE_CONFIG_TIME_RESOLUTION",
            ErrorCode::IncompleteConfiguration => "INCOMPLETE_CONFIGURATION",
            ErrorCode::NotSupportedLogOnNotification => "NOT_SUPPORTED_LOG_ON_NOTIFICATION",
            ErrorCode::NotSupportedLogOnRequest => "NOT_SUPPORTED_LOG_ON_REQUEST",
            ErrorCode::NotSupportedVariableSteps => "NOT_SUPPORTED_VARIABLE_STEPS",
            ErrorCode::NotSupportedTransportProtocol => "NOT_SUPPORTED_TRANSPORT_PROTOCOL",
            ErrorCode::NotSupportedPdu => "NOT_SUPPORTED_PDU",
            ErrorCode::NotSupportedPduSize => "NOT_SUPPORTED_PDU_SIZE",
        }
    }
}

impl std::fmt::Display for ErrorCode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} (0x{:04X})", self.name(), *self as u16)
    }
}

/// The transport-protocol-specific part of a network information PDU.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NetworkInformation {
    /// UDP/IPv4 (Tables 133–135): port, then the address as a uint32 whose most significant byte
    /// is the first octet (127.0.0.1 = 0x7F000001, sent 01 00 00 7F).
    UdpIpv4 { port: u16, ip: Ipv4Addr },
    /// Another transport protocol: its number and the bytes after it.
    Other {
        transport_protocol: u8,
        data: Vec<u8>,
    },
}

/// A PDU. Field names are the spec's (Table 57); `seq` is `pdu_seq_id` in requests and data PDUs and
/// `resp_seq_id` in responses.
#[derive(Debug, Clone, PartialEq)]
pub enum Pdu {
    StcRegister {
        seq: u16,
        receiver: u8,
        state_id: u8,
        slave_uuid: [u8; 16],
        op_mode: u8,
        major_version: u8,
        minor_version: u8,
    },
    /// The STC PDUs made of `pdu_seq_id`, `receiver`, `state_id` only: deregister, prepare, configure,
    /// initialize, send_outputs, stop, reset.
    Stc {
        kind: PduType,
        seq: u16,
        receiver: u8,
        state_id: u8,
    },
    StcRun {
        seq: u16,
        receiver: u8,
        state_id: u8,
        /// Absolute time (UNIX seconds, §3.1.14.1) to start at; 0 = now.
        time: i64,
    },
    StcDoStep {
        seq: u16,
        receiver: u8,
        state_id: u8,
        steps: u32,
    },
    /// INF_state, INF_error, CFG_clear: `pdu_seq_id` and `receiver` only.
    Short {
        kind: PduType,
        seq: u16,
        receiver: u8,
    },
    InfLog {
        seq: u16,
        receiver: u8,
        log_category: u8,
        log_max_num: u8,
    },
    CfgTimeRes {
        seq: u16,
        receiver: u8,
        numerator: u32,
        denominator: u32,
    },
    CfgSteps {
        seq: u16,
        receiver: u8,
        steps: u32,
        data_id: u16,
    },
    CfgInput {
        seq: u16,
        receiver: u8,
        data_id: u16,
        pos: u16,
        target_vr: u64,
        source_data_type: u8,
    },
    CfgOutput {
        seq: u16,
        receiver: u8,
        data_id: u16,
        pos: u16,
        source_vr: u64,
    },
    /// CFG_target_network_information, CFG_source_network_information (`id` = data_id),
    /// CFG_param_network_information (`id` = param_id).
    CfgNetworkInformation {
        kind: PduType,
        seq: u16,
        receiver: u8,
        id: u16,
        network: NetworkInformation,
    },
    CfgParameter {
        seq: u16,
        receiver: u8,
        parameter_vr: u64,
        source_data_type: u8,
        payload: Vec<u8>,
    },
    CfgTunableParameter {
        seq: u16,
        receiver: u8,
        param_id: u16,
        pos: u16,
        parameter_vr: u64,
        source_data_type: u8,
    },
    CfgLogging {
        seq: u16,
        receiver: u8,
        log_category: u8,
        log_level: u8,
        log_mode: u8,
    },
    CfgScope {
        seq: u16,
        receiver: u8,
        data_id: u16,
        scope: u8,
    },
    RspAck {
        seq: u16,
        sender: u8,
    },
    RspNack {
        seq: u16,
        sender: u8,
        exp_seq_id: u16,
        error_code: u16,
    },
    RspStateAck {
        seq: u16,
        sender: u8,
        state_id: u8,
    },
    RspErrorAck {
        seq: u16,
        sender: u8,
        error_code: u16,
    },
    RspLogAck {
        seq: u16,
        sender: u8,
        log_entries: Vec<u8>,
    },
    NtfStateChanged {
        sender: u8,
        state_id: u8,
    },
    NtfLog {
        sender: u8,
        time: i64,
        log_template_id: u8,
        log_arg_val: Vec<u8>,
    },
    /// DAT_input_output (`id` = data_id) and DAT_parameter (`id` = param_id).
    Dat {
        kind: PduType,
        seq: u16,
        id: u16,
        payload: Vec<u8>,
    },
}

/// Why a datagram is not a PDU.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum DecodeError {
    #[error("empty datagram")]
    Empty,
    #[error("unknown type_id 0x{0:02X}")]
    UnknownType(u8),
    #[error("{kind}: {length} bytes, the spec's length is {expected}")]
    Length {
        kind: PduType,
        length: usize,
        expected: &'static str,
    },
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0; N];
        out.copy_from_slice(&self.bytes[self.at..self.at + N]);
        self.at += N;
        out
    }
    fn u8(&mut self) -> u8 {
        self.take::<1>()[0]
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.take())
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take())
    }
    fn i64(&mut self) -> i64 {
        i64::from_le_bytes(self.take())
    }
    fn rest(&mut self) -> Vec<u8> {
        let rest = self.bytes[self.at..].to_vec();
        self.at = self.bytes.len();
        rest
    }
}

fn expected_text(length: Length) -> &'static str {
    // Static texts for the lengths in use (the error is Copy).
    match length {
        Length::Exact(3) => "3",
        Length::Exact(4) => "4",
        Length::Exact(5) => "5",
        Length::Exact(6) => "6",
        Length::Exact(7) => "7",
        Length::Exact(8) => "8",
        Length::Exact(9) => "9",
        Length::Exact(10) => "10",
        Length::Exact(12) => "12",
        Length::Exact(13) => "13",
        Length::Exact(16) => "16",
        Length::Exact(17) => "17",
        Length::Exact(24) => "24",
        Length::AtLeast(4) => "at least 4",
        Length::AtLeast(5) => "at least 5",
        Length::AtLeast(7) => "at least 7",
        Length::AtLeast(11) => "at least 11",
        Length::AtLeast(13) => "at least 13",
        _ => "another",
    }
}

impl Pdu {
    /// The type of this PDU.
    pub fn kind(&self) -> PduType {
        match self {
            Pdu::StcRegister { .. } => PduType::StcRegister,
            Pdu::Stc { kind, .. }
            | Pdu::Short { kind, .. }
            | Pdu::CfgNetworkInformation { kind, .. }
            | Pdu::Dat { kind, .. } => *kind,
            Pdu::StcRun { .. } => PduType::StcRun,
            Pdu::StcDoStep { .. } => PduType::StcDoStep,
            Pdu::InfLog { .. } => PduType::InfLog,
            Pdu::CfgTimeRes { .. } => PduType::CfgTimeRes,
            Pdu::CfgSteps { .. } => PduType::CfgSteps,
            Pdu::CfgInput { .. } => PduType::CfgInput,
            Pdu::CfgOutput { .. } => PduType::CfgOutput,
            Pdu::CfgParameter { .. } => PduType::CfgParameter,
            Pdu::CfgTunableParameter { .. } => PduType::CfgTunableParameter,
            Pdu::CfgLogging { .. } => PduType::CfgLogging,
            Pdu::CfgScope { .. } => PduType::CfgScope,
            Pdu::RspAck { .. } => PduType::RspAck,
            Pdu::RspNack { .. } => PduType::RspNack,
            Pdu::RspStateAck { .. } => PduType::RspStateAck,
            Pdu::RspErrorAck { .. } => PduType::RspErrorAck,
            Pdu::RspLogAck { .. } => PduType::RspLogAck,
            Pdu::NtfStateChanged { .. } => PduType::NtfStateChanged,
            Pdu::NtfLog { .. } => PduType::NtfLog,
        }
    }

    /// Appends the PDU's bytes to `out`.
    pub fn encode(&self, out: &mut Vec<u8>) {
        out.push(self.kind() as u8);
        let u16 = |out: &mut Vec<u8>, v: u16| out.extend_from_slice(&v.to_le_bytes());
        let u32 = |out: &mut Vec<u8>, v: u32| out.extend_from_slice(&v.to_le_bytes());
        let u64 = |out: &mut Vec<u8>, v: u64| out.extend_from_slice(&v.to_le_bytes());
        match self {
            Pdu::StcRegister {
                seq,
                receiver,
                state_id,
                slave_uuid,
                op_mode,
                major_version,
                minor_version,
            } => {
                u16(out, *seq);
                out.extend_from_slice(&[*receiver, *state_id]);
                out.extend_from_slice(slave_uuid);
                out.extend_from_slice(&[*op_mode, *major_version, *minor_version]);
            }
            Pdu::Stc {
                seq,
                receiver,
                state_id,
                ..
            } => {
                u16(out, *seq);
                out.extend_from_slice(&[*receiver, *state_id]);
            }
            Pdu::StcRun {
                seq,
                receiver,
                state_id,
                time,
            } => {
                u16(out, *seq);
                out.extend_from_slice(&[*receiver, *state_id]);
                out.extend_from_slice(&time.to_le_bytes());
            }
            Pdu::StcDoStep {
                seq,
                receiver,
                state_id,
                steps,
            } => {
                u16(out, *seq);
                out.extend_from_slice(&[*receiver, *state_id]);
                u32(out, *steps);
            }
            Pdu::Short { seq, receiver, .. } => {
                u16(out, *seq);
                out.push(*receiver);
            }
            Pdu::InfLog {
                seq,
                receiver,
                log_category,
                log_max_num,
            } => {
                u16(out, *seq);
                out.extend_from_slice(&[*receiver, *log_category, *log_max_num]);
            }
            Pdu::CfgTimeRes {
                seq,
                receiver,
                numerator,
                denominator,
            } => {
                u16(out, *seq);
                out.push(*receiver);
                u32(out, *numerator);
                u32(out, *denominator);
            }
            Pdu::CfgSteps {
                seq,
                receiver,
                steps,
                data_id,
            } => {
                u16(out, *seq);
                out.push(*receiver);
                u32(out, *steps);
                u16(out, *data_id);
            }
            Pdu::CfgInput {
                seq,
                receiver,
                data_id,
                pos,
                target_vr,
                source_data_type,
            } => {
                u16(out, *seq);
                out.push(*receiver);
                u16(out, *data_id);
                u16(out, *pos);
                u64(out, *target_vr);
                out.push(*source_data_type);
            }
            Pdu::CfgOutput {
                seq,
                receiver,
                data_id,
                pos,
                source_vr,
            } => {
                u16(out, *seq);
                out.push(*receiver);
                u16(out, *data_id);
                u16(out, *pos);
                u64(out, *source_vr);
            }
            Pdu::CfgNetworkInformation {
                seq,
                receiver,
                id,
                network,
                ..
            } => {
                u16(out, *seq);
                out.push(*receiver);
                u16(out, *id);
                match network {
                    NetworkInformation::UdpIpv4 { port, ip } => {
                        out.push(crate::UDP_IPV4);
                        u16(out, *port);
                        u32(out, u32::from(*ip));
                    }
                    NetworkInformation::Other {
                        transport_protocol,
                        data,
                    } => {
                        out.push(*transport_protocol);
                        out.extend_from_slice(data);
                    }
                }
            }
            Pdu::CfgParameter {
                seq,
                receiver,
                parameter_vr,
                source_data_type,
                payload,
            } => {
                u16(out, *seq);
                out.push(*receiver);
                u64(out, *parameter_vr);
                out.push(*source_data_type);
                out.extend_from_slice(payload);
            }
            Pdu::CfgTunableParameter {
                seq,
                receiver,
                param_id,
                pos,
                parameter_vr,
                source_data_type,
            } => {
                u16(out, *seq);
                out.push(*receiver);
                u16(out, *param_id);
                u16(out, *pos);
                u64(out, *parameter_vr);
                out.push(*source_data_type);
            }
            Pdu::CfgLogging {
                seq,
                receiver,
                log_category,
                log_level,
                log_mode,
            } => {
                u16(out, *seq);
                out.extend_from_slice(&[*receiver, *log_category, *log_level, *log_mode]);
            }
            Pdu::CfgScope {
                seq,
                receiver,
                data_id,
                scope,
            } => {
                u16(out, *seq);
                out.push(*receiver);
                u16(out, *data_id);
                out.push(*scope);
            }
            Pdu::RspAck { seq, sender } => {
                u16(out, *seq);
                out.push(*sender);
            }
            Pdu::RspNack {
                seq,
                sender,
                exp_seq_id,
                error_code,
            } => {
                u16(out, *seq);
                out.push(*sender);
                u16(out, *exp_seq_id);
                u16(out, *error_code);
            }
            Pdu::RspStateAck {
                seq,
                sender,
                state_id,
            } => {
                u16(out, *seq);
                out.extend_from_slice(&[*sender, *state_id]);
            }
            Pdu::RspErrorAck {
                seq,
                sender,
                error_code,
            } => {
                u16(out, *seq);
                out.push(*sender);
                u16(out, *error_code);
            }
            Pdu::RspLogAck {
                seq,
                sender,
                log_entries,
            } => {
                u16(out, *seq);
                out.push(*sender);
                out.extend_from_slice(log_entries);
            }
            Pdu::NtfStateChanged { sender, state_id } => {
                out.extend_from_slice(&[*sender, *state_id]);
            }
            Pdu::NtfLog {
                sender,
                time,
                log_template_id,
                log_arg_val,
            } => {
                out.push(*sender);
                out.extend_from_slice(&time.to_le_bytes());
                out.push(*log_template_id);
                out.extend_from_slice(log_arg_val);
            }
            Pdu::Dat {
                seq, id, payload, ..
            } => {
                u16(out, *seq);
                u16(out, *id);
                out.extend_from_slice(payload);
            }
        }
    }

    /// The PDU's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::new();
        self.encode(&mut out);
        out
    }

    /// Reads one PDU (the whole datagram).
    pub fn decode(bytes: &[u8]) -> Result<Pdu, DecodeError> {
        let id = *bytes.first().ok_or(DecodeError::Empty)?;
        let kind = PduType::from_id(id).ok_or(DecodeError::UnknownType(id))?;
        let length = kind.length();
        if !length.accepts(bytes.len()) {
            return Err(DecodeError::Length {
                kind,
                length: bytes.len(),
                expected: expected_text(length),
            });
        }
        let mut r = Reader { bytes, at: 1 };
        Ok(match kind {
            PduType::StcRegister => Pdu::StcRegister {
                seq: r.u16(),
                receiver: r.u8(),
                state_id: r.u8(),
                slave_uuid: r.take(),
                op_mode: r.u8(),
                major_version: r.u8(),
                minor_version: r.u8(),
            },
            PduType::StcDeregister
            | PduType::StcPrepare
            | PduType::StcConfigure
            | PduType::StcInitialize
            | PduType::StcSendOutputs
            | PduType::StcStop
            | PduType::StcReset => Pdu::Stc {
                kind,
                seq: r.u16(),
                receiver: r.u8(),
                state_id: r.u8(),
            },
            PduType::StcRun => Pdu::StcRun {
                seq: r.u16(),
                receiver: r.u8(),
                state_id: r.u8(),
                time: r.i64(),
            },
            PduType::StcDoStep => Pdu::StcDoStep {
                seq: r.u16(),
                receiver: r.u8(),
                state_id: r.u8(),
                steps: r.u32(),
            },
            PduType::InfState | PduType::InfError | PduType::CfgClear => Pdu::Short {
                kind,
                seq: r.u16(),
                receiver: r.u8(),
            },
            PduType::InfLog => Pdu::InfLog {
                seq: r.u16(),
                receiver: r.u8(),
                log_category: r.u8(),
                log_max_num: r.u8(),
            },
            PduType::CfgTimeRes => Pdu::CfgTimeRes {
                seq: r.u16(),
                receiver: r.u8(),
                numerator: r.u32(),
                denominator: r.u32(),
            },
            PduType::CfgSteps => Pdu::CfgSteps {
                seq: r.u16(),
                receiver: r.u8(),
                steps: r.u32(),
                data_id: r.u16(),
            },
            PduType::CfgInput => Pdu::CfgInput {
                seq: r.u16(),
                receiver: r.u8(),
                data_id: r.u16(),
                pos: r.u16(),
                target_vr: r.u64(),
                source_data_type: r.u8(),
            },
            PduType::CfgOutput => Pdu::CfgOutput {
                seq: r.u16(),
                receiver: r.u8(),
                data_id: r.u16(),
                pos: r.u16(),
                source_vr: r.u64(),
            },
            PduType::CfgTargetNetworkInformation
            | PduType::CfgSourceNetworkInformation
            | PduType::CfgParamNetworkInformation => {
                let seq = r.u16();
                let receiver = r.u8();
                let id = r.u16();
                let transport_protocol = r.u8();
                let network = if transport_protocol == crate::UDP_IPV4 {
                    if bytes.len() != 13 {
                        return Err(DecodeError::Length {
                            kind,
                            length: bytes.len(),
                            expected: "13 (UDP/IPv4)",
                        });
                    }
                    NetworkInformation::UdpIpv4 {
                        port: r.u16(),
                        ip: Ipv4Addr::from(r.u32()),
                    }
                } else {
                    NetworkInformation::Other {
                        transport_protocol,
                        data: r.rest(),
                    }
                };
                Pdu::CfgNetworkInformation {
                    kind,
                    seq,
                    receiver,
                    id,
                    network,
                }
            }
            PduType::CfgParameter => Pdu::CfgParameter {
                seq: r.u16(),
                receiver: r.u8(),
                parameter_vr: r.u64(),
                source_data_type: r.u8(),
                payload: r.rest(),
            },
            PduType::CfgTunableParameter => Pdu::CfgTunableParameter {
                seq: r.u16(),
                receiver: r.u8(),
                param_id: r.u16(),
                pos: r.u16(),
                parameter_vr: r.u64(),
                source_data_type: r.u8(),
            },
            PduType::CfgLogging => Pdu::CfgLogging {
                seq: r.u16(),
                receiver: r.u8(),
                log_category: r.u8(),
                log_level: r.u8(),
                log_mode: r.u8(),
            },
            PduType::CfgScope => Pdu::CfgScope {
                seq: r.u16(),
                receiver: r.u8(),
                data_id: r.u16(),
                scope: r.u8(),
            },
            PduType::RspAck => Pdu::RspAck {
                seq: r.u16(),
                sender: r.u8(),
            },
            PduType::RspNack => Pdu::RspNack {
                seq: r.u16(),
                sender: r.u8(),
                exp_seq_id: r.u16(),
                error_code: r.u16(),
            },
            PduType::RspStateAck => Pdu::RspStateAck {
                seq: r.u16(),
                sender: r.u8(),
                state_id: r.u8(),
            },
            PduType::RspErrorAck => Pdu::RspErrorAck {
                seq: r.u16(),
                sender: r.u8(),
                error_code: r.u16(),
            },
            PduType::RspLogAck => Pdu::RspLogAck {
                seq: r.u16(),
                sender: r.u8(),
                log_entries: r.rest(),
            },
            PduType::NtfStateChanged => Pdu::NtfStateChanged {
                sender: r.u8(),
                state_id: r.u8(),
            },
            PduType::NtfLog => Pdu::NtfLog {
                sender: r.u8(),
                time: r.i64(),
                log_template_id: r.u8(),
                log_arg_val: r.rest(),
            },
            PduType::DatInputOutput | PduType::DatParameter => Pdu::Dat {
                kind,
                seq: r.u16(),
                id: r.u16(),
                payload: r.rest(),
            },
        })
    }
}

/// The header fields every request PDU starts with (type_id, pdu_seq_id, receiver; §3.3.7), read
/// without the rest, so that a receiver can check them in the order of Table 107 before the length.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RequestHeader {
    pub kind: PduType,
    pub seq: u16,
    pub receiver: u8,
}

impl RequestHeader {
    /// `None` for fewer than 4 bytes (Table 105: dropped at once) or a type that is not a request.
    pub fn peek(bytes: &[u8]) -> Option<RequestHeader> {
        if bytes.len() < 4 {
            return None;
        }
        let kind = PduType::from_id(bytes[0])?;
        (kind.family() == Family::Request).then(|| RequestHeader {
            kind,
            seq: u16::from_le_bytes([bytes[1], bytes[2]]),
            receiver: bytes[3],
        })
    }
}
