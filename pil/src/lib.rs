//! Processor in the loop: a unit of the co-simulation reached over a byte stream — a serial device
//! (`/dev/ttyACM0`: a board on USB) or a TCP socket (what QEMU's `-serial tcp:…,server` offers
//! for firmware in an instruction-set simulator). The messages are HILP's (docs/src/hil-protocol.md)
//! in COBS frames with a CRC-32 ([`pil_frame`]); the master's side of the protocol, its timing and
//! its policies are `hilp`'s [`RemoteUnit`](hilp::RemoteUnit), over a [`StreamLink`].
//!
//! ```toml
//! [units.controller]
//! [units.controller.serial]
//! tcp = "127.0.0.1:5555"               # QEMU -serial tcp:127.0.0.1:5555,server=on,wait=on, or
//! # device = "/dev/ttyACM0"            # a serial device
//! # baud = 115200                      # its rate (default 115200)
//! inputs = ["eta[1..6]", "nu[1..6]"]
//! outputs = ["thruster_cmd[1..8]", "step_ticks"]
//! feedthrough = true
//! timeout = 1000                       # ms per reply; init_timeout, retries, on_timeout, max_lost as for udp
//! ```
//!
//! The stream adds two faults to HILP's: a frame that fails its check (noise on the line), and the
//! board announcing that it booted (a reset, a brown-out) while a session runs. Either ends the run
//! with an error naming the unit and the time ([`hilp::RemoteError::Link`]); the rows so far stay.

mod kind;
mod link;

use std::time::Duration;

use cosim::scenario::{Scenario, ScenarioError, UnitFile};
use hilp::{CarrierLimits, InterfaceFile, OnTimeout, Peer, RemoteSpec};
use serde::Deserialize;

pub use kind::Serial;
pub use link::{Port, StreamLink};

/// The default rate of a serial device, Bd.
pub const DEFAULT_BAUD: u32 = 115_200;

/// `[units.NAME.serial]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SerialFile {
    #[serde(default)]
    pub device: Option<String>,
    #[serde(default)]
    pub baud: Option<u32>,
    #[serde(default)]
    pub tcp: Option<String>,
    #[serde(default)]
    pub inputs: Vec<String>,
    #[serde(default)]
    pub outputs: Vec<String>,
    #[serde(default)]
    pub feedthrough: bool,
    /// ms.
    #[serde(default)]
    pub timeout: Option<u64>,
    /// ms.
    #[serde(default)]
    pub init_timeout: Option<u64>,
    #[serde(default)]
    pub retries: Option<u32>,
    #[serde(default)]
    pub on_timeout: Option<OnTimeout>,
    #[serde(default)]
    pub max_lost: Option<u32>,
}

/// Where the byte stream goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Endpoint {
    Device {
        path: String,
        baud: u32,
    },
    /// host:port of a listening socket (QEMU's `-serial tcp:…,server`).
    Tcp(String),
}

impl std::fmt::Display for Endpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Endpoint::Device { path, baud } => write!(f, "{path} at {baud} Bd"),
            Endpoint::Tcp(address) => write!(f, "tcp {address}"),
        }
    }
}

/// A unit of kind `serial`, validated.
#[derive(Debug, Clone)]
pub struct SerialSpec {
    pub endpoint: Endpoint,
    pub remote: RemoteSpec,
}

impl SerialSpec {
    /// Validates unit `name` of `scenario`, which has a `serial` table.
    pub fn from_scenario(
        scenario: &Scenario,
        name: &str,
        unit: &UnitFile,
    ) -> Result<SerialSpec, ScenarioError> {
        let file: SerialFile = scenario.unit_table(name, unit, "serial")?;
        let key = |k: &str| format!("units.{name}.serial.{k}");
        let endpoint = match (file.device, file.tcp) {
            (Some(path), None) => {
                let baud = file.baud.unwrap_or(DEFAULT_BAUD);
                if baud == 0 {
                    return Err(scenario.error(key("baud"), "must be > 0"));
                }
                if path.trim().is_empty() {
                    return Err(scenario.error(key("device"), "is empty"));
                }
                Endpoint::Device { path, baud }
            }
            (None, Some(address)) => {
                if file.baud.is_some() {
                    return Err(scenario.error(key("baud"), "is for a serial device, not tcp"));
                }
                if !address.rsplit_once(':').is_some_and(|(host, port)| {
                    !host.is_empty() && port.parse::<u16>().is_ok_and(|p| p != 0)
                }) {
                    return Err(scenario.error(key("tcp"), format!("`{address}` is not host:port")));
                }
                Endpoint::Tcp(address)
            }
            _ => return Err(scenario.error(
                format!("units.{name}.serial"),
                "give exactly one of device = \"/dev/…\" (a serial device) and tcp = \"host:port\"",
            )),
        };
        let interface = InterfaceFile {
            inputs: file.inputs,
            outputs: file.outputs,
            feedthrough: file.feedthrough,
            timeout: file.timeout,
            init_timeout: file.init_timeout,
            retries: file.retries,
            on_timeout: file.on_timeout,
            max_lost: file.max_lost,
        };
        let limits = CarrierLimits {
            max_values: pil_frame::MAX_VALUES,
            what: "one serial frame",
        };
        let remote = RemoteSpec::declare(
            scenario,
            name,
            unit,
            "serial",
            Peer::Described(endpoint.to_string()),
            None,
            interface,
            limits,
        )?;
        Ok(SerialSpec { endpoint, remote })
    }

    /// How long `connect` keeps trying a TCP endpoint that is not listening yet (QEMU starting).
    pub fn connect_patience(&self) -> Duration {
        self.remote.init_timeout
    }
}
