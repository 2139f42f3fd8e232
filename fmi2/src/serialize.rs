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

// 36 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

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
            describe_guid(their_guid)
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

/// The GUID field of a refused state, fit for a log message. It can hold any bytes: a damaged length field
/// makes it swallow part of the payload, which printed as it is put hundreds of bytes of binary, control
/// characters included, into the message. Escaped, and cut after `MAX` bytes with the full length stated.
fn describe_guid(field: &[u8]) -> String {
    const MAX: usize = 64;
    let shown = String::from_utf8_lossy(&field[..field.len().min(MAX)]);
    let mut text = shown.escape_debug().to_string();
    if field.len() > MAX {
        text.push_str(&format!("… ({} bytes)", field.len()));
    }
    text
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

/// One direction of a model's payload layout: a model lists its fields once, in order, in a function
/// generic over `Fields`; run with a [`StateWriter::append_to`] writer it writes each field, run with a [`StateReader`] it
/// fills each field from the bytes. Serialization and deserialization then cannot disagree on the order.
pub trait Fields {
    fn f64(&mut self, x: &mut f64) -> Result<(), String>;
    fn i32(&mut self, x: &mut i32) -> Result<(), String>;
    fn bool(&mut self, x: &mut bool) -> Result<(), String>;
    fn f64s(&mut self, xs: &mut [f64]) -> Result<(), String> {
        xs.iter_mut().try_for_each(|x| self.f64(x))
    }
}

impl Fields for AppendWriter<'_> {
    fn f64(&mut self, x: &mut f64) -> Result<(), String> {
        AppendWriter::f64(self, *x);
        Ok(())
    }
    fn i32(&mut self, x: &mut i32) -> Result<(), String> {
        AppendWriter::i32(self, *x);
        Ok(())
    }
    fn bool(&mut self, x: &mut bool) -> Result<(), String> {
        AppendWriter::bool(self, *x);
        Ok(())
    }
}

impl Fields for StateReader<'_> {
    fn f64(&mut self, x: &mut f64) -> Result<(), String> {
        *x = StateReader::f64(self)?;
        Ok(())
    }
    fn i32(&mut self, x: &mut i32) -> Result<(), String> {
        *x = StateReader::i32(self)?;
        Ok(())
    }
    fn bool(&mut self, x: &mut bool) -> Result<(), String> {
        *x = StateReader::bool(self)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> Header {
        Header {
            phase: Phase::from_code(2).unwrap(),
            time: 1.5,
            start_time: 0.0,
            stop_time: None,
        }
    }

    #[test]
    fn round_trip() {
        let blob = encode("{abc}", &header(), &[1, 2, 3]);
        let (h, payload) = decode("{abc}", &blob).unwrap();
        assert_eq!(h, header());
        assert_eq!(payload, &[1, 2, 3]);
    }

    /// A damaged GUID length makes the GUID field run into the payload: the message stays short and printable.
    #[test]
    fn a_damaged_guid_length_gives_a_short_printable_message() {
        let guid = "{4c176550-e861-883a-b7e1-daf809ea0174}";
        let mut blob = encode(guid, &header(), &[0x02, 0x00, 0x14, 0x07, 0x1b].repeat(60));
        blob[10] ^= 0xFF; // GUID length 38 -> 217
        let e = decode(guid, &blob).unwrap_err();
        assert!(e.contains("belongs to GUID"), "{e}");
        assert!(e.contains("… (217 bytes)"), "{e}");
        assert!(!e.chars().any(|c| c.is_control()), "{e:?}");
        assert!(e.len() < 64 * 6 + 120, "{} characters: {e}", e.len());
        // An intact foreign GUID is shown as it is.
        let other = encode("{other}", &header(), &[]);
        assert_eq!(
            decode(guid, &other).unwrap_err(),
            format!("serialized FMU state belongs to GUID {{other}}, this FMU is {guid}")
        );
    }
}
