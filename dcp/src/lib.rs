//! DCP 1.0, the Modelica Association's Distributed Co-Simulation Protocol (2019), over UDP/IPv4.
//!
//! Generic: nothing here knows FMI or AUVs.
//! - [`pdu`]: every PDU of the specification (§3.3.7), encoded and decoded little-endian byte for
//!   byte as the spec's tables lay them out, with the length of each checked.
//! - [`state`]: the slave's states (Table 13) and which PDUs each accepts (Table 63).
//! - [`slave`]: a slave protocol engine: validates each received PDU in the order of Table 107
//!   (drop, or RSP_nack with the error code), drives the state machine (§3.2.5), calls a [`slave::Model`]
//!   and says which PDUs to send; it counts what it rejected.
//! - [`description`]: the DCP slave description (dcpSlaveDescription XML, §5), written and read.
//! - [`time`]: the resolution (numerator / denominator, §3.1.16) of a communication step.

pub mod description;
pub mod pdu;
pub mod slave;
pub mod state;
pub mod time;

pub use pdu::{DataType, ErrorCode, OpMode, Pdu, PduType};
pub use state::State;

/// The version of DCP implemented (§3.1.2).
pub const MAJOR_VERSION: u8 = 1;
pub const MINOR_VERSION: u8 = 0;
/// The DCP slave id zero is the master's (§3.3.3.2).
pub const MASTER_ID: u8 = 0;
/// The transport protocol number of UDP/IPv4 (Table 12).
pub const UDP_IPV4: u8 = 0x00;
/// The largest UDP/IPv4 PDU (the slave description's default `maxPduSize`).
pub const MAX_PDU_SIZE: usize = 65_507;
