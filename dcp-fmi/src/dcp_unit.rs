//! The master's side of a DCP 1.0 slave: a scenario unit `[units.NAME.dcp]` driven over UDP/IPv4
//! with the same calls as an FMU instance.
//!
//! ```toml
//! [units.controller.dcp]
//! peer = "127.0.0.1:40000"            # the slave's control address (IPv4)
//! description = "controller.dcpx"     # its DCP slave description (relative to this file)
//! mode = "NRT"                        # "NRT" (lockstep, default) or "SRT" (paced by the wall clock)
//! timeout = 1000                      # ms to wait for each response or state change (default 1000)
//! retries = 2                         # resends of an unanswered request (default 2)
//! outputs = "after-step"              # or "before-step": see "Timing" (default "after-step")
//! # bind = "127.0.0.1:0"              # local address (default 0.0.0.0, OS-assigned port)
//! ```
//!
//! Life cycle (§3.2, Figure 1): `Simulation::new` registers the slave (STC_register with the uuid
//! of the description, slave id 1); before initialisation the master sends the configuration —
//! CFG_time_res (one resolution interval = one communication step), CFG_input/CFG_output (data_id
//! 1: the inputs, master → slave; data_id 2: the outputs, slave → master; each value a Float64 at
//! its position), CFG_scope, CFG_steps (every mode: Table 105 requires it for each output data_id;
//! an NRT slave uses the steps of STC_do_step), CFG_source/target_network_information (the slave's
//! data port; this socket), CFG_parameter for every parameter set in the scenario — then
//! STC_prepare and STC_configure. Initialisation: DAT_input_output with the inputs, STC_initialize,
//! STC_send_outputs (the outputs at the start come back in a DAT_input_output), STC_run (CONFIGURED →
//! SYNCHRONIZING → SYNCHRONIZED, Tables 52–53) and a second STC_run (SYNCHRONIZED → RUNNING,
//! §3.3.7.6); a slave that goes straight to RUNNING (Table 44) gets no second one. Each NRT
//! step: DAT_input_output(inputs), STC_do_step(1) with the state the slave last reported,
//! STC_send_outputs; the slave answers each request
//! with RSP_ack and reports every state it enters with NTF_state_changed, and sends its outputs in
//! SENDING_D. At the end STC_stop and STC_deregister.
//!
//! Timing. The spec's reading (`outputs = "after-step"`, the default): the outputs a slave sends after
//! STC_do_step from t_k are those at t_k + h (§3.2.4.13–14), so every slave is stepped in
//! `do_step(t_k, h)` and its outputs are read at the next point; for a slave with direct
//! feedthrough they were computed with the inputs of t_k, so the interface declares no output
//! dependencies (a one-step delay, as with any standard DCP slave). `outputs = "before-step"`, for
//! a slave served with `serve --dcp --dcp-outputs before-step`: a slave with direct feedthrough (an
//! output with `Dependencies/Run`, a controller) is stepped when its outputs are first read at t_k,
//! after its inputs are set: it applies u_k, sends y_k, then advances over [t_k, t_k + h) — lockstep,
//! as for an FMU in process (design.md §4); at the stop time it is stepped once more to give the last
//! outputs (one step past the stop time, after the last recorded row).
//!
//! SRT: after STC_run the slave steps on its own clock and sends its outputs each step; the master
//! (paced with `--realtime`) sends its inputs at every communication point and uses the latest
//! outputs received. No lockstep: results depend on timing.
//!
//! Every received PDU is validated (type, length, sender, response sequence, data_id, payload
//! length, data sequence); anything else is counted and discarded. A RSP_nack ends the run with its
//! error code, except INVALID_SEQUENCE_ID whose `exp_seq_id` is the resent request's sequence + 1:
//! the slave executed the first copy. A slave entering ERRORHANDLING ends the run with the error
//! code from INF_error. No response after the retries, or ICMP port unreachable: the slave is gone.

use std::io::ErrorKind;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use dcp::description::{Causality as DcpCausality, SlaveDescription};
use dcp::pdu::{NetworkInformation, Pdu, PduType};
use dcp::time::Resolution;
use dcp::{DataType, ErrorCode, OpMode, State};
use model_description::{
    Causality, IntegerAttributes, ModelDescription, RealAttributes, ScalarVariable, Unknown,
    Variability, VariableKind,
};
use serde::Deserialize;

use super::RemoteError;
use crate::scenario::{Scenario, ScenarioError, UnitFile};

/// The slave id the master gives its slave (0 is the master's, §3.3.3.2).
const SLAVE_ID: u8 = 1;
/// data_id of the inputs (master → slave) and of the outputs (slave → master).
const INPUT_DATA: u16 = 1;
const OUTPUT_DATA: u16 = 2;
pub const DEFAULT_TIMEOUT_MS: u64 = 1000;
pub const DEFAULT_RETRIES: u32 = 2;
/// Warnings printed per link before discarded PDUs are only counted.
const WARNINGS_SHOWN: u32 = 5;

/// `[units.NAME.dcp]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DcpFile {
    pub peer: String,
    pub description: PathBuf,
    #[serde(default)]
    pub mode: Option<String>,
    #[serde(default)]
    pub timeout: Option<u64>,
    #[serde(default)]
    pub retries: Option<u32>,
    #[serde(default)]
    pub bind: Option<String>,
    #[serde(default)]
    pub outputs: Option<String>,
}

/// A DCP unit, validated.
#[derive(Debug, Clone)]
pub struct DcpSpec {
    pub unit: String,
    pub peer: SocketAddrV4,
    pub bind: SocketAddrV4,
    pub description_path: PathBuf,
    pub description: SlaveDescription,
    pub mode: OpMode,
    pub timeout: Duration,
    pub retries: u32,
    /// DCP value references and types, in the order of the interface model: parameters, inputs,
    /// outputs.
    parameters: Vec<(u64, DataType)>,
    inputs: Vec<u64>,
    outputs: Vec<u64>,
    /// A feedthrough slave whose outputs are read before its step (`outputs = "before-step"`).
    feedthrough: bool,
    model: ModelDescription,
}

impl DcpSpec {
    pub fn from_scenario(
        scenario: &Scenario,
        name: &str,
        unit: &UnitFile,
    ) -> Result<DcpSpec, ScenarioError> {
        let file: DcpFile = scenario.unit_table(name, unit, "dcp")?;
        let key = |k: &str| format!("units.{name}.dcp.{k}");
        let v4 = |text: &str, k: &str| -> Result<SocketAddrV4, ScenarioError> {
            use std::net::ToSocketAddrs;
            let addresses = text.to_socket_addrs().map_err(|e| {
                scenario.error(key(k), format!("`{text}` is not a host:port address: {e}"))
            })?;
            addresses
                .filter_map(|a| match a {
                    SocketAddr::V4(a) => Some(a),
                    SocketAddr::V6(_) => None,
                })
                .next()
                .ok_or_else(|| {
                    scenario.error(
                        key(k),
                        format!("`{text}` has no IPv4 address (DCP runs over UDP/IPv4)"),
                    )
                })
        };
        let peer = v4(&file.peer, "peer")?;
        if peer.port() == 0 {
            return Err(scenario.error(key("peer"), "port 0 is not a slave's port"));
        }
        let bind = match &file.bind {
            Some(text) => v4(text, "bind")?,
            None => SocketAddrV4::new(Ipv4Addr::UNSPECIFIED, 0),
        };
        let mode = match file.mode.as_deref().unwrap_or("NRT") {
            "NRT" | "nrt" => OpMode::Nrt,
            "SRT" | "srt" => OpMode::Srt,
            other => {
                return Err(scenario.error(
                    key("mode"),
                    format!("`{other}`: give \"NRT\" (lockstep) or \"SRT\" (soft real time); HRT is not supported"),
                ))
            }
        };
        let description_path = if file.description.is_absolute() {
            file.description.clone()
        } else {
            scenario
                .path
                .parent()
                .unwrap_or(std::path::Path::new("."))
                .join(&file.description)
        };
        let text = std::fs::read_to_string(&description_path).map_err(|e| {
            scenario.error(
                key("description"),
                format!("cannot read {}: {e}", description_path.display()),
            )
        })?;
        let description = SlaveDescription::from_xml(&text).map_err(|e| {
            scenario.error(
                key("description"),
                format!("{}: {e}", description_path.display()),
            )
        })?;
        if !description.op_modes.contains(&mode) {
            return Err(scenario.error(
                key("mode"),
                format!(
                    "the slave description {} offers {}, not {}",
                    description_path.display(),
                    description
                        .op_modes
                        .iter()
                        .map(|m| m.name())
                        .collect::<Vec<_>>()
                        .join(", "),
                    mode.name()
                ),
            ));
        }
        let of = |c: DcpCausality| {
            description
                .variables
                .iter()
                .filter(move |v| v.causality == c)
        };
        for v in of(DcpCausality::Input).chain(of(DcpCausality::Output)) {
            if v.data_type != DataType::Float64 {
                return Err(scenario.error(
                    key("description"),
                    format!("variable `{}` is {}: this master exchanges Float64 inputs and outputs only", v.name, v.data_type.element()),
                ));
            }
        }
        let mut parameters = Vec::new();
        for v in of(DcpCausality::Parameter) {
            match v.data_type {
                DataType::Float64
                | DataType::Float32
                | DataType::Int8
                | DataType::Int16
                | DataType::Int32
                | DataType::Uint8
                | DataType::Uint16 => parameters.push((v.value_reference, v.data_type)),
                // Not settable from a scenario: left at the slave's start value.
                _ => {}
            }
        }
        let inputs: Vec<u64> = of(DcpCausality::Input).map(|v| v.value_reference).collect();
        let outputs: Vec<u64> = of(DcpCausality::Output)
            .map(|v| v.value_reference)
            .collect();
        let before_step = match file.outputs.as_deref().unwrap_or("after-step") {
            "after-step" => false,
            "before-step" => true,
            other => {
                return Err(scenario.error(
                    key("outputs"),
                    format!("`{other}`: give \"after-step\" (the spec's reading, default) or \"before-step\" (lockstep with `serve --dcp --dcp-outputs before-step`)"),
                ))
            }
        };
        let feedthrough = before_step && of(DcpCausality::Output).any(|v| !v.depends_on.is_empty());
        let model = interface_model(
            name,
            &description,
            &parameters,
            &inputs,
            &outputs,
            feedthrough,
        );
        let timeout = scenario.milliseconds(key("timeout"), file.timeout, DEFAULT_TIMEOUT_MS)?;
        Ok(DcpSpec {
            unit: name.to_owned(),
            peer,
            bind,
            description_path,
            description,
            mode,
            timeout,
            retries: file.retries.unwrap_or(DEFAULT_RETRIES),
            parameters,
            inputs,
            outputs,
            feedthrough,
            model,
        })
    }

    /// The slave's interface as an FMI 2.0 model description (value references 0.. in the order
    /// parameters, inputs, outputs), so that the scenario is validated and scheduled as for an FMU.
    pub fn model_description(&self) -> &ModelDescription {
        &self.model
    }
}

fn interface_model(
    unit: &str,
    description: &SlaveDescription,
    parameters: &[(u64, DataType)],
    inputs: &[u64],
    outputs: &[u64],
    feedthrough: bool,
) -> ModelDescription {
    let mut model_variables = Vec::new();
    let find = |vr: u64| {
        description
            .variables
            .iter()
            .find(|v| v.value_reference == vr)
            .expect("value reference from the description")
    };
    for (vr, data_type) in parameters {
        let v = find(*vr);
        let kind = match data_type {
            DataType::Float64 | DataType::Float32 => VariableKind::Real(RealAttributes {
                start: Some(
                    v.start
                        .as_deref()
                        .and_then(|s| s.parse().ok())
                        .unwrap_or(0.0),
                ),
                ..RealAttributes::default()
            }),
            _ => VariableKind::Integer(IntegerAttributes {
                start: Some(v.start.as_deref().and_then(|s| s.parse().ok()).unwrap_or(0)),
                ..IntegerAttributes::default()
            }),
        };
        model_variables.push(scalar(
            &v.name,
            model_variables.len(),
            Causality::Parameter,
            kind,
            v.description.clone(),
        ));
    }
    let first_input = model_variables.len() + 1;
    for vr in inputs {
        let v = find(*vr);
        let start = v
            .start
            .as_deref()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.0);
        let kind = VariableKind::Real(RealAttributes {
            start: Some(start),
            ..RealAttributes::default()
        });
        model_variables.push(scalar(
            &v.name,
            model_variables.len(),
            Causality::Input,
            kind,
            v.description.clone(),
        ));
    }
    let mut structure = Vec::new();
    for vr in outputs {
        let v = find(*vr);
        let kind = VariableKind::Real(RealAttributes::default());
        let dependencies = v
            .depends_on
            .iter()
            .filter(|_| feedthrough)
            .filter_map(|d| inputs.iter().position(|i| i == d))
            .map(|i| (first_input + i) as u32)
            .collect();
        model_variables.push(scalar(
            &v.name,
            model_variables.len(),
            Causality::Output,
            kind,
            v.description.clone(),
        ));
        structure.push(Unknown {
            index: model_variables.len() as u32,
            dependencies: Some(dependencies),
            dependencies_kind: None,
        });
    }
    super::unit_model_description(
        unit,
        format!("DCP slave {}", description.name),
        dcp::description::uuid_text(&description.uuid),
        format!("the DCP slave of unit {unit}"),
        model_variables,
        structure,
    )
}

fn scalar(
    name: &str,
    vr: usize,
    causality: Causality,
    kind: VariableKind,
    description: Option<String>,
) -> ScalarVariable {
    ScalarVariable {
        name: name.to_owned(),
        value_reference: vr as u32,
        description,
        causality,
        variability: if causality == Causality::Parameter {
            Variability::Fixed
        } else {
            Variability::Continuous
        },
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind,
    }
}

/// What happened on a DCP link, printed at the end of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DcpStats {
    pub requests: u64,
    pub retransmissions: u64,
    pub acks: u64,
    pub nacks: u64,
    pub notifications: u64,
    pub data_sent: u64,
    pub data_received: u64,
    /// Responses to an older request, duplicated or late data PDUs.
    pub stale: u64,
    /// PDUs that failed validation.
    pub rejected: u64,
    /// Round trip request → response, s.
    pub round_trip_sum: f64,
    pub round_trip_max: f64,
}

impl std::fmt::Display for DcpStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "DCP: {} requests ({} retransmitted), {} RSP_ack, {} RSP_nack, {} NTF_state_changed, {} DAT sent, {} DAT received, {} stale/duplicate discarded, {} rejected",
            self.requests,
            self.retransmissions,
            self.acks,
            self.nacks,
            self.notifications,
            self.data_sent,
            self.data_received,
            self.stale,
            self.rejected
        )?;
        let answered = self.acks + self.nacks;
        if answered > 0 {
            write!(
                f,
                "; round trip mean {:.1} µs, max {:.1} µs",
                self.round_trip_sum / answered as f64 * 1e6,
                self.round_trip_max * 1e6
            )?;
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Registered,
    Configured,
    Initialized,
    Running,
    Deregistered,
}

/// A DCP slave driven by this master.
pub struct DcpUnit {
    spec: Box<DcpSpec>,
    socket: UdpSocket,
    seq: u16,
    slave_state: State,
    phase: Phase,
    resolution: Resolution,
    /// Parameter values set by the scenario (by interface index), sent at configuration.
    parameter_values: Vec<Option<f64>>,
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    out_seq: u16,
    last_in_seq: Option<u16>,
    /// A DAT_input_output with the outputs arrived since the last request.
    fresh_outputs: bool,
    /// Time of the next NRT step (master's time, checked against do_step's).
    ticks: u64,
    point_time: f64,
    exchanged: bool,
    time: f64,
    warnings: u32,
    receive: Box<[u8]>,
    stats: DcpStats,
}

impl DcpUnit {
    /// Opens the socket and registers the slave. `start`, `stop` and `step` are the scenario's: NRT
    /// needs start 0, a step with an exact resolution and a whole number of steps (the slave
    /// computes its times from integers).
    pub fn connect(
        spec: DcpSpec,
        start: f64,
        stop: f64,
        step: f64,
    ) -> Result<DcpUnit, RemoteError> {
        let usage = |message: String| RemoteError::Usage {
            unit: spec.unit.clone(),
            peer: SocketAddr::V4(spec.peer).into(),
            message,
        };
        let resolution = Resolution::of_step(step).ok_or_else(|| {
            usage(format!("the step {step} s has no exact resolution numerator/denominator (a power of 10 or 2 as denominator) for DCP"))
        })?;
        if spec.mode == OpMode::Nrt {
            if start != 0.0 {
                return Err(usage(format!(
                    "start_time = {start}: DCP simulation time starts at 0 (give start_time = 0)"
                )));
            }
            let steps = (stop - start) / step;
            if (steps - steps.round()).abs() > 1e-9 * steps.max(1.0) {
                return Err(usage(format!("stop_time = {stop} is not a whole number of steps of {step} s: DCP steps are whole resolution intervals")));
            }
        }
        let io = |context: &'static str, e: std::io::Error| RemoteError::Io {
            unit: spec.unit.clone(),
            peer: SocketAddr::V4(spec.peer).into(),
            context,
            source: std::sync::Arc::new(e),
        };
        let socket = UdpSocket::bind(spec.bind).map_err(|e| io("binding the local socket", e))?;
        socket
            .connect(spec.peer)
            .map_err(|e| io("connecting the socket", e))?;
        let parameter_values = vec![None; spec.parameters.len()];
        let inputs = spec
            .model
            .model_variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| match &v.kind {
                VariableKind::Real(r) => r.start.unwrap_or(0.0),
                _ => 0.0,
            })
            .collect();
        let outputs = vec![0.0; spec.outputs.len()];
        let mut unit = DcpUnit {
            spec: Box::new(spec),
            socket,
            seq: 0,
            slave_state: State::Alive,
            phase: Phase::Deregistered,
            resolution,
            parameter_values,
            inputs,
            outputs,
            out_seq: 0,
            last_in_seq: None,
            fresh_outputs: false,
            ticks: 0,
            point_time: start,
            exchanged: false,
            time: start,
            warnings: 0,
            receive: vec![0u8; dcp::MAX_PDU_SIZE + 1].into_boxed_slice(),
            stats: DcpStats::default(),
        };
        let register = Pdu::StcRegister {
            seq: unit.seq,
            receiver: SLAVE_ID,
            state_id: State::Alive as u8,
            slave_uuid: unit.spec.description.uuid,
            op_mode: unit.spec.mode as u8,
            major_version: dcp::MAJOR_VERSION,
            minor_version: dcp::MINOR_VERSION,
        };
        unit.request(register)?;
        unit.phase = Phase::Registered;
        unit.await_state(State::Configuration, PduType::StcRegister)?;
        Ok(unit)
    }

    pub fn name(&self) -> &str {
        &self.spec.unit
    }

    pub fn peer(&self) -> SocketAddr {
        SocketAddr::V4(self.spec.peer)
    }

    pub fn stats(&self) -> &DcpStats {
        &self.stats
    }

    pub fn mode(&self) -> OpMode {
        self.spec.mode
    }

    fn error(&self, message: String) -> RemoteError {
        RemoteError::Dcp {
            unit: self.spec.unit.clone(),
            peer: self.peer().into(),
            time: self.time,
            message,
        }
    }

    fn next_seq(&mut self) -> u16 {
        self.seq = self.seq.wrapping_add(1);
        self.seq
    }

    fn send(&mut self, bytes: &[u8], what: PduType) -> Result<(), RemoteError> {
        match self.socket.send(bytes) {
            Ok(_) => Ok(()),
            Err(e) if e.kind() == ErrorKind::ConnectionRefused => Err(self.gone(what)),
            Err(e) => Err(self.error(format!("sending {what}: {e}"))),
        }
    }

    fn gone(&self, what: PduType) -> RemoteError {
        RemoteError::PeerGone {
            unit: self.spec.unit.clone(),
            peer: self.peer().into(),
            time: self.time,
            reason: format!("ICMP port unreachable while waiting for the answer to {what}: nothing listens at the slave's address"),
        }
    }

    fn warn(&mut self, message: String) {
        self.warnings += 1;
        if self.warnings <= WARNINGS_SHOWN {
            eprintln!(
                "warning: unit `{}` ({}): {message}",
                self.spec.unit,
                self.peer()
            );
        }
    }

    /// One datagram within `deadline`; `None` on timeout.
    fn receive_one(
        &mut self,
        deadline: Instant,
        what: PduType,
    ) -> Result<Option<Pdu>, RemoteError> {
        let now = Instant::now();
        if now >= deadline {
            return Ok(None);
        }
        self.socket
            .set_read_timeout(Some((deadline - now).max(Duration::from_micros(10))))
            .map_err(|e| self.error(format!("socket: {e}")))?;
        let length = match self.socket.recv(&mut self.receive) {
            Ok(n) => n,
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {
                return Ok(None)
            }
            Err(e) if e.kind() == ErrorKind::Interrupted => return Ok(None),
            Err(e) if e.kind() == ErrorKind::ConnectionRefused => return Err(self.gone(what)),
            Err(e) => return Err(self.error(format!("receiving: {e}"))),
        };
        match Pdu::decode(&self.receive[..length]) {
            Ok(pdu) => Ok(Some(pdu)),
            Err(e) => {
                self.stats.rejected += 1;
                self.warn(format!("discarded a datagram of {length} bytes: {e}"));
                Ok(Some(Pdu::Short {
                    kind: PduType::InfState,
                    seq: 0,
                    receiver: 0xFF,
                }))
            }
        }
    }

    /// Handles a PDU that is not the awaited response: notifications and data. Returns an error if
    /// the slave reports the Error superstate.
    fn absorb(&mut self, pdu: Pdu) -> Result<(), RemoteError> {
        match pdu {
            // The placeholder of a rejected datagram (already counted).
            Pdu::Short { receiver: 0xFF, .. } => Ok(()),
            Pdu::NtfStateChanged { sender, state_id } => {
                let Some(state) = State::from_id(state_id).filter(|_| sender == SLAVE_ID) else {
                    self.stats.rejected += 1;
                    self.warn(format!(
                        "discarded NTF_state_changed from sender {sender}, state {state_id}"
                    ));
                    return Ok(());
                };
                self.stats.notifications += 1;
                self.slave_state = state;
                if state.is_error() {
                    return Err(self.slave_error());
                }
                Ok(())
            }
            Pdu::Dat {
                kind: PduType::DatInputOutput,
                seq,
                id,
                payload,
            } => {
                if id != OUTPUT_DATA || payload.len() != 8 * self.outputs.len() {
                    self.stats.rejected += 1;
                    self.warn(format!("discarded DAT_input_output data_id {id} with {} payload bytes (expected data_id {OUTPUT_DATA}, {} bytes)", payload.len(), 8 * self.outputs.len()));
                    return Ok(());
                }
                if let Some(last) = self.last_in_seq {
                    let ahead = seq.wrapping_sub(last);
                    if ahead == 0 || ahead >= 0x8000 {
                        self.stats.stale += 1;
                        return Ok(());
                    }
                }
                self.last_in_seq = Some(seq);
                for (v, chunk) in self.outputs.iter_mut().zip(payload.chunks_exact(8)) {
                    let mut b = [0u8; 8];
                    b.copy_from_slice(chunk);
                    *v = f64::from_le_bytes(b);
                }
                self.stats.data_received += 1;
                self.fresh_outputs = true;
                Ok(())
            }
            Pdu::RspAck { .. }
            | Pdu::RspNack { .. }
            | Pdu::RspStateAck { .. }
            | Pdu::RspErrorAck { .. } => {
                self.stats.stale += 1;
                Ok(())
            }
            other => {
                self.stats.rejected += 1;
                self.warn(format!("discarded an unexpected {}", other.kind()));
                Ok(())
            }
        }
    }

    /// The slave is in the Error superstate: asks INF_error for the code (best effort).
    fn slave_error(&mut self) -> RemoteError {
        let state = self.slave_state;
        let seq = self.next_seq();
        let bytes = Pdu::Short {
            kind: PduType::InfError,
            seq,
            receiver: SLAVE_ID,
        }
        .to_bytes();
        let mut code = None;
        if self.socket.send(&bytes).is_ok() {
            let deadline = Instant::now() + self.spec.timeout;
            while let Ok(Some(pdu)) = self.receive_one(deadline, PduType::InfError) {
                if let Pdu::RspErrorAck {
                    seq: s, error_code, ..
                } = pdu
                {
                    if s == seq {
                        code = Some(error_code);
                        break;
                    }
                }
            }
        }
        let code = match code {
            Some(c) => ErrorCode::from_code(c).map_or(format!("0x{c:04X}"), |e| e.to_string()),
            None => "unknown (no RSP_error_ack)".to_owned(),
        };
        self.error(format!("the slave entered {state}: its error code is {code} (see the slave's log for the model's message)"))
    }

    /// Sends a request and waits for its RSP_ack, resending up to `retries` times.
    fn request(&mut self, pdu: Pdu) -> Result<(), RemoteError> {
        let kind = pdu.kind();
        let seq = match &pdu {
            Pdu::StcRegister { seq, .. } => *seq,
            _ => self.next_seq(),
        };
        let pdu = with_seq(pdu, seq);
        let bytes = pdu.to_bytes();
        self.stats.requests += 1;
        let started = Instant::now();
        for attempt in 0..=self.spec.retries {
            if attempt > 0 {
                self.stats.retransmissions += 1;
            }
            self.send(&bytes, kind)?;
            let deadline = Instant::now() + self.spec.timeout;
            while let Some(answer) = self.receive_one(deadline, kind)? {
                match answer {
                    Pdu::RspAck { seq: s, sender } if s == seq && sender == SLAVE_ID => {
                        self.round_trip(started);
                        self.stats.acks += 1;
                        return Ok(());
                    }
                    Pdu::RspNack {
                        seq: s,
                        sender,
                        exp_seq_id,
                        error_code,
                    } if s == seq && sender == SLAVE_ID => {
                        self.round_trip(started);
                        self.stats.nacks += 1;
                        if attempt > 0
                            && error_code == ErrorCode::InvalidSequenceId as u16
                            && exp_seq_id == seq.wrapping_add(1)
                        {
                            // The first copy was executed; its RSP_ack was lost.
                            return Ok(());
                        }
                        let code = ErrorCode::from_code(error_code)
                            .map_or(format!("0x{error_code:04X}"), |e| e.to_string());
                        return Err(self.error(format!(
                            "the slave refused {kind} (pdu_seq_id {seq}) in state {}: RSP_nack {code}",
                            self.slave_state
                        )));
                    }
                    other => self.absorb(other)?,
                }
            }
        }
        Err(self.error(format!(
            "no response to {kind} (pdu_seq_id {seq}) within {} ms ({} attempt{}): the slave is gone or the link is down",
            self.spec.timeout.as_millis(),
            self.spec.retries + 1,
            if self.spec.retries == 0 { "" } else { "s" }
        )))
    }

    fn round_trip(&mut self, started: Instant) {
        let rt = started.elapsed().as_secs_f64();
        self.stats.round_trip_sum += rt;
        self.stats.round_trip_max = self.stats.round_trip_max.max(rt);
    }

    /// Waits until the slave reports one of `states` (and, with `outputs`, sent its outputs).
    fn await_until(
        &mut self,
        states: &[State],
        outputs: bool,
        after: PduType,
    ) -> Result<(), RemoteError> {
        let deadline = Instant::now() + self.spec.timeout;
        while !states.contains(&self.slave_state) || (outputs && !self.fresh_outputs) {
            match self.receive_one(deadline, after)? {
                Some(pdu) => self.absorb(pdu)?,
                None => {
                    let names: Vec<&str> = states.iter().map(|s| s.name()).collect();
                    return Err(self.error(format!(
                        "after {after} the slave did not report {}{} within {} ms (last reported state {})",
                        names.join(" or "),
                        if outputs { " with its outputs" } else { "" },
                        self.spec.timeout.as_millis(),
                        self.slave_state
                    )));
                }
            }
        }
        Ok(())
    }

    fn await_state(&mut self, state: State, after: PduType) -> Result<(), RemoteError> {
        self.await_until(&[state], false, after)
    }

    fn stc(&mut self, kind: PduType) -> Result<(), RemoteError> {
        let pdu = Pdu::Stc {
            kind,
            seq: 0,
            receiver: SLAVE_ID,
            state_id: self.slave_state as u8,
        };
        self.request(pdu)
    }

    fn send_inputs(&mut self) -> Result<(), RemoteError> {
        if self.inputs.is_empty() {
            return Ok(());
        }
        let mut payload = Vec::with_capacity(8 * self.inputs.len());
        for v in &self.inputs {
            payload.extend_from_slice(&v.to_le_bytes());
        }
        let bytes = Pdu::Dat {
            kind: PduType::DatInputOutput,
            seq: self.out_seq,
            id: INPUT_DATA,
            payload,
        }
        .to_bytes();
        self.out_seq = self.out_seq.wrapping_add(1);
        self.stats.data_sent += 1;
        self.send(&bytes, PduType::DatInputOutput)
    }

    /// CONFIGURATION → CONFIGURED: the data layout, the network information, the parameters.
    fn configure(&mut self) -> Result<(), RemoteError> {
        self.request(Pdu::CfgTimeRes {
            seq: 0,
            receiver: SLAVE_ID,
            numerator: self.resolution.numerator,
            denominator: self.resolution.denominator,
        })?;
        let local = match self.socket.local_addr() {
            Ok(SocketAddr::V4(a)) => a,
            _ => return Err(self.error("the local socket has no IPv4 address".into())),
        };
        let data_port = self
            .spec
            .description
            .data_port
            .unwrap_or(self.spec.peer.port());
        let inputs = self.spec.inputs.clone();
        for (pos, vr) in inputs.iter().enumerate() {
            self.request(Pdu::CfgInput {
                seq: 0,
                receiver: SLAVE_ID,
                data_id: INPUT_DATA,
                pos: pos as u16,
                target_vr: *vr,
                source_data_type: DataType::Float64 as u8,
            })?;
        }
        if !inputs.is_empty() {
            self.request(Pdu::CfgScope {
                seq: 0,
                receiver: SLAVE_ID,
                data_id: INPUT_DATA,
                scope: 0,
            })?;
            self.request(Pdu::CfgNetworkInformation {
                kind: PduType::CfgSourceNetworkInformation,
                seq: 0,
                receiver: SLAVE_ID,
                id: INPUT_DATA,
                network: NetworkInformation::UdpIpv4 {
                    port: data_port,
                    ip: *self.spec.peer.ip(),
                },
            })?;
        }
        let outputs = self.spec.outputs.clone();
        for (pos, vr) in outputs.iter().enumerate() {
            self.request(Pdu::CfgOutput {
                seq: 0,
                receiver: SLAVE_ID,
                data_id: OUTPUT_DATA,
                pos: pos as u16,
                source_vr: *vr,
            })?;
        }
        if !outputs.is_empty() {
            self.request(Pdu::CfgScope {
                seq: 0,
                receiver: SLAVE_ID,
                data_id: OUTPUT_DATA,
                scope: 0,
            })?;
            self.request(Pdu::CfgSteps {
                seq: 0,
                receiver: SLAVE_ID,
                steps: 1,
                data_id: OUTPUT_DATA,
            })?;
            self.request(Pdu::CfgNetworkInformation {
                kind: PduType::CfgTargetNetworkInformation,
                seq: 0,
                receiver: SLAVE_ID,
                id: OUTPUT_DATA,
                network: NetworkInformation::UdpIpv4 {
                    port: local.port(),
                    ip: *local.ip(),
                },
            })?;
        }
        let parameters = self.spec.parameters.clone();
        for (i, (vr, data_type)) in parameters.iter().enumerate() {
            let Some(value) = self.parameter_values[i] else {
                continue;
            };
            let payload = parameter_payload(*data_type, value).map_err(|m| {
                self.error(format!(
                    "parameter `{}`: {m}",
                    self.spec.model.model_variables[i].name
                ))
            })?;
            self.request(Pdu::CfgParameter {
                seq: 0,
                receiver: SLAVE_ID,
                parameter_vr: *vr,
                source_data_type: *data_type as u8,
                payload,
            })?;
        }
        self.stc(PduType::StcPrepare)?;
        self.await_state(State::Prepared, PduType::StcPrepare)?;
        self.stc(PduType::StcConfigure)?;
        self.await_state(State::Configured, PduType::StcConfigure)?;
        self.phase = Phase::Configured;
        Ok(())
    }

    pub fn setup_experiment(&mut self, start: f64) -> Result<(), RemoteError> {
        self.time = start;
        if self.phase == Phase::Registered {
            self.configure()?;
        }
        Ok(())
    }

    /// INITIALIZING → INITIALIZED → SENDING_I → CONFIGURED: the outputs at the start.
    fn initialize(&mut self) -> Result<(), RemoteError> {
        if self.phase == Phase::Registered {
            self.configure()?;
        }
        self.send_inputs()?;
        self.stc(PduType::StcInitialize)?;
        self.await_state(State::Initialized, PduType::StcInitialize)?;
        self.fresh_outputs = self.outputs.is_empty();
        self.stc(PduType::StcSendOutputs)?;
        self.await_until(&[State::Configured], true, PduType::StcSendOutputs)?;
        self.phase = Phase::Initialized;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), RemoteError> {
        if self.phase != Phase::Initialized {
            self.initialize()?;
        }
        // CONFIGURED → SYNCHRONIZING → SYNCHRONIZED, then SYNCHRONIZED → RUNNING.
        let run = |state: State| Pdu::StcRun {
            seq: 0,
            receiver: SLAVE_ID,
            state_id: state as u8,
            time: 0,
        };
        self.request(run(self.slave_state))?;
        self.await_until(
            &[State::Synchronized, State::Running],
            false,
            PduType::StcRun,
        )?;
        if self.slave_state == State::Synchronized {
            self.request(run(State::Synchronized))?;
            self.await_state(State::Running, PduType::StcRun)?;
        }
        self.phase = Phase::Running;
        self.exchanged = false;
        Ok(())
    }

    pub fn communication_point(&mut self, time: f64, _step: f64) {
        if time != self.point_time {
            self.exchanged = false;
        }
        self.point_time = time;
        self.time = time;
    }

    /// One NRT step with the current inputs: the slave's outputs come back.
    fn step_exchange(&mut self) -> Result<(), RemoteError> {
        self.send_inputs()?;
        // The slave returns to the state of the Run superstate it left (§3.2.3.4).
        let run_state = self.slave_state;
        let pdu = Pdu::StcDoStep {
            seq: 0,
            receiver: SLAVE_ID,
            state_id: run_state as u8,
            steps: 1,
        };
        self.request(pdu)?;
        self.await_state(State::Computed, PduType::StcDoStep)?;
        self.fresh_outputs = self.outputs.is_empty();
        self.stc(PduType::StcSendOutputs)?;
        self.await_until(&[run_state], true, PduType::StcSendOutputs)?;
        self.ticks += 1;
        Ok(())
    }

    /// SRT: takes in whatever the slave sent, without waiting.
    fn drain(&mut self) -> Result<(), RemoteError> {
        self.socket
            .set_nonblocking(true)
            .map_err(|e| self.error(format!("socket: {e}")))?;
        let outcome = loop {
            match self.socket.recv(&mut self.receive) {
                Ok(n) => match Pdu::decode(&self.receive[..n]) {
                    Ok(pdu) => {
                        if let Err(e) = self.absorb(pdu) {
                            break Err(e);
                        }
                    }
                    Err(e) => {
                        self.stats.rejected += 1;
                        self.warn(format!("discarded a datagram of {n} bytes: {e}"));
                    }
                },
                Err(e) if e.kind() == ErrorKind::WouldBlock => break Ok(()),
                Err(e) if e.kind() == ErrorKind::ConnectionRefused => {
                    break Err(self.gone(PduType::DatInputOutput))
                }
                Err(e) => break Err(self.error(format!("receiving: {e}"))),
            }
        };
        let _ = self.socket.set_nonblocking(false);
        outcome
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), RemoteError> {
        let first_output = self.spec.parameters.len() + self.spec.inputs.len();
        match self.phase {
            Phase::Registered | Phase::Configured => self.initialize()?,
            Phase::Running if self.spec.mode == OpMode::Srt => self.drain()?,
            Phase::Running if self.spec.feedthrough && !self.exchanged => {
                self.step_exchange()?;
                self.exchanged = true;
            }
            _ => {}
        }
        for (value, &vr) in values.iter_mut().zip(vrs) {
            let vr = vr as usize;
            *value = if vr >= first_output {
                self.outputs[vr - first_output]
            } else if vr >= self.spec.parameters.len() {
                self.inputs[vr - self.spec.parameters.len()]
            } else {
                self.parameter_values[vr].unwrap_or(0.0)
            };
        }
        Ok(())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), RemoteError> {
        let p = self.spec.parameters.len();
        for (&vr, &value) in vrs.iter().zip(values) {
            let vr = vr as usize;
            if vr < p {
                if self.phase != Phase::Registered {
                    return Err(self.error(format!(
                        "parameter `{}` set after configuration",
                        self.spec.model.model_variables[vr].name
                    )));
                }
                self.parameter_values[vr] = Some(value);
            } else if vr < p + self.inputs.len() {
                self.inputs[vr - p] = value;
            } else {
                return Err(self.error(format!(
                    "`{}` is an output",
                    self.spec.model.model_variables[vr].name
                )));
            }
        }
        Ok(())
    }

    /// Integer parameters (carried as f64 here, exact for 32-bit values).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), RemoteError> {
        let reals: Vec<f64> = values.iter().map(|&v| f64::from(v)).collect();
        if vrs
            .iter()
            .any(|&vr| vr as usize >= self.spec.parameters.len())
        {
            return Err(self.error("only parameters of a DCP unit are Integer".into()));
        }
        self.set_real(vrs, &reals)
    }

    pub fn do_step(&mut self, time: f64, step: f64) -> Result<(), RemoteError> {
        self.time = time;
        match self.spec.mode {
            OpMode::Srt | OpMode::Hrt => self.send_inputs(),
            OpMode::Nrt => {
                // A feedthrough slave was already stepped when its outputs were read at this point.
                let pending = u64::from(self.spec.feedthrough && self.exchanged);
                let expected = self.resolution.time(self.ticks - pending);
                if time.to_bits() != expected.to_bits()
                    || step.to_bits() != self.resolution.seconds().to_bits()
                {
                    return Err(self.error(format!(
                        "do_step({time}, {step}): a DCP NRT slave steps by whole resolution intervals from {expected} s by {} s",
                        self.resolution.seconds()
                    )));
                }
                if !(self.spec.feedthrough && self.exchanged) {
                    self.step_exchange()?;
                }
                self.exchanged = false;
                Ok(())
            }
        }
    }

    pub fn terminate(&mut self) -> Result<(), RemoteError> {
        if self.phase == Phase::Deregistered {
            return Ok(());
        }
        if self.phase != Phase::Registered {
            self.stc(PduType::StcStop)?;
            self.await_state(State::Stopped, PduType::StcStop)?;
        }
        self.stc(PduType::StcDeregister)?;
        self.await_state(State::Alive, PduType::StcDeregister)?;
        self.phase = Phase::Deregistered;
        Ok(())
    }
}

impl Drop for DcpUnit {
    /// A run that ended early still releases the slave (best effort, short timeout): STC_stop
    /// where allowed, then STC_deregister.
    fn drop(&mut self) {
        if self.phase == Phase::Deregistered {
            return;
        }
        self.spec.timeout = self.spec.timeout.min(Duration::from_millis(200));
        self.spec.retries = 0;
        if !matches!(
            self.slave_state,
            State::Configuration | State::Stopped | State::ErrorResolved | State::Alive
        ) && self.stc(PduType::StcStop).is_ok()
        {
            let _ = self.await_state(State::Stopped, PduType::StcStop);
        }
        if matches!(
            self.slave_state,
            State::Configuration | State::Stopped | State::ErrorResolved
        ) && self.stc(PduType::StcDeregister).is_ok()
        {
            let _ = self.await_state(State::Alive, PduType::StcDeregister);
        }
    }
}

fn with_seq(pdu: Pdu, s: u16) -> Pdu {
    match pdu {
        Pdu::Stc {
            kind,
            receiver,
            state_id,
            ..
        } => Pdu::Stc {
            kind,
            seq: s,
            receiver,
            state_id,
        },
        Pdu::StcRun {
            receiver,
            state_id,
            time,
            ..
        } => Pdu::StcRun {
            seq: s,
            receiver,
            state_id,
            time,
        },
        Pdu::StcDoStep {
            receiver,
            state_id,
            steps,
            ..
        } => Pdu::StcDoStep {
            seq: s,
            receiver,
            state_id,
            steps,
        },
        Pdu::Short { kind, receiver, .. } => Pdu::Short {
            kind,
            seq: s,
            receiver,
        },
        Pdu::CfgTimeRes {
            receiver,
            numerator,
            denominator,
            ..
        } => Pdu::CfgTimeRes {
            seq: s,
            receiver,
            numerator,
            denominator,
        },
        Pdu::CfgSteps {
            receiver,
            steps,
            data_id,
            ..
        } => Pdu::CfgSteps {
            seq: s,
            receiver,
            steps,
            data_id,
        },
        Pdu::CfgInput {
            receiver,
            data_id,
            pos,
            target_vr,
            source_data_type,
            ..
        } => Pdu::CfgInput {
            seq: s,
            receiver,
            data_id,
            pos,
            target_vr,
            source_data_type,
        },
        Pdu::CfgOutput {
            receiver,
            data_id,
            pos,
            source_vr,
            ..
        } => Pdu::CfgOutput {
            seq: s,
            receiver,
            data_id,
            pos,
            source_vr,
        },
        Pdu::CfgNetworkInformation {
            kind,
            receiver,
            id,
            network,
            ..
        } => Pdu::CfgNetworkInformation {
            kind,
            seq: s,
            receiver,
            id,
            network,
        },
        Pdu::CfgParameter {
            receiver,
            parameter_vr,
            source_data_type,
            payload,
            ..
        } => Pdu::CfgParameter {
            seq: s,
            receiver,
            parameter_vr,
            source_data_type,
            payload,
        },
        Pdu::CfgScope {
            receiver,
            data_id,
            scope,
            ..
        } => Pdu::CfgScope {
            seq: s,
            receiver,
            data_id,
            scope,
        },
        other => other,
    }
}

/// A parameter value in its declared type's bytes (§3.1.12).
fn parameter_payload(data_type: DataType, value: f64) -> Result<Vec<u8>, String> {
    let integer = |min: f64, max: f64| -> Result<i64, String> {
        if value.fract() != 0.0 || value < min || value > max {
            Err(format!("{value} is not a {} value", data_type.element()))
        } else {
            Ok(value as i64)
        }
    };
    Ok(match data_type {
        DataType::Float64 => value.to_le_bytes().to_vec(),
        DataType::Float32 => (value as f32).to_le_bytes().to_vec(),
        DataType::Int8 => (integer(-128.0, 127.0)? as i8).to_le_bytes().to_vec(),
        DataType::Int16 => (integer(-32768.0, 32767.0)? as i16).to_le_bytes().to_vec(),
        DataType::Int32 => (integer(f64::from(i32::MIN), f64::from(i32::MAX))? as i32)
            .to_le_bytes()
            .to_vec(),
        DataType::Uint8 => (integer(0.0, 255.0)? as u8).to_le_bytes().to_vec(),
        DataType::Uint16 => (integer(0.0, 65535.0)? as u16).to_le_bytes().to_vec(),
        other => return Err(format!("{} parameters are not supported", other.element())),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn description() -> SlaveDescription {
        SlaveDescription {
            name: "s".into(),
            uuid: [1; 16],
            description: None,
            generation_tool: None,
            op_modes: vec![OpMode::Nrt],
            resolution: Resolution {
                numerator: 1,
                denominator: 1000,
            },
            resolution_fixed: false,
            control_host: None,
            control_port: None,
            data_port: None,
            variables: vec![
                dcp::description::Variable {
                    name: "u".into(),
                    value_reference: 5,
                    description: None,
                    causality: DcpCausality::Input,
                    data_type: DataType::Float64,
                    start: Some("0.5".into()),
                    depends_on: vec![],
                },
                dcp::description::Variable {
                    name: "y".into(),
                    value_reference: 6,
                    description: None,
                    causality: DcpCausality::Output,
                    data_type: DataType::Float64,
                    start: None,
                    depends_on: vec![5],
                },
                dcp::description::Variable {
                    name: "n".into(),
                    value_reference: 7,
                    description: None,
                    causality: DcpCausality::Parameter,
                    data_type: DataType::Int32,
                    start: Some("2".into()),
                    depends_on: vec![],
                },
            ],
        }
    }

    /// Parses a scenario with unit `s` whose table is `table`, the description beside it.
    fn spec(table: &str) -> Result<DcpSpec, ScenarioError> {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("s.dcpx"), description().to_xml()).unwrap();
        let path = dir.path().join("x.toml");
        let text = format!("[units.s]\n{table}\n");
        let scenario = Scenario::parse(&path, &text)?;
        DcpSpec::from_scenario(&scenario, "s", &scenario.file.units["s"])
    }

    #[test]
    fn the_interface_comes_from_the_description() {
        let standard =
            spec("[units.s.dcp]\npeer = \"127.0.0.1:4000\"\ndescription = \"s.dcpx\"").unwrap();
        let model = standard.model_description();
        if let Err(violations) = model.validate() {
            panic!("{violations:?}");
        }
        let names: Vec<&str> = model
            .model_variables
            .iter()
            .map(|v| v.name.as_str())
            .collect();
        assert_eq!(names, ["n", "u", "y"]);
        assert!(matches!(
            model.model_variables[0].kind,
            VariableKind::Integer(_)
        ));
        // The spec's reading: y after do_step from t_k is y(t_k + h), computed with u(t_k), so at a
        // communication point it depends on no input of that point.
        assert_eq!(model.model_structure.outputs[0].dependencies, Some(vec![]));
        assert!(!standard.feedthrough);
        assert_eq!(standard.mode, OpMode::Nrt);
        // Lockstep: y depends on u (index 2, 1-based) in the interface's ModelStructure.
        let lockstep = spec(
            "[units.s.dcp]\npeer = \"127.0.0.1:4000\"\ndescription = \"s.dcpx\"\noutputs = \"before-step\"",
        )
        .unwrap();
        let model = lockstep.model_description();
        assert_eq!(model.model_structure.outputs[0].dependencies, Some(vec![2]));
        assert!(lockstep.feedthrough);
    }

    #[test]
    fn bad_tables_name_the_key() {
        let cases = [
            ("[units.s.dcp]\npeer = \"127.0.0.1:4000\"\ndescription = \"s.dcpx\"\nmode = \"HRT\"", "units.s.dcp.mode"),
            ("[units.s.dcp]\npeer = \"127.0.0.1:4000\"\ndescription = \"s.dcpx\"\nmode = \"SRT\"", "units.s.dcp.mode"),
            ("[units.s.dcp]\npeer = \"127.0.0.1:4000\"\ndescription = \"missing.dcpx\"", "units.s.dcp.description"),
            ("[units.s.dcp]\npeer = \"[::1]:4000\"\ndescription = \"s.dcpx\"", "units.s.dcp.peer"),
            ("[units.s.dcp]\npeer = \"127.0.0.1:0\"\ndescription = \"s.dcpx\"", "units.s.dcp.peer"),
            ("[units.s.dcp]\npeer = \"127.0.0.1:4000\"\ndescription = \"s.dcpx\"\ntimeout = 0", "units.s.dcp.timeout"),
            ("[units.s.dcp]\npeer = \"127.0.0.1:4000\"\ndescription = \"s.dcpx\"\noutputs = \"before\"", "units.s.dcp.outputs"),
            ("fmu = \"a.fmu\"\n[units.s.dcp]\npeer = \"127.0.0.1:4000\"\ndescription = \"s.dcpx\"", "units.s"),
        ];
        for (table, key) in cases {
            let error = spec(table).unwrap_err();
            assert_eq!(error.key, key, "{table}: {error}");
        }
    }

    #[test]
    fn nrt_needs_exact_times() {
        let spec =
            spec("[units.s.dcp]\npeer = \"127.0.0.1:4000\"\ndescription = \"s.dcpx\"").unwrap();
        for (start, stop, step, what) in [
            (0.0, 1.0, 1.0 / 3.0, "exact resolution"),
            (1.0, 2.0, 0.01, "start_time"),
            (0.0, 1.005, 0.01, "whole number of steps"),
        ] {
            let error = DcpUnit::connect(spec.clone(), start, stop, step)
                .err()
                .unwrap()
                .to_string();
            assert!(error.contains(what), "{error}");
        }
    }
}
