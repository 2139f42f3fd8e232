//! The .ssp archive (SSP 1.0 §3): a ZIP with `SystemStructure.ssd` at its root and the files it refers
//! to (FMUs, .ssv, .ssm) under `resources/`. Unpacking uses the master's .fmu unpacker, so an .ssp
//! is held to the same rules: no absolute or `..` entry names, no links, bounded entry count and size,
//! nothing written outside a private temporary directory.

// 1 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::io::Write;
use std::path::{Path, PathBuf};

use cosim::fmu::archive::{self, Limits, Unpacked};
use cosim::fmu::FmuError;

use crate::SspError;

/// The name of the default system structure in an .ssp.
pub const DEFAULT_SSD: &str = "SystemStructure.ssd";

/// An unpacked .ssp; removed on drop.
pub struct UnpackedSsp {
    unpacked: Unpacked,
    ssp: PathBuf,
}

impl UnpackedSsp {
    /// The root of the archive.
    pub fn root(&self) -> &Path {
        self.unpacked.root()
    }

    /// The archive it came from.
    pub fn ssp(&self) -> &Path {
        &self.ssp
    }
}

/// Unpacks `ssp` into a private temporary directory with the default [`Limits`].
pub fn unpack(ssp: &Path) -> Result<UnpackedSsp, SspError> {
    unpack_with_limits(ssp, &Limits::default())
}

pub fn unpack_with_limits(ssp: &Path, limits: &Limits) -> Result<UnpackedSsp, SspError> {
    let unpacked = archive::unpack(ssp, limits).map_err(|e| match e {
        FmuError::Archive { message, .. } => SspError::file(ssp, message),
        FmuError::Io { path, source } => {
            SspError::file(ssp, format!("{}: {source}", path.display()))
        }
        other => SspError::file(ssp, other.to_string()),
    })?;
    if !unpacked.root().join(DEFAULT_SSD).is_file() {
        return Err(SspError::file(
            ssp,
            format!("has no {DEFAULT_SSD} at its root (SSP 1.0 §3)"),
        ));
    }
    Ok(UnpackedSsp {
        unpacked,
        ssp: ssp.to_owned(),
    })
}

/// One file to put into an archive.
pub enum Entry {
    /// Bytes made in memory, at this archive path.
    Bytes(String, Vec<u8>),
    /// A file on disk, at this archive path.
    File(String, PathBuf),
}

/// Writes an .ssp: the entries in order (SystemStructure.ssd should be the first). The archive is
/// written next to `out` and renamed into place, so a failure leaves no half-written file.
pub fn pack(out: &Path, entries: &[Entry]) -> Result<(), SspError> {
    let io = |e: std::io::Error| SspError::file(out, e.to_string());
    let zip_error = |e: zip::result::ZipError| SspError::file(out, e.to_string());
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(io)?;
    let temporary = tempfile::NamedTempFile::new_in(dir).map_err(io)?;
    let mut zip = zip::ZipWriter::new(temporary.as_file());
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    for entry in entries {
        match entry {
            Entry::Bytes(name, bytes) => {
                zip.start_file(name.as_str(), options).map_err(zip_error)?;
                zip.write_all(bytes).map_err(io)?;
            }
            Entry::File(name, path) => {
                let bytes = std::fs::read(path)
                    .map_err(|e| SspError::file(path, format!("cannot read: {e}")))?;
                // FMUs are ZIPs already: store them.
                let stored = options.compression_method(zip::CompressionMethod::Stored);
                zip.start_file(name.as_str(), stored).map_err(zip_error)?;
                zip.write_all(&bytes).map_err(io)?;
            }
        }
    }
    zip.finish().map_err(zip_error)?;
    temporary.persist(out).map_err(|e| io(e.error))?;
    Ok(())
}
