//! Hardware-in-the-loop: a unit of the co-simulation that lives outside the process, reached over UDP.
//!
//! A scenario unit with a `[units.NAME.udp]` table instead of `fmu = "…"` is a *remote unit*: the
//! master exchanges one datagram pair per communication step with a peer (an electronics board, a
//! controller on a microcontroller, or `fmu-master serve` exposing an FMU) using the protocol of
//! [`protocol`] (specified in `docs/hil-protocol.md`).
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
//! caught by the same code, and the [`schedule`](crate::schedule) orders the exchange by the declared
//! feedthrough exactly as it does for an FMU. Only Real (f64) variables travel; Integer or Boolean
//! signals of the hardware must be carried as f64.

pub mod dcp_slave;
pub mod dcp_unit;
pub mod pacing;
pub mod protocol;
pub mod serve;
pub mod udp_unit;

use std::net::{SocketAddr, ToSocketAddrs};
use std::time::Duration;

use model_description::{
    Causality, CoSimulation, ModelDescription, ModelStructure, RealAttributes, ScalarVariable,
    Unknown, Variability, VariableKind, VariableNamingConvention,
};
use serde::Deserialize;

use crate::scenario::{Scenario, ScenarioError, UnitFile};
pub use dcp_unit::{DcpFile, DcpSpec, DcpStats, DcpUnit};
pub use protocol::ReplyTiming;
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

/// A remote unit, validated: where the peer is, its interface, and the link policy.
#[derive(Debug, Clone)]
pub struct RemoteSpec {
    pub unit: String,
    pub peer: SocketAddr,
    pub bind: SocketAddr,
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

/// Default reply timeout.
pub const DEFAULT_TIMEOUT_MS: u64 = 1000;
/// Default INIT_ACK timeout (the peer may instantiate a model on INIT).
pub const DEFAULT_INIT_TIMEOUT_MS: u64 = 5000;
/// Default number of consecutive lost replies after which the peer is taken as gone.
pub const DEFAULT_MAX_LOST: u32 = 10;

/// Checks that a unit is exactly one of an FMU (`fmu = "…"`), a HILP remote unit
/// (`[units.NAME.udp]`) or a DCP slave (`[units.NAME.dcp]`), and that FMU-only keys are not given to
/// a remote unit.
pub fn check_unit_kind(
    scenario: &Scenario,
    name: &str,
    unit: &UnitFile,
) -> Result<(), ScenarioError> {
    let has_fmu = !unit.fmu.as_os_str().is_empty();
    let kinds =
        usize::from(has_fmu) + usize::from(unit.udp.is_some()) + usize::from(unit.dcp.is_some());
    if kinds > 1 {
        return Err(scenario.error(
            format!("units.{name}"),
            "give one of `fmu = \"…\"` (an FMU), a [units.NAME.udp] table (a HILP remote unit) or a [units.NAME.dcp] table (a DCP slave), not both",
        ));
    }
    if kinds == 0 {
        return Err(scenario.error(
            format!("units.{name}"),
            "missing `fmu = \"path.fmu\"` (or a [units.NAME.udp] or [units.NAME.dcp] table for a remote unit)",
        ));
    }
    if !has_fmu && unit.instance.is_some() {
        return Err(scenario.error(
            format!("units.{name}.instance"),
            "a remote unit has no FMU instance name (remove `instance`)",
        ));
    }
    if !has_fmu && (unit.logging || !unit.log_categories.is_empty()) {
        return Err(scenario.error(
            format!("units.{name}.logging"),
            "`logging` is for FMU units; a remote unit's link is reported at the end of the run",
        ));
    }
    Ok(())
}

/// Expands a declared signal: `"name"`, `"name[3]"`, or `"name[a..b]"` (= name[a] … name[b]).
fn expand_signal(text: &str) -> Result<Vec<String>, String> {
    let text = text.trim();
    if text.is_empty() || text.contains(char::is_whitespace) {
        return Err(format!(
            "`{text}` is not a variable name (empty or with white space)"
        ));
    }
    if let Some((base, range)) = text
        .strip_suffix(']')
        .and_then(|inner| inner.rsplit_once('['))
        .and_then(|(base, list)| list.split_once("..").map(|r| (base, r)))
    {
        let parse = |s: &str| s.trim().parse::<u32>().ok();
        return match (base.is_empty(), parse(range.0), parse(range.1)) {
            (false, Some(a), Some(b)) if a >= 1 && a <= b && b - a < 100_000 => {
                Ok((a..=b).map(|i| format!("{base}[{i}]")).collect())
            }
            _ => Err(format!(
                "`{text}`: a range is written name[a..b] with 1 ≤ a ≤ b (e.g. eta[1..6])"
            )),
        };
    }
    Ok(vec![text.to_owned()])
}

/// Parameter names for one `[units.NAME.parameters]` entry: a number is one parameter, an array of
/// numbers a family `name[1]…`, nested arrays a 2-D family `name[i,j]` (row-major), as for FMUs.
fn parameter_names(name: &str, value: &toml::Value) -> Vec<String> {
    fn shape(value: &toml::Value, out: &mut Vec<usize>) {
        if let Some(items) = value.as_array() {
            out.push(items.len());
            if let Some(first) = items.first() {
                shape(first, out);
            }
        }
    }
    let mut extents = Vec::new();
    shape(value, &mut extents);
    if extents.is_empty() || extents.contains(&0) {
        return vec![name.to_owned()];
    }
    let total: usize = extents.iter().product();
    (0..total)
        .map(|flat| {
            let mut rest = flat;
            let mut indices = vec![0; extents.len()];
            for d in (0..extents.len()).rev() {
                indices[d] = rest % extents[d] + 1;
                rest /= extents[d];
            }
            let list: Vec<String> = indices.iter().map(|i| i.to_string()).collect();
            format!("{name}[{}]", list.join(","))
        })
        .collect()
}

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
        let file = unit
            .udp
            .as_ref()
            .ok_or_else(|| scenario.error(format!("units.{name}"), "not a remote unit"))?;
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
        let mut seen = std::collections::HashMap::new();
        let mut declare = |list: &[String], what: &str| -> Result<Vec<String>, ScenarioError> {
            let mut names = Vec::new();
            for (i, text) in list.iter().enumerate() {
                let at = format!("units.{name}.udp.{what}[{i}]");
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
        if values > protocol::MAX_VALUES {
            return Err(scenario.error(
                key("outputs"),
                format!(
                    "{values} signals do not fit one datagram (at most {})",
                    protocol::MAX_VALUES
                ),
            ));
        }
        let ms = |value: Option<u64>, default: u64, k: &str| -> Result<Duration, ScenarioError> {
            match value.unwrap_or(default) {
                0 => Err(scenario.error(key(k), "must be at least 1 ms")),
                v if v > 3_600_000 => Err(scenario.error(key(k), "must be at most one hour")),
                v => Ok(Duration::from_millis(v)),
            }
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

/// Builds the model description of a declared interface (see [`RemoteSpec::model_description`]).
fn interface_model(
    unit: &str,
    parameters: &[String],
    inputs: &[String],
    outputs: &[String],
    feedthrough: bool,
) -> ModelDescription {
    let variable = |name: &String, vr: usize, causality: Causality| ScalarVariable {
        name: name.clone(),
        value_reference: vr as u32,
        description: None,
        causality,
        variability: if causality == Causality::Parameter {
            Variability::Fixed
        } else {
            Variability::Continuous
        },
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableKind::Real(RealAttributes {
            start: (causality != Causality::Output).then_some(0.0),
            ..RealAttributes::default()
        }),
    };
    let mut model_variables = Vec::new();
    for (list, causality) in [
        (parameters, Causality::Parameter),
        (inputs, Causality::Input),
        (outputs, Causality::Output),
    ] {
        for name in list {
            let vr = model_variables.len();
            model_variables.push(variable(name, vr, causality));
        }
    }
    let first_input = parameters.len() + 1; // 1-based
    let input_indices: Vec<u32> = (first_input..first_input + inputs.len())
        .map(|i| i as u32)
        .collect();
    let first_output = first_input + inputs.len();
    let outputs_structure: Vec<Unknown> = (first_output..first_output + outputs.len())
        .map(|index| Unknown {
            index: index as u32,
            dependencies: Some(if feedthrough {
                input_indices.clone()
            } else {
                Vec::new()
            }),
            dependencies_kind: None,
        })
        .collect();
    unit_model_description(
        unit,
        format!("remote unit {unit}"),
        String::new(),
        "declared interface of a remote (UDP) unit".into(),
        model_variables,
        outputs_structure,
    )
}

/// The model description the master schedules a remote (UDP or DCP) unit by: co-simulation, its
/// variables, and its outputs (as outputs and initial unknowns) with their dependencies on inputs.
pub(crate) fn unit_model_description(
    unit: &str,
    model_name: String,
    guid: String,
    description: String,
    model_variables: Vec<ScalarVariable>,
    outputs: Vec<Unknown>,
) -> ModelDescription {
    ModelDescription {
        fmi_version: "2.0".into(),
        model_name,
        guid,
        description: Some(description),
        author: None,
        version: None,
        copyright: None,
        license: None,
        generation_tool: None,
        generation_date_and_time: None,
        variable_naming_convention: VariableNamingConvention::Structured,
        number_of_event_indicators: None,
        model_exchange: None,
        co_simulation: Some(CoSimulation {
            model_identifier: unit.to_owned(),
            can_handle_variable_communication_step_size: true,
            ..CoSimulation::default()
        }),
        unit_definitions: Vec::new(),
        type_definitions: Vec::new(),
        log_categories: Vec::new(),
        default_experiment: None,
        model_variables,
        model_structure: ModelStructure {
            initial_unknowns: outputs.clone(),
            outputs,
            derivatives: Vec::new(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_expand() {
        assert_eq!(expand_signal("depth").unwrap(), ["depth"]);
        assert_eq!(expand_signal("eta[3]").unwrap(), ["eta[3]"]);
        assert_eq!(
            expand_signal("eta[2..4]").unwrap(),
            ["eta[2]", "eta[3]", "eta[4]"]
        );
        assert!(expand_signal("eta[0..3]").is_err());
        assert!(expand_signal("eta[4..3]").is_err());
        assert!(expand_signal("[1..3]").is_err());
        assert!(expand_signal("a b").is_err());
        assert!(expand_signal("").is_err());
    }

    #[test]
    fn parameter_families_expand_row_major() {
        let value: toml::Value = toml::from_str("v = [[1, 2, 3], [4, 5, 6]]").unwrap();
        assert_eq!(
            parameter_names("p", &value["v"]),
            ["p[1,1]", "p[1,2]", "p[1,3]", "p[2,1]", "p[2,2]", "p[2,3]"]
        );
        let value: toml::Value = toml::from_str("v = 2.5").unwrap();
        assert_eq!(parameter_names("k", &value["v"]), ["k"]);
    }

    #[test]
    fn the_interface_model_is_valid_fmi() {
        let names = |list: &[&str]| list.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        for feedthrough in [false, true] {
            let model = interface_model(
                "c",
                &names(&["k"]),
                &names(&["u[1]", "u[2]"]),
                &names(&["y"]),
                feedthrough,
            );
            if let Err(violations) = model.validate() {
                panic!("{violations:?}");
            }
            let dependencies = model.model_structure.outputs[0].dependencies.clone();
            assert_eq!(
                dependencies,
                Some(if feedthrough { vec![2, 3] } else { vec![] })
            );
        }
    }
}
