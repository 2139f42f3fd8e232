//! Unpacking an `.fmu` (a ZIP archive, FMI 2.0 §2.3) into a private temporary directory.
//!
//! An FMU is untrusted input: every entry name is checked before anything is written (no absolute
//! paths, no `..` or root components, no backslashes or NUL bytes, no symbolic links), and the number
//! of entries and the total uncompressed size are bounded while decompressing (the sizes declared in
//! the archive are not trusted). Only the private directory is ever written to.

use std::fs::File;
use std::io::{self, Read, Write};
use std::path::{Component, Path, PathBuf};

use tempfile::TempDir;

use super::FmuError;

/// Bounds on what an archive may unpack to, and where.
#[derive(Debug, Clone)]
pub struct Limits {
    /// Total uncompressed bytes of all entries.
    pub max_total_bytes: u64,
    /// Number of entries (files and directories).
    pub max_entries: usize,
    /// The directory in which the private temporary directory is made (default: the system's).
    pub temp_parent: Option<PathBuf>,
}

impl Default for Limits {
    /// 1 GiB and 10 000 entries: far above any real FMU, far below what fills a disk.
    fn default() -> Self {
        Limits {
            max_total_bytes: 1 << 30,
            max_entries: 10_000,
            temp_parent: None,
        }
    }
}

/// An unpacked FMU; the directory and everything in it is removed on drop.
#[derive(Debug)]
pub struct Unpacked {
    dir: TempDir,
}

impl Unpacked {
    /// The root of the unpacked archive (holds `modelDescription.xml`, `binaries/`, `resources/`).
    pub fn root(&self) -> &Path {
        self.dir.path()
    }
}

/// `S_IFMT` and `S_IFLNK` of the unix mode kept in a ZIP entry's external attributes.
const S_IFMT: u32 = 0o170_000;
const S_IFLNK: u32 = 0o120_000;

/// Checks one entry name and returns the relative path to write it to.
fn safe_relative_path(name: &str) -> Result<PathBuf, String> {
    if name.contains('\0') {
        return Err("contains a NUL byte".into());
    }
    if name.contains('\\') {
        return Err(
            "contains a backslash (not a ZIP path separator; refused as a possible path escape)"
                .into(),
        );
    }
    let path = Path::new(name);
    let mut relative = PathBuf::new();
    for component in path.components() {
        match component {
            Component::Normal(part) => relative.push(part),
            Component::CurDir => {}
            Component::ParentDir => return Err("contains a `..` component".into()),
            Component::RootDir | Component::Prefix(_) => return Err("is an absolute path".into()),
        }
    }
    if relative.as_os_str().is_empty() {
        return Err("is empty".into());
    }
    Ok(relative)
}

/// Unpacks `fmu` into a new private temporary directory.
pub fn unpack(fmu: &Path, limits: &Limits) -> Result<Unpacked, FmuError> {
    let archive_error = |message: String| FmuError::Archive {
        fmu: fmu.to_owned(),
        message,
    };
    let file = File::open(fmu).map_err(|e| FmuError::Io {
        path: fmu.to_owned(),
        source: e,
    })?;
    let mut archive = zip::ZipArchive::new(io::BufReader::new(file))
        .map_err(|e| archive_error(format!("not a ZIP archive: {e}")))?;
    if archive.len() > limits.max_entries {
        return Err(archive_error(format!(
            "has {} entries, more than the limit of {}",
            archive.len(),
            limits.max_entries
        )));
    }

    // Check every name and type before writing anything.
    let mut plan = Vec::with_capacity(archive.len());
    for index in 0..archive.len() {
        let entry = archive
            .by_index_raw(index)
            .map_err(|e| archive_error(format!("entry {index}: {e}")))?;
        let name = String::from_utf8_lossy(entry.name_raw()).into_owned();
        let relative = safe_relative_path(&name)
            .map_err(|why| archive_error(format!("entry `{name}` {why}")))?;
        let is_link = entry.is_symlink()
            || entry
                .unix_mode()
                .is_some_and(|mode| mode & S_IFMT == S_IFLNK);
        if is_link {
            return Err(archive_error(format!("entry `{name}` is a symbolic link")));
        }
        plan.push((relative, entry.is_dir()));
    }

    let parent = limits
        .temp_parent
        .clone()
        .unwrap_or_else(std::env::temp_dir);
    let dir = tempfile::Builder::new()
        .prefix("fmu-master-")
        .tempdir_in(&parent)
        .map_err(|e| FmuError::Io {
            path: parent,
            source: e,
        })?;
    let root = dir.path().to_owned();
    let mut budget = limits.max_total_bytes;
    for (index, (relative, is_dir)) in plan.into_iter().enumerate() {
        let target = root.join(&relative);
        // An error names the .fmu and the entry (the private directory's path is no use to the
        // user): a name the file system refuses (a component longer than 255 bytes) fails here.
        let entry_error = |what: &str, e: io::Error| {
            archive_error(format!("entry `{}` {what}: {e}", relative.display()))
        };
        if is_dir {
            std::fs::create_dir_all(&target).map_err(|e| entry_error("cannot be created", e))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| entry_error("cannot have its folder created", e))?;
        }
        let mut entry = archive
            .by_index(index)
            .map_err(|e| archive_error(format!("entry {}: {e}", relative.display())))?;
        // create_new: an entry named twice (or a path made a directory by another entry) is refused
        // rather than silently overwritten.
        let mut out = File::options()
            .write(true)
            .create_new(true)
            .open(&target)
            .map_err(|e| {
                archive_error(format!(
                    "entry `{}` cannot be created: {e}",
                    relative.display()
                ))
            })?;
        // Read at most budget + 1 bytes so that a lying header cannot make us write more.
        let written = io::copy(&mut (&mut entry).take(budget + 1), &mut out)
            .map_err(|e| archive_error(format!("entry `{}`: {e}", relative.display())))?;
        if written > budget {
            return Err(archive_error(format!(
                "unpacks to more than the limit of {} bytes (at entry `{}`)",
                limits.max_total_bytes,
                relative.display()
            )));
        }
        budget -= written;
        out.flush()
            .map_err(|e| entry_error("cannot be written", e))?;
    }
    Ok(Unpacked { dir })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_names_are_checked() {
        assert_eq!(
            safe_relative_path("binaries/linux64/a.so").unwrap(),
            PathBuf::from("binaries/linux64/a.so")
        );
        assert_eq!(
            safe_relative_path("./modelDescription.xml").unwrap(),
            PathBuf::from("modelDescription.xml")
        );
        assert!(safe_relative_path("../evil").unwrap_err().contains(".."));
        assert!(safe_relative_path("a/../../evil")
            .unwrap_err()
            .contains(".."));
        assert!(safe_relative_path("a/../b").unwrap_err().contains(".."));
        assert!(safe_relative_path("/etc/passwd")
            .unwrap_err()
            .contains("absolute"));
        assert!(safe_relative_path("..\\evil")
            .unwrap_err()
            .contains("backslash"));
        assert!(safe_relative_path("").is_err());
        assert!(safe_relative_path("a\0b").is_err());
    }
}
