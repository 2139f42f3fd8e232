//! Replaying committed inputs: every entry of `fuzz/corpus/<target>.tar.gz` (the minimised corpus, one
//! archive per target, written by `fuzz/corpus.sh pack`) and every file of `fuzz/regressions/<target>/`
//! (the inputs of bugs found and fixed) through a target's body. The archive is read in memory: nothing
//! is unpacked to disk.

use std::io::Read;
use std::path::{Path, PathBuf};

/// The fuzz folder of the repository.
pub fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz")
}

/// The corpus archive of `target`.
pub fn corpus_archive(target: &str) -> PathBuf {
    fuzz_dir().join("corpus").join(format!("{target}.tar.gz"))
}

/// One committed input: where it comes from (`corpus/<target>.tar.gz:<entry>` or the regression's
/// path) and its bytes.
pub struct Input {
    pub name: String,
    pub data: Vec<u8>,
}

/// The regular files of a gzip-compressed tar archive, in archive order, each named `<archive>:<entry>`.
pub fn read_archive(archive: &Path) -> Result<Vec<Input>, String> {
    let what = |e: std::io::Error| format!("{}: {e}", archive.display());
    let file = std::fs::File::open(archive).map_err(what)?;
    let mut tar = tar::Archive::new(flate2::read::GzDecoder::new(std::io::BufReader::new(file)));
    let mut inputs = Vec::new();
    for entry in tar.entries().map_err(what)? {
        let mut entry = entry.map_err(what)?;
        if !entry.header().entry_type().is_file() {
            continue;
        }
        let name = entry.path().map_err(what)?.display().to_string();
        let mut data = Vec::with_capacity(entry.size() as usize);
        entry
            .read_to_end(&mut data)
            .map_err(|e| format!("{}:{name}: {e}", archive.display()))?;
        inputs.push(Input {
            name: format!("{}:{name}", archive.display()),
            data,
        });
    }
    Ok(inputs)
}

/// The committed inputs of `target`: its corpus archive's entries, then its regression files sorted by
/// path. A corpus archive that exists but does not read is an error (a panic naming it).
pub fn inputs(target: &str) -> Vec<Input> {
    let archive = corpus_archive(target);
    let mut inputs = if archive.exists() {
        read_archive(&archive).unwrap_or_else(|e| panic!("{e}"))
    } else {
        Vec::new()
    };
    let dir = fuzz_dir().join("regressions").join(target);
    let mut regressions: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|entries| {
            entries
                .map(|e| e.unwrap().path())
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    regressions.sort();
    for path in regressions {
        let data = std::fs::read(&path).unwrap();
        inputs.push(Input {
            name: path.display().to_string(),
            data,
        });
    }
    inputs
}

/// Runs `body` on every committed input of `target` and returns how many there were; an input that
/// panics fails with its name. A target without inputs fails: its corpus was not committed.
pub fn replay(target: &str, body: impl Fn(&[u8])) -> usize {
    let inputs = inputs(target);
    assert!(
        !inputs.is_empty(),
        "no corpus committed for `{target}` ({} is missing)",
        corpus_archive(target).display()
    );
    for input in &inputs {
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| body(&input.data)));
        assert!(outcome.is_ok(), "{target}: {} fails", input.name);
    }
    inputs.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A gzip-compressed tar archive (made here with the tar crate's builder; the committed ones, by GNU
    /// tar, are read by every replay test) reads back entry for entry, byte for byte, folders skipped.
    #[test]
    fn an_archive_reads_back_its_files() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.tar.gz");
        let files: [(&str, &[u8]); 3] =
            [("a", b"\x00\xff binary"), ("b", b""), ("c", &[7u8; 5000])];
        let gz = flate2::write::GzEncoder::new(
            std::fs::File::create(&path).unwrap(),
            flate2::Compression::default(),
        );
        let mut builder = tar::Builder::new(gz);
        let mut header = tar::Header::new_ustar();
        header.set_entry_type(tar::EntryType::Directory);
        header.set_size(0);
        header.set_mode(0o755);
        builder
            .append_data(&mut header, "sub/", std::io::empty())
            .unwrap();
        for (name, data) in files {
            let mut header = tar::Header::new_ustar();
            header.set_size(data.len() as u64);
            header.set_mode(0o644);
            builder.append_data(&mut header, name, data).unwrap();
        }
        builder.into_inner().unwrap().finish().unwrap();

        let inputs = read_archive(&path).unwrap();
        assert_eq!(inputs.len(), 3);
        for (input, (name, data)) in inputs.iter().zip(files) {
            assert_eq!(input.name, format!("{}:{name}", path.display()));
            assert_eq!(input.data, data);
        }
    }

    #[test]
    fn a_damaged_archive_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.tar.gz");
        std::fs::write(&path, b"\x1f\x8b\x08\x00not gzip at all").unwrap();
        let error = read_archive(&path).err().unwrap();
        assert!(error.starts_with(&path.display().to_string()), "{error}");
    }
}
