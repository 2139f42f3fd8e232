//! The .fmu and .ssp unpackers, zip bytes in: what they unpack stays inside the private directory and
//! inside the limits, and what they refuse is an error that names the archive.

use std::path::Path;

use cosim::fmu::archive::{self, Limits};

/// The limits the targets unpack with: small, so that a bomb is refused quickly.
const MAX_TOTAL_BYTES: u64 = 1 << 20;
const MAX_ENTRIES: usize = 64;

/// A scratch directory holding the archive (`in.<ext>`) and the private parent the unpacker writes in.
struct Scratch {
    dir: tempfile::TempDir,
}

impl Scratch {
    fn new(data: &[u8], name: &str) -> Scratch {
        let dir = tempfile::Builder::new()
            .prefix("fuzz-archive-")
            .tempdir()
            .expect("scratch directory");
        std::fs::create_dir(dir.path().join("private")).unwrap();
        std::fs::write(dir.path().join(name), data).unwrap();
        Scratch { dir }
    }

    fn limits(&self) -> Limits {
        Limits {
            max_total_bytes: MAX_TOTAL_BYTES,
            max_entries: MAX_ENTRIES,
            temp_parent: Some(self.dir.path().join("private")),
        }
    }

    /// Nothing but the archive and the private directory at the top: no entry escaped.
    fn assert_nothing_outside(&self, name: &str) {
        let mut top: Vec<String> = std::fs::read_dir(self.dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        top.sort();
        assert_eq!(top, [name, "private"], "an entry was written outside");
    }

    /// The unpacked tree: regular files and directories only, within the limits.
    fn assert_bounded(root: &Path) {
        let (mut bytes, mut entries) = (0u64, 0usize);
        let mut stack = vec![root.to_owned()];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let entry = entry.unwrap();
                let kind = entry.file_type().unwrap();
                assert!(!kind.is_symlink(), "{}: a link", entry.path().display());
                entries += 1;
                if kind.is_dir() {
                    stack.push(entry.path());
                } else {
                    bytes += entry.metadata().unwrap().len();
                }
            }
        }
        assert!(bytes <= MAX_TOTAL_BYTES, "{bytes} bytes unpacked");
        // Directories implied by file names are made too: at most one per path component.
        assert!(entries <= MAX_ENTRIES * 64, "{entries} entries unpacked");
    }

    fn private_is_empty(&self) -> bool {
        std::fs::read_dir(self.dir.path().join("private"))
            .unwrap()
            .next()
            .is_none()
    }
}

/// Zip bytes as an .fmu: `cosim::fmu::archive::unpack` and, when it unpacks, the model description
/// read from it as the loader does.
pub fn fmu_archive(data: &[u8]) {
    let scratch = Scratch::new(data, "in.fmu");
    let fmu = scratch.dir.path().join("in.fmu");
    match archive::unpack(&fmu, &scratch.limits()) {
        Ok(unpacked) => {
            assert!(unpacked
                .root()
                .starts_with(scratch.dir.path().join("private")));
            Scratch::assert_bounded(unpacked.root());
            if let Ok(xml) = std::fs::read(unpacked.root().join("modelDescription.xml")) {
                crate::model_description(&xml);
            }
            drop(unpacked);
        }
        Err(e) => {
            let text = e.to_string();
            assert!(
                text.contains("in.fmu"),
                "the error does not name the FMU: {text}"
            );
        }
    }
    scratch.assert_nothing_outside("in.fmu");
    assert!(scratch.private_is_empty(), "the unpacked files outlive it");
}

/// Zip bytes as an .ssp: `ssp::archive::unpack_with_limits`, the same rules plus the system structure
/// at the root.
pub fn ssp_archive(data: &[u8]) {
    let scratch = Scratch::new(data, "in.ssp");
    let ssp = scratch.dir.path().join("in.ssp");
    match ssp::archive::unpack_with_limits(&ssp, &scratch.limits()) {
        Ok(unpacked) => {
            assert!(unpacked.root().join(ssp::archive::DEFAULT_SSD).is_file());
            Scratch::assert_bounded(unpacked.root());
            drop(unpacked);
        }
        Err(e) => {
            assert_eq!(e.file, ssp, "{e}");
            assert!(!e.message.is_empty());
        }
    }
    scratch.assert_nothing_outside("in.ssp");
    assert!(scratch.private_is_empty(), "the unpacked files outlive it");
}
