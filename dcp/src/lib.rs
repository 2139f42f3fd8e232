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
//!
//! # Example: STC_do_step on the wire (Table 71)
//! ```
//! use dcp::{Pdu, State};
//!
//! // pdu_seq_id 0x0F to slave 1 in RUNNING: one step (the manual's NRT example, byte by byte).
//! let pdu = Pdu::StcDoStep { seq: 0x0F, receiver: 1, state_id: State::Running as u8, steps: 1 };
//! let bytes = pdu.to_bytes();
//! assert_eq!(bytes, [0x07, 0x0F, 0x00, 0x01, 0x0B, 0x01, 0x00, 0x00, 0x00]);
//! assert_eq!(Pdu::decode(&bytes).unwrap(), pdu);
//! // A PDU of the wrong length is refused, not read as something else.
//! assert!(Pdu::decode(&bytes[..8]).is_err());
//! ```

// Every public item says what it is: these crates are built on by others (cargo doc --workspace).
#![warn(missing_docs)]

pub mod description;
pub mod pdu;
pub mod slave;
pub mod state;
pub mod time;

pub use pdu::{DataType, ErrorCode, OpMode, Pdu, PduType};
pub use state::State;

/// The version of DCP implemented (§3.1.2): major.
pub const MAJOR_VERSION: u8 = 1;
/// The version of DCP implemented (§3.1.2): minor.
pub const MINOR_VERSION: u8 = 0;
/// The DCP slave id zero is the master's (§3.3.3.2).
pub const MASTER_ID: u8 = 0;
/// The transport protocol number of UDP/IPv4 (Table 12).
pub const UDP_IPV4: u8 = 0x00;
/// The largest UDP/IPv4 PDU (the slave description's default `maxPduSize`).
pub const MAX_PDU_SIZE: usize = 65_507;
