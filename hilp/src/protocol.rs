//! The HIL wire protocol, version 1: one UDP datagram per message, little-endian, fixed layout.
//!
//! The full specification, written for someone implementing the peer side in C on a microcontroller,
//! is `docs/src/hil-protocol.md`; this module is its reference implementation and the two must agree.
//!
//! ```text
//! offset size  field
//!  0      4    magic     u32  0x504C4948 (the bytes 'H' 'I' 'L' 'P')
//!  4      2    version   u16  1
//!  6      2    type      u16  MessageType
//!  8      4    sequence  u32  request number; a reply echoes its request's
//! 12      4    flags     u32  0 (reserved)
//! 16      8    time      f64  simulation time t_k, s
//! 24      8    step      f64  communication step h_k, s (0 = evaluate only, do not advance)
//! 32      4    count     u32  number of f64 values after the header (ERROR: bytes of text)
//! 36      4    reserved  u32  0 (keeps the values 8-byte aligned)
//! 40   8·count values    f64[count]
//! ```
//!
//! INIT carries an [`InitBlock`] (40 bytes) between the header and its values, and the names after them.
//!
//! Everything here works on caller-provided buffers: encoding and decoding never allocate, so the
//! per-step exchange stays allocation-free.

/// `'H' 'I' 'L' 'P'` read as a little-endian u32.
pub const MAGIC: u32 = u32::from_le_bytes(*b"HILP");
/// The protocol version this module speaks; any other is rejected.
pub const VERSION: u16 = 1;
/// Size of the common header.
pub const HEADER_LEN: usize = 40;
/// Size of the INIT block that follows the header of an INIT message.
pub const INIT_BLOCK_LEN: usize = 40;
/// The largest UDP payload over IPv4 (65535 − 8 UDP − 20 IP): no message may be longer.
pub const MAX_DATAGRAM: usize = 65_507;
/// The most f64 values one STEP message can carry.
pub const MAX_VALUES: usize = (MAX_DATAGRAM - HEADER_LEN) / 8;

/// The message types. Requests go from the master to the peer, replies back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u16)]
pub enum MessageType {
    /// Master → peer: start a session (parameters, initial inputs, names); answered by INIT_ACK.
    Init = 1,
    /// Peer → master: initialised; the outputs at the start time.
    InitAck = 2,
    /// Master → peer: the inputs at t_k and the step h_k; answered by STEP_REPLY.
    StepRequest = 3,
    /// Peer → master: the outputs (at t_k + h_k, or at t_k for a feedthrough unit; see [`ReplyTiming`]).
    StepReply = 4,
    /// Master → peer: the run is over; answered by TERMINATE_ACK.
    Terminate = 5,
    /// Peer → master: terminated.
    TerminateAck = 6,
    /// Peer → master: the request with this sequence cannot be served; `count` bytes of UTF-8 text say why.
    Error = 7,
}

impl MessageType {
    pub fn from_u16(value: u16) -> Option<MessageType> {
        Some(match value {
            1 => MessageType::Init,
            2 => MessageType::InitAck,
            3 => MessageType::StepRequest,
            4 => MessageType::StepReply,
            5 => MessageType::Terminate,
            6 => MessageType::TerminateAck,
            7 => MessageType::Error,
            _ => return None,
        })
    }

    /// The name used in the specification and in messages.
    pub fn name(self) -> &'static str {
        match self {
            MessageType::Init => "INIT",
            MessageType::InitAck => "INIT_ACK",
            MessageType::StepRequest => "STEP_REQUEST",
            MessageType::StepReply => "STEP_REPLY",
            MessageType::Terminate => "TERMINATE",
            MessageType::TerminateAck => "TERMINATE_ACK",
            MessageType::Error => "ERROR",
        }
    }
}

/// Which outputs a STEP_REPLY carries (the INIT block's `mode`), so that a remote unit follows the same
/// timing as an in-process FMU (design.md §4) with one round trip per communication step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum ReplyTiming {
    /// Mode 0, for a unit whose outputs depend on its state only (a plant): the peer applies the
    /// inputs, advances over [t_k, t_k + h_k), and replies with the outputs at t_k + h_k. The master
    /// uses them at the next communication point.
    AfterStep = 0,
    /// Mode 1, for a unit with direct feedthrough (a controller): the peer applies the inputs, replies
    /// with the outputs at t_k computed from them, then advances over [t_k, t_k + h_k) with the inputs
    /// held (before it answers the next request).
    BeforeStep = 1,
}

impl ReplyTiming {
    pub fn from_u32(value: u32) -> Option<ReplyTiming> {
        match value {
            0 => Some(ReplyTiming::AfterStep),
            1 => Some(ReplyTiming::BeforeStep),
            _ => None,
        }
    }
}

/// The common header of every message.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Header {
    pub kind: MessageType,
    pub sequence: u32,
    pub time: f64,
    pub step: f64,
    pub count: u32,
}

/// The INIT block (offsets 40..80 of an INIT message).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitBlock {
    pub parameter_count: u32,
    pub input_count: u32,
    pub output_count: u32,
    pub timing: ReplyTiming,
    pub stop_time: f64,
    /// The tolerance for `fmi2SetupExperiment`; 0 = none given.
    pub tolerance: f64,
    /// Bytes of names after the values.
    pub names_len: u32,
}

/// Why a datagram was rejected. Each kind is counted separately.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Reject {
    /// Shorter than the header, or its length does not match `count`.
    Size,
    Magic,
    Version,
    /// Unknown type, or a type that is not expected here (a request sent to the master, say).
    Type,
    /// Non-zero flags or reserved fields.
    Reserved,
    /// A sequence number ahead of the outstanding request (nothing was sent with it).
    Sequence,
    /// A reply whose time or step differs from its request's.
    Time,
    /// A value count different from the declared number of outputs (or inputs).
    Count,
    /// A malformed INIT block or names.
    Init,
}

impl Reject {
    pub const ALL: [Reject; 9] = [
        Reject::Size,
        Reject::Magic,
        Reject::Version,
        Reject::Type,
        Reject::Reserved,
        Reject::Sequence,
        Reject::Time,
        Reject::Count,
        Reject::Init,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Reject::Size => "size",
            Reject::Magic => "magic",
            Reject::Version => "version",
            Reject::Type => "type",
            Reject::Reserved => "reserved fields",
            Reject::Sequence => "sequence",
            Reject::Time => "time",
            Reject::Count => "value count",
            Reject::Init => "INIT block",
        }
    }

    pub fn index(self) -> usize {
        self as usize
    }
}

#[inline]
fn u16_at(bytes: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([bytes[at], bytes[at + 1]])
}

#[inline]
fn u32_at(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
}

#[inline]
fn f64_at(bytes: &[u8], at: usize) -> f64 {
    let mut raw = [0u8; 8];
    raw.copy_from_slice(&bytes[at..at + 8]);
    f64::from_le_bytes(raw)
}

/// Checks the header of `datagram` (size, magic, version, type, reserved fields, and that the length
/// matches `count`) and returns it. INIT's own block is checked by [`decode_init`].
pub fn decode_header(datagram: &[u8]) -> Result<Header, Reject> {
    if datagram.len() < HEADER_LEN {
        return Err(Reject::Size);
    }
    if u32_at(datagram, 0) != MAGIC {
        return Err(Reject::Magic);
    }
    if u16_at(datagram, 4) != VERSION {
        return Err(Reject::Version);
    }
    let kind = MessageType::from_u16(u16_at(datagram, 6)).ok_or(Reject::Type)?;
    if u32_at(datagram, 12) != 0 || u32_at(datagram, 36) != 0 {
        return Err(Reject::Reserved);
    }
    let header = Header {
        kind,
        sequence: u32_at(datagram, 8),
        time: f64_at(datagram, 16),
        step: f64_at(datagram, 24),
        count: u32_at(datagram, 32),
    };
    let count = header.count as usize;
    let expected = match kind {
        MessageType::Error => Some(HEADER_LEN + count),
        // INIT's length depends on its block; decode_init checks it.
        MessageType::Init => None,
        _ => Some(HEADER_LEN + 8 * count),
    };
    match expected {
        Some(length) if length != datagram.len() => Err(Reject::Size),
        _ => Ok(header),
    }
}

/// The `time` field of an encoded message (at least a header long).
#[inline]
pub fn time_of(datagram: &[u8]) -> f64 {
    f64_at(datagram, 16)
}

/// The `step` field of an encoded message (at least a header long).
#[inline]
pub fn step_of(datagram: &[u8]) -> f64 {
    f64_at(datagram, 24)
}

/// The `index`-th f64 value of a STEP/ACK message (after the header).
#[inline]
pub fn value(datagram: &[u8], index: usize) -> f64 {
    f64_at(datagram, HEADER_LEN + 8 * index)
}

/// Copies the values of a checked message into `out` (whose length is the count).
#[inline]
pub fn read_values(datagram: &[u8], out: &mut [f64]) {
    for (i, v) in out.iter_mut().enumerate() {
        *v = value(datagram, i);
    }
}

/// The text of an ERROR message (invalid UTF-8 replaced).
pub fn error_text(datagram: &[u8]) -> String {
    String::from_utf8_lossy(&datagram[HEADER_LEN.min(datagram.len())..]).into_owned()
}

/// Writes a header into `out[..HEADER_LEN]`.
fn put_header(out: &mut Vec<u8>, header: &Header) {
    out.extend_from_slice(&MAGIC.to_le_bytes());
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(header.kind as u16).to_le_bytes());
    out.extend_from_slice(&header.sequence.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&header.time.to_le_bytes());
    out.extend_from_slice(&header.step.to_le_bytes());
    out.extend_from_slice(&header.count.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
}

/// Encodes a message whose body is `values` (STEP_REQUEST, STEP_REPLY, INIT_ACK, TERMINATE, …) into
/// `out`, replacing its contents. With `out` of capacity ≥ `HEADER_LEN + 8 · values.len()` this does
/// not allocate.
pub fn encode(
    out: &mut Vec<u8>,
    kind: MessageType,
    sequence: u32,
    time: f64,
    step: f64,
    values: &[f64],
) {
    out.clear();
    put_header(
        out,
        &Header {
            kind,
            sequence,
            time,
            step,
            count: values.len() as u32,
        },
    );
    for v in values {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// Encodes an ERROR message carrying `text` (cut to fit one datagram, at a character boundary).
pub fn encode_error(out: &mut Vec<u8>, sequence: u32, time: f64, text: &str) {
    let mut end = text.len().min(MAX_DATAGRAM - HEADER_LEN);
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    out.clear();
    put_header(
        out,
        &Header {
            kind: MessageType::Error,
            sequence,
            time,
            step: 0.0,
            count: end as u32,
        },
    );
    out.extend_from_slice(&text.as_bytes()[..end]);
}

/// What an INIT message says.
#[derive(Debug, Clone, PartialEq)]
pub struct Init<'a> {
    pub header: Header,
    pub block: InitBlock,
    pub parameters: Vec<f64>,
    pub inputs: Vec<f64>,
    /// Parameter, input and output names, in that order.
    pub names: Vec<&'a str>,
}

/// Encodes INIT. `names` are the parameter, input and output names, in that order (each must be free
/// of `'\n'`); `parameters` and `inputs` are the values. Returns `Err` with a reason if the message
/// would not fit one datagram.
#[allow(clippy::too_many_arguments)]
pub fn encode_init(
    out: &mut Vec<u8>,
    sequence: u32,
    start_time: f64,
    step: f64,
    stop_time: f64,
    tolerance: f64,
    timing: ReplyTiming,
    parameters: &[f64],
    inputs: &[f64],
    output_count: usize,
    names: &[&str],
) -> Result<(), String> {
    let names_len: usize = names.iter().map(|n| n.len() + 1).sum();
    let total = HEADER_LEN + INIT_BLOCK_LEN + 8 * (parameters.len() + inputs.len()) + names_len;
    if total > MAX_DATAGRAM {
        return Err(format!(
            "INIT would be {total} bytes, more than one UDP datagram ({MAX_DATAGRAM}); declare fewer parameters or shorter names"
        ));
    }
    out.clear();
    put_header(
        out,
        &Header {
            kind: MessageType::Init,
            sequence,
            time: start_time,
            step,
            count: (parameters.len() + inputs.len()) as u32,
        },
    );
    out.extend_from_slice(&(parameters.len() as u32).to_le_bytes());
    out.extend_from_slice(&(inputs.len() as u32).to_le_bytes());
    out.extend_from_slice(&(output_count as u32).to_le_bytes());
    out.extend_from_slice(&(timing as u32).to_le_bytes());
    out.extend_from_slice(&stop_time.to_le_bytes());
    out.extend_from_slice(&tolerance.to_le_bytes());
    out.extend_from_slice(&(names_len as u32).to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    for v in parameters.iter().chain(inputs) {
        out.extend_from_slice(&v.to_le_bytes());
    }
    for name in names {
        out.extend_from_slice(name.as_bytes());
        out.push(b'\n');
    }
    Ok(())
}

/// Decodes an INIT message whose header [`decode_header`] accepted: the block, the values, and the
/// names (which must be UTF-8, one per parameter, input and output, each ended by `'\n'`).
pub fn decode_init(datagram: &[u8], header: Header) -> Result<Init<'_>, Reject> {
    if datagram.len() < HEADER_LEN + INIT_BLOCK_LEN {
        return Err(Reject::Size);
    }
    let at = HEADER_LEN;
    let block = InitBlock {
        parameter_count: u32_at(datagram, at),
        input_count: u32_at(datagram, at + 4),
        output_count: u32_at(datagram, at + 8),
        timing: ReplyTiming::from_u32(u32_at(datagram, at + 12)).ok_or(Reject::Init)?,
        stop_time: f64_at(datagram, at + 16),
        tolerance: f64_at(datagram, at + 24),
        names_len: u32_at(datagram, at + 32),
    };
    if u32_at(datagram, at + 36) != 0 {
        return Err(Reject::Reserved);
    }
    let (p, i) = (block.parameter_count as usize, block.input_count as usize);
    if p.checked_add(i) != Some(header.count as usize) {
        return Err(Reject::Count);
    }
    let values_at = HEADER_LEN + INIT_BLOCK_LEN;
    let names_at = values_at + 8 * (p + i);
    if names_at.checked_add(block.names_len as usize) != Some(datagram.len()) {
        return Err(Reject::Size);
    }
    let read = |first: usize, n: usize| -> Vec<f64> {
        (0..n)
            .map(|k| f64_at(datagram, values_at + 8 * (first + k)))
            .collect()
    };
    let text = std::str::from_utf8(&datagram[names_at..]).map_err(|_| Reject::Init)?;
    let names: Vec<&str> = match text.strip_suffix('\n') {
        Some(body) => body.split('\n').collect(),
        None if text.is_empty() => Vec::new(),
        None => return Err(Reject::Init),
    };
    if names.len() != p + i + block.output_count as usize || names.iter().any(|n| n.is_empty()) {
        return Err(Reject::Init);
    }
    Ok(Init {
        header,
        block,
        parameters: read(0, p),
        inputs: read(p, i),
        names,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn magic_spells_hilp_in_memory_order() {
        let mut out = Vec::new();
        encode(&mut out, MessageType::TerminateAck, 9, 1.5, 0.0, &[]);
        assert_eq!(&out[..4], b"HILP");
        assert_eq!(out.len(), HEADER_LEN);
    }

    /// The layout of the specification, byte by byte, written out by hand.
    #[test]
    fn step_request_layout_matches_the_specification() {
        let mut out = Vec::new();
        encode(
            &mut out,
            MessageType::StepRequest,
            0x0102_0304,
            0.5,
            0.25,
            &[1.0, -2.0],
        );
        let mut expected = Vec::new();
        expected.extend_from_slice(&[0x48, 0x49, 0x4C, 0x50]); // "HILP"
        expected.extend_from_slice(&[1, 0]); // version 1
        expected.extend_from_slice(&[3, 0]); // STEP_REQUEST
        expected.extend_from_slice(&[4, 3, 2, 1]); // sequence
        expected.extend_from_slice(&[0; 4]); // flags
        expected.extend_from_slice(&[0, 0, 0, 0, 0, 0, 0xE0, 0x3F]); // 0.5
        expected.extend_from_slice(&[0, 0, 0, 0, 0, 0, 0xD0, 0x3F]); // 0.25
        expected.extend_from_slice(&[2, 0, 0, 0]); // count
        expected.extend_from_slice(&[0; 4]); // reserved
        expected.extend_from_slice(&[0, 0, 0, 0, 0, 0, 0xF0, 0x3F]); // 1.0
        expected.extend_from_slice(&[0, 0, 0, 0, 0, 0, 0, 0xC0]); // -2.0
        assert_eq!(out, expected);
        let header = decode_header(&out).unwrap();
        assert_eq!(
            header,
            Header {
                kind: MessageType::StepRequest,
                sequence: 0x0102_0304,
                time: 0.5,
                step: 0.25,
                count: 2
            }
        );
        let mut values = [0.0; 2];
        read_values(&out, &mut values);
        assert_eq!(values, [1.0, -2.0]);
    }

    #[test]
    fn every_header_defect_is_named() {
        let mut good = Vec::new();
        encode(&mut good, MessageType::StepReply, 1, 0.0, 0.1, &[3.0]);
        assert!(decode_header(&good).is_ok());
        let defect = |at: usize, byte: u8| {
            let mut bad = good.clone();
            bad[at] = byte;
            decode_header(&bad)
        };
        assert_eq!(decode_header(&good[..39]), Err(Reject::Size));
        assert_eq!(decode_header(&good[..47]), Err(Reject::Size));
        assert_eq!(defect(0, b'X'), Err(Reject::Magic));
        assert_eq!(defect(4, 2), Err(Reject::Version));
        assert_eq!(defect(6, 0), Err(Reject::Type));
        assert_eq!(defect(6, 8), Err(Reject::Type));
        assert_eq!(defect(12, 1), Err(Reject::Reserved));
        assert_eq!(defect(36, 1), Err(Reject::Reserved));
        assert_eq!(defect(32, 2), Err(Reject::Size));
    }

    #[test]
    fn init_round_trips_and_its_defects_are_rejected() {
        let mut out = Vec::new();
        encode_init(
            &mut out,
            1,
            0.0,
            0.01,
            180.0,
            0.125,
            ReplyTiming::BeforeStep,
            &[2.0],
            &[0.5, 0.25],
            1,
            &["controller", "eta[1]", "eta[2]", "thruster_cmd[1]"],
        )
        .unwrap();
        // docs/src/hil-protocol.md §2 and §4, byte by byte, written out by hand.
        let mut expected = Vec::new();
        expected.extend_from_slice(b"HILP");
        expected.extend_from_slice(&[1, 0]); // version 1
        expected.extend_from_slice(&[1, 0]); // INIT
        expected.extend_from_slice(&[1, 0, 0, 0]); // sequence 1
        expected.extend_from_slice(&[0; 4]); // flags
        expected.extend_from_slice(&[0; 8]); // time 0.0
        expected.extend_from_slice(&[0x7B, 0x14, 0xAE, 0x47, 0xE1, 0x7A, 0x84, 0x3F]); // step 0.01
        expected.extend_from_slice(&[3, 0, 0, 0]); // count = P + I
        expected.extend_from_slice(&[0; 4]); // reserved
        expected.extend_from_slice(&[1, 0, 0, 0]); // 40: parameter_count P
        expected.extend_from_slice(&[2, 0, 0, 0]); // 44: input_count I
        expected.extend_from_slice(&[1, 0, 0, 0]); // 48: output_count O
        expected.extend_from_slice(&[1, 0, 0, 0]); // 52: mode 1 = before step (feedthrough)
        expected.extend_from_slice(&[0, 0, 0, 0, 0, 0x80, 0x66, 0x40]); // 56: stop_time 180.0
        expected.extend_from_slice(&[0, 0, 0, 0, 0, 0, 0xC0, 0x3F]); // 64: tolerance 0.125
        expected.extend_from_slice(&[41, 0, 0, 0]); // 72: names_length 11 + 7 + 7 + 16
        expected.extend_from_slice(&[0; 4]); // 76: reserved
        expected.extend_from_slice(&[0, 0, 0, 0, 0, 0, 0, 0x40]); // 80: parameter 2.0
        expected.extend_from_slice(&[0, 0, 0, 0, 0, 0, 0xE0, 0x3F]); // input 0.5
        expected.extend_from_slice(&[0, 0, 0, 0, 0, 0, 0xD0, 0x3F]); // input 0.25
        expected.extend_from_slice(b"controller\neta[1]\neta[2]\nthruster_cmd[1]\n");
        assert_eq!(expected.len(), 80 + 8 * 3 + 41);
        assert_eq!(out, expected);
        let header = decode_header(&out).unwrap();
        let init = decode_init(&out, header).unwrap();
        assert_eq!(init.parameters, [2.0]);
        assert_eq!(init.inputs, [0.5, 0.25]);
        assert_eq!(init.block.stop_time, 180.0);
        assert_eq!(init.block.tolerance, 0.125);
        assert_eq!(init.block.timing, ReplyTiming::BeforeStep);
        assert_eq!(
            init.names,
            ["controller", "eta[1]", "eta[2]", "thruster_cmd[1]"]
        );
        // Truncated names, a wrong mode, a count that disagrees with the block.
        assert_eq!(
            decode_init(&out[..out.len() - 1], header),
            Err(Reject::Size)
        );
        let mut bad = out.clone();
        bad[HEADER_LEN + 12] = 7;
        assert_eq!(decode_init(&bad, header), Err(Reject::Init));
        let mut bad = out.clone();
        bad[HEADER_LEN] = 2;
        assert_eq!(decode_init(&bad, header), Err(Reject::Count));
        let mut bad = out.clone();
        let last = bad.len() - 1;
        bad[last] = b'x';
        assert_eq!(decode_init(&bad, header), Err(Reject::Init));
    }

    #[test]
    fn error_text_is_cut_at_a_character_boundary() {
        let mut out = Vec::new();
        let long = "é".repeat(MAX_DATAGRAM);
        encode_error(&mut out, 3, 1.0, &long);
        assert!(out.len() <= MAX_DATAGRAM);
        let header = decode_header(&out).unwrap();
        assert_eq!(header.kind, MessageType::Error);
        assert!(error_text(&out).chars().all(|c| c == 'é'));
    }
}
