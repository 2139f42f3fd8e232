//! The serialized FMI 3.0 FMU state: the FMI 2.0 layer's layout ([`fmi2::serialize`]) with its own magic,
//! the instantiation token in place of the GUID and an FMI 3.0 state code, around the same model payload
//! (`Model::serialize_state`). A state serialized by one interface is refused by the other with a reason.
//!
//! ```text
//! offset  size  field
//! 0       8     magic "FMI3RSST"
//! 8       2     format version (u16) = FORMAT_VERSION
//! 10      2     token length g (u16)
//! 12      g     instantiationToken (UTF-8) of the FMU that wrote it
//! 12+g    1     state (0 Instantiated, 1 Initialization Mode, 2 Step Mode, 3 Step Discarded,
//!               4 Terminated, 5 Error, 6 Fatal)
//! 13+g    8     current time (f64)
//! 21+g    8     start time (f64)
//! 29+g    1     stop time defined (0/1)
//! 30+g    8     stop time (f64)
//! 38+g    8     payload length p (u64)
//! 46+g    p     model payload
//! ```

use fmi2::serialize::{StateReader, StateWriter};

use crate::state_machine::Phase;

pub const MAGIC: &[u8; 8] = b"FMI3RSST";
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
pub fn encode(token: &str, header: &Header, payload: &[u8]) -> Vec<u8> {
    let mut w = StateWriter::with_capacity(46 + token.len() + payload.len());
    w.bytes(MAGIC);
    w.u16(FORMAT_VERSION);
    w.u16(token.len() as u16);
    w.bytes(token.as_bytes());
    w.u8(header.phase.code());
    w.f64(header.time);
    w.f64(header.start_time);
    w.bool(header.stop_time.is_some());
    w.f64(header.stop_time.unwrap_or(0.0));
    w.u64(payload.len() as u64);
    w.bytes(payload);
    w.into_inner()
}

/// Checks the header against this FMU's token and returns it with the model payload.
pub fn decode<'a>(token: &str, bytes: &'a [u8]) -> Result<(Header, &'a [u8]), String> {
    let mut r = StateReader::new(bytes);
    let magic = r.take(8).map_err(|_| {
        format!(
            "{} bytes are too short to be a serialized FMU state",
            bytes.len()
        )
    })?;
    if magic == fmi2::serialize::MAGIC {
        return Err(
            "this is an FMI 2.0 FMU state (magic \"FMI2RSST\"); this is the FMI 3.0 interface"
                .into(),
        );
    }
    if magic != MAGIC {
        return Err(format!(
            "not a serialized FMU state of this layer (magic {magic:02x?}, expected \"FMI3RSST\")"
        ));
    }
    let version = r.u16()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}; this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let n = r.u16()? as usize;
    let theirs = r.take(n)?;
    if theirs != token.as_bytes() {
        let shown = String::from_utf8_lossy(&theirs[..theirs.len().min(64)])
            .escape_debug()
            .to_string();
        return Err(format!(
            "serialized FMU state belongs to instantiationToken {shown}{}, this FMU is {token}",
            if theirs.len() > 64 {
                format!("… ({} bytes)", theirs.len())
            } else {
                String::new()
            }
        ));
    }
    let code = r.u8()?;
    let phase = Phase::from_code(code).ok_or_else(|| format!("invalid state code {code}"))?;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The layout of the module documentation, byte by byte.
    #[test]
    fn the_layout_is_the_documented_one() {
        let h = Header {
            phase: Phase::StepMode,
            time: 1.5,
            start_time: 0.0,
            stop_time: Some(10.0),
        };
        let blob = encode("{t}", &h, &[7, 8]);
        assert_eq!(&blob[..8], b"FMI3RSST");
        assert_eq!(&blob[8..10], &1u16.to_le_bytes());
        assert_eq!(&blob[10..12], &3u16.to_le_bytes());
        assert_eq!(&blob[12..15], b"{t}");
        assert_eq!(blob[15], 2);
        assert_eq!(&blob[16..24], &1.5f64.to_le_bytes());
        assert_eq!(blob[32], 1);
        assert_eq!(&blob[33..41], &10.0f64.to_le_bytes());
        assert_eq!(&blob[41..49], &2u64.to_le_bytes());
        assert_eq!(&blob[49..], &[7, 8]);
        assert_eq!(blob.len(), 46 + 3 + 2);
        let (back, payload) = decode("{t}", &blob).unwrap();
        assert_eq!((back, payload), (h, &[7u8, 8][..]));
        let e = decode("{other}", &blob).unwrap_err();
        assert!(e.contains("belongs to instantiationToken {t}"), "{e}");
        let mut fmi2_state = blob.clone();
        fmi2_state[..8].copy_from_slice(b"FMI2RSST");
        assert!(decode("{t}", &fmi2_state)
            .unwrap_err()
            .contains("FMI 2.0 FMU state"));
    }
}
