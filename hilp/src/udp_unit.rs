//! The master's side of a remote unit: the same calls as an FMU instance (set/get Real, setup,
//! initialise, step, terminate), carried out as datagram exchanges with the peer.
//!
//! Timing (design.md §4, one round trip per communication step):
//! - INIT is sent when the outputs are first needed during initialisation (or at
//!   exitInitializationMode if they are not), with the input values known at that moment: for a
//!   feedthrough unit these are the inputs the master just set; for a unit without feedthrough, whose
//!   outputs are read before its inputs, the start values. INIT_ACK brings the outputs at the start.
//! - Without feedthrough (a plant): reading outputs at t_k returns the values cached from the last
//!   reply (outputs at t_k); `do_step(t_k, h)` sends STEP_REQUEST(t_k, h, inputs) and the reply brings
//!   the outputs at t_k + h.
//! - With feedthrough (a controller): the first read of outputs at t_k (after the inputs are set) sends
//!   STEP_REQUEST(t_k, h_k, inputs); the reply brings the outputs at t_k, and the peer advances over
//!   [t_k, t_k + h_k) on its own; `do_step` then sends nothing. At the stop time h = 0: evaluate only.
//!
//! Every received datagram is validated (size, magic, version, type, reserved fields, sequence, time,
//! count); anything else is discarded and counted, the first few with a warning. A reply with an older
//! sequence (a duplicate, or late after a retransmission) is discarded as stale. Reads never block
//! longer than the timeout; a lost reply is resent `retries` times, then handled by `on_timeout`.
//! ECONNREFUSED (ICMP port unreachable on the connected socket) means nothing listens at the peer:
//! the run ends at once.
//!
//! Buffers are allocated once: the per-step exchange does not allocate.
//!
//! The unit talks through a [`Link`]: its connected UDP socket, or any other carrier of datagrams
//! (the `hilp_unit` fuzz target feeds it scripted replies, without a socket).

use std::io::ErrorKind;
use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use super::protocol::{self, MessageType, Reject, ReplyTiming};
use super::{OnTimeout, Peer, RemoteSpec};

/// Warnings printed per link before rejections, stale replies and holds are only counted.
const WARNINGS_SHOWN: u32 = 5;

/// Why a remote unit stopped the run.
#[derive(Debug, Clone, thiserror::Error)]
pub enum RemoteError {
    #[error("unit `{unit}` ({peer}) at t = {time} s: no reply to {} sequence {sequence} within {timeout_ms} ms ({attempts} attempt{}){}", request.name(), if *attempts == 1 { "" } else { "s" }, policy_note(*request, *policy))]
    Timeout {
        unit: String,
        peer: Peer,
        time: f64,
        request: MessageType,
        sequence: u32,
        timeout_ms: u64,
        attempts: u32,
        policy: OnTimeout,
    },
    #[error("unit `{unit}` ({peer}) at t = {time} s: the peer is gone: {reason}")]
    PeerGone {
        unit: String,
        peer: Peer,
        time: f64,
        reason: String,
    },
    /// The carrier of the messages failed mid-run: a corrupt frame on a serial line, the board
    /// restarting (see [`Link::receive`]).
    #[error("unit `{unit}` ({peer}) at t = {time} s: the link failed: {reason}")]
    Link {
        unit: String,
        peer: Peer,
        time: f64,
        reason: String,
    },
    #[error("unit `{unit}` ({peer}) at t = {time} s: the peer answered {} sequence {sequence} with ERROR: {message}", request.name())]
    Peer {
        unit: String,
        peer: Peer,
        time: f64,
        request: MessageType,
        sequence: u32,
        message: String,
    },
    #[error("unit `{unit}` ({peer}): {context}: {source}")]
    Io {
        unit: String,
        peer: Peer,
        context: &'static str,
        source: std::sync::Arc<std::io::Error>,
    },
    #[error("unit `{unit}` ({peer}): {message}")]
    Usage {
        unit: String,
        peer: Peer,
        message: String,
    },
    /// A DCP slave (see the `dcp-fmi` crate) refused a request, reported an error, or stopped answering.
    #[error("DCP unit `{unit}` ({peer}) at t = {time} s: {message}")]
    Dcp {
        unit: String,
        peer: Peer,
        time: f64,
        message: String,
    },
}

fn policy_note(request: MessageType, policy: OnTimeout) -> &'static str {
    match (request, policy) {
        (MessageType::Init, _) => " (INIT is never held)",
        (_, OnTimeout::Fail) => "; on_timeout = \"fail\"",
        (_, OnTimeout::Hold) => "",
    }
}

/// What happened on one link, printed at the end of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LinkStats {
    /// Requests sent (not counting retransmissions).
    pub requests: u64,
    pub retransmissions: u64,
    /// Valid replies accepted.
    pub replies: u64,
    /// Requests left without a reply after every retry.
    pub lost: u64,
    /// Steps that went on with the previous outputs (`on_timeout = "hold"`).
    pub held: u64,
    /// Replies with an old sequence number (duplicates, or late ones), discarded.
    pub stale: u64,
    /// Datagrams rejected, per [`Reject`] kind.
    pub rejected: [u64; Reject::ALL.len()],
    /// TERMINATE left without TERMINATE_ACK.
    pub terminate_unanswered: bool,
    /// Round trip of accepted replies (first send to reply), s.
    pub round_trip_sum: f64,
    pub round_trip_max: f64,
}

impl LinkStats {
    pub fn rejected_total(&self) -> u64 {
        self.rejected.iter().sum()
    }
}

impl std::fmt::Display for LinkStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} requests, {} replies, {} retransmitted, {} lost ({} held), {} stale/duplicate discarded, {} rejected",
            self.requests,
            self.replies,
            self.retransmissions,
            self.lost,
            self.held,
            self.stale,
            self.rejected_total()
        )?;
        if self.rejected_total() > 0 {
            let kinds: Vec<String> = Reject::ALL
                .iter()
                .filter(|r| self.rejected[r.index()] > 0)
                .map(|r| format!("{} {}", self.rejected[r.index()], r.name()))
                .collect();
            write!(f, " ({})", kinds.join(", "))?;
        }
        if self.replies > 0 {
            write!(
                f,
                "; round trip mean {:.1} µs, max {:.1} µs",
                self.round_trip_sum / self.replies as f64 * 1e6,
                self.round_trip_max * 1e6
            )?;
        }
        if self.terminate_unanswered {
            write!(f, "; TERMINATE was not acknowledged")?;
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Created,
    Initializing,
    /// INIT acknowledged.
    Running,
    Terminated,
}

/// The outcome of one request.
enum Answer {
    Reply,
    Lost { attempts: u32 },
}

/// What carries a remote unit's datagrams to its peer and back.
pub trait Link {
    /// Sends one datagram to the peer.
    fn send(&mut self, datagram: &[u8]) -> std::io::Result<()>;
    /// Waits up to `timeout` for the next datagram from the peer and puts it into `buffer` (which is
    /// one byte longer than a datagram may be, so that an oversized one shows): its length, or `None`
    /// when none came in time. An error of kind `InvalidData` (a frame that failed its check),
    /// `ConnectionReset` (the peer restarted) or `UnexpectedEof` (the line closed) ends the run with
    /// [`RemoteError::Link`], naming the time.
    fn receive(&mut self, buffer: &mut [u8], timeout: Duration) -> std::io::Result<Option<usize>>;
}

/// The socket, connected to the peer (so that only the peer's datagrams arrive, and ICMP errors are
/// reported as `ConnectionRefused`).
impl Link for UdpSocket {
    fn send(&mut self, datagram: &[u8]) -> std::io::Result<()> {
        UdpSocket::send(self, datagram).map(|_| ())
    }

    fn receive(&mut self, buffer: &mut [u8], timeout: Duration) -> std::io::Result<Option<usize>> {
        self.set_read_timeout(Some(timeout))?;
        match self.recv(buffer) {
            Ok(n) => Ok(Some(n)),
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => Ok(None),
            Err(e) => Err(e),
        }
    }
}

/// A remote unit, connected to its peer through `L` (a UDP socket unless said otherwise).
pub struct RemoteUnit<L: Link = UdpSocket> {
    /// Boxed: the spec holds the interface's model description, cold data.
    spec: Box<RemoteSpec>,
    link: L,
    timing: ReplyTiming,
    parameters: Vec<f64>,
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    send: Vec<u8>,
    receive: Box<[u8]>,
    sequence: u32,
    phase: Phase,
    start_time: f64,
    stop_time: f64,
    tolerance: Option<f64>,
    nominal_step: f64,
    /// The communication point announced by [`RemoteUnit::communication_point`].
    point_time: f64,
    point_step: f64,
    /// Whether the feedthrough exchange of the current point has happened.
    exchanged: bool,
    /// The time of the last request (for messages).
    time: f64,
    consecutive_lost: u32,
    warnings: u32,
    stats: LinkStats,
}

impl RemoteUnit<UdpSocket> {
    /// Opens the socket (bound to `spec.bind`, connected to the peer, so that only the peer's
    /// datagrams are received and ICMP errors are reported). `nominal_step` is sent in INIT.
    pub fn connect(spec: RemoteSpec, nominal_step: f64) -> Result<RemoteUnit, RemoteError> {
        let io = |context: &'static str, e: std::io::Error| RemoteError::Io {
            unit: spec.unit.clone(),
            peer: spec.peer.clone(),
            context,
            source: std::sync::Arc::new(e),
        };
        let (Peer::Address(peer), Some(bind)) = (&spec.peer, spec.bind) else {
            return Err(RemoteError::Usage {
                unit: spec.unit.clone(),
                peer: spec.peer.clone(),
                message: "not a UDP peer".into(),
            });
        };
        let socket = UdpSocket::bind(bind).map_err(|e| io("binding the local UDP socket", e))?;
        socket
            .connect(*peer)
            .map_err(|e| io("connecting the UDP socket to the peer", e))?;
        Ok(RemoteUnit::with_link(spec, nominal_step, socket))
    }

    /// The local address of the link's socket.
    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.link.local_addr().ok()
    }
}

impl<L: Link> RemoteUnit<L> {
    /// The unit of `spec` talking through `link`. `nominal_step` is sent in INIT.
    pub fn with_link(spec: RemoteSpec, nominal_step: f64, link: L) -> RemoteUnit<L> {
        let longest = spec.inputs.len().max(spec.outputs.len());
        RemoteUnit {
            timing: spec.timing(),
            parameters: vec![0.0; spec.parameters.len()],
            inputs: vec![0.0; spec.inputs.len()],
            outputs: vec![0.0; spec.outputs.len()],
            send: Vec::with_capacity(protocol::HEADER_LEN + 8 * longest),
            receive: vec![0u8; protocol::MAX_DATAGRAM + 1].into_boxed_slice(),
            sequence: 0,
            phase: Phase::Created,
            start_time: 0.0,
            stop_time: 0.0,
            tolerance: None,
            nominal_step,
            point_time: 0.0,
            point_step: 0.0,
            exchanged: false,
            time: 0.0,
            consecutive_lost: 0,
            warnings: 0,
            stats: LinkStats::default(),
            link,
            spec: Box::new(spec),
        }
    }

    pub fn name(&self) -> &str {
        &self.spec.unit
    }

    pub fn peer(&self) -> &Peer {
        &self.spec.peer
    }

    pub fn stats(&self) -> &LinkStats {
        &self.stats
    }

    /// What carries the datagrams.
    pub fn link(&self) -> &L {
        &self.link
    }

    fn usage(&self, message: impl Into<String>) -> RemoteError {
        RemoteError::Usage {
            unit: self.spec.unit.clone(),
            peer: self.spec.peer.clone(),
            message: message.into(),
        }
    }

    fn warn(&mut self, message: std::fmt::Arguments<'_>) {
        self.warnings += 1;
        if self.warnings <= WARNINGS_SHOWN {
            eprintln!(
                "warning: unit `{}` ({}): {message}{}",
                self.spec.unit,
                self.spec.peer,
                if self.warnings == WARNINGS_SHOWN {
                    " (further link warnings are only counted; see the summary at the end)"
                } else {
                    ""
                }
            );
        }
    }

    /// Value references: parameters 0..P, inputs P..P+I, outputs P+I..P+I+O.
    #[inline]
    fn slot(&self, vr: u32) -> Option<(u8, usize)> {
        let (p, i, o) = (self.parameters.len(), self.inputs.len(), self.outputs.len());
        let vr = vr as usize;
        if vr < p {
            Some((0, vr))
        } else if vr < p + i {
            Some((1, vr - p))
        } else if vr < p + i + o {
            Some((2, vr - p - i))
        } else {
            None
        }
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) {
        self.start_time = start;
        self.time = start;
        self.stop_time = stop.unwrap_or(f64::INFINITY);
        self.tolerance = tolerance;
    }

    pub fn enter_initialization_mode(&mut self) {
        self.phase = Phase::Initializing;
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), RemoteError> {
        if self.phase != Phase::Running {
            self.init()?;
        }
        Ok(())
    }

    /// Announces the communication point t with the step h that will follow it (0 at the stop time).
    #[inline]
    pub fn communication_point(&mut self, time: f64, step: f64) {
        self.point_time = time;
        self.point_step = step;
        self.exchanged = false;
    }

    /// Stores parameters (before INIT) and inputs.
    // Not inlined: keeps the remote branch of the simulation loop a plain call, so that the FMU branch
    // stays small enough for LLVM to inline `Instance`'s calls as before.
    #[inline(never)]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), RemoteError> {
        for (&vr, &value) in vrs.iter().zip(values) {
            match self.slot(vr) {
                Some((0, k))
                    if self.phase == Phase::Created || self.phase == Phase::Initializing =>
                {
                    self.parameters[k] = value
                }
                Some((1, k)) => self.inputs[k] = value,
                _ => return Err(self.cold_set_error(vr)),
            }
        }
        Ok(())
    }

    #[cold]
    fn cold_set_error(&self, vr: u32) -> RemoteError {
        self.usage(format!(
            "value reference {vr} cannot be set now (outputs never; parameters only before INIT)"
        ))
    }

    /// Reads outputs (exchanging with the peer first if this point needs it), inputs or parameters.
    // Not inlined: keeps the remote branch of the simulation loop a plain call, so that the FMU branch
    // stays small enough for LLVM to inline `Instance`'s calls as before.
    #[inline(never)]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), RemoteError> {
        let wants_outputs = vrs.iter().any(|&vr| matches!(self.slot(vr), Some((2, _))));
        if wants_outputs {
            match self.phase {
                Phase::Created | Phase::Initializing => self.init()?,
                Phase::Running if self.timing == ReplyTiming::BeforeStep && !self.exchanged => {
                    self.step_exchange(self.point_time, self.point_step)?
                }
                _ => {}
            }
        }
        for (&vr, value) in vrs.iter().zip(values.iter_mut()) {
            *value = match self.slot(vr) {
                Some((0, k)) => self.parameters[k],
                Some((1, k)) => self.inputs[k],
                Some((_, k)) => self.outputs[k],
                None => return Err(self.usage(format!("unknown value reference {vr}"))),
            };
        }
        Ok(())
    }

    /// Advances over [t, t + h): the exchange for a unit without feedthrough; for a feedthrough unit
    /// only if its outputs were not read at this point (the peer must step all the same).
    // Not inlined: keeps the remote branch of the simulation loop a plain call, so that the FMU branch
    // stays small enough for LLVM to inline `Instance`'s calls as before.
    #[inline(never)]
    pub fn do_step(&mut self, time: f64, step: f64) -> Result<(), RemoteError> {
        if self.phase != Phase::Running {
            return Err(self.usage("doStep before initialisation"));
        }
        match self.timing {
            ReplyTiming::AfterStep => self.step_exchange(time, step),
            ReplyTiming::BeforeStep if !self.exchanged => self.step_exchange(time, step),
            ReplyTiming::BeforeStep => Ok(()),
        }
    }

    /// TERMINATE, waiting for TERMINATE_ACK (a missing one is reported, not an error: the run is
    /// complete).
    pub fn terminate(&mut self) -> Result<(), RemoteError> {
        if self.phase != Phase::Running {
            self.phase = Phase::Terminated;
            return Ok(());
        }
        let sequence = self.next_sequence()?;
        protocol::encode(
            &mut self.send,
            MessageType::Terminate,
            sequence,
            self.time,
            0.0,
            &[],
        );
        self.phase = Phase::Terminated;
        match self.request(
            MessageType::Terminate,
            MessageType::TerminateAck,
            0,
            self.spec.timeout,
        )? {
            Answer::Reply => Ok(()),
            Answer::Lost { attempts } => {
                self.stats.terminate_unanswered = true;
                self.warn(format_args!(
                    "no TERMINATE_ACK to sequence {sequence} within {} ms ({attempts} attempts)",
                    self.spec.timeout.as_millis()
                ));
                Ok(())
            }
        }
    }

    fn next_sequence(&mut self) -> Result<u32, RemoteError> {
        self.sequence = self
            .sequence
            .checked_add(1)
            .ok_or_else(|| self.usage("the sequence number would wrap around; split the run"))?;
        Ok(self.sequence)
    }

    fn init(&mut self) -> Result<(), RemoteError> {
        let sequence = self.next_sequence()?;
        let names: Vec<&str> = self
            .spec
            .parameters
            .iter()
            .chain(&self.spec.inputs)
            .chain(&self.spec.outputs)
            .map(String::as_str)
            .collect();
        let mut buffer = Vec::new();
        protocol::encode_init(
            &mut buffer,
            sequence,
            self.start_time,
            self.nominal_step,
            self.stop_time,
            self.tolerance.unwrap_or(0.0),
            self.timing,
            &self.parameters,
            &self.inputs,
            self.outputs.len(),
            &names,
        )
        .map_err(|m| self.usage(m))?;
        let saved = std::mem::replace(&mut self.send, buffer);
        self.time = self.start_time;
        let answer = self.request(
            MessageType::Init,
            MessageType::InitAck,
            self.outputs.len(),
            self.spec.init_timeout,
        );
        self.send = saved;
        match answer? {
            Answer::Reply => {
                self.phase = Phase::Running;
                Ok(())
            }
            Answer::Lost { attempts } => Err(RemoteError::Timeout {
                unit: self.spec.unit.clone(),
                peer: self.spec.peer.clone(),
                time: self.start_time,
                request: MessageType::Init,
                sequence,
                timeout_ms: self.spec.init_timeout.as_millis() as u64,
                attempts,
                policy: self.spec.on_timeout,
            }),
        }
    }

    fn step_exchange(&mut self, time: f64, step: f64) -> Result<(), RemoteError> {
        self.exchanged = true;
        let sequence = self.next_sequence()?;
        self.time = time;
        protocol::encode(
            &mut self.send,
            MessageType::StepRequest,
            sequence,
            time,
            step,
            &self.inputs,
        );
        match self.request(
            MessageType::StepRequest,
            MessageType::StepReply,
            self.outputs.len(),
            self.spec.timeout,
        )? {
            Answer::Reply => {
                self.consecutive_lost = 0;
                Ok(())
            }
            Answer::Lost { attempts } => self.lost(time, sequence, attempts),
        }
    }

    #[cold]
    fn lost(&mut self, time: f64, sequence: u32, attempts: u32) -> Result<(), RemoteError> {
        match self.spec.on_timeout {
            OnTimeout::Fail => Err(RemoteError::Timeout {
                unit: self.spec.unit.clone(),
                peer: self.spec.peer.clone(),
                time,
                request: MessageType::StepRequest,
                sequence,
                timeout_ms: self.spec.timeout.as_millis() as u64,
                attempts,
                policy: OnTimeout::Fail,
            }),
            OnTimeout::Hold => {
                self.consecutive_lost += 1;
                if self.consecutive_lost >= self.spec.max_lost {
                    return Err(RemoteError::PeerGone {
                        unit: self.spec.unit.clone(),
                        peer: self.spec.peer.clone(),
                        time,
                        reason: format!(
                            "no reply to {} requests in a row (max_lost = {}), the last sequence {sequence}",
                            self.consecutive_lost, self.spec.max_lost
                        ),
                    });
                }
                self.stats.held += 1;
                self.warn(format_args!(
                    "t = {time} s: no STEP_REPLY to sequence {sequence}; holding the last outputs"
                ));
                Ok(())
            }
        }
    }

    /// Sends `self.send` (the request with sequence `self.sequence`) and waits for the reply, resending
    /// up to `retries` times. Valid reply values land in `self.outputs`.
    fn request(
        &mut self,
        request: MessageType,
        reply: MessageType,
        count: usize,
        timeout: Duration,
    ) -> Result<Answer, RemoteError> {
        let sequence = self.sequence;
        let (time, step) = (protocol::time_of(&self.send), protocol::step_of(&self.send));
        let started = Instant::now();
        self.stats.requests += 1;
        let attempts = self.spec.retries + 1;
        for attempt in 0..attempts {
            if attempt > 0 {
                self.stats.retransmissions += 1;
            }
            match self.link.send(&self.send) {
                Ok(_) => {}
                Err(e) if e.kind() == ErrorKind::ConnectionRefused => {
                    return Err(self.gone(
                        time,
                        "nothing listens at the peer's port (ICMP port unreachable)",
                    ))
                }
                Err(e) => return Err(self.io("sending", e)),
            }
            let deadline = Instant::now() + timeout;
            loop {
                let now = Instant::now();
                let remaining = deadline.saturating_duration_since(now);
                if remaining < Duration::from_micros(1) {
                    break;
                }
                let length = match self.link.receive(&mut self.receive, remaining) {
                    Ok(Some(n)) => n,
                    Ok(None) => break,
                    Err(e) if e.kind() == ErrorKind::Interrupted => continue,
                    Err(e)
                        if matches!(
                            e.kind(),
                            ErrorKind::InvalidData
                                | ErrorKind::ConnectionReset
                                | ErrorKind::UnexpectedEof
                        ) =>
                    {
                        return Err(RemoteError::Link {
                            unit: self.spec.unit.clone(),
                            peer: self.spec.peer.clone(),
                            time,
                            reason: e.to_string(),
                        })
                    }
                    Err(e) if e.kind() == ErrorKind::ConnectionRefused => {
                        return Err(self.gone(
                            time,
                            "nothing listens at the peer's port (ICMP port unreachable)",
                        ))
                    }
                    Err(e) => return Err(self.io("receiving", e)),
                };
                match self.check_reply(length, request, reply, sequence, time, step, count) {
                    Ok(()) => {
                        let rtt = started.elapsed().as_secs_f64();
                        self.stats.replies += 1;
                        self.stats.round_trip_sum += rtt;
                        self.stats.round_trip_max = self.stats.round_trip_max.max(rtt);
                        if count > 0 {
                            protocol::read_values(&self.receive[..length], &mut self.outputs);
                        }
                        return Ok(Answer::Reply);
                    }
                    Err(Some(error)) => return Err(error),
                    Err(None) => {} // discarded and counted; keep waiting
                }
            }
        }
        self.stats.lost += 1;
        Ok(Answer::Lost { attempts })
    }

    /// Validates a received datagram against the outstanding request. `Err(None)`: discarded (and
    /// counted); `Err(Some(e))`: the peer reported an error for this request.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn check_reply(
        &mut self,
        length: usize,
        request: MessageType,
        reply: MessageType,
        sequence: u32,
        time: f64,
        step: f64,
        count: usize,
    ) -> Result<(), Option<RemoteError>> {
        let datagram = &self.receive[..length];
        if length > protocol::MAX_DATAGRAM {
            return Err(self.reject(Reject::Size, length));
        }
        let header = match protocol::decode_header(datagram) {
            Ok(header) => header,
            Err(reason) => return Err(self.reject(reason, length)),
        };
        if header.sequence < sequence {
            self.stats.stale += 1;
            let kind = header.kind.name();
            self.warn(format_args!(
                "discarded a stale {kind} (sequence {} while waiting for {sequence})",
                header.sequence
            ));
            return Err(None);
        }
        if header.sequence > sequence {
            return Err(self.reject(Reject::Sequence, length));
        }
        if header.kind == MessageType::Error {
            let message = protocol::error_text(datagram);
            return Err(Some(RemoteError::Peer {
                unit: self.spec.unit.clone(),
                peer: self.spec.peer.clone(),
                time,
                request,
                sequence,
                message,
            }));
        }
        if header.kind != reply {
            return Err(self.reject(Reject::Type, length));
        }
        if header.time.to_bits() != time.to_bits() || header.step.to_bits() != step.to_bits() {
            return Err(self.reject(Reject::Time, length));
        }
        if header.count as usize != count {
            return Err(self.reject(Reject::Count, length));
        }
        Ok(())
    }

    #[cold]
    fn reject(&mut self, reason: Reject, length: usize) -> Option<RemoteError> {
        self.stats.rejected[reason.index()] += 1;
        self.warn(format_args!(
            "rejected a datagram of {length} bytes (bad {})",
            reason.name()
        ));
        None
    }

    #[cold]
    fn gone(&self, time: f64, reason: &str) -> RemoteError {
        RemoteError::PeerGone {
            unit: self.spec.unit.clone(),
            peer: self.spec.peer.clone(),
            time,
            reason: reason.to_owned(),
        }
    }

    #[cold]
    fn io(&self, context: &'static str, e: std::io::Error) -> RemoteError {
        RemoteError::Io {
            unit: self.spec.unit.clone(),
            peer: self.spec.peer.clone(),
            context,
            source: std::sync::Arc::new(e),
        }
    }
}

impl<L: Link> Drop for RemoteUnit<L> {
    /// A run that stopped early tells the peer, best effort (no wait), so that it can end its session.
    fn drop(&mut self) {
        if self.phase == Phase::Running {
            if let Some(sequence) = self.sequence.checked_add(1) {
                protocol::encode(
                    &mut self.send,
                    MessageType::Terminate,
                    sequence,
                    self.time,
                    0.0,
                    &[],
                );
                let _ = self.link.send(&self.send);
            }
        }
    }
}
