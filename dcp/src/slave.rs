//! A DCP slave's protocol engine, independent of the socket and of the model behind it.
//!
//! [`Slave::handle`] takes one received datagram and returns the PDUs to send (RSP, NTF, DAT);
//! [`Slave::tick`] runs the real-time (SRT) steps that are due. Every datagram is checked in the
//! order of Table 107 (requests) and Table 109 (data):
//!
//! 1. type identifier and receiver: unknown types, PDUs a slave never receives (RSP, NTF), fewer
//!    than 4 bytes, a receiver that is not this slave, or a sender that is not the registered
//!    master (§4.2.1: its address is fixed at STC_register) — dropped silently, counted;
//! 2. sequence id (§3.4.1.1: the last valid `pdu_seq_id` + 1) — RSP_nack INVALID_SEQUENCE_ID with
//!    `exp_seq_id`; a retransmitted request therefore gets a NACK whose `exp_seq_id` is its own
//!    sequence + 1, which tells the master it was executed;
//! 3. support — NOT_SUPPORTED_PDU (logging, tunable parameters);
//! 4. length — INVALID_LENGTH;
//! 5. state (Table 63) — PROTOCOL_ERROR_PDU_NOT_ALLOWED_IN_THIS_STATE;
//! 6. semantics (Tables 110–131), e.g. INVALID_STATE_ID, INVALID_UUID, INVALID_STEPS.
//!
//! Data PDUs that fail a check are dropped (Table 109), counted. A request that passed the
//! sequence check consumes its sequence number even if it is refused later (the master counts on
//! it: the next request carries the next number).
//!
//! A state change is acknowledged (RSP_ack), performed, and each state entered is reported with
//! NTF_state_changed (§3.4.3). When the model fails, the slave goes to ERRORHANDLING, stops the
//! model, and goes to ERRORRESOLVED (§3.4.10); INF_error then answers with the error code.

// 22 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::collections::{BTreeMap, HashMap};
use std::net::{SocketAddr, SocketAddrV4};
use std::time::{Duration, Instant};

use crate::pdu::{
    DataType, ErrorCode, Family, NetworkInformation, OpMode, Pdu, PduType, RequestHeader,
};
use crate::state::{reception, Reception, State};
use crate::time::Resolution;

/// A parameter value received with CFG_parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i64),
}

/// What the slave runs: an FMU, a test double, hardware. Inputs and outputs are Float64; errors are
/// texts (the slave reports PROTOCOL_ERROR_GENERIC and keeps the text for its log).
pub trait Model {
    /// CONFIGURING: a fresh model with these parameters (value reference, value).
    fn configure(&mut self, parameters: &[(u64, Value)]) -> Result<(), String>;
    /// INITIALIZING: enter initialisation at simulation time 0 with these inputs.
    fn initialize(&mut self, inputs: &[u64], values: &[f64]) -> Result<(), String>;
    fn set_inputs(&mut self, inputs: &[u64], values: &[f64]) -> Result<(), String>;
    fn get_outputs(&mut self, outputs: &[u64], values: &mut [f64]) -> Result<(), String>;
    /// STC_run: leave initialisation.
    fn run(&mut self) -> Result<(), String>;
    /// Advance over [time, time + step).
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String>;
    /// STOPPING (or the stopping routine of ERRORHANDLING).
    fn stop(&mut self);
}

/// The slave's fixed side: what its description declares.
#[derive(Debug, Clone)]
pub struct SlaveConfig {
    pub uuid: [u8; 16],
    pub op_modes: Vec<OpMode>,
    /// Float64 inputs, outputs (value references), parameters (value reference, declared type).
    pub inputs: Vec<u64>,
    pub input_starts: Vec<f64>,
    pub outputs: Vec<u64>,
    pub parameters: Vec<(u64, DataType)>,
    /// What the outputs sent after STC_do_step are (see [`Outputs`]).
    pub outputs_after: Outputs,
    /// The resolution used when the master sends no CFG_time_res.
    pub default_resolution: Resolution,
    /// The UDP port DAT_input_output is received on (the slave description's AvailablePort).
    pub data_port: u16,
}

/// When, in an NRT step, the outputs the slave sends in SENDING_D are read.
///
/// The spec's reading (§3.2.4.13–14, Table 26: in COMPUTING "the virtual simulation time is
/// incremented", and COMPUTED holds "the computation results"): after STC_do_step from t_k the
/// outputs are those at t_k + h, computed with the most recent inputs — for every slave, with or
/// without direct feedthrough. A generic master (DCPLib's) takes them as the values at t_k + h.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Outputs {
    /// The standard: set the inputs, advance over [t_k, t_k + h), read the outputs at t_k + h.
    #[default]
    AfterStep,
    /// Lockstep for a direct-feedthrough slave (HILP's "mode 1"): set the inputs of t_k, read the
    /// outputs y(t_k), then advance. A master that reads y(t_k) for u(t_k) in the same
    /// communication point (fmu-master with `outputs = "before_step"`) gets exactly the values
    /// of an in-process run; a generic master sees them one step late.
    BeforeStep,
}

/// One PDU to send.
#[derive(Debug, Clone, PartialEq)]
pub struct Outgoing {
    pub to: SocketAddr,
    pub bytes: Vec<u8>,
}

/// What the slave saw and refused.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Counters {
    pub datagrams: u64,
    /// Dropped silently (Table 107/108 order 1): unknown type, too short, responses and
    /// notifications, wrong receiver, not from the registered master.
    pub dropped: u64,
    /// RSP_nack sent, per error code.
    pub nacks: BTreeMap<u16, u64>,
    pub data_received: u64,
    /// Data PDUs dropped (Table 109): unknown data_id, wrong length, old or repeated sequence,
    /// not allowed in the state.
    pub data_dropped: u64,
    /// Data PDUs received in a state that does not consider them (Table 63 note 4).
    pub data_ignored: u64,
    pub steps: u64,
    /// Real-time steps that started later than their due time by more than one step.
    pub overruns: u64,
    pub sessions: u64,
}

impl Counters {
    pub fn nacks_total(&self) -> u64 {
        self.nacks.values().sum()
    }
}

impl std::fmt::Display for Counters {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} datagrams, {} sessions, {} steps, {} dropped, {} RSP_nack",
            self.datagrams,
            self.sessions,
            self.steps,
            self.dropped,
            self.nacks_total()
        )?;
        if !self.nacks.is_empty() {
            let list: Vec<String> = self
                .nacks
                .iter()
                .map(|(code, n)| match ErrorCode::from_code(*code) {
                    Some(e) => format!("{n} {}", e.name()),
                    None => format!("{n} 0x{code:04X}"),
                })
                .collect();
            write!(f, " ({})", list.join(", "))?;
        }
        write!(
            f,
            ", {} DAT received, {} DAT dropped, {} DAT ignored",
            self.data_received, self.data_dropped, self.data_ignored
        )?;
        if self.overruns > 0 {
            write!(f, ", {} real-time overruns", self.overruns)?;
        }
        Ok(())
    }
}

/// The configuration received in CONFIGURATION (cleared by CFG_clear, STC_reset, STC_deregister).
#[derive(Debug, Clone, Default)]
struct Configuration {
    resolution: Option<Resolution>,
    /// data_id → (pos, input index).
    inputs: HashMap<u16, Vec<(u16, usize)>>,
    /// data_id → (pos, output index).
    outputs: HashMap<u16, Vec<(u16, usize)>>,
    steps: HashMap<u16, u32>,
    scope: HashMap<u16, u8>,
    sources: HashMap<u16, SocketAddrV4>,
    targets: HashMap<u16, Vec<SocketAddrV4>>,
    parameters: Vec<(u64, Value)>,
}

/// The run-time data layout, fixed at STC_prepare: per data_id, the value indices in `pos` order.
#[derive(Debug, Clone, Default)]
struct Layout {
    inputs: Vec<(u16, Vec<usize>)>,
    outputs: Vec<(u16, Vec<usize>, Vec<SocketAddrV4>, u8)>,
}

/// Scope values (Table 102).
const SCOPE_ALL: u8 = 0x0;
const SCOPE_INITIALIZATION: u8 = 0x1;
const SCOPE_RUN: u8 = 0x2;

pub struct Slave {
    config: SlaveConfig,
    state: State,
    mode: OpMode,
    id: u8,
    master: Option<SocketAddr>,
    last_seq: u16,
    configuration: Configuration,
    layout: Layout,
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    last_data_seq: HashMap<u16, u16>,
    out_seq: HashMap<u16, u16>,
    /// Resolution intervals elapsed since the run started.
    ticks: u64,
    /// The state of the Run superstate the last STC_do_step left, re-entered after SENDING_D.
    run_state: State,
    error: ErrorCode,
    /// The model's last error text.
    pub last_error: Option<String>,
    /// SRT: when the run started and the step.
    realtime: Option<(Instant, Duration, u32)>,
    pub counters: Counters,
}

fn nack(seq: u16, sender: u8, exp_seq_id: u16, code: ErrorCode) -> Pdu {
    Pdu::RspNack {
        seq,
        sender,
        exp_seq_id,
        error_code: code as u16,
    }
}

impl Slave {
    pub fn new(config: SlaveConfig) -> Slave {
        let inputs = config.input_starts.clone();
        let outputs = vec![0.0; config.outputs.len()];
        Slave {
            config,
            state: State::Alive,
            mode: OpMode::Nrt,
            id: 0,
            master: None,
            last_seq: 0,
            configuration: Configuration::default(),
            layout: Layout::default(),
            inputs,
            outputs,
            last_data_seq: HashMap::new(),
            out_seq: HashMap::new(),
            ticks: 0,
            run_state: State::Running,
            error: ErrorCode::None,
            last_error: None,
            realtime: None,
            counters: Counters::default(),
        }
    }

    pub fn state(&self) -> State {
        self.state
    }

    pub fn op_mode(&self) -> OpMode {
        self.mode
    }

    pub fn master(&self) -> Option<SocketAddr> {
        self.master
    }

    /// When the next real-time step is due (SRT in the Run superstate), for the caller's receive timeout.
    pub fn next_due(&self) -> Option<Instant> {
        match (self.state, self.realtime) {
            (state, Some((start, step, _))) if state.is_run() => {
                Some(start + step * self.ticks_in_steps() as u32)
            }
            _ => None,
        }
    }

    fn ticks_in_steps(&self) -> u64 {
        match self.realtime {
            Some((_, _, steps)) if steps > 0 => self.ticks / u64::from(steps),
            _ => 0,
        }
    }

    /// Handles one datagram from `from`, with `model` behind the slave.
    pub fn handle(
        &mut self,
        bytes: &[u8],
        from: SocketAddr,
        model: &mut dyn Model,
    ) -> Vec<Outgoing> {
        self.counters.datagrams += 1;
        let mut out = Vec::new();
        match bytes.first().and_then(|&id| PduType::from_id(id)) {
            Some(kind) if kind.family() == Family::Data => {
                self.data(bytes, from);
                return out;
            }
            Some(kind) if kind.family() == Family::Request => {}
            _ => {
                self.counters.dropped += 1;
                return out;
            }
        }
        let Some(header) = RequestHeader::peek(bytes) else {
            self.counters.dropped += 1;
            return out;
        };
        // 1. Receiver, and the registered master's address.
        let registered = self.state != State::Alive;
        if registered {
            if header.receiver != self.id || self.master != Some(from) {
                self.counters.dropped += 1;
                return out;
            }
        } else if header.receiver == crate::MASTER_ID {
            self.counters.dropped += 1;
            return out;
        }
        let sender = if registered { self.id } else { header.receiver };
        let mut reply = |slave: &mut Slave, pdu: Pdu| {
            if let Pdu::RspNack { error_code, .. } = pdu {
                *slave.counters.nacks.entry(error_code).or_insert(0) += 1;
            }
            out.push(Outgoing {
                to: from,
                bytes: pdu.to_bytes(),
            });
        };
        // 2. Sequence.
        if registered {
            let expected = self.last_seq.wrapping_add(1);
            if header.seq != expected {
                reply(
                    self,
                    nack(header.seq, sender, expected, ErrorCode::InvalidSequenceId),
                );
                return out;
            }
            self.last_seq = header.seq;
        }
        let exp = header.seq.wrapping_add(1);
        // 3. Support.
        if matches!(
            header.kind,
            PduType::CfgTunableParameter
                | PduType::CfgParamNetworkInformation
                | PduType::CfgLogging
                | PduType::InfLog
        ) {
            reply(
                self,
                nack(header.seq, sender, exp, ErrorCode::NotSupportedPdu),
            );
            return out;
        }
        // 4. Length.
        let pdu = match Pdu::decode(bytes) {
            Ok(pdu) => pdu,
            Err(_) => {
                reply(
                    self,
                    nack(header.seq, sender, exp, ErrorCode::InvalidLength),
                );
                return out;
            }
        };
        // 5. State.
        if reception(header.kind, self.state, self.mode) != Reception::Process {
            reply(
                self,
                nack(
                    header.seq,
                    sender,
                    exp,
                    ErrorCode::ProtocolErrorPduNotAllowedInThisState,
                ),
            );
            return out;
        }
        // 6. Semantics, then the action.
        match self.semantics(&pdu) {
            Err(code) => reply(self, nack(header.seq, sender, exp, code)),
            Ok(()) => {
                match pdu {
                    Pdu::Short {
                        kind: PduType::InfState,
                        ..
                    } => reply(
                        self,
                        Pdu::RspStateAck {
                            seq: header.seq,
                            sender,
                            state_id: self.state as u8,
                        },
                    ),
                    Pdu::Short {
                        kind: PduType::InfError,
                        ..
                    } => reply(
                        self,
                        Pdu::RspErrorAck {
                            seq: header.seq,
                            sender,
                            error_code: self.error as u16,
                        },
                    ),
                    _ => reply(
                        self,
                        Pdu::RspAck {
                            seq: header.seq,
                            sender,
                        },
                    ),
                }
                self.act(pdu, from, model, &mut out);
            }
        }
        out
    }

    /// Table 110–131 checks of an accepted PDU in the current state.
    fn semantics(&self, pdu: &Pdu) -> Result<(), ErrorCode> {
        let state_id = |id: u8| {
            if id == self.state as u8 {
                Ok(())
            } else {
                Err(ErrorCode::InvalidStateId)
            }
        };
        match pdu {
            Pdu::StcRegister {
                state_id: s,
                slave_uuid,
                op_mode,
                major_version,
                minor_version,
                ..
            } => {
                state_id(*s)?;
                if *slave_uuid != self.config.uuid {
                    return Err(ErrorCode::InvalidUuid);
                }
                match OpMode::from_id(*op_mode) {
                    Some(m) if self.config.op_modes.contains(&m) => {}
                    _ => return Err(ErrorCode::InvalidOpMode),
                }
                if *major_version != crate::MAJOR_VERSION {
                    return Err(ErrorCode::InvalidMajorVersion);
                }
                if *minor_version != crate::MINOR_VERSION {
                    return Err(ErrorCode::InvalidMinorVersion);
                }
                Ok(())
            }
            Pdu::Stc {
                kind, state_id: s, ..
            } => {
                state_id(*s)?;
                if *kind == PduType::StcPrepare {
                    self.complete()?;
                }
                Ok(())
            }
            Pdu::StcRun {
                state_id: s, time, ..
            } => {
                state_id(*s)?;
                if self.mode != OpMode::Nrt && *time != 0 && *time < unix_now() {
                    return Err(ErrorCode::InvalidStartTime);
                }
                Ok(())
            }
            Pdu::StcDoStep {
                state_id: s, steps, ..
            } => {
                state_id(*s)?;
                if *steps == 0 {
                    return Err(ErrorCode::InvalidSteps);
                }
                Ok(())
            }
            Pdu::CfgTimeRes {
                numerator,
                denominator,
                ..
            } => {
                if *numerator == 0 || *denominator == 0 {
                    Err(ErrorCode::InvalidTimeResolution)
                } else {
                    Ok(())
                }
            }
            Pdu::CfgSteps { steps, .. } => {
                if *steps == 0 {
                    Err(ErrorCode::InvalidSteps)
                } else {
                    Ok(())
                }
            }
            Pdu::CfgInput {
                target_vr,
                source_data_type,
                ..
            } => {
                if !self.config.inputs.contains(target_vr) {
                    return Err(ErrorCode::InvalidValueReference);
                }
                if *source_data_type != DataType::Float64 as u8 {
                    return Err(ErrorCode::InvalidSourceDataType);
                }
                Ok(())
            }
            Pdu::CfgOutput { source_vr, .. } => {
                if self.config.outputs.contains(source_vr) {
                    Ok(())
                } else {
                    Err(ErrorCode::InvalidValueReference)
                }
            }
            Pdu::CfgNetworkInformation { kind, network, .. } => match network {
                NetworkInformation::Other { .. } => Err(ErrorCode::InvalidTransportProtocol),
                NetworkInformation::UdpIpv4 { port, .. } => {
                    if *kind == PduType::CfgSourceNetworkInformation
                        && *port != self.config.data_port
                    {
                        // The slave receives data on the port its description offers, only.
                        Err(ErrorCode::InvalidNetworkInformation)
                    } else if *port == 0 {
                        Err(ErrorCode::InvalidNetworkInformation)
                    } else {
                        Ok(())
                    }
                }
            },
            Pdu::CfgParameter {
                parameter_vr,
                source_data_type,
                payload,
                ..
            } => {
                let Some((_, declared)) = self
                    .config
                    .parameters
                    .iter()
                    .find(|(vr, _)| vr == parameter_vr)
                else {
                    return Err(ErrorCode::InvalidValueReference);
                };
                if *source_data_type != *declared as u8 {
                    return Err(ErrorCode::InvalidSourceDataType);
                }
                if Some(payload.len()) != declared.size() {
                    return Err(ErrorCode::InvalidPayload);
                }
                Ok(())
            }
            Pdu::CfgScope { scope, .. } => {
                if *scope <= SCOPE_RUN {
                    Ok(())
                } else {
                    Err(ErrorCode::InvalidScope)
                }
            }
            _ => Ok(()),
        }
    }

    /// Table 112: the configuration is complete enough to prepare.
    fn complete(&self) -> Result<(), ErrorCode> {
        let c = &self.configuration;
        let gap_free = |entries: &Vec<(u16, usize)>| {
            let mut positions: Vec<u16> = entries.iter().map(|e| e.0).collect();
            positions.sort_unstable();
            positions.iter().enumerate().all(|(i, &p)| p as usize == i)
        };
        if !c.inputs.values().all(gap_free) {
            return Err(ErrorCode::IncompleteConfigGapInputPos);
        }
        if !c.outputs.values().all(gap_free) {
            return Err(ErrorCode::IncompleteConfigGapOutputPos);
        }
        if c.inputs.keys().any(|id| !c.sources.contains_key(id)) {
            return Err(ErrorCode::IncompleteConfigNwInfoInput);
        }
        if c.outputs.keys().any(|id| !c.targets.contains_key(id)) {
            return Err(ErrorCode::IncompleteConfigNwInfoOutput);
        }
        if self.mode != OpMode::Nrt && c.outputs.keys().any(|id| !c.steps.contains_key(id)) {
            return Err(ErrorCode::IncompleteConfigSteps);
        }
        if c.inputs
            .keys()
            .chain(c.outputs.keys())
            .any(|id| !c.scope.contains_key(id))
        {
            return Err(ErrorCode::IncompleteConfigScope);
        }
        let size: usize = c
            .outputs
            .values()
            .map(|e| 5 + 8 * e.len())
            .max()
            .unwrap_or(0);
        if size > crate::MAX_PDU_SIZE {
            return Err(ErrorCode::NotSupportedPduSize);
        }
        Ok(())
    }

    fn enter(&mut self, state: State, out: &mut Vec<Outgoing>) {
        self.state = state;
        if let Some(master) = self.master {
            out.push(Outgoing {
                to: master,
                bytes: Pdu::NtfStateChanged {
                    sender: self.id,
                    state_id: state as u8,
                }
                .to_bytes(),
            });
        }
    }

    fn fail(&mut self, message: String, model: &mut dyn Model, out: &mut Vec<Outgoing>) {
        self.error = ErrorCode::ProtocolErrorGeneric;
        self.last_error = Some(message);
        self.enter(State::ErrorHandling, out);
        model.stop();
        self.realtime = None;
        self.enter(State::ErrorResolved, out);
    }

    fn act(&mut self, pdu: Pdu, from: SocketAddr, model: &mut dyn Model, out: &mut Vec<Outgoing>) {
        let c = &mut self.configuration;
        match pdu {
            Pdu::StcRegister {
                seq,
                receiver,
                op_mode,
                ..
            } => {
                self.id = receiver;
                self.master = Some(from);
                self.last_seq = seq;
                self.mode = OpMode::from_id(op_mode).unwrap_or(OpMode::Nrt);
                self.configuration = Configuration::default();
                self.error = ErrorCode::None;
                self.counters.sessions += 1;
                self.enter(State::Configuration, out);
            }
            Pdu::Stc { kind, .. } => match kind {
                PduType::StcDeregister => {
                    self.enter(State::Alive, out);
                    self.master = None;
                    self.configuration = Configuration::default();
                }
                PduType::StcReset => {
                    self.configuration = Configuration::default();
                    self.error = ErrorCode::None;
                    self.enter(State::Configuration, out);
                }
                PduType::StcPrepare => {
                    self.enter(State::Preparing, out);
                    self.prepare();
                    self.enter(State::Prepared, out);
                }
                PduType::StcConfigure => {
                    self.enter(State::Configuring, out);
                    let parameters = self.configuration.parameters.clone();
                    match model.configure(&parameters) {
                        Ok(()) => self.enter(State::Configured, out),
                        Err(e) => self.fail(e, model, out),
                    }
                }
                PduType::StcInitialize => {
                    self.enter(State::Initializing, out);
                    let outcome = model
                        .initialize(&self.config.inputs, &self.inputs)
                        .and_then(|()| model.get_outputs(&self.config.outputs, &mut self.outputs));
                    match outcome {
                        Ok(()) => self.enter(State::Initialized, out),
                        Err(e) => self.fail(e, model, out),
                    }
                }
                PduType::StcSendOutputs => {
                    if self.state == State::Initialized {
                        self.enter(State::SendingI, out);
                        self.send_outputs(SCOPE_INITIALIZATION, out);
                        self.enter(State::Configured, out);
                    } else {
                        self.enter(State::SendingD, out);
                        self.send_outputs(SCOPE_RUN, out);
                        // Back to the state of the Run superstate the step left (§3.2.3.4, History).
                        self.enter(self.run_state, out);
                    }
                }
                PduType::StcStop => {
                    self.enter(State::Stopping, out);
                    model.stop();
                    self.realtime = None;
                    self.enter(State::Stopped, out);
                }
                _ => {}
            },
            // CONFIGURED → SYNCHRONIZING (Table 52), and at once SYNCHRONIZED (Table 53: an FMU has
            // no transient to wait out); a second STC_run in SYNCHRONIZED → RUNNING (§3.3.7.6).
            Pdu::StcRun { .. } if self.state == State::Synchronized => {
                self.enter(State::Running, out);
            }
            Pdu::StcRun { time, .. } => match model.run() {
                Ok(()) => {
                    self.ticks = 0;
                    if self.mode != OpMode::Nrt {
                        let steps = self
                            .layout
                            .outputs
                            .first()
                            .and_then(|(id, ..)| self.configuration.steps.get(id).copied())
                            .unwrap_or(1);
                        let resolution = self.resolution();
                        let step = Duration::from_secs_f64(resolution.seconds() * f64::from(steps));
                        let delay = if time > 0 {
                            Duration::from_secs((time - unix_now()).max(0) as u64)
                        } else {
                            Duration::ZERO
                        };
                        self.realtime = Some((Instant::now() + delay, step, steps));
                    }
                    self.enter(State::Synchronizing, out);
                    self.enter(State::Synchronized, out);
                }
                Err(e) => self.fail(e, model, out),
            },
            Pdu::StcDoStep { steps, .. } => {
                self.run_state = self.state;
                self.enter(State::Computing, out);
                match self.compute(steps, model) {
                    Ok(()) => self.enter(State::Computed, out),
                    Err(e) => self.fail(e, model, out),
                }
            }
            Pdu::CfgTimeRes {
                numerator,
                denominator,
                ..
            } => {
                c.resolution = Some(Resolution {
                    numerator,
                    denominator,
                })
            }
            Pdu::CfgSteps { steps, data_id, .. } => {
                c.steps.insert(data_id, steps);
            }
            Pdu::CfgInput {
                data_id,
                pos,
                target_vr,
                ..
            } => {
                let index = self.config.inputs.iter().position(|v| *v == target_vr);
                if let Some(index) = index {
                    let entries = c.inputs.entry(data_id).or_default();
                    entries.retain(|e| e.0 != pos);
                    entries.push((pos, index));
                }
            }
            Pdu::CfgOutput {
                data_id,
                pos,
                source_vr,
                ..
            } => {
                let index = self.config.outputs.iter().position(|v| *v == source_vr);
                if let Some(index) = index {
                    let entries = c.outputs.entry(data_id).or_default();
                    entries.retain(|e| e.0 != pos);
                    entries.push((pos, index));
                }
            }
            Pdu::Short {
                kind: PduType::CfgClear,
                ..
            } => self.configuration = Configuration::default(),
            Pdu::CfgNetworkInformation {
                kind,
                id,
                network: NetworkInformation::UdpIpv4 { port, ip },
                ..
            } => {
                let address = SocketAddrV4::new(ip, port);
                if kind == PduType::CfgSourceNetworkInformation {
                    c.sources.insert(id, address);
                } else {
                    let targets = c.targets.entry(id).or_default();
                    if !targets.contains(&address) {
                        targets.push(address);
                    }
                }
            }
            Pdu::CfgParameter {
                parameter_vr,
                source_data_type,
                payload,
                ..
            } => {
                if let Some(value) =
                    DataType::from_id(source_data_type).and_then(|t| parameter_value(t, &payload))
                {
                    c.parameters.retain(|(vr, _)| *vr != parameter_vr);
                    c.parameters.push((parameter_vr, value));
                }
            }
            Pdu::CfgScope { data_id, scope, .. } => {
                c.scope.insert(data_id, scope);
            }
            _ => {}
        }
    }

    fn resolution(&self) -> Resolution {
        self.configuration
            .resolution
            .unwrap_or(self.config.default_resolution)
    }

    /// PREPARING: fix the data layout.
    fn prepare(&mut self) {
        let c = &self.configuration;
        let sorted = |entries: &Vec<(u16, usize)>| {
            let mut e = entries.clone();
            e.sort_unstable();
            e.into_iter().map(|(_, i)| i).collect::<Vec<_>>()
        };
        let mut inputs: Vec<(u16, Vec<usize>)> =
            c.inputs.iter().map(|(id, e)| (*id, sorted(e))).collect();
        inputs.sort_by_key(|e| e.0);
        let mut outputs: Vec<_> = c
            .outputs
            .iter()
            .map(|(id, e)| {
                (
                    *id,
                    sorted(e),
                    c.targets.get(id).cloned().unwrap_or_default(),
                    c.scope.get(id).copied().unwrap_or(SCOPE_ALL),
                )
            })
            .collect();
        outputs.sort_by_key(|e| e.0);
        self.layout = Layout { inputs, outputs };
        self.last_data_seq.clear();
        self.out_seq.clear();
        self.inputs = self.config.input_starts.clone();
    }

    /// COMPUTING (NRT): one step of `steps` resolution intervals with the latest inputs.
    fn compute(&mut self, steps: u32, model: &mut dyn Model) -> Result<(), String> {
        let resolution = self.resolution();
        let time = resolution.time(self.ticks);
        let step = resolution.seconds() * f64::from(steps);
        model.set_inputs(&self.config.inputs, &self.inputs)?;
        match self.config.outputs_after {
            Outputs::BeforeStep => {
                model.get_outputs(&self.config.outputs, &mut self.outputs)?;
                model.do_step(time, step)?;
            }
            Outputs::AfterStep => {
                model.do_step(time, step)?;
                model.get_outputs(&self.config.outputs, &mut self.outputs)?;
            }
        }
        self.ticks += u64::from(steps);
        self.counters.steps += 1;
        Ok(())
    }

    /// DAT_input_output for every output data_id whose scope includes `scope`.
    fn send_outputs(&mut self, scope: u8, out: &mut Vec<Outgoing>) {
        for (id, indices, targets, data_scope) in &self.layout.outputs {
            if *data_scope != SCOPE_ALL && *data_scope != scope {
                continue;
            }
            let seq = self.out_seq.entry(*id).or_insert(0);
            let mut payload = Vec::with_capacity(8 * indices.len());
            for &i in indices {
                payload.extend_from_slice(&self.outputs[i].to_le_bytes());
            }
            let bytes = Pdu::Dat {
                kind: PduType::DatInputOutput,
                seq: *seq,
                id: *id,
                payload,
            }
            .to_bytes();
            *seq = seq.wrapping_add(1);
            for target in targets {
                out.push(Outgoing {
                    to: SocketAddr::V4(*target),
                    bytes: bytes.clone(),
                });
            }
        }
    }

    /// A data PDU (Table 109): dropped unless its data_id, length, sequence and state fit.
    fn data(&mut self, bytes: &[u8], from: SocketAddr) {
        if self.master.is_some_and(|m| m.ip() != from.ip()) {
            self.counters.data_dropped += 1;
            return;
        }
        let Ok(Pdu::Dat {
            kind: PduType::DatInputOutput,
            seq,
            id,
            payload,
        }) = Pdu::decode(bytes)
        else {
            self.counters.data_dropped += 1;
            return;
        };
        let Some((_, indices)) = self.layout.inputs.iter().find(|(d, _)| *d == id) else {
            self.counters.data_dropped += 1;
            return;
        };
        if payload.len() != 8 * indices.len() {
            self.counters.data_dropped += 1;
            return;
        }
        if let Some(last) = self.last_data_seq.get(&id) {
            // Newer means ahead by less than half the number space (wrapping, §3.4.1).
            let ahead = seq.wrapping_sub(*last);
            if ahead == 0 || ahead >= 0x8000 {
                self.counters.data_dropped += 1;
                return;
            }
        }
        match reception(PduType::DatInputOutput, self.state, self.mode) {
            Reception::NotAllowed => {
                self.counters.data_dropped += 1;
                return;
            }
            Reception::Ignore => {
                self.counters.data_ignored += 1;
                return;
            }
            Reception::Process => {}
        }
        self.last_data_seq.insert(id, seq);
        self.counters.data_received += 1;
        for (chunk, &i) in payload.chunks_exact(8).zip(indices.iter()) {
            let mut b = [0u8; 8];
            b.copy_from_slice(chunk);
            self.inputs[i] = f64::from_le_bytes(b);
        }
    }

    /// SRT in the Run superstate: performs the step that is due at `now`, if any, and sends the outputs.
    pub fn tick(&mut self, now: Instant, model: &mut dyn Model) -> Vec<Outgoing> {
        let mut out = Vec::new();
        let Some((start, step, steps)) = self.realtime else {
            return out;
        };
        if !self.state.is_run() {
            return out;
        }
        let k = self.ticks_in_steps();
        let due = start + step * (k as u32);
        if now < due {
            return out;
        }
        if now > due + step {
            self.counters.overruns += 1;
        }
        match self.compute(steps, model) {
            Ok(()) => self.send_outputs(SCOPE_RUN, &mut out),
            Err(e) => self.fail(e, model, &mut out),
        }
        out
    }
}

fn parameter_value(kind: DataType, payload: &[u8]) -> Option<Value> {
    let array = |n: usize| -> Option<[u8; 8]> {
        let mut b = [0u8; 8];
        if payload.len() != n {
            return None;
        }
        b[..n].copy_from_slice(payload);
        Some(b)
    };
    Some(match kind {
        DataType::Float64 => Value::Real(f64::from_le_bytes(array(8)?)),
        DataType::Float32 => {
            let b = array(4)?;
            Value::Real(f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])))
        }
        DataType::Int8 => Value::Integer(i64::from(payload.first().copied()? as i8)),
        DataType::Uint8 => Value::Integer(i64::from(*payload.first()?)),
        DataType::Int16 => Value::Integer(i64::from(i16::from_le_bytes([
            *payload.first()?,
            *payload.get(1)?,
        ]))),
        DataType::Uint16 => Value::Integer(i64::from(u16::from_le_bytes([
            *payload.first()?,
            *payload.get(1)?,
        ]))),
        DataType::Int32 => {
            let b = array(4)?;
            Value::Integer(i64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])))
        }
        DataType::Uint32 => {
            let b = array(4)?;
            Value::Integer(i64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])))
        }
        DataType::Int64 => Value::Integer(i64::from_le_bytes(array(8)?)),
        DataType::Uint64 => Value::Integer(u64::from_le_bytes(array(8)?) as i64),
        DataType::String | DataType::Binary => return None,
    })
}

/// Absolute time (§3.1.14.1), s.
pub fn unix_now() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0)
}
