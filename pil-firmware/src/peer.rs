//! The HILP peer of docs/src/hil-protocol.md, for the AUV controller: parses requests, runs the session
//! and builds replies, in fixed buffers. Board-independent; `main.rs` feeds it frames and times it.
//!
//! A session starts with INIT (which also replaces a running one, so the master can start again
//! without resetting the board) and ends with TERMINATE. The controller is the FMU's
//! (`fmu-controller`) on the same configuration, and keeps the FMU's clock: t = start + h + h + …,
//! not the request's time, so that its outputs are those of the in-process run bit for bit.

use core::fmt::Write;

use auv::control::{Command, Controller, ControllerConfig, ControllerKind};
use auv::reference::{Hold, Spiral, SpiralMapping, Trajectory};
use auv::{Vector6, THRUSTERS};
use pil_frame::MAX_PAYLOAD;

const MAGIC: u32 = u32::from_le_bytes(*b"HILP");
const VERSION: u16 = 1;
const HEADER: usize = 40;
const INIT_BLOCK: usize = 40;
const INIT: u16 = 1;
const INIT_ACK: u16 = 2;
const STEP_REQUEST: u16 = 3;
const STEP_REPLY: u16 = 4;
const TERMINATE: u16 = 5;
const TERMINATE_ACK: u16 = 6;
const ERROR: u16 = 7;
/// Mode 1 of the INIT block: outputs before the step (a feedthrough unit).
const BEFORE_STEP: u32 = 1;
/// The most inputs and outputs a session can declare.
pub const MAX_SIGNALS: usize = 64;
/// How far the request's time may be from the controller's clock (which sums the steps).
const TIME_TOLERANCE: f64 = 1e-9;

/// An input of the controller.
#[derive(Clone, Copy)]
enum Input {
    Eta(usize),
    Nu(usize),
}

/// An output: a value of the [`Command`], or a measurement of the firmware itself.
#[derive(Clone, Copy)]
enum Output {
    ThrusterCmd(usize),
    EtaD(usize),
    TauCmd(usize),
    Sigma(usize),
    Alpha(usize),
    Beta(usize),
    /// Counter ticks of the last controller period: this point's `command` and the last `advance`.
    StepTicks,
    /// The most stack used since boot, bytes.
    StackHighWater,
}

/// What the firmware measured, for the outputs that report it and the report at TERMINATE.
#[derive(Clone, Copy, Default)]
pub struct Measured {
    /// Ticks of the last `advance` (set by the caller, which runs it after the reply).
    pub advance_ticks: u32,
    /// Ticks of the last controller period: `command` now plus the last `advance`.
    pub step_ticks: u32,
    /// The largest `step_ticks` of the session, and the number of steps.
    pub worst_step_ticks: u32,
    pub steps: u32,
    pub sum_step_ticks: u64,
    /// Bytes of stack used at the deepest since boot (set by the caller).
    pub stack_high_water: u32,
}

/// A running session.
struct Session {
    controller: Controller,
    time: f64,
    eta: Vector6,
    nu: Vector6,
    inputs: [Input; MAX_SIGNALS],
    input_count: usize,
    outputs: [Output; MAX_SIGNALS],
    output_count: usize,
}

/// The reply to one request, in [`Peer::reply`].
pub enum Answer {
    /// Nothing to send (a datagram that is not a request for this peer: discarded, counted).
    Discard,
    /// `Peer::reply()[..n]` is the reply.
    Reply(usize),
}

/// The work a STEP_REQUEST leaves for after its reply is sent (mode 1: advance over h).
pub struct Pending {
    command: Command,
    step: f64,
}

/// The peer: the session, the last request's sequence and reply (for retransmissions).
pub struct Peer {
    session: Option<Session>,
    last_sequence: u32,
    /// CRC-32 and length of the last request answered, so that a retransmission (the same bytes) is
    /// known without keeping the request.
    last_request: (u32, usize),
    reply: [u8; MAX_PAYLOAD],
    reply_len: usize,
    /// Why the last `advance` failed, answered to the next request.
    failure: Option<ErrorText>,
    /// Discarded datagrams (not HILP, malformed, stale).
    pub discarded: u32,
}

fn u16_at(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}
fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}
fn f64_at(b: &[u8], at: usize) -> f64 {
    let mut raw = [0u8; 8];
    raw.copy_from_slice(&b[at..at + 8]);
    f64::from_le_bytes(raw)
}

/// `name[i]` with 1 ≤ i ≤ n: the 0-based index.
fn element(name: &str, family: &str, n: usize) -> Option<usize> {
    let rest = name
        .strip_prefix(family)?
        .strip_prefix('[')?
        .strip_suffix(']')?;
    let i: usize = rest.parse().ok()?;
    (1..=n).contains(&i).then(|| i - 1)
}

fn input_named(name: &str) -> Option<Input> {
    element(name, "eta", 6)
        .map(Input::Eta)
        .or_else(|| element(name, "nu", 6).map(Input::Nu))
}

/// An output family: its name, its length and its element.
type OutputFamily = (&'static str, usize, fn(usize) -> Output);

fn output_named(name: &str) -> Option<Output> {
    Some(match name {
        "step_ticks" => Output::StepTicks,
        "stack_high_water" => Output::StackHighWater,
        _ => {
            let families: [OutputFamily; 6] = [
                ("thruster_cmd", THRUSTERS, Output::ThrusterCmd),
                ("eta_d", 6, Output::EtaD),
                ("tau_cmd", 6, Output::TauCmd),
                ("sigma", 6, Output::Sigma),
                ("alpha", 6, Output::Alpha),
                ("beta", 6, Output::Beta),
            ];
            return families
                .iter()
                .find_map(|(family, n, make)| element(name, family, *n).map(make));
        }
    })
}

/// The parameters of a session, as the AuvController FMU has them (its start values until set).
struct Parameters {
    config: ControllerConfig,
    spiral: Spiral,
    hold: bool,
    beta0: Vector6,
}

/// The parameter families this firmware knows, with the FMU's names.
const VECTOR_PARAMETERS: [&str; 12] = [
    "K1",
    "K2",
    "K3",
    "alpha0",
    "beta0",
    "epsilon",
    "lambda",
    "gamma1",
    "omega1",
    "mu",
    "alpha_min",
    "eta_d0",
];

impl Parameters {
    fn new() -> Parameters {
        Parameters {
            config: ControllerConfig::default(),
            spiral: Spiral::default(),
            hold: false,
            beta0: Vector6::zeros(),
        }
    }

    /// Sets parameter `name` (an enumeration arrives as its f64 value); an error says why not.
    fn set(&mut self, name: &str, value: f64, why: &mut ErrorText) -> Result<(), ()> {
        let enumeration = |what: &str, why: &mut ErrorText, choices: &str| {
            let _ = write!(why, "parameter {name} = {value}: {what} must be {choices}");
            Err(())
        };
        match name {
            "controller" if value == 1.0 => self.config.kind = ControllerKind::Bstsmc,
            "controller" if value == 2.0 => self.config.kind = ControllerKind::Abstsmc,
            "controller" => return enumeration("controller", why, "1 (BSTSMC) or 2 (ABSTSMC)"),
            "trajectory" if value == 1.0 || value == 2.0 => self.hold = value == 2.0,
            "trajectory" => return enumeration("trajectory", why, "1 (spiral) or 2 (hold)"),
            "spiral_mapping" if value == 1.0 => self.spiral.mapping = SpiralMapping::ReflectZ,
            "spiral_mapping" if value == 2.0 => self.spiral.mapping = SpiralMapping::RotateX,
            "spiral_mapping" => {
                return enumeration("spiral_mapping", why, "1 (reflect_z) or 2 (rotate_x)")
            }
            "U_d" => self.spiral.u_d = value,
            "w_d" => self.spiral.w_d = value,
            "r_d" => self.spiral.r_d = value,
            _ => {
                let Some((family, i)) = VECTOR_PARAMETERS
                    .iter()
                    .find_map(|f| element(name, f, 6).map(|i| (*f, i)))
                else {
                    let _ = write!(
                        why,
                        "parameter `{name}` is not known to this firmware (it takes controller, \
                         trajectory, spiral_mapping, U_d, w_d, r_d and"
                    );
                    for f in VECTOR_PARAMETERS {
                        let _ = write!(why, " {f}[1..6]");
                    }
                    let _ = write!(why, "; the nominal vehicle is the default one)");
                    return Err(());
                };
                let c = &mut self.config;
                let slot = match family {
                    "K1" => &mut c.gains.k1[i],
                    "K2" => &mut c.gains.k2[i],
                    "K3" => &mut c.gains.k3[i],
                    "alpha0" => &mut c.alpha0[i],
                    "beta0" => &mut self.beta0[i],
                    "epsilon" => &mut c.adaptation.epsilon[i],
                    "lambda" => &mut c.adaptation.lambda[i],
                    "gamma1" => &mut c.adaptation.gamma1[i],
                    "omega1" => &mut c.adaptation.omega1[i],
                    "mu" => &mut c.adaptation.mu[i],
                    "alpha_min" => &mut c.adaptation.alpha_min[i],
                    _ => &mut self.spiral.eta0[i],
                };
                *slot = value;
            }
        }
        Ok(())
    }

    /// The configuration, assembled as the FMU assembles it.
    fn config(mut self) -> ControllerConfig {
        self.config.trajectory = if self.hold {
            Trajectory::Hold(Hold {
                eta0: self.spiral.eta0,
            })
        } else {
            Trajectory::Spiral(self.spiral)
        };
        self.config.beta0 = self.config.beta0_from_parameter(&self.beta0);
        self.config
    }
}

impl Peer {
    pub const fn new() -> Peer {
        Peer {
            session: None,
            last_sequence: 0,
            last_request: (0, 0),
            reply: [0; MAX_PAYLOAD],
            reply_len: 0,
            failure: None,
            discarded: 0,
        }
    }

    pub fn reply(&self) -> &[u8] {
        &self.reply[..self.reply_len]
    }

    fn header(&mut self, kind: u16, sequence: u32, time: f64, step: f64, count: usize) {
        let r = &mut self.reply;
        r[0..4].copy_from_slice(&MAGIC.to_le_bytes());
        r[4..6].copy_from_slice(&VERSION.to_le_bytes());
        r[6..8].copy_from_slice(&kind.to_le_bytes());
        r[8..12].copy_from_slice(&sequence.to_le_bytes());
        r[12..16].fill(0);
        r[16..24].copy_from_slice(&time.to_le_bytes());
        r[24..32].copy_from_slice(&step.to_le_bytes());
        r[32..36].copy_from_slice(&(count as u32).to_le_bytes());
        r[36..40].fill(0);
        self.reply_len = HEADER;
    }

    /// ERROR with `text` (cut to fit).
    fn error(&mut self, sequence: u32, time: f64, text: &str) -> Answer {
        let n = text.len().min(MAX_PAYLOAD - HEADER);
        let mut cut = n;
        while !text.is_char_boundary(cut) {
            cut -= 1;
        }
        self.header(ERROR, sequence, time, 0.0, cut);
        self.reply[HEADER..HEADER + cut].copy_from_slice(&text.as_bytes()[..cut]);
        self.reply_len = HEADER + cut;
        Answer::Reply(self.reply_len)
    }

    fn outputs(&mut self, command: &Command, measured: Measured) {
        let Some(s) = &self.session else { return };
        let mut at = self.reply_len;
        for output in &s.outputs[..s.output_count] {
            let value = match *output {
                Output::ThrusterCmd(i) => command.thruster_cmd[i],
                Output::EtaD(i) => command.eta_d[i],
                Output::TauCmd(i) => command.tau_cmd[i],
                Output::Sigma(i) => command.errors.sigma[i],
                Output::Alpha(i) => command.alpha[i],
                Output::Beta(i) => command.beta[i],
                Output::StepTicks => measured.step_ticks as f64,
                Output::StackHighWater => measured.stack_high_water as f64,
            };
            self.reply[at..at + 8].copy_from_slice(&value.to_le_bytes());
            at += 8;
        }
        self.reply_len = at;
    }

    /// Serves one HILP message. `clock` times the controller's work (a board's counter, modulo
    /// 2^`clock_bits`). A STEP_REQUEST returns the advance over h in `pending`, to run after the
    /// reply is sent.
    pub fn handle(
        &mut self,
        message: &[u8],
        measured: &mut Measured,
        pending: &mut Option<Pending>,
        clock: &dyn Fn() -> u32,
        clock_bits: u32,
    ) -> Answer {
        if message.len() < HEADER
            || u32_at(message, 0) != MAGIC
            || u16_at(message, 4) != VERSION
            || u32_at(message, 12) != 0
            || u32_at(message, 36) != 0
        {
            self.discarded += 1;
            return Answer::Discard;
        }
        let kind = u16_at(message, 6);
        let sequence = u32_at(message, 8);
        let time = f64_at(message, 16);
        let step = f64_at(message, 24);
        let count = u32_at(message, 32) as usize;
        let request = (pil_frame::crc32(message), message.len());
        if kind != INIT && sequence == self.last_sequence && self.reply_len > 0 {
            if request == self.last_request {
                return Answer::Reply(self.reply_len); // a retransmission: the kept reply
            }
            self.discarded += 1;
            return Answer::Discard;
        }
        if kind != INIT && self.session.is_some() && sequence < self.last_sequence {
            self.discarded += 1;
            return Answer::Discard;
        }
        if kind != INIT {
            if let Some(failure) = self.failure.take() {
                self.session = None;
                return self.error(sequence, time, failure.as_str());
            }
        }
        let answer = match kind {
            INIT => {
                self.failure = None;
                *measured = Measured {
                    stack_high_water: measured.stack_high_water,
                    ..Measured::default()
                };
                self.init(message, sequence, time, step, count, measured)
            }
            STEP_REQUEST if message.len() == HEADER + 8 * count => self.step(
                message, sequence, time, step, count, measured, pending, clock, clock_bits,
            ),
            TERMINATE if message.len() == HEADER && count == 0 => {
                if self.session.take().is_none() {
                    return self.error(sequence, time, "TERMINATE without a session (INIT first)");
                }
                self.header(TERMINATE_ACK, sequence, time, step, 0);
                Answer::Reply(self.reply_len)
            }
            _ => {
                self.discarded += 1;
                return Answer::Discard;
            }
        };
        if let Answer::Reply(_) = answer {
            self.last_sequence = sequence;
            self.last_request = request;
        }
        answer
    }

    fn init(
        &mut self,
        m: &[u8],
        sequence: u32,
        time: f64,
        step: f64,
        count: usize,
        measured: &Measured,
    ) -> Answer {
        self.session = None;
        if m.len() < HEADER + INIT_BLOCK {
            self.discarded += 1;
            return Answer::Discard;
        }
        let p = u32_at(m, 40) as usize;
        let i = u32_at(m, 44) as usize;
        let o = u32_at(m, 48) as usize;
        let mode = u32_at(m, 52);
        let names_len = u32_at(m, 72) as usize;
        let values_at = HEADER + INIT_BLOCK;
        let names_at = values_at + 8 * count;
        if p + i != count || u32_at(m, 76) != 0 || names_at + names_len != m.len() {
            self.discarded += 1;
            return Answer::Discard;
        }
        let mut why = ErrorText::default();
        if mode != BEFORE_STEP {
            return self.error(
                sequence,
                time,
                "this firmware is a controller (outputs before the step): declare the unit with \
                 feedthrough = true",
            );
        }
        if i > MAX_SIGNALS || o > MAX_SIGNALS {
            let _ = write!(
                why,
                "{i} inputs and {o} outputs: this firmware takes at most {MAX_SIGNALS} of each"
            );
            return self.error(sequence, time, why.as_str());
        }
        let Ok(names) = core::str::from_utf8(&m[names_at..]) else {
            return self.error(sequence, time, "the names are not UTF-8");
        };
        let mut names = names.split_terminator('\n');
        let mut parameters = Parameters::new();
        let mut session_inputs = [Input::Eta(0); MAX_SIGNALS];
        let mut session_outputs = [Output::StepTicks; MAX_SIGNALS];
        let (mut eta, mut nu) = (Vector6::zeros(), Vector6::zeros());
        for k in 0..p + i + o {
            let Some(name) = names.next() else {
                return self.error(
                    sequence,
                    time,
                    "fewer names than parameters, inputs and outputs",
                );
            };
            if k < p {
                let value = f64_at(m, values_at + 8 * k);
                if parameters.set(name, value, &mut why).is_err() {
                    return self.error(sequence, time, why.as_str());
                }
            } else if k < p + i {
                let Some(input) = input_named(name) else {
                    let _ = write!(why, "input `{name}` is not known to this firmware (it takes eta[1..6], nu[1..6])");
                    return self.error(sequence, time, why.as_str());
                };
                let value = f64_at(m, values_at + 8 * k);
                match input {
                    Input::Eta(j) => eta[j] = value,
                    Input::Nu(j) => nu[j] = value,
                }
                session_inputs[k - p] = input;
            } else {
                let Some(output) = output_named(name) else {
                    let _ = write!(why, "output `{name}` is not known to this firmware (it gives thruster_cmd[1..8], eta_d, tau_cmd, sigma, alpha, beta[1..6], step_ticks, stack_high_water)");
                    return self.error(sequence, time, why.as_str());
                };
                session_outputs[k - p - i] = output;
            }
        }
        let controller = match Controller::new(parameters.config()) {
            Ok(c) => c,
            Err(e) => {
                let _ = write!(why, "{e}");
                return self.error(sequence, time, why.as_str());
            }
        };
        let command = match controller.command(time, &eta, &nu) {
            Ok(c) => c,
            Err(e) => {
                let _ = write!(why, "at the start time: {e}");
                return self.error(sequence, time, why.as_str());
            }
        };
        self.session = Some(Session {
            controller,
            time,
            eta,
            nu,
            inputs: session_inputs,
            input_count: i,
            outputs: session_outputs,
            output_count: o,
        });
        self.header(INIT_ACK, sequence, time, step, o);
        self.outputs(&command, *measured);
        Answer::Reply(self.reply_len)
    }

    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        m: &[u8],
        sequence: u32,
        time: f64,
        step: f64,
        count: usize,
        measured: &mut Measured,
        pending: &mut Option<Pending>,
        clock: &dyn Fn() -> u32,
        clock_bits: u32,
    ) -> Answer {
        let mut why = ErrorText::default();
        let Some(s) = &mut self.session else {
            return self.error(
                sequence,
                time,
                "STEP_REQUEST without a session (INIT first)",
            );
        };
        if count != s.input_count {
            self.discarded += 1;
            return Answer::Discard;
        }
        if !(step >= 0.0 && step.is_finite())
            || (time - s.time).abs() > TIME_TOLERANCE * s.time.abs().max(1.0)
        {
            let _ = write!(
                why,
                "STEP_REQUEST at t = {time} s with h = {step} s, but the controller's clock is at {} s \
                 (a skipped request? this firmware does not catch up)",
                s.time
            );
            return self.error(sequence, time, why.as_str());
        }
        for (k, input) in s.inputs[..s.input_count].iter().enumerate() {
            let value = f64_at(m, HEADER + 8 * k);
            match *input {
                Input::Eta(j) => s.eta[j] = value,
                Input::Nu(j) => s.nu[j] = value,
            }
        }
        let started = clock();
        let command = s.controller.command(s.time, &s.eta, &s.nu);
        let spent = crate::board::elapsed(started, clock(), clock_bits);
        let command = match command {
            Ok(c) => c,
            Err(e) => {
                let _ = write!(why, "{e}");
                return self.error(sequence, time, why.as_str());
            }
        };
        measured.step_ticks = measured.advance_ticks.saturating_add(spent);
        measured.worst_step_ticks = measured.worst_step_ticks.max(measured.step_ticks);
        measured.sum_step_ticks += measured.step_ticks as u64;
        measured.steps += 1;
        let output_count = s.output_count;
        if step > 0.0 {
            *pending = Some(Pending { command, step });
        }
        self.header(STEP_REPLY, sequence, time, step, output_count);
        self.outputs(&command, *measured);
        Answer::Reply(self.reply_len)
    }

    /// Advances the controller over the step of the last STEP_REQUEST (after its reply went out);
    /// a failure is answered to the next request.
    pub fn advance(&mut self, pending: Pending) {
        let Some(s) = &mut self.session else {
            return;
        };
        match s.controller.advance(&pending.command, pending.step) {
            // One clock with the plant, as the FMU keeps it: t_{k+1} = t_k + h.
            Ok(()) => s.time += pending.step,
            Err(e) => {
                let mut text = ErrorText::default();
                let _ = write!(text, "advancing the controller after t = {} s: {e}", s.time);
                self.failure = Some(text);
            }
        }
    }

    /// Whether a session runs.
    pub fn in_session(&self) -> bool {
        self.session.is_some()
    }
}

/// An error message in a fixed buffer (what does not fit is cut at a character boundary): error
/// paths do not allocate.
pub struct ErrorText {
    bytes: [u8; 512],
    len: usize,
}

impl Default for ErrorText {
    fn default() -> Self {
        ErrorText {
            bytes: [0; 512],
            len: 0,
        }
    }
}

impl ErrorText {
    pub fn as_str(&self) -> &str {
        core::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }
}

impl Write for ErrorText {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        let mut cut = s.len().min(self.bytes.len() - self.len);
        while !s.is_char_boundary(cut) {
            cut -= 1;
        }
        self.bytes[self.len..self.len + cut].copy_from_slice(&s.as_bytes()[..cut]);
        self.len += cut;
        Ok(())
    }
}
