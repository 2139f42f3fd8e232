//! The linux64 glibc ceiling: the comparison at its boundary, and `required_glibc` on a real shared
//! object that needs more than 2.17 (built here with `cc`, calling `getrandom`, which glibc versions
//! GLIBC_2.25), checked against what binutils' `objdump -T` lists; packaging's check refuses it.
//!
//! Needs `cc` and `objdump` (binutils) on PATH and a glibc of at least 2.25 on the host (Debian 10,
//! Ubuntu 18.04 and later): without them the test fails and says so.

use std::path::{Path, PathBuf};
use std::process::Command;

use packaging::symbols::{
    check_glibc_ceiling, required_glibc, within_glibc_ceiling, GLIBC_CEILING,
};

#[test]
fn the_ceiling_is_2_17_compared_as_numbers() {
    assert_eq!(GLIBC_CEILING, (2, 17));
    for accepted in [(2, 2), (2, 9), (2, 14), (2, 17), (1, 99)] {
        assert!(within_glibc_ceiling(accepted), "{accepted:?}");
    }
    // 2.18 is the first above; 2.100 is above too (numbers, not text); 3.0 is a new major.
    for refused in [(2, 18), (2, 25), (2, 100), (3, 0), (3, 17)] {
        assert!(!within_glibc_ceiling(refused), "{refused:?}");
    }
}

/// Runs `program args…`, panicking with what to install when it is missing or fails.
fn run(program: &str, args: &[&std::ffi::OsStr]) -> String {
    let output = Command::new(program)
        .args(args)
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run `{program}` (this test needs cc and binutils' objdump): {e}")
        });
    assert!(
        output.status.success(),
        "`{program} {args:?}` failed:\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

/// A shared object calling `getrandom` (and `memcpy`, versioned GLIBC_2.14 on x86_64), built in `dir`.
fn getrandom_so(dir: &Path) -> PathBuf {
    let source = dir.join("needs_getrandom.c");
    std::fs::write(
        &source,
        "#include <string.h>\n#include <sys/random.h>\n\
         long fill(void *buffer, size_t n) { return (long)getrandom(buffer, n, 0); }\n\
         void copy(void *to, const void *from, size_t n) { memcpy(to, from, n); }\n",
    )
    .unwrap();
    let so = dir.join("libneeds_getrandom.so");
    let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    run(
        &compiler,
        &[
            "-shared".as_ref(),
            "-fPIC".as_ref(),
            "-O1".as_ref(),
            "-o".as_ref(),
            so.as_os_str(),
            source.as_os_str(),
        ],
    );
    so
}

/// The highest `GLIBC_x.y` in `objdump -T`'s version column (`(GLIBC_2.25)`, or `GLIBC_2.2.5` without
/// parentheses on older binutils), a patch level ignored, as the dynamic loader compares them.
fn objdump_highest_glibc(so: &Path) -> Option<(u32, u32)> {
    let table = run("objdump", &["-T".as_ref(), so.as_os_str()]);
    table
        .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
        .filter_map(|word| word.strip_prefix("GLIBC_"))
        .filter_map(|version| {
            // GLIBC_PRIVATE and the like are no version number.
            let mut parts = version.split('.').map(|p| p.parse::<u32>().ok());
            Some((parts.next()??, parts.next()??))
        })
        .max()
}

#[test]
fn a_shared_object_that_needs_glibc_2_25_is_read_as_such_and_refused() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("glibc_ceiling");
    std::fs::create_dir_all(&dir).unwrap();
    let so = getrandom_so(&dir);
    // getrandom entered glibc in 2.25 (its NEWS); the symbol carries that version.
    let listed = objdump_highest_glibc(&so);
    assert_eq!(
        listed,
        Some((2, 25)),
        "objdump -T of {} (is the host's glibc older than 2.25?)",
        so.display()
    );
    assert_eq!(required_glibc(&so).unwrap(), listed);
    let message = check_glibc_ceiling(&so).unwrap_err().to_string();
    assert_eq!(
        message,
        format!("{} needs GLIBC_2.25, above 2.17", so.display())
    );
}

#[test]
fn a_shared_object_within_the_ceiling_passes_the_check() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("glibc_ceiling_within");
    std::fs::create_dir_all(&dir).unwrap();
    let source = dir.join("plain.c");
    std::fs::write(&source, "int twice(int x) { return 2 * x; }\n").unwrap();
    let so = dir.join("libplain.so");
    run(
        &std::env::var("CC").unwrap_or_else(|_| "cc".into()),
        &[
            "-shared".as_ref(),
            "-fPIC".as_ref(),
            "-o".as_ref(),
            so.as_os_str(),
            source.as_os_str(),
        ],
    );
    // What objdump lists (at most the GLIBC_2.2.5 of __cxa_finalize on x86_64, or nothing) is what
    // packaging reads, and it passes.
    let listed = objdump_highest_glibc(&so);
    assert!(listed.is_none_or(within_glibc_ceiling), "{listed:?}");
    assert_eq!(required_glibc(&so).unwrap(), listed);
    assert_eq!(check_glibc_ceiling(&so).unwrap(), listed);
}
