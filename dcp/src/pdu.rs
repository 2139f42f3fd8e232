//! The PDUs of DCP 1.0 (§3.3.7, Tables 65–99), little-endian (§3.1.11), no padding.
//!
//! [`Pdu::encode`] writes exactly the bytes of the spec's table for the PDU; [`Pdu::decode`] reads
//! them back and refuses a datagram whose length is not the table's (or, for PDUs with a payload,
//! shorter than their fixed part). The transport-protocol-specific part of the three network
//! information PDUs is decoded for UDP/IPv4 (Tables 133–135: port, IPv4 address); for another
//! transport protocol it is kept as bytes (the receiver refuses it with INVALID_TRANSPORT_PROTOCOL).

// 121 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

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

/// One field of a PDU's table (§3.3.7): its bytes, little-endian (§3.1.11), no padding.
trait Field: Sized {
    /// Bytes of the field in the PDU's fixed part.
    const SIZE: usize;
    /// The field runs to the end of the datagram (a payload): the PDU's length is "at least".
    const TRAILING: bool = false;
    fn put(&self, out: &mut Vec<u8>);
    /// Reads the field; `Err` gives the length the PDU should have had (the fixed part was
    /// checked before, so only a field that sizes the rest can fail).
    fn get(r: &mut Reader) -> Result<Self, &'static str>;
}

macro_rules! little_endian_fields {
    ($($t:ty),*) => {$(
        impl Field for $t {
            const SIZE: usize = std::mem::size_of::<$t>();
            fn put(&self, out: &mut Vec<u8>) {
                out.extend_from_slice(&self.to_le_bytes());
            }
            fn get(r: &mut Reader) -> Result<Self, &'static str> {
                Ok(<$t>::from_le_bytes(r.take()))
            }
        }
    )*};
}
little_endian_fields!(u8, u16, u32, u64, i64);

/// A uuid (§3.3.3.22): 16 bytes as they are.
impl Field for [u8; 16] {
    const SIZE: usize = 16;
    fn put(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(self);
    }
    fn get(r: &mut Reader) -> Result<Self, &'static str> {
        Ok(r.take())
    }
}

/// A payload: the rest of the datagram.
impl Field for Vec<u8> {
    const SIZE: usize = 0;
    const TRAILING: bool = true;
    fn put(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(self);
    }
    fn get(r: &mut Reader) -> Result<Self, &'static str> {
        let rest = r.bytes[r.at..].to_vec();
        r.at = r.bytes.len();
        Ok(rest)
    }
}

/// The type of a PDU shared by several types (`kind`): written as type_id, not again.
impl Field for PduType {
    const SIZE: usize = 0;
    fn put(&self, _: &mut Vec<u8>) {}
    fn get(r: &mut Reader) -> Result<Self, &'static str> {
        Ok(r.kind)
    }
}

/// transport_protocol, then its part: for UDP/IPv4 port and address (Tables 133–135, 6 bytes).
impl Field for NetworkInformation {
    const SIZE: usize = 1;
    const TRAILING: bool = true;
    fn put(&self, out: &mut Vec<u8>) {
        match self {
            NetworkInformation::UdpIpv4 { port, ip } => {
                out.push(crate::UDP_IPV4);
                port.put(out);
                u32::from(*ip).put(out);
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
    fn get(r: &mut Reader) -> Result<Self, &'static str> {
        let transport_protocol = u8::get(r)?;
        if transport_protocol != crate::UDP_IPV4 {
            return Ok(NetworkInformation::Other {
                transport_protocol,
                data: Vec::get(r)?,
            });
        }
        if r.bytes.len() - r.at != 6 {
            return Err("13 (UDP/IPv4)");
        }
        Ok(NetworkInformation::UdpIpv4 {
            port: u16::get(r)?,
            ip: Ipv4Addr::from(u32::get(r)?),
        })
    }
}

/// Each PDU described once, its fields in the order of its table: the enum, the length of each
/// type (1 for type_id plus the fields' sizes; "at least" with a payload), encode and decode all
/// come from this list. `[types]` are the PDU types laid out so; `(kind)` names the field that
/// tells them apart when there are several.
macro_rules! pdus {
    ($(
        $(#[$doc:meta])*
        $variant:ident [$($kind:ident),+] $(($kf:ident))? {
            $($(#[$fdoc:meta])* $field:ident : $ty:ty),* $(,)?
        }
    )*) => {
        /// A PDU. Field names are the spec's (Table 57); `seq` is `pdu_seq_id` in requests and data
        /// PDUs and `resp_seq_id` in responses.
        #[derive(Debug, Clone, PartialEq)]
        pub enum Pdu {
            $($(#[$doc])* $variant { $($kf: PduType,)? $($(#[$fdoc])* $field: $ty),* },)*
        }

        impl PduType {
            /// The length in bytes of a PDU of this type, `Exact(n)`, or `AtLeast(n)` for those with
            /// a payload (a fixed part of n bytes, then data).
            pub fn length(self) -> Length {
                match self {
                    $($(PduType::$kind)|+ => {
                        let fixed = 1 $(+ <$ty as Field>::SIZE)*;
                        if false $(|| <$ty as Field>::TRAILING)* {
                            Length::AtLeast(fixed)
                        } else {
                            Length::Exact(fixed)
                        }
                    })*
                }
            }
        }

        impl Pdu {
            /// The type of this PDU.
            pub fn kind(&self) -> PduType {
                match self {
                    $(Pdu::$variant { $($kf,)? .. } => pdus!(@kind [$(PduType::$kind),+] $($kf)?),)*
                }
            }

            /// Appends the PDU's bytes to `out`.
            pub fn encode(&self, out: &mut Vec<u8>) {
                out.push(self.kind() as u8);
                match self {
                    $(Pdu::$variant { $($field,)* .. } => { $(Field::put($field, out);)* })*
                }
            }

            /// The fields after type_id, in the table's order (struct fields evaluate in order).
            fn fields(r: &mut Reader) -> Result<Pdu, &'static str> {
                let kind = r.kind;
                Ok(match kind {
                    $($(PduType::$kind)|+ => Pdu::$variant {
                        $($kf: kind,)?
                        $($field: Field::get(r)?,)*
                    },)*
                })
            }
        }
    };
    (@kind [$single:expr]) => { $single };
    (@kind [$($k:expr),+] $kf:ident) => { *$kf };
}

pdus! {
    /// Table 65.
    StcRegister [StcRegister] {
        seq: u16,
        receiver: u8,
        state_id: u8,
        slave_uuid: [u8; 16],
        op_mode: u8,
        major_version: u8,
        minor_version: u8,
    }
    /// The STC PDUs made of `pdu_seq_id`, `receiver`, `state_id` only: deregister, prepare,
    /// configure, initialize, send_outputs, stop, reset (Tables 66–69, 72–74).
    Stc [StcDeregister, StcPrepare, StcConfigure, StcInitialize, StcSendOutputs, StcStop, StcReset] (kind) {
        seq: u16,
        receiver: u8,
        state_id: u8,
    }
    /// Table 70.
    StcRun [StcRun] {
        seq: u16,
        receiver: u8,
        state_id: u8,
        /// Absolute time (UNIX seconds, §3.1.14.1) to start at; 0 = now.
        time: i64,
    }
    /// Table 71.
    StcDoStep [StcDoStep] {
        seq: u16,
        receiver: u8,
        state_id: u8,
        steps: u32,
    }
    /// INF_state, INF_error, CFG_clear: `pdu_seq_id` and `receiver` only (Tables 75, 76, 82).
    Short [InfState, InfError, CfgClear] (kind) {
        seq: u16,
        receiver: u8,
    }
    /// Table 77.
    InfLog [InfLog] {
        seq: u16,
        receiver: u8,
        log_category: u8,
        log_max_num: u8,
    }
    /// Table 78.
    CfgTimeRes [CfgTimeRes] {
        seq: u16,
        receiver: u8,
        numerator: u32,
        denominator: u32,
    }
    /// Table 79.
    CfgSteps [CfgSteps] {
        seq: u16,
        receiver: u8,
        steps: u32,
        data_id: u16,
    }
    /// Table 80.
    CfgInput [CfgInput] {
        seq: u16,
        receiver: u8,
        data_id: u16,
        pos: u16,
        target_vr: u64,
        source_data_type: u8,
    }
    /// Table 81.
    CfgOutput [CfgOutput] {
        seq: u16,
        receiver: u8,
        data_id: u16,
        pos: u16,
        source_vr: u64,
    }
    /// CFG_target_network_information, CFG_source_network_information (`id` = data_id),
    /// CFG_param_network_information (`id` = param_id): Tables 83, 84, 87.
    CfgNetworkInformation [CfgTargetNetworkInformation, CfgSourceNetworkInformation, CfgParamNetworkInformation] (kind) {
        seq: u16,
        receiver: u8,
        id: u16,
        network: NetworkInformation,
    }
    /// Table 85.
    CfgParameter [CfgParameter] {
        seq: u16,
        receiver: u8,
        parameter_vr: u64,
        source_data_type: u8,
        payload: Vec<u8>,
    }
    /// Table 86.
    CfgTunableParameter [CfgTunableParameter] {
        seq: u16,
        receiver: u8,
        param_id: u16,
        pos: u16,
        parameter_vr: u64,
        source_data_type: u8,
    }
    /// Table 88.
    CfgLogging [CfgLogging] {
        seq: u16,
        receiver: u8,
        log_category: u8,
        log_level: u8,
        log_mode: u8,
    }
    /// Table 89.
    CfgScope [CfgScope] {
        seq: u16,
        receiver: u8,
        data_id: u16,
        scope: u8,
    }
    /// Table 90.
    RspAck [RspAck] {
        seq: u16,
        sender: u8,
    }
    /// Table 91.
    RspNack [RspNack] {
        seq: u16,
        sender: u8,
        exp_seq_id: u16,
        error_code: u16,
    }
    /// Table 92.
    RspStateAck [RspStateAck] {
        seq: u16,
        sender: u8,
        state_id: u8,
    }
    /// Table 93.
    RspErrorAck [RspErrorAck] {
        seq: u16,
        sender: u8,
        error_code: u16,
    }
    /// Table 94.
    RspLogAck [RspLogAck] {
        seq: u16,
        sender: u8,
        log_entries: Vec<u8>,
    }
    /// Table 96.
    NtfStateChanged [NtfStateChanged] {
        sender: u8,
        state_id: u8,
    }
    /// Table 97.
    NtfLog [NtfLog] {
        sender: u8,
        time: i64,
        log_template_id: u8,
        log_arg_val: Vec<u8>,
    }
    /// DAT_input_output (`id` = data_id) and DAT_parameter (`id` = param_id): Tables 98, 99.
    Dat [DatInputOutput, DatParameter] (kind) {
        seq: u16,
        id: u16,
        payload: Vec<u8>,
    }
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

/// The datagram being decoded, its type read.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    kind: PduType,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0; N];
        out.copy_from_slice(&self.bytes[self.at..self.at + N]);
        self.at += N;
        out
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
    /// The PDU's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::new();
        self.encode(&mut out);
        out
    }

    /// Reads one PDU (the whole datagram); refuses a length that is not the table's.
    pub fn decode(bytes: &[u8]) -> Result<Pdu, DecodeError> {
        let id = *bytes.first().ok_or(DecodeError::Empty)?;
        let kind = PduType::from_id(id).ok_or(DecodeError::UnknownType(id))?;
        let length = kind.length();
        let refused = |expected| DecodeError::Length {
            kind,
            length: bytes.len(),
            expected,
        };
        if !length.accepts(bytes.len()) {
            return Err(refused(expected_text(length)));
        }
        Pdu::fields(&mut Reader { bytes, at: 1, kind }).map_err(refused)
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
