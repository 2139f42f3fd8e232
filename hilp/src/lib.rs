//! Hardware-in-the-loop: a unit of the co-simulation that lives outside the process, reached over UDP.
//!
//! A scenario unit with a `[units.NAME.udp]` table instead of `fmu = "…"` is a *remote unit*: the
//! master exchanges one datagram pair per communication step with a peer (an electronics board, a
//! controller on a microcontroller, or `fmu-master serve` exposing an FMU) using the protocol of
//! [`protocol`] (specified in `docs/src/hil-protocol.md`).
//!
//! ```toml
//! [units.controller]
//! [units.controller.udp]
//! peer = "127.0.0.1:40000"             # the peer's address (IPv4 or IPv6 "host:port")
//! inputs = ["eta[1..6]", "nu[1..6]"]    # Real inputs in wire order; "name[a..b]" = name[a] … name[b]
//! outputs = ["thruster_cmd[1..8]"]      # Real outputs in wire order
//! feedthrough = true                    # outputs depend on the inputs of the same instant (default false)
//! timeout = 100                         # ms to wait for each reply (default 1000)
//! init_timeout = 5000                   # ms to wait for INIT_ACK (default 5000)
//! retries = 1                           # resends of an unanswered request (default 0)
//! on_timeout = "hold"                   # "fail" (default) or "hold" the last outputs
//! max_lost = 10                         # consecutive lost replies that end a run even under "hold"
//! # bind = "127.0.0.1:0"                # local address (default: any address, OS-assigned port)
//!
//! [units.controller.parameters]         # sent in INIT (f64), in the alphabetical order of the keys
//! controller = 2
//! K1 = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]   # a family: K1[1] … K1[6]
//!
//! [units.controller.start]              # initial input values (default 0)
//! eta = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
//! ```
//!
//! The master validates a remote unit like an FMU: it builds a model description from the declared
//! interface ([`RemoteSpec::model_description`]) — Real parameters, inputs and outputs; with
//! `feedthrough = true` every output depends on every input in its ModelStructure, otherwise on none —
//! so unknown variables, causality and type mismatches, double connections and algebraic loops are
//! caught by the same code, and the [`schedule`](cosim::schedule) orders the exchange by the declared
//! feedthrough exactly as it does for an FMU. Only Real (f64) variables travel; Integer or Boolean
//! signals of the hardware must be carried as f64.

mod kind;
pub mod protocol;
pub mod serve;
pub mod udp_unit;

use std::net::{SocketAddr, ToSocketAddrs};
use std::time::Duration;

use cosim::interface::{expand_signal, interface_model, parameter_names};
use cosim::scenario::{Scenario, ScenarioError, UnitFile};
use model_description::ModelDescription;
use serde::Deserialize;

pub use kind::Hilp;
pub use protocol::ReplyTiming;
pub use udp_unit::Link;
pub use udp_unit::{LinkStats, RemoteError, RemoteUnit};

/// What to do when a reply does not come (after the retries).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OnTimeout {
    /// Stop the run with an error naming the unit, the time and the sequence number.
    Fail,
    /// Keep the last outputs for this step, count it, and go on (up to `max_lost` in a row).
    Hold,
}

/// `[units.NAME.udp]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RemoteFile {
    pub peer: String,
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
    #[serde(default)]
    pub bind: Option<String>,
}

/// Where a remote unit's peer is, as messages name it: a UDP address (`[units.NAME.udp]`), or the
/// description of another carrier of HILP messages (a serial line, say) given by its crate.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Peer {
    Address(SocketAddr),
    Described(String),
}

impl std::fmt::Display for Peer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Peer::Address(address) => address.fmt(f),
            Peer::Described(text) => f.write_str(text),
        }
    }
}

impl From<SocketAddr> for Peer {
    fn from(address: SocketAddr) -> Peer {
        Peer::Address(address)
    }
}

/// The interface and link policy of a remote unit as written, whatever carries its messages: the
/// fields `[units.NAME.udp]` shares with the tables of other carriers (see [`RemoteSpec::declare`]).
#[derive(Debug, Clone, Default)]
pub struct InterfaceFile {
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
    pub feedthrough: bool,
    /// ms.
    pub timeout: Option<u64>,
    /// ms.
    pub init_timeout: Option<u64>,
    pub retries: Option<u32>,
    pub on_timeout: Option<OnTimeout>,
    pub max_lost: Option<u32>,
}

/// A remote unit, validated: where the peer is, its interface, and the link policy.
#[derive(Debug, Clone)]
pub struct RemoteSpec {
    pub unit: String,
    pub peer: Peer,
    /// The local UDP address (UDP peers only).
    pub bind: Option<SocketAddr>,
    pub parameters: Vec<String>,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
    pub feedthrough: bool,
    pub timeout: Duration,
    pub init_timeout: Duration,
    pub retries: u32,
    pub on_timeout: OnTimeout,
    pub max_lost: u32,
    model: ModelDescription,
}

/// What one message of a carrier can hold, for [`RemoteSpec::declare`].
#[derive(Debug, Clone, Copy)]
pub struct CarrierLimits {
    /// The most f64 values of one message.
    pub max_values: usize,
    /// The message, for errors ("one datagram", "one serial frame").
    pub what: &'static str,
}

/// Default reply timeout.
pub const DEFAULT_TIMEOUT_MS: u64 = 1000;
/// Default INIT_ACK timeout (the peer may instantiate a model on INIT).
pub const DEFAULT_INIT_TIMEOUT_MS: u64 = 5000;
/// Default number of consecutive lost replies after which the peer is taken as gone.
pub const DEFAULT_MAX_LOST: u32 = 10;

fn resolve_address(text: &str) -> Result<SocketAddr, String> {
    text.to_socket_addrs()
        .map_err(|e| format!("`{text}` is not a host:port address: {e}"))?
        .next()
        .ok_or_else(|| format!("`{text}` resolves to no address"))
}

impl RemoteSpec {
    /// Validates unit `name` of `scenario`, which has a `udp` table.
    pub fn from_scenario(
        scenario: &Scenario,
        name: &str,
        unit: &UnitFile,
    ) -> Result<RemoteSpec, ScenarioError> {
        let file: RemoteFile = scenario.unit_table(name, unit, "udp")?;
        let key = |k: &str| format!("units.{name}.udp.{k}");
        let peer = resolve_address(&file.peer).map_err(|m| scenario.error(key("peer"), m))?;
        if peer.port() == 0 {
            return Err(scenario.error(key("peer"), "port 0 is not a peer's port"));
        }
        let bind = match &file.bind {
            Some(text) => resolve_address(text).map_err(|m| scenario.error(key("bind"), m))?,
            None if peer.is_ipv4() => SocketAddr::from(([0, 0, 0, 0], 0)),
            None => SocketAddr::from(([0u16; 8], 0)),
        };
        if bind.is_ipv4() != peer.is_ipv4() {
            return Err(scenario.error(
                key("bind"),
                "the local address and the peer must both be IPv4 or both IPv6",
            ));
        }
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
            max_values: protocol::MAX_VALUES,
            what: "one datagram",
        };
        RemoteSpec::declare(
            scenario,
            name,
            unit,
            "udp",
            Peer::Address(peer),
            Some(bind),
            interface,
            limits,
        )
    }

    /// Validates the interface and link policy of unit `name`, whose messages a carrier of table
    /// `[units.NAME.<table>]` brings to `peer`: the signal lists, the parameters, the timeouts.
    #[allow(clippy::too_many_arguments)]
    pub fn declare(
        scenario: &Scenario,
        name: &str,
        unit: &UnitFile,
        table: &str,
        peer: Peer,
        bind: Option<SocketAddr>,
        file: InterfaceFile,
        limits: CarrierLimits,
    ) -> Result<RemoteSpec, ScenarioError> {
        let key = |k: &str| format!("units.{name}.{table}.{k}");
        let mut seen = std::collections::HashMap::new();
        let mut declare = |list: &[String], what: &str| -> Result<Vec<String>, ScenarioError> {
            let mut names = Vec::new();
            for (i, text) in list.iter().enumerate() {
                let at = format!("units.{name}.{table}.{what}[{i}]");
                for signal in expand_signal(text).map_err(|m| scenario.error(&at, m))? {
                    if let Some(first) = seen.insert(signal.clone(), at.clone()) {
                        return Err(scenario.error(
                            &at,
                            format!("`{signal}` is declared twice (first by {first})"),
                        ));
                    }
                    names.push(signal);
                }
            }
            Ok(names)
        };
        let inputs = declare(&file.inputs, "inputs")?;
        let outputs = declare(&file.outputs, "outputs")?;
        if outputs.is_empty() && inputs.is_empty() {
            return Err(scenario.error(
                key("outputs"),
                "a remote unit needs at least one input or output",
            ));
        }
        let mut parameters = Vec::new();
        for (parameter, value) in &unit.parameters {
            for p in parameter_names(parameter, value) {
                if expand_signal(&p).is_err() || p.contains('\n') {
                    return Err(scenario.error(
                        format!("units.{name}.parameters.{parameter}"),
                        "a parameter name of a remote unit cannot contain white space",
                    ));
                }
                if let Some(first) = seen.insert(p.clone(), format!("units.{name}.parameters")) {
                    return Err(scenario.error(
                        format!("units.{name}.parameters.{parameter}"),
                        format!("`{p}` is also declared by {first}"),
                    ));
                }
                parameters.push(p);
            }
        }
        let values = inputs.len().max(outputs.len());
        if values > limits.max_values {
            return Err(scenario.error(
                key("outputs"),
                format!(
                    "{values} signals do not fit {} (at most {})",
                    limits.what, limits.max_values
                ),
            ));
        }
        let ms = |value: Option<u64>, default: u64, k: &str| {
            scenario.milliseconds(key(k), value, default)
        };
        let timeout = ms(file.timeout, DEFAULT_TIMEOUT_MS, "timeout")?;
        let init_timeout = ms(file.init_timeout, DEFAULT_INIT_TIMEOUT_MS, "init_timeout")?;
        let max_lost = file.max_lost.unwrap_or(DEFAULT_MAX_LOST);
        if max_lost == 0 {
            return Err(scenario.error(key("max_lost"), "must be at least 1"));
        }
        let model = interface_model(name, &parameters, &inputs, &outputs, file.feedthrough);
        Ok(RemoteSpec {
            unit: name.to_owned(),
            peer,
            bind,
            parameters,
            inputs,
            outputs,
            feedthrough: file.feedthrough,
            timeout,
            init_timeout,
            retries: file.retries.unwrap_or(0),
            on_timeout: file.on_timeout.unwrap_or(OnTimeout::Fail),
            max_lost,
            model,
        })
    }

    /// The declared interface as an FMI 2.0 model description: parameters (value references
    /// 0..P), inputs (P..P+I), outputs (P+I..), all Real.
    pub fn model_description(&self) -> &ModelDescription {
        &self.model
    }

    /// The reply timing this unit asks of its peer.
    pub fn timing(&self) -> ReplyTiming {
        if self.feedthrough {
            ReplyTiming::BeforeStep
        } else {
            ReplyTiming::AfterStep
        }
    }
}
