//! Frames of HILP over a serial line (docs/src/pil.md, "Framing"): each HILP message
//! (docs/src/hil-protocol.md) followed by its CRC-32, COBS-encoded, then one zero byte.
//!
//! ```text
//! frame = COBS(payload ‖ CRC-32(payload) as u32 little-endian) ‖ 0x00
//! ```
//!
//! COBS (Cheshire & Baker, "Consistent Overhead Byte Stuffing", 1999) rather than SLIP (RFC 1055):
//! a COBS frame never contains 0x00, so a receiver that starts mid-frame, or loses bytes, is in step
//! again at the next zero; its overhead is at most one byte in 254 whatever the data (SLIP doubles
//! every 0xC0 and 0xDB, bytes that f64 values hold often), so the longest frame, and the buffer for
//! it, is known in advance. A UART checks nothing (at most a parity bit per byte), so each frame
//! carries the CRC-32 of IEEE 802.3 (reflected polynomial 0xEDB88320, initial value and final XOR
//! 0xFFFFFFFF): it detects every error burst up to 32 bits and any odd number of flipped bits.
//!
//! Besides HILP messages the peer sends one other payload: the boot announcement, [`BOOT_MAGIC`]
//! followed by UTF-8 text, once after each reset, so that the master sees a board that restarted
//! mid-run. `no_std`, no allocation: the firmware and the master share this crate.

#![no_std]

/// The bytes that start a boot announcement (a HILP message starts with `HILP`).
pub const BOOT_MAGIC: [u8; 4] = *b"BOOT";

/// The frame delimiter; no other byte of a frame is zero.
pub const DELIMITER: u8 = 0;

/// Bytes of the CRC after the payload.
pub const CRC_LEN: usize = 4;

/// The longest payload both sides accept (a HILP message of up to 507 values; an INIT with its
/// names). The firmware's buffers are sized by it.
pub const MAX_PAYLOAD: usize = 4096;

/// The most f64 values one STEP message can carry in a frame (40-byte header).
pub const MAX_VALUES: usize = (MAX_PAYLOAD - 40) / 8;

/// The longest encoded frame of a payload of `payload` bytes, delimiter included.
pub const fn encoded_len(payload: usize) -> usize {
    let data = payload + CRC_LEN;
    data + data / 254 + 1 + 1
}

/// The buffer of a [`Decoder`] for [`MAX_PAYLOAD`]: the encoded frame without its delimiter.
pub const MAX_ENCODED: usize = encoded_len(MAX_PAYLOAD) - 1;

/// Why bytes up to a delimiter are not a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameError {
    /// More bytes than [`MAX_ENCODED`] before a delimiter (the rest up to it was skipped).
    TooLong,
    /// The COBS code bytes do not add up (a lost or corrupted byte).
    Cobs,
    /// Fewer than [`CRC_LEN`] bytes after decoding.
    TooShort,
    /// The CRC-32 does not match the payload.
    Crc { expected: u32, found: u32 },
}

impl core::fmt::Display for FrameError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FrameError::TooLong => write!(f, "a frame longer than {MAX_ENCODED} bytes"),
            FrameError::Cobs => f.write_str("a frame whose COBS encoding is broken"),
            FrameError::TooShort => f.write_str("a frame too short to hold its CRC"),
            FrameError::Crc { expected, found } => write!(
                f,
                "a frame that failed its CRC-32 check (computed {expected:#010x}, carried {found:#010x})"
            ),
        }
    }
}

const fn crc_table() -> [u32; 256] {
    let mut table = [0u32; 256];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u32;
        let mut k = 0;
        while k < 8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
            k += 1;
        }
        table[i] = c;
        i += 1;
    }
    table
}

static CRC_TABLE: [u32; 256] = crc_table();

/// CRC-32 (IEEE 802.3, as zlib's `crc32`) of `bytes`.
pub fn crc32(bytes: &[u8]) -> u32 {
    !bytes.iter().fold(!0u32, |c, &b| {
        CRC_TABLE[((c ^ b as u32) & 0xFF) as usize] ^ (c >> 8)
    })
}

/// Encodes `payload` as one frame into `out`; returns the frame's length (delimiter included), or
/// `None` if `out` is shorter than [`encoded_len`]`(payload.len())`.
pub fn encode(payload: &[u8], out: &mut [u8]) -> Option<usize> {
    if out.len() < encoded_len(payload.len()) {
        return None;
    }
    let crc = crc32(payload).to_le_bytes();
    let mut code_at = 0;
    let mut at = 1;
    let mut code: u8 = 1;
    for &byte in payload.iter().chain(crc.iter()) {
        if byte == 0 {
            out[code_at] = code;
            code_at = at;
            at += 1;
            code = 1;
        } else {
            out[at] = byte;
            at += 1;
            code += 1;
            if code == 0xFF {
                out[code_at] = code;
                code_at = at;
                at += 1;
                code = 1;
            }
        }
    }
    out[code_at] = code;
    out[at] = DELIMITER;
    Some(at + 1)
}

/// Reassembles frames from a byte stream, one byte at a time, in a fixed buffer.
pub struct Decoder {
    buffer: [u8; MAX_ENCODED],
    len: usize,
    /// Bytes are being skipped up to the next delimiter (the frame was too long).
    skipping: bool,
    /// Length of the last good payload, at the start of `buffer`.
    payload: usize,
}

impl Default for Decoder {
    fn default() -> Self {
        Decoder::new()
    }
}

impl Decoder {
    pub const fn new() -> Decoder {
        Decoder {
            buffer: [0; MAX_ENCODED],
            len: 0,
            skipping: false,
            payload: 0,
        }
    }

    /// Takes the next byte of the stream. At a delimiter that ends a frame: `Some(Ok(n))` with the
    /// payload in [`Decoder::payload`] (`n` bytes), or `Some(Err(_))`; otherwise `None`. Zero bytes
    /// between frames (an idle line) are no frames.
    pub fn push(&mut self, byte: u8) -> Option<Result<usize, FrameError>> {
        if byte != DELIMITER {
            if self.skipping {
                return None;
            }
            if self.len == self.buffer.len() {
                self.skipping = true;
                self.len = 0;
                return None;
            }
            self.buffer[self.len] = byte;
            self.len += 1;
            return None;
        }
        if self.skipping {
            self.skipping = false;
            return Some(Err(FrameError::TooLong));
        }
        let len = core::mem::take(&mut self.len);
        if len == 0 {
            return None;
        }
        Some(self.decode(len))
    }

    /// The payload of the last frame `push` returned `Ok` for.
    pub fn payload(&self) -> &[u8] {
        &self.buffer[..self.payload]
    }

    /// Forgets a partial frame (after a timeout, before a new session).
    pub fn clear(&mut self) {
        self.len = 0;
        self.skipping = false;
    }

    /// COBS-decodes `buffer[..len]` in place (the output never overtakes the input) and checks the CRC.
    fn decode(&mut self, len: usize) -> Result<usize, FrameError> {
        let mut read = 0;
        let mut write = 0;
        while read < len {
            let code = self.buffer[read] as usize;
            if code == 0 || read + code > len {
                return Err(FrameError::Cobs);
            }
            read += 1;
            for _ in 1..code {
                self.buffer[write] = self.buffer[read];
                write += 1;
                read += 1;
            }
            if code != 0xFF && read < len {
                self.buffer[write] = 0;
                write += 1;
            }
        }
        if write < CRC_LEN {
            return Err(FrameError::TooShort);
        }
        let n = write - CRC_LEN;
        let found = u32::from_le_bytes([
            self.buffer[n],
            self.buffer[n + 1],
            self.buffer[n + 2],
            self.buffer[n + 3],
        ]);
        let expected = crc32(&self.buffer[..n]);
        if expected != found {
            return Err(FrameError::Crc { expected, found });
        }
        self.payload = n;
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::vec::Vec;

    /// COBS of `data` alone (no CRC), by the definition: each zero-free run of up to 254 bytes,
    /// prefixed with its length + 1; a run of 254 bytes is followed by no implied zero.
    fn cobs_by_definition(data: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut run = Vec::new();
        for &b in data {
            if b == 0 {
                out.push(run.len() as u8 + 1);
                out.append(&mut run);
            } else {
                run.push(b);
                if run.len() == 254 {
                    out.push(255);
                    out.append(&mut run);
                }
            }
        }
        out.push(run.len() as u8 + 1);
        out.append(&mut run);
        out
    }

    fn frame(payload: &[u8]) -> Vec<u8> {
        let mut out = std::vec![0u8; encoded_len(payload.len())];
        let n = encode(payload, &mut out).unwrap();
        out.truncate(n);
        out
    }

    fn decode_all(bytes: &[u8]) -> Vec<Result<Vec<u8>, FrameError>> {
        let mut d = Decoder::new();
        let mut frames = Vec::new();
        for &b in bytes {
            if let Some(r) = d.push(b) {
                frames.push(r.map(|_| d.payload().to_vec()));
            }
        }
        frames
    }

    #[test]
    fn crc32_check_value() {
        // The check value of CRC-32/ISO-HDLC (the catalogue's "123456789" test), and zlib's crc32 of "".
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
        assert_eq!(
            crc32(b"The quick brown fox jumps over the lazy dog"),
            0x414F_A339
        );
    }

    #[test]
    fn cobs_examples_of_the_paper() {
        // The examples of Cheshire & Baker (and of the Wikipedia article), for the COBS part alone.
        let cases: [(&[u8], &[u8]); 4] = [
            (&[0x00], &[0x01, 0x01]),
            (&[0x00, 0x00], &[0x01, 0x01, 0x01]),
            (&[0x11, 0x22, 0x00, 0x33], &[0x03, 0x11, 0x22, 0x02, 0x33]),
            (&[0x11, 0x00, 0x00, 0x00], &[0x02, 0x11, 0x01, 0x01, 0x01]),
        ];
        for (data, cobs) in cases {
            assert_eq!(cobs_by_definition(data), cobs);
        }
    }

    #[test]
    fn frames_are_cobs_of_payload_and_crc() {
        let long: Vec<u8> = (0..600u32).map(|i| (i % 256) as u8).collect();
        let nonzero: Vec<u8> = (0..600u32).map(|i| (i % 255 + 1) as u8).collect();
        for payload in [&b""[..], b"HILP", &[0u8; 7], &long, &nonzero] {
            let mut data = payload.to_vec();
            data.extend_from_slice(&crc32(payload).to_le_bytes());
            let mut expected = cobs_by_definition(&data);
            expected.push(0);
            let got = frame(payload);
            assert_eq!(got, expected, "payload of {} bytes", payload.len());
            assert!(got.len() <= encoded_len(payload.len()));
            assert!(!got[..got.len() - 1].contains(&0));
            assert_eq!(decode_all(&got), std::vec![Ok(payload.to_vec())]);
        }
    }

    #[test]
    fn every_single_bit_flip_is_detected() {
        let payload: Vec<u8> = (0..100u8).collect();
        let good = frame(&payload);
        for byte in 0..good.len() - 1 {
            for bit in 0..8 {
                let mut bad = good.clone();
                bad[byte] ^= 1 << bit;
                // A flip may create a zero (splitting the frame) or break the COBS codes: either way no
                // frame decodes to a payload.
                assert!(
                    decode_all(&bad).iter().all(|r| r.is_err()),
                    "byte {byte} bit {bit}"
                );
            }
        }
    }

    #[test]
    fn resynchronises_after_garbage_and_overlong_frames() {
        let mut stream = std::vec![0x55u8; 20]; // the tail of a frame whose start was missed
        stream.push(0);
        stream.extend(std::iter::repeat_n(0x42u8, MAX_ENCODED + 10));
        stream.push(0);
        stream.extend(frame(b"HILP after"));
        stream.extend([0, 0, 0]); // idle line
        stream.extend(frame(b"BOOT again"));
        let frames = decode_all(&stream);
        assert!(frames[0].is_err());
        assert_eq!(frames[1], Err(FrameError::TooLong));
        assert_eq!(frames[2], Ok(b"HILP after".to_vec()));
        assert_eq!(frames[3], Ok(b"BOOT again".to_vec()));
        assert_eq!(frames.len(), 4);
    }

    #[test]
    fn the_longest_payload_fits() {
        let payload = std::vec![0xA5u8; MAX_PAYLOAD];
        let got = frame(&payload);
        assert_eq!(got.len(), encoded_len(MAX_PAYLOAD));
        assert_eq!(decode_all(&got), std::vec![Ok(payload)]);
        let mut out = std::vec![0u8; encoded_len(10) - 1];
        assert_eq!(encode(&[1; 10], &mut out), None);
    }
}
