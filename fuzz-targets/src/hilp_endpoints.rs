//! The two HILP endpoints fed arbitrary datagrams, without sockets:
//!
//! - `hilp_serve`: [`hilp::serve::Endpoint`] serving a real FMU (the packaged AuvController, loaded by
//!   the master's FFI layer), datagram sequences from two senders. After every datagram: garbage
//!   (what fails the header check, or a reply type) gets no reply and is counted once; a reply decodes,
//!   is a reply type that answers the request's type, echoes its sequence (and, for INIT_ACK and
//!   STEP_REPLY, its time and step), carries as many values as the session has outputs, and goes to
//!   the session's master only (an ERROR may go to anyone); only a TERMINATE ends a session.
//! - `hilp_unit`: [`hilp::RemoteUnit`] driven through a whole run by a scripted [`Link`] whose
//!   replies come from the input. Every datagram the unit sends is a request (a retransmission is the
//!   same bytes; a new request the next sequence); it waits past every datagram that does not answer
//!   its outstanding request and accepts the first that does, whose values are then the outputs; an
//!   ERROR for it ends the call with the peer's error; every delivered datagram is counted once; an
//!   error names the unit; the run ends once the script does (every receive after it times out).

use std::net::SocketAddr;
use std::path::Path;
use std::time::Duration;

use cosim::fmu::Fmu;
use cosim::scenario::Scenario;
use hilp::protocol::{self, MessageType, ReplyTiming, HEADER_LEN, MAX_DATAGRAM};
use hilp::serve::Endpoint;
use hilp::udp_unit::Link;
use hilp::{RemoteError, RemoteSpec, RemoteUnit};
use model_description::Causality;

use crate::bytes::Bytes;

/// The two senders datagrams come from: a master, and a stranger.
fn sender(which: u8) -> SocketAddr {
    if which & 1 == 0 {
        "127.0.0.1:40000".parse().unwrap()
    } else {
        "127.0.0.2:40000".parse().unwrap()
    }
}

fn is_reply(kind: MessageType) -> bool {
    matches!(
        kind,
        MessageType::InitAck
            | MessageType::StepReply
            | MessageType::TerminateAck
            | MessageType::Error
    )
}

/// The reply type that answers a request type.
fn answer_of(request: MessageType) -> Option<MessageType> {
    match request {
        MessageType::Init => Some(MessageType::InitAck),
        MessageType::StepRequest => Some(MessageType::StepReply),
        MessageType::Terminate => Some(MessageType::TerminateAck),
        _ => None,
    }
}

/// The FMU's variable names by causality: parameters, inputs, outputs, and all of them.
struct Names {
    parameters: Vec<String>,
    inputs: Vec<String>,
    outputs: Vec<String>,
    all: Vec<String>,
}

impl Names {
    fn of(fmu: &Fmu) -> Names {
        let variables = &fmu.model_description().model_variables;
        let with = |c: Causality| {
            variables
                .iter()
                .filter(|v| v.causality == c)
                .map(|v| v.name.clone())
                .collect()
        };
        Names {
            parameters: with(Causality::Parameter),
            inputs: with(Causality::Input),
            outputs: with(Causality::Output),
            all: variables.iter().map(|v| v.name.clone()).collect(),
        }
    }

    /// A name from `list`, or (one time in eight) from every variable.
    fn pick<'a>(&'a self, list: &'a [String], input: &mut Bytes<'_>) -> &'a str {
        let b = input.u8();
        let list = if b & 7 == 7 || list.is_empty() {
            &self.all
        } else {
            list
        };
        &list[usize::from(b >> 3) % list.len()]
    }
}

/// A well-formed INIT of up to 3 parameters, 7 inputs and 7 outputs named after the FMU's variables.
fn build_init(input: &mut Bytes<'_>, names: &Names, sequence: u32, out: &mut Vec<u8>) {
    let counts = input.u8();
    let (p, i, o) = (
        usize::from(counts & 3) % 4,
        usize::from(counts >> 2 & 7),
        usize::from(counts >> 5),
    );
    let mut chosen: Vec<&str> = Vec::new();
    for _ in 0..p {
        chosen.push(names.pick(&names.parameters, input));
    }
    for _ in 0..i {
        chosen.push(names.pick(&names.inputs, input));
    }
    for _ in 0..o {
        chosen.push(names.pick(&names.outputs, input));
    }
    let parameters: Vec<f64> = (0..p).map(|_| input.f64()).collect();
    let inputs: Vec<f64> = (0..i).map(|_| input.f64()).collect();
    let timing = if input.bool() {
        ReplyTiming::BeforeStep
    } else {
        ReplyTiming::AfterStep
    };
    let (start, step, stop, tolerance) = if input.bool() {
        (input.f64(), input.f64(), input.f64(), input.f64())
    } else {
        (0.0, 0.1, 10.0, 0.0)
    };
    protocol::encode_init(
        out,
        sequence,
        start,
        step,
        stop,
        tolerance,
        timing,
        &parameters,
        &inputs,
        o,
        &chosen,
    )
    .expect("a few short names fit a datagram");
}

/// What the harness knows of the server's session, from the replies it saw.
struct Session {
    peer: SocketAddr,
    outputs: u32,
}

/// Input: frames of `[control][...]`. Control bit 0 picks the sender; bits 1–2 the frame: raw bytes
/// (a length byte, then the datagram), or a well-formed STEP_REQUEST, INIT or TERMINATE built from the
/// bytes that follow; bit 3: the built message takes the next of a running sequence (else a u32 from
/// the input); bit 4: a STEP_REQUEST at the running time with step 0.1 (else time and step from the
/// input); bit 5: one byte of the datagram is then flipped.
pub fn hilp_serve(data: &[u8], fmu: &Fmu) {
    let names = Names::of(fmu);
    let mut input = Bytes::new(data);
    let mut endpoint = Endpoint::new(false).quiet();
    let mut sequence: u32 = 0;
    let mut time = 0.0;
    let mut session: Option<Session> = None;
    let mut handled = 0;
    let mut datagram = Vec::new();
    while !input.is_empty() {
        let control = input.u8();
        let from = sender(control);
        let mut next_sequence = |input: &mut Bytes<'_>| {
            if control & 8 != 0 {
                sequence = sequence.wrapping_add(1);
                sequence
            } else {
                input.u32()
            }
        };
        match control >> 1 & 3 {
            0 => datagram = input.frame().to_vec(),
            1 => {
                let seq = next_sequence(&mut input);
                let (t, h) = if control & 16 != 0 {
                    time += 0.1;
                    (time - 0.1, 0.1)
                } else {
                    (input.f64(), input.f64())
                };
                let values: Vec<f64> = (0..input.u8() % 8).map(|_| input.f64()).collect();
                protocol::encode(&mut datagram, MessageType::StepRequest, seq, t, h, &values);
            }
            2 => {
                let seq = next_sequence(&mut input);
                build_init(&mut input, &names, seq, &mut datagram);
            }
            _ => {
                let seq = next_sequence(&mut input);
                protocol::encode(&mut datagram, MessageType::Terminate, seq, time, 0.0, &[]);
            }
        }
        if control & 32 != 0 && !datagram.is_empty() {
            let at = usize::from(input.u16()) % datagram.len();
            datagram[at] ^= input.u8() | 1;
        }
        let rejected_before: u64 = endpoint.stats.rejected.iter().sum();
        let outcome = endpoint.handle(fmu, &datagram, from);
        let (reply, ended) = (outcome.reply.map(<[u8]>::to_vec), outcome.ended);
        handled += 1;
        let rejected: u64 = endpoint.stats.rejected.iter().sum();
        check_served(
            &datagram,
            from,
            reply.as_deref(),
            ended,
            rejected - rejected_before,
            &mut session,
        );
        // The harness's view of the session and the endpoint's agree.
        assert_eq!(
            endpoint.session_peer(),
            session.as_ref().map(|s| s.peer),
            "the session's master"
        );
    }
    assert_eq!(endpoint.stats.datagrams, handled);
}

fn check_served(
    datagram: &[u8],
    from: SocketAddr,
    reply: Option<&[u8]>,
    ended: bool,
    newly_rejected: u64,
    session: &mut Option<Session>,
) {
    let request = match protocol::decode_header(datagram) {
        Ok(header) if !is_reply(header.kind) => header,
        _ => {
            assert!(reply.is_none(), "a reply to garbage or to a reply type");
            assert_eq!(newly_rejected, 1, "garbage is counted once");
            assert!(!ended);
            return;
        }
    };
    let Some(reply) = reply else {
        assert!(!ended, "a session ended without a reply");
        // An INIT is always answered: INIT_ACK, the cached one, or ERROR.
        assert_ne!(request.kind, MessageType::Init, "an INIT went unanswered");
        return;
    };
    let header = protocol::decode_header(reply)
        .unwrap_or_else(|e| panic!("the server sent a datagram that does not decode: {e:?}"));
    assert!(is_reply(header.kind), "the server sent a {:?}", header.kind);
    assert_eq!(header.sequence, request.sequence, "the reply's sequence");
    if header.kind == MessageType::Error {
        assert!(
            !protocol::error_text(reply).is_empty(),
            "an ERROR without text"
        );
    } else {
        assert_eq!(
            Some(header.kind),
            answer_of(request.kind),
            "{:?} answers a {:?}",
            header.kind,
            request.kind
        );
    }
    match header.kind {
        MessageType::InitAck => {
            let init = protocol::decode_init(datagram, request).expect("INIT_ACK to a bad INIT");
            assert_eq!(header.count, init.block.output_count, "INIT_ACK's values");
            assert_eq!(header.time.to_bits(), request.time.to_bits());
            assert_eq!(header.step.to_bits(), request.step.to_bits());
            *session = Some(Session {
                peer: from,
                outputs: header.count,
            });
        }
        MessageType::StepReply => {
            let s = session.as_ref().expect("a STEP_REPLY without a session");
            assert_eq!(s.peer, from, "a STEP_REPLY to another address");
            assert_eq!(header.count, s.outputs, "STEP_REPLY's values");
            assert_eq!(header.time.to_bits(), request.time.to_bits());
            assert_eq!(header.step.to_bits(), request.step.to_bits());
        }
        MessageType::Error
            if request.kind == MessageType::Init
                && protocol::decode_init(datagram, request).is_ok() =>
        {
            // A well-formed INIT replaced the session before it failed.
            *session = None;
        }
        _ => {}
    }
    if ended {
        assert_eq!(request.kind, MessageType::Terminate, "only TERMINATE ends");
        assert!(
            session.as_ref().is_some_and(|s| s.peer == from),
            "a TERMINATE from outside the session ended it"
        );
        *session = None;
    } else if header.kind == MessageType::TerminateAck {
        // The cached TERMINATE_ACK of the session that ended: no session since.
        assert!(session.is_none(), "TERMINATE_ACK while a session goes on");
    }
}

/// One event on the scripted link, in order.
#[derive(Debug)]
enum Event {
    Sent(Vec<u8>),
    /// A datagram handed to the unit, and whether it answers the outstanding request.
    Delivered(Verdict),
    /// A receive that found nothing (the script said so, or it ended).
    Nothing,
    /// A receive that failed.
    Failed,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Verdict {
    /// The reply the outstanding request waits for.
    Answer,
    /// An ERROR for the outstanding request.
    PeerError,
    /// Anything else: to be discarded.
    Other,
}

/// The peer, played by the input: each receive takes a control byte — nothing; a raw frame; the
/// answer to the last request (values from the input), possibly with one header field off; an
/// ERROR for it; an oversized datagram; a receive error.
struct Script<'a> {
    input: Bytes<'a>,
    events: Vec<Event>,
    /// The last datagram sent.
    request: Vec<u8>,
    outputs: usize,
    /// The values of the last answer delivered.
    accepted: Option<Vec<f64>>,
}

impl Script<'_> {
    /// Whether `datagram` answers the last request (the protocol's rule, stated here independently).
    fn verdict(&self, datagram: &[u8]) -> Verdict {
        let (Ok(sent), Ok(got)) = (
            protocol::decode_header(&self.request),
            protocol::decode_header(datagram),
        ) else {
            return Verdict::Other;
        };
        if datagram.len() > MAX_DATAGRAM || got.sequence != sent.sequence {
            return Verdict::Other;
        }
        if got.kind == MessageType::Error {
            return Verdict::PeerError;
        }
        let count = if sent.kind == MessageType::Terminate {
            0
        } else {
            self.outputs
        };
        if Some(got.kind) == answer_of(sent.kind)
            && got.time.to_bits() == sent.time.to_bits()
            && got.step.to_bits() == sent.step.to_bits()
            && got.count as usize == count
        {
            Verdict::Answer
        } else {
            Verdict::Other
        }
    }
}

impl Link for Script<'_> {
    fn send(&mut self, datagram: &[u8]) -> std::io::Result<()> {
        self.request = datagram.to_vec();
        self.events.push(Event::Sent(datagram.to_vec()));
        Ok(())
    }

    fn receive(&mut self, buffer: &mut [u8], _timeout: Duration) -> std::io::Result<Option<usize>> {
        assert_eq!(buffer.len(), MAX_DATAGRAM + 1, "the receive buffer");
        if self.input.is_empty() {
            self.events.push(Event::Nothing);
            return Ok(None);
        }
        let control = self.input.u8();
        let mut datagram = Vec::new();
        match control % 8 {
            0 => {
                self.events.push(Event::Nothing);
                return Ok(None);
            }
            1 => datagram = self.input.frame().to_vec(),
            2..=4 => {
                let sent = protocol::decode_header(&self.request).expect("a request was sent");
                let kind = answer_of(sent.kind).unwrap_or(MessageType::Error);
                let count = if kind == MessageType::TerminateAck {
                    0
                } else {
                    self.outputs
                };
                let values: Vec<f64> = (0..count).map(|_| self.input.f64()).collect();
                protocol::encode(
                    &mut datagram,
                    kind,
                    sent.sequence,
                    sent.time,
                    sent.step,
                    &values,
                );
                if control % 8 == 4 {
                    // One field off: the type, sequence (stale or ahead), time, step, count or size.
                    let at = [6, 8, 16, 24, 32, 40][usize::from(self.input.u8()) % 6];
                    if at < datagram.len() {
                        datagram[at] ^= 1 << (self.input.u8() % 8);
                    } else {
                        datagram.push(0);
                    }
                }
            }
            5 => {
                let sent = protocol::decode_header(&self.request).expect("a request was sent");
                let text = String::from_utf8_lossy(self.input.frame()).into_owned();
                protocol::encode_error(&mut datagram, sent.sequence, sent.time, &text);
            }
            6 => {
                // Longer than any datagram may be: the buffer full.
                let sent = protocol::decode_header(&self.request).expect("a request was sent");
                protocol::encode(
                    &mut datagram,
                    MessageType::StepReply,
                    sent.sequence,
                    sent.time,
                    sent.step,
                    &[],
                );
                datagram.resize(buffer.len(), 0);
            }
            _ => {
                self.events.push(Event::Failed);
                let kind = if self.input.bool() {
                    std::io::ErrorKind::ConnectionRefused
                } else {
                    std::io::ErrorKind::Interrupted
                };
                return Err(kind.into());
            }
        }
        let verdict = self.verdict(&datagram);
        let carries_outputs = datagram.len() == HEADER_LEN + 8 * self.outputs;
        if verdict == Verdict::Answer && carries_outputs {
            self.accepted = Some(
                (0..self.outputs)
                    .map(|k| protocol::value(&datagram, k))
                    .collect(),
            );
        }
        self.events.push(Event::Delivered(verdict));
        buffer[..datagram.len()].copy_from_slice(&datagram);
        Ok(Some(datagram.len()))
    }
}

const UNIT: &str = "hw";

/// The remote unit's spec, from a scenario text as a user would write it.
fn spec(input: &mut Bytes<'_>) -> RemoteSpec {
    let shape = input.u8();
    let (inputs, outputs) = (usize::from(shape & 3), usize::from(shape >> 2 & 3) + 1);
    let list = |name: &str, n: usize| {
        (1..=n)
            .map(|k| format!("\"{name}{k}\""))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let policy = input.u8();
    let text = format!(
        "stop_time = 1.0\nstep = 0.1\n[units.{UNIT}]\n[units.{UNIT}.parameters]\nk = 2.0\n[units.{UNIT}.udp]\npeer = \"127.0.0.1:40000\"\ninputs = [{}]\noutputs = [{}]\nfeedthrough = {}\nretries = {}\non_timeout = \"{}\"\nmax_lost = {}\n",
        list("u", inputs),
        list("y", outputs),
        shape & 16 != 0,
        policy & 3,
        if policy & 4 != 0 { "hold" } else { "fail" },
        (policy >> 3 & 3) + 1,
    );
    let scenario = Scenario::parse(Path::new("hilp_unit.toml"), &text).expect("the scenario");
    let unit = &scenario.file.units[UNIT];
    RemoteSpec::from_scenario(&scenario, UNIT, unit).expect("the remote unit")
}

/// Input: the unit's shape and link policy (two bytes), the number of steps, then the script.
pub fn hilp_unit(data: &[u8]) {
    let mut input = Bytes::new(data);
    let spec = spec(&mut input);
    let steps = input.u8() % 12;
    let (p, i, o) = (
        spec.parameters.len() as u32,
        spec.inputs.len() as u32,
        spec.outputs.len() as u32,
    );
    let retries = spec.retries;
    let script = Script {
        input,
        events: Vec::new(),
        request: Vec::new(),
        outputs: o as usize,
        accepted: None,
    };
    let mut unit = RemoteUnit::with_link(spec, 0.1, script);
    let parameter_vrs: Vec<u32> = (0..p).collect();
    let input_vrs: Vec<u32> = (p..p + i).collect();
    let output_vrs: Vec<u32> = (p + i..p + i + o).collect();
    let mut outputs = vec![0.0; o as usize];
    let check = |result: Result<(), RemoteError>, unit: &RemoteUnit<Script<'_>>| {
        if let Err(e) = result {
            assert!(
                e.to_string().contains(&format!("unit `{UNIT}`")),
                "the error does not name the unit: {e}"
            );
            if let RemoteError::Timeout { attempts, .. } = &e {
                assert_eq!(*attempts, retries + 1, "{e}");
            }
            if let RemoteError::Peer { .. } = &e {
                assert!(
                    matches!(
                        unit_events(unit).last(),
                        Some(Event::Delivered(Verdict::PeerError))
                    ),
                    "a peer error without an ERROR: {e}"
                );
            }
            false
        } else {
            true
        }
    };
    unit.setup_experiment(None, 0.0, Some(1.0));
    unit.enter_initialization_mode();
    let mut going = check(unit.set_real(&parameter_vrs, &[2.0]), &unit)
        && check(unit.set_real(&input_vrs, &vec![0.5; i as usize]), &unit);
    going = going && check(unit.get_real(&output_vrs, &mut outputs), &unit);
    going = going && check(unit.exit_initialization_mode(), &unit);
    if going {
        read_back(&unit, &outputs);
    }
    let mut time = 0.0;
    for k in 0..steps {
        if !going {
            break;
        }
        let h = if k + 1 == steps { 0.0 } else { 0.1 };
        unit.communication_point(time, h);
        going = check(
            unit.set_real(&input_vrs, &vec![f64::from(k); i as usize]),
            &unit,
        ) && check(unit.get_real(&output_vrs, &mut outputs), &unit);
        if going {
            read_back(&unit, &outputs);
        }
        going = going && (h == 0.0 || check(unit.do_step(time, h), &unit));
        time += h;
    }
    let terminated = unit.terminate();
    check(terminated, &unit);
    check_link(unit_events(&unit), unit.stats());
}

fn unit_events<'u>(unit: &'u RemoteUnit<Script<'_>>) -> &'u [Event] {
    &unit.link().events
}

/// What a successful read of the outputs gave is the last answer's values (held after a loss).
fn read_back(unit: &RemoteUnit<Script<'_>>, outputs: &[f64]) {
    if let Some(accepted) = &unit.link().accepted {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(outputs), bits(accepted), "the outputs read");
    }
}

/// The order of events on the link, and the counters.
fn check_link(events: &[Event], stats: &hilp::LinkStats) {
    let mut last_sent: Option<&[u8]> = None;
    let mut sequence = 0;
    let (mut answers, mut others) = (0, 0);
    for (k, event) in events.iter().enumerate() {
        let next = events.get(k + 1);
        match event {
            Event::Sent(bytes) => {
                let header = protocol::decode_header(bytes)
                    .unwrap_or_else(|e| panic!("the unit sent garbage: {e:?}"));
                assert!(
                    answer_of(header.kind).is_some(),
                    "the unit sent a {:?}",
                    header.kind
                );
                if header.kind == MessageType::StepRequest {
                    assert_eq!(bytes.len() - HEADER_LEN, 8 * header.count as usize);
                }
                if last_sent == Some(bytes.as_slice()) {
                    // A retransmission: only after a receive that found nothing.
                    assert!(
                        matches!(events[k - 1], Event::Nothing),
                        "resent without a timeout"
                    );
                } else {
                    assert_eq!(header.sequence, sequence + 1, "the next sequence");
                    sequence = header.sequence;
                }
                last_sent = Some(bytes);
            }
            Event::Delivered(Verdict::Answer) => {
                answers += 1;
                assert!(
                    matches!(next, None | Some(Event::Sent(_))),
                    "the unit kept waiting after its answer: {next:?}"
                );
            }
            Event::Delivered(Verdict::Other) => {
                others += 1;
                assert!(
                    matches!(
                        next,
                        Some(Event::Delivered(_) | Event::Nothing | Event::Failed)
                    ),
                    "the unit stopped waiting after a datagram that does not answer it: {next:?}"
                );
            }
            Event::Delivered(Verdict::PeerError) => {
                assert!(
                    matches!(next, None | Some(Event::Sent(_))),
                    "the unit kept waiting after an ERROR: {next:?}"
                );
            }
            Event::Nothing | Event::Failed => {}
        }
    }
    assert_eq!(stats.replies, answers, "replies counted");
    assert_eq!(
        stats.stale + stats.rejected_total(),
        others,
        "discarded datagrams counted"
    );
}
