//! Replaying committed inputs: every file of `fuzz/corpus/<target>/` (the minimised corpus) and
//! `fuzz/regressions/<target>/` (the inputs of bugs found and fixed) through a target's body.

use std::path::{Path, PathBuf};

/// The fuzz folder of the repository.
pub fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz")
}

/// The committed inputs of `target`, corpus and regressions, sorted by path.
pub fn inputs(target: &str) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for kind in ["corpus", "regressions"] {
        let dir = fuzz_dir().join(kind).join(target);
        if let Ok(entries) = std::fs::read_dir(&dir) {
            files.extend(entries.map(|e| e.unwrap().path()).filter(|p| p.is_file()));
        }
    }
    files.sort();
    files
}

/// Runs `body` on every committed input of `target` and returns how many there were; an input that
/// panics fails with its path. A target without inputs fails: its corpus was not committed.
pub fn replay(target: &str, body: impl Fn(&[u8])) -> usize {
    let files = inputs(target);
    assert!(!files.is_empty(), "no corpus committed for `{target}`");
    for file in &files {
        let data = std::fs::read(file).unwrap();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| body(&data)));
        assert!(outcome.is_ok(), "{target}: {} fails", file.display());
    }
    files.len()
}
