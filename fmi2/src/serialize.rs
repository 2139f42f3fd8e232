//! The serialized FMU state: portable (little-endian, fixed layout) and versioned, so a state
//! saved by one build or machine is either restored exactly or rejected with a clear reason.
//!
//! ```text
//! offset  size  field
//! 0       8     magic "FMI2RSST"
//! 8       2     format version (u16) = FORMAT_VERSION
//! 10      2     GUID length g (u16)
//! 12      g     GUID (UTF-8) of the FMU that wrote it
//! 12+g    1     state-machine state (0 instantiated … 8 fatal)
//! 13+g    8     current time (f64)
//! 21+g    8     start time (f64)
//! 29+g    1     stop time defined (0/1)
//! 30+g    8     stop time (f64)
//! 38+g    8     payload length p (u64)
//! 46+g    p     model payload (Model::serialize_state)
//! ```

use crate::state_machine::Phase;

pub const MAGIC: &[u8; 8] = b"FMI2RSST";
pub const FORMAT_VERSION: u16 = 1;

/// The layer's part of an FMU state (everything but the model's own state).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Header {
    pub phase: Phase,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

/// Writes header and payload.
pub fn encode(guid: &str, header: &Header, payload: &[u8]) -> Vec<u8> {
    let mut w = StateWriter::with_capacity(46 + guid.len() + payload.len());
    w.bytes(MAGIC);
    w.u16(FORMAT_VERSION);
    w.u16(guid.len() as u16);
    w.bytes(guid.as_bytes());
    w.u8(header.phase.code());
    w.f64(header.time);
    w.f64(header.start_time);
    w.bool(header.stop_time.is_some());
    w.f64(header.stop_time.unwrap_or(0.0));
    w.u64(payload.len() as u64);
    w.bytes(payload);
    w.into_inner()
}

/// Checks the header against this FMU's GUID and returns it with the model payload.
pub fn decode<'a>(guid: &str, bytes: &'a [u8]) -> Result<(Header, &'a [u8]), String> {
    let mut r = StateReader::new(bytes);
    let magic = r.take(8).map_err(|_| {
        format!(
            "{} bytes are too short to be a serialized FMU state",
            bytes.len()
        )
    })?;
    if magic != MAGIC {
        return Err(format!(
            "not a serialized FMU state of this layer (magic {magic:02x?}, expected \"FMI2RSST\")"
        ));
    }
    let version = r.u16()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}; this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let n = r.u16()? as usize;
    let their_guid = r.take(n)?;
    if their_guid != guid.as_bytes() {
        return Err(format!(
            "serialized FMU state belongs to GUID {}, this FMU is {guid}",
            String::from_utf8_lossy(their_guid)
        ));
    }
    let code = r.u8()?;
    let phase =
        Phase::from_code(code).ok_or_else(|| format!("invalid state-machine state {code}"))?;
    let time = r.f64()?;
    let start_time = r.f64()?;
    let stop_defined = r.bool()?;
    let stop = r.f64()?;
    let len = r.u64()?;
    let payload =
        r.take(usize::try_from(len).map_err(|_| "payload length overflows".to_string())?)?;
    r.finish()?;
    if !time.is_finite() || !start_time.is_finite() {
        return Err("serialized FMU state has a non-finite time".into());
    }
    Ok((
        Header {
            phase,
            time,
            start_time,
            stop_time: stop_defined.then_some(stop),
        },
        payload,
    ))
}

/// Little-endian writer for model payloads.
#[derive(Debug, Default, Clone)]
pub struct StateWriter {
    buf: Vec<u8>,
}

impl StateWriter {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn with_capacity(n: usize) -> Self {
        StateWriter {
            buf: Vec::with_capacity(n),
        }
    }
    /// Wraps an existing buffer (e.g. the `out` of `Model::serialize_state`) to append to it.
    pub fn append_to(buf: &mut Vec<u8>) -> AppendWriter<'_> {
        AppendWriter { buf }
    }
    pub fn bytes(&mut self, b: &[u8]) {
        self.buf.extend_from_slice(b);
    }
    pub fn u8(&mut self, x: u8) {
        self.buf.push(x);
    }
    pub fn u16(&mut self, x: u16) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn i32(&mut self, x: i32) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn f64(&mut self, x: f64) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn bool(&mut self, x: bool) {
        self.u8(u8::from(x));
    }
    pub fn into_inner(self) -> Vec<u8> {
        self.buf
    }
}

/// Little-endian appender onto a borrowed buffer (what `Model::serialize_state` receives).
#[derive(Debug)]
pub struct AppendWriter<'a> {
    buf: &'a mut Vec<u8>,
}

impl AppendWriter<'_> {
    pub fn u8(&mut self, x: u8) {
        self.buf.push(x);
    }
    pub fn bool(&mut self, x: bool) {
        self.u8(u8::from(x));
    }
    pub fn i32(&mut self, x: i32) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    pub fn u64(&mut self, x: u64) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    pub fn f64(&mut self, x: f64) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    pub fn f64s(&mut self, xs: &[f64]) {
        for x in xs {
            self.f64(*x);
        }
    }
    /// Length-prefixed (u64) UTF-8.
    pub fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        self.buf.extend_from_slice(s.as_bytes());
    }
}

/// Little-endian reader with bounds checks; every error names what was being read.
#[derive(Debug, Clone)]
pub struct StateReader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> StateReader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        StateReader { bytes, pos: 0 }
    }
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|e| *e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "serialized state truncated: need {n} bytes at offset {}, have {}",
                    self.pos,
                    self.bytes.len()
                )
            })?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let s = self.take(N)?;
        let mut a = [0; N];
        a.copy_from_slice(s);
        Ok(a)
    }
    pub fn u8(&mut self) -> Result<u8, String> {
        Ok(self.array::<1>()?[0])
    }
    pub fn bool(&mut self) -> Result<bool, String> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!(
                "invalid boolean byte {b} at offset {}",
                self.pos - 1
            )),
        }
    }
    pub fn u16(&mut self) -> Result<u16, String> {
        Ok(u16::from_le_bytes(self.array()?))
    }
    pub fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.array()?))
    }
    pub fn i32(&mut self) -> Result<i32, String> {
        Ok(i32::from_le_bytes(self.array()?))
    }
    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.array()?))
    }
    pub fn f64s(&mut self, out: &mut [f64]) -> Result<(), String> {
        for x in out {
            *x = self.f64()?;
        }
        Ok(())
    }
    pub fn str(&mut self) -> Result<String, String> {
        let n = usize::try_from(self.u64()?).map_err(|_| "string length overflows".to_string())?;
        let b = self.take(n)?;
        String::from_utf8(b.to_vec())
            .map_err(|e| format!("invalid UTF-8 in serialized string: {e}"))
    }
    /// Errors if bytes are left over (a payload of the wrong length is a different format).
    pub fn finish(&self) -> Result<(), String> {
        if self.pos == self.bytes.len() {
            Ok(())
        } else {
            Err(format!(
                "serialized state has {} unexpected trailing bytes",
                self.bytes.len() - self.pos
            ))
        }
    }
}
