//! `fmu-master serve FMU --bind ADDR`: an FMU exposed as a remote unit — the stand-in for hardware in
//! tests, and the reference implementation of the peer side of the protocol (docs/src/hil-protocol.md).
//!
//! Each INIT starts a session with a fresh FMU instance: the names in INIT are mapped to the FMU's
//! variables (parameters of any numeric type; inputs and outputs must be Real), the instance is
//! initialised with the given parameters and inputs, and INIT_ACK carries its outputs. A later INIT
//! (from any address: a restarted master) replaces the session. Then every STEP_REQUEST is answered as
//! the INIT block's mode says:
//! - mode 0 (after step): set inputs, `fmi2DoStep(t, h)`, get outputs;
//! - mode 1 (before step, feedthrough): set inputs, get outputs, then `fmi2DoStep(t, h)`;
//!
//! and `h = 0` only evaluates. This is exactly the sequence of calls an in-process master makes, so a
//! served FMU gives the same results bit for bit. A request whose time is ahead of the instance (the
//! master went on without a reply, `on_timeout = "hold"`) is first caught up by a doStep with the
//! previous inputs held — what hardware does while it waits.
//!
//! The server keeps its last reply: a retransmitted request (the same bytes) gets it again without a
//! second step; another datagram with that sequence is no retransmission and is discarded (counted
//! as a bad sequence), and an ERROR to a datagram outside the session (no session yet, a bad INIT)
//! leaves the kept reply as it was. Requests with an older sequence are discarded; datagrams that fail validation are
//! counted (no reply to garbage: a peer never answers what it cannot attribute); well-formed requests
//! it cannot serve get an ERROR reply.
//!
//! The protocol lives in [`Endpoint`] (one datagram in, at most one reply out, no socket), so that it
//! can be driven with bytes (the `hilp_serve` fuzz target); [`Server`] is the socket loop around it.

use std::io::ErrorKind;
use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use model_description::{Causality, Variability, VariableKind};

use super::protocol::{self, Header, MessageType, Reject, ReplyTiming};
use cosim::fmu::{Fmu, Instance};
use cosim::variables::VariableTable;

/// How often the receive loop looks at the stop flag.
const POLL: Duration = Duration::from_millis(100);

/// What the server saw.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ServeStats {
    pub datagrams: u64,
    pub sessions: u64,
    pub steps: u64,
    /// Retransmitted requests answered from the cached reply.
    pub duplicates: u64,
    /// Requests with an older sequence, discarded.
    pub stale: u64,
    /// Datagrams from an address that has no session.
    pub foreign: u64,
    pub rejected: [u64; Reject::ALL.len()],
    pub errors_sent: u64,
    /// Requests ahead of the instance's time, caught up with the inputs held.
    pub catch_ups: u64,
}

impl std::fmt::Display for ServeStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let rejected: u64 = self.rejected.iter().sum();
        write!(
            f,
            "{} datagrams, {} sessions, {} steps, {} duplicates answered again, {} stale discarded, {} from other addresses, {} rejected",
            self.datagrams, self.sessions, self.steps, self.duplicates, self.stale, self.foreign, rejected
        )?;
        if rejected > 0 {
            let kinds: Vec<String> = Reject::ALL
                .iter()
                .filter(|r| self.rejected[r.index()] > 0)
                .map(|r| format!("{} {}", self.rejected[r.index()], r.name()))
                .collect();
            write!(f, " ({})", kinds.join(", "))?;
        }
        write!(
            f,
            ", {} ERROR replies, {} catch-up steps",
            self.errors_sent, self.catch_ups
        )
    }
}

struct Session {
    peer: SocketAddr,
    instance: Instance,
    timing: ReplyTiming,
    input_vrs: Vec<u32>,
    output_vrs: Vec<u32>,
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    /// The instance's time: the end of its last step.
    time: f64,
    init_sequence: u32,
    last_sequence: u32,
    /// The request answered last (INIT, then each STEP_REQUEST): its retransmission is these bytes.
    last_request: Vec<u8>,
    /// Set once a call failed: every later request gets this as ERROR.
    failed: Option<String>,
}

/// The last reply of an ended session, for a retransmitted TERMINATE.
struct Finished {
    peer: SocketAddr,
    /// The TERMINATE that ended it.
    request: Vec<u8>,
}

/// Which buffer answers the datagram being handled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Answer {
    /// The kept reply (what a retransmission gets again).
    Kept,
    /// A one-off ERROR to a datagram outside the session.
    OneOff,
}

/// The served side of the protocol without the socket: sessions, the cached reply and the counters.
/// [`Endpoint::handle`] takes one datagram and gives the reply to send back, if any.
pub struct Endpoint {
    logging: bool,
    session: Option<Session>,
    finished: Option<Finished>,
    /// The last reply made (of the session, or the TERMINATE_ACK of the finished one).
    reply: Vec<u8>,
    /// An ERROR that is not the session's (and must not replace `reply`).
    one_off: Vec<u8>,
    /// How the datagram being handled is answered, if at all.
    answer: Option<Answer>,
    pub stats: ServeStats,
    verbose: bool,
}

/// What one datagram did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Handled<'a> {
    /// The datagram to send back to the sender.
    pub reply: Option<&'a [u8]>,
    /// A session terminated.
    pub ended: bool,
}

impl Endpoint {
    pub fn new(logging: bool) -> Endpoint {
        Endpoint {
            logging,
            session: None,
            finished: None,
            reply: Vec::with_capacity(protocol::MAX_DATAGRAM),
            one_off: Vec::new(),
            answer: None,
            stats: ServeStats::default(),
            verbose: true,
        }
    }

    /// No session notices on stderr (library use).
    pub fn quiet(mut self) -> Self {
        self.verbose = false;
        self
    }

    /// The address of the session's master, if a session is open.
    pub fn session_peer(&self) -> Option<SocketAddr> {
        self.session.as_ref().map(|s| s.peer)
    }

    /// Handles one datagram from `from`, instantiating `fmu` on INIT.
    pub fn handle(&mut self, fmu: &Fmu, datagram: &[u8], from: SocketAddr) -> Handled<'_> {
        self.stats.datagrams += 1;
        self.answer = None;
        let ended = self.dispatch(fmu, datagram, from);
        let reply = match self.answer {
            Some(Answer::Kept) => Some(self.reply.as_slice()),
            Some(Answer::OneOff) => Some(self.one_off.as_slice()),
            None => None,
        };
        Handled { reply, ended }
    }

    fn notice(&self, message: std::fmt::Arguments<'_>) {
        if self.verbose {
            eprintln!("serve: {message}");
        }
    }

    /// Handles one datagram; returns whether a session terminated.
    fn dispatch(&mut self, fmu: &Fmu, datagram: &[u8], from: SocketAddr) -> bool {
        if datagram.len() > protocol::MAX_DATAGRAM {
            self.stats.rejected[Reject::Size.index()] += 1;
            return false;
        }
        let header = match protocol::decode_header(datagram) {
            Ok(header) => header,
            Err(reason) => {
                self.stats.rejected[reason.index()] += 1;
                return false;
            }
        };
        match header.kind {
            MessageType::Init => {
                self.init(fmu, datagram, header, from);
                false
            }
            MessageType::StepRequest => {
                self.step(datagram, header, from);
                false
            }
            MessageType::Terminate => self.terminate(datagram, header, from),
            _ => {
                self.stats.rejected[Reject::Type.index()] += 1;
                false
            }
        }
    }

    /// Answers the datagram with `self.reply` as it stands.
    fn send_reply(&mut self) {
        self.answer = Some(Answer::Kept);
    }

    /// Answers with an ERROR that a retransmission gets again (the session's request failed).
    fn send_error(&mut self, sequence: u32, time: f64, text: &str) {
        self.stats.errors_sent += 1;
        protocol::encode_error(&mut self.reply, sequence, time, text);
        self.send_reply();
    }

    /// Answers with an ERROR that leaves the kept reply alone (the datagram is not the session's).
    fn send_one_off_error(&mut self, sequence: u32, time: f64, text: &str) {
        self.stats.errors_sent += 1;
        protocol::encode_error(&mut self.one_off, sequence, time, text);
        self.answer = Some(Answer::OneOff);
    }

    /// The sequence check shared by STEP_REQUEST and TERMINATE: true = new, process; false =
    /// answered again or discarded.
    fn fresh(&mut self, datagram: &[u8], header: &Header, from: SocketAddr) -> bool {
        let Some(session) = &self.session else {
            if let Some(finished) = &self.finished {
                if finished.peer == from && finished.request == datagram {
                    self.stats.duplicates += 1;
                    self.send_reply();
                    return false;
                }
            }
            self.stats.foreign += 1;
            self.send_one_off_error(header.sequence, header.time, "no session: send INIT first");
            return false;
        };
        if session.peer != from {
            self.stats.foreign += 1;
            return false;
        }
        if header.sequence == session.last_sequence {
            if session.last_request == datagram {
                self.stats.duplicates += 1;
                self.send_reply();
            } else {
                // The sequence of another request: not a retransmission of it.
                self.stats.rejected[Reject::Sequence.index()] += 1;
            }
            return false;
        }
        if header.sequence < session.last_sequence {
            self.stats.stale += 1;
            return false;
        }
        true
    }

    fn init(&mut self, fmu: &Fmu, datagram: &[u8], header: Header, from: SocketAddr) {
        if let Some(session) = &self.session {
            if session.peer == from
                && session.init_sequence == header.sequence
                && session.last_sequence == header.sequence
                && session.last_request == datagram
            {
                self.stats.duplicates += 1;
                return self.send_reply();
            }
        }
        let init = match protocol::decode_init(datagram, header) {
            Ok(init) => init,
            Err(reason) => {
                self.stats.rejected[reason.index()] += 1;
                return self.send_one_off_error(
                    header.sequence,
                    header.time,
                    &format!("malformed INIT (bad {})", reason.name()),
                );
            }
        };
        if let Some(old) = self.session.take() {
            self.notice(format_args!(
                "INIT from {from} replaces the session of {}",
                old.peer
            ));
        }
        match start_session(fmu, &init, datagram, from, self.logging) {
            Ok((session, warnings)) => {
                for warning in warnings {
                    self.notice(format_args!("warning: {warning}"));
                }
                self.stats.sessions += 1;
                self.finished = None;
                protocol::encode(
                    &mut self.reply,
                    MessageType::InitAck,
                    header.sequence,
                    header.time,
                    header.step,
                    &session.outputs,
                );
                self.notice(format_args!(
                    "session with {from}: {} parameters, {} inputs, {} outputs, mode {}",
                    init.parameters.len(),
                    session.inputs.len(),
                    session.outputs.len(),
                    session.timing as u32
                ));
                self.session = Some(session);
                self.send_reply()
            }
            Err(message) => {
                self.notice(format_args!("INIT from {from} refused: {message}"));
                self.send_one_off_error(header.sequence, header.time, &message)
            }
        }
    }

    fn step(&mut self, datagram: &[u8], header: Header, from: SocketAddr) {
        if !self.fresh(datagram, &header, from) {
            return;
        }
        let session = self.session.as_mut().expect("checked by fresh");
        session.last_sequence = header.sequence;
        session.last_request.clear();
        session.last_request.extend_from_slice(datagram);
        let (time, step) = (header.time, header.step);
        let problem = if let Some(failed) = &session.failed {
            Some(failed.clone())
        } else if header.count as usize != session.inputs.len() {
            self.stats.rejected[Reject::Count.index()] += 1;
            Some(format!(
                "STEP_REQUEST carries {} values; the session has {} inputs",
                header.count,
                session.inputs.len()
            ))
        } else if !(time.is_finite() && step.is_finite() && step >= 0.0) {
            Some(format!(
                "invalid time {time} or step {step} (finite, step ≥ 0)"
            ))
        } else if time < session.time - slack(session.time) {
            Some(format!(
                "time goes backwards: the instance is at t = {} s, the request is for t = {time} s",
                session.time
            ))
        } else {
            protocol::read_values(datagram, &mut session.inputs);
            match advance(session, time, step, &mut self.stats) {
                Ok(()) => None,
                Err(message) => {
                    session.failed = Some(message.clone());
                    Some(message)
                }
            }
        };
        match problem {
            Some(message) => self.send_error(header.sequence, time, &message),
            None => {
                self.stats.steps += 1;
                protocol::encode(
                    &mut self.reply,
                    MessageType::StepReply,
                    header.sequence,
                    time,
                    step,
                    &session.outputs,
                );
                self.send_reply()
            }
        }
    }

    fn terminate(&mut self, datagram: &[u8], header: Header, from: SocketAddr) -> bool {
        if !self.fresh(datagram, &header, from) {
            return false;
        }
        let mut session = self.session.take().expect("checked by fresh");
        let outcome = session.instance.terminate();
        self.finished = Some(Finished {
            peer: from,
            request: datagram.to_vec(),
        });
        match outcome {
            Ok(()) => {
                protocol::encode(
                    &mut self.reply,
                    MessageType::TerminateAck,
                    header.sequence,
                    header.time,
                    header.step,
                    &[],
                );
                self.send_reply();
            }
            Err(e) => self.send_error(header.sequence, header.time, &e.to_string()),
        }
        self.notice(format_args!(
            "session with {from} terminated at t = {} s",
            session.time
        ));
        true
    }
}

/// An FMU served on a UDP socket: the receive loop around an [`Endpoint`].
pub struct Server {
    fmu: Fmu,
    socket: UdpSocket,
    receive: Box<[u8]>,
    endpoint: Endpoint,
}

impl Server {
    /// Binds `address` (port 0: the OS picks one; see [`Server::local_addr`]).
    pub fn bind(fmu: Fmu, address: SocketAddr, logging: bool) -> std::io::Result<Server> {
        let socket = UdpSocket::bind(address)?;
        socket.set_read_timeout(Some(POLL))?;
        Ok(Server {
            fmu,
            socket,
            // One byte more than a datagram may have: a longer one is seen, and rejected.
            receive: vec![0u8; protocol::MAX_DATAGRAM + 1].into_boxed_slice(),
            endpoint: Endpoint::new(logging),
        })
    }

    /// No session notices on stderr (library use).
    pub fn quiet(mut self) -> Self {
        self.endpoint = self.endpoint.quiet();
        self
    }

    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    /// What the server saw.
    pub fn stats(&self) -> &ServeStats {
        &self.endpoint.stats
    }

    /// Answers requests until `stop` is set, or (with `once`) until the first session terminates.
    pub fn run(&mut self, stop: &AtomicBool, once: bool) -> std::io::Result<()> {
        while !stop.load(Ordering::Relaxed) {
            let (length, from) = match self.socket.recv_from(&mut self.receive) {
                Ok(received) => received,
                Err(e)
                    if matches!(
                        e.kind(),
                        ErrorKind::WouldBlock | ErrorKind::TimedOut | ErrorKind::Interrupted
                    ) =>
                {
                    continue
                }
                // A master that went away makes the kernel report ICMP errors on the next receive.
                Err(e) if e.kind() == ErrorKind::ConnectionRefused => continue,
                Err(e) => return Err(e),
            };
            let handled = self
                .endpoint
                .handle(&self.fmu, &self.receive[..length], from);
            if let Some(reply) = handled.reply {
                match self.socket.send_to(reply, from) {
                    Ok(_) => {}
                    // The master is gone; its next INIT (or nothing) follows.
                    Err(e) if e.kind() == ErrorKind::ConnectionRefused => {}
                    Err(e) => return Err(e),
                }
            }
            if handled.ended && once {
                return Ok(());
            }
        }
        Ok(())
    }
}

/// Times closer than this are the same communication point (t_k is computed as t_0 + k·h by the
/// master and as t_{k−1} + h by the instance; they differ by rounding only).
fn slack(time: f64) -> f64 {
    1e-9 * time.abs().max(1.0)
}

/// One STEP_REQUEST on the instance (inputs already in `session.inputs`).
fn advance(
    session: &mut Session,
    time: f64,
    step: f64,
    stats: &mut ServeStats,
) -> Result<(), String> {
    let instance = &mut session.instance;
    if time > session.time + slack(session.time) {
        // Requests were lost: advance to `time` with the previous inputs held.
        instance
            .do_step(session.time, time - session.time)
            .map_err(|e| e.to_string())?;
        stats.catch_ups += 1;
    }
    instance
        .set_real(&session.input_vrs, &session.inputs)
        .map_err(|e| e.to_string())?;
    match session.timing {
        ReplyTiming::BeforeStep => {
            instance
                .get_real(&session.output_vrs, &mut session.outputs)
                .map_err(|e| e.to_string())?;
            if step > 0.0 {
                instance.do_step(time, step).map_err(|e| e.to_string())?;
            }
        }
        ReplyTiming::AfterStep => {
            if step > 0.0 {
                instance.do_step(time, step).map_err(|e| e.to_string())?;
            }
            instance
                .get_real(&session.output_vrs, &mut session.outputs)
                .map_err(|e| e.to_string())?;
        }
    }
    session.time = if step > 0.0 { time + step } else { time };
    Ok(())
}

/// Maps INIT's names to the FMU's variables and initialises a fresh instance; returns the session and
/// warnings, or the message for an ERROR reply.
fn start_session(
    fmu: &Fmu,
    init: &protocol::Init<'_>,
    datagram: &[u8],
    peer: SocketAddr,
    logging: bool,
) -> Result<(Session, Vec<String>), String> {
    let model = fmu.model_description();
    let table = VariableTable::new(model);
    let (p, i) = (init.parameters.len(), init.inputs.len());
    let (parameter_names, rest) = init.names.split_at(p);
    let (input_names, output_names) = rest.split_at(i);
    let lookup = |name: &str, wanted: Causality, what: &str| {
        let index = table.index_of(name).ok_or_else(|| {
            format!(
                "the FMU `{}` has no variable `{name}` ({what})",
                model.model_name
            )
        })?;
        let variable = table.variable(index);
        if variable.causality != wanted {
            return Err(format!(
                "`{name}` is not {what} of the FMU (its causality is {:?})",
                variable.causality
            ));
        }
        Ok((index, variable))
    };
    let mut real_parameters = (Vec::new(), Vec::new());
    let mut integer_parameters = (Vec::new(), Vec::new());
    let mut boolean_parameters = (Vec::new(), Vec::new());
    for (name, &value) in parameter_names.iter().zip(&init.parameters) {
        let (_, variable) = lookup(name, Causality::Parameter, "a parameter")?;
        if variable.variability == Variability::Constant {
            return Err(format!("`{name}` is a constant"));
        }
        let vr = variable.value_reference;
        match &variable.kind {
            VariableKind::Real(_) => {
                real_parameters.0.push(vr);
                real_parameters.1.push(value);
            }
            VariableKind::Integer(_) | VariableKind::Enumeration(_) => {
                if value.fract() != 0.0
                    || !(f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(&value)
                {
                    return Err(format!(
                        "`{name}` is an integer parameter; {value} is not a 32-bit integer"
                    ));
                }
                integer_parameters.0.push(vr);
                integer_parameters.1.push(value as i32);
            }
            VariableKind::Boolean { .. } => {
                if value != 0.0 && value != 1.0 {
                    return Err(format!(
                        "`{name}` is a Boolean parameter; send 0 or 1, not {value}"
                    ));
                }
                boolean_parameters.0.push(vr);
                boolean_parameters.1.push(value as i32);
            }
            VariableKind::String { .. } => {
                return Err(format!(
                    "`{name}` is a String parameter; it cannot travel as f64"
                ))
            }
        }
    }
    let real = |name: &str, wanted: Causality, what: &str| -> Result<(usize, u32), String> {
        let (index, variable) = lookup(name, wanted, what)?;
        match variable.kind {
            VariableKind::Real(_) => Ok((index, variable.value_reference)),
            _ => Err(format!("`{name}` is not a Real variable; the protocol carries Real inputs and outputs only")),
        }
    };
    let mut input_indices = Vec::new();
    let mut input_vrs = Vec::new();
    for name in input_names {
        let (index, vr) = real(name, Causality::Input, "an input")?;
        input_indices.push(index);
        input_vrs.push(vr);
    }
    let mut warnings = Vec::new();
    let mut output_vrs = Vec::new();
    for name in output_names {
        let (index, vr) = real(name, Causality::Output, "an output")?;
        output_vrs.push(vr);
        if init.block.timing == ReplyTiming::AfterStep {
            let feeds = match cosim::schedule::reads(model, index) {
                cosim::schedule::Reads::Nothing => false,
                cosim::schedule::Reads::Inputs(list) => {
                    list.iter().any(|d| input_indices.contains(d))
                }
                cosim::schedule::Reads::AllInputs => !input_indices.is_empty(),
            };
            if feeds {
                warnings.push(format!(
                    "output `{name}` depends on inputs (direct feedthrough) but the master asked for mode 0: \
                     it will see the inputs of t_k at t_k + h (declare feedthrough = true)"
                ));
            }
        }
    }
    let name = format!("served_{}", model.model_name);
    let mut instance = fmu.instantiate(&name, logging).map_err(|e| e.to_string())?;
    let call = |r: Result<(), cosim::fmu::CallError>| r.map_err(|e| e.to_string());
    if !real_parameters.0.is_empty() {
        call(instance.set_real(&real_parameters.0, &real_parameters.1))?;
    }
    if !integer_parameters.0.is_empty() {
        call(instance.set_integer(&integer_parameters.0, &integer_parameters.1))?;
    }
    if !boolean_parameters.0.is_empty() {
        call(instance.set_boolean(&boolean_parameters.0, &boolean_parameters.1))?;
    }
    let tolerance = (init.block.tolerance > 0.0).then_some(init.block.tolerance);
    let stop = init
        .block
        .stop_time
        .is_finite()
        .then_some(init.block.stop_time);
    call(instance.setup_experiment(tolerance, init.header.time, stop))?;
    call(instance.enter_initialization_mode())?;
    if !input_vrs.is_empty() {
        call(instance.set_real(&input_vrs, &init.inputs))?;
    }
    call(instance.exit_initialization_mode())?;
    let mut outputs = vec![0.0; output_vrs.len()];
    call(instance.get_real(&output_vrs, &mut outputs))?;
    Ok((
        Session {
            peer,
            instance,
            timing: init.block.timing,
            inputs: init.inputs.clone(),
            input_vrs,
            output_vrs,
            outputs,
            time: init.header.time,
            init_sequence: init.header.sequence,
            last_sequence: init.header.sequence,
            last_request: datagram.to_vec(),
            failed: None,
        },
        warnings,
    ))
}
