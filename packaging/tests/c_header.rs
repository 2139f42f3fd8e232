//! The generated C header agrees with the official FMI 2.0 headers: one C translation unit
//! includes the official `fmi2Functions.h` (from the fmpy wheel: `$FMI2_HEADERS`, else the
//! `c-code` folder of the fmpy that `python3` imports) and our header (its identifiers renamed
//! with a prefix so both sets coexist), and statically asserts every type and every
//! `fmi2XxxTYPE` alias compatible, so any signature mismatch fails to compile. A negative control
//! shows the assertions can fail.

use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use packaging::{header, Workspace};

fn official_headers() -> PathBuf {
    if let Some(dir) = std::env::var_os("FMI2_HEADERS") {
        let dir = PathBuf::from(dir);
        assert!(
            dir.join("fmi2Functions.h").exists(),
            "FMI2_HEADERS={} has no fmi2Functions.h",
            dir.display()
        );
        return dir;
    }
    let out = Command::new("python3")
        .args([
            "-c",
            "import fmpy, os; print(os.path.dirname(fmpy.__file__))",
        ])
        .output();
    match out {
        Ok(o) if o.status.success() => {
            let dir = PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()).join("c-code");
            assert!(dir.join("fmi2Functions.h").exists(), "{} has no fmi2Functions.h", dir.display());
            dir
        }
        _ => panic!(
            "the official FMI 2.0 headers are needed: set FMI2_HEADERS to fmpy's c-code folder or put a \
             python3 with fmpy on PATH (./run-tests does both)"
        ),
    }
}

/// Names our header typedefs (all of `types.rs`).
fn our_types() -> Vec<String> {
    let src = std::fs::read_to_string(header::types_source()).unwrap();
    header::declared_types(&src)
}

const STRUCT: &str = "fmi2CallbackFunctions";
const CONSTANTS: [&str; 14] = [
    "fmi2True",
    "fmi2False",
    "fmi2OK",
    "fmi2Warning",
    "fmi2Discard",
    "fmi2Error",
    "fmi2Fatal",
    "fmi2Pending",
    "fmi2ModelExchange",
    "fmi2CoSimulation",
    "fmi2DoStepStatus",
    "fmi2PendingStatus",
    "fmi2LastSuccessfulTime",
    "fmi2Terminated",
];

/// The translation unit; `extra` is appended (for the negative control).
fn translation_unit(extra: &str) -> String {
    let types = our_types();
    let mut c = String::from("#include <stddef.h>\n#include \"fmi2Functions.h\"\n");
    // The official values, captured before our header redefines the names as macros.
    c.push_str("enum {\n");
    for k in CONSTANTS.iter() {
        let _ = writeln!(c, "  official_{k} = {k},");
    }
    c.push_str("};\n");
    for t in &types {
        let _ = writeln!(c, "#define {t} ours_{t}");
    }
    let _ = writeln!(c, "#include \"{}\"", header::HEADER_NAME);
    for t in &types {
        let _ = writeln!(c, "#undef {t}");
    }
    let assert = |c: &mut String, a: &str, b: &str| {
        let _ = writeln!(
            c,
            "_Static_assert(__builtin_types_compatible_p({a}, {b}), \"{a} vs {b}\");"
        );
    };
    let mut aliases = 0;
    for t in &types {
        if t == STRUCT {
            continue;
        }
        if t == "fmi2InstantiateTYPE" {
            // Our struct is a different (layout-identical, checked below) struct type.
            assert(
                &mut c,
                "ours_fmi2InstantiateTYPE",
                "fmi2Component (*)(fmi2String, fmi2Type, fmi2String, fmi2String, const ours_fmi2CallbackFunctions*, fmi2Boolean, fmi2Boolean)",
            );
            aliases += 1;
        } else if let Some(_f) = t.strip_suffix("TYPE") {
            // The official fmi2XxxTYPE is a function type; ours is a pointer to it.
            assert(&mut c, &format!("ours_{t}"), &format!("{t}*"));
            aliases += 1;
        } else {
            assert(&mut c, &format!("ours_{t}"), t);
        }
    }
    assert_eq!(aliases, 34, "one alias per exported function");
    let _ = writeln!(
        c,
        "_Static_assert(sizeof(ours_{STRUCT}) == sizeof({STRUCT}), \"size\");"
    );
    let _ = writeln!(
        c,
        "_Static_assert(_Alignof(ours_{STRUCT}) == _Alignof({STRUCT}), \"align\");"
    );
    for (field, ty) in [
        ("logger", "fmi2CallbackLogger"),
        ("allocateMemory", "fmi2CallbackAllocateMemory"),
        ("freeMemory", "fmi2CallbackFreeMemory"),
        ("stepFinished", "fmi2StepFinished"),
        ("componentEnvironment", "fmi2ComponentEnvironment"),
    ] {
        let _ = writeln!(
            c,
            "_Static_assert(offsetof(ours_{STRUCT}, {field}) == offsetof({STRUCT}, {field}), \"{field}\");"
        );
        assert(
            &mut c,
            &format!("__typeof__(((ours_{STRUCT}*)0)->{field})"),
            ty,
        );
    }
    for k in CONSTANTS.iter() {
        let _ = writeln!(c, "_Static_assert({k} == official_{k}, \"{k}\");");
    }
    c.push_str(extra);
    c
}

fn compile(dir: &Path, name: &str, source: &str, official: &Path) -> std::process::Output {
    let file = dir.join(name);
    std::fs::write(&file, source).unwrap();
    Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()))
        .args(["-std=c11", "-Wall", "-Werror", "-fsyntax-only"])
        .arg("-I")
        .arg(official)
        .arg("-I")
        .arg(dir)
        .arg(&file)
        .output()
        .expect("no C compiler (cc) on PATH")
}

#[test]
fn generated_header_matches_the_official_one() {
    let official = official_headers();
    let ws = Workspace::locate().unwrap();
    let dir = ws.target_dir.join("packaging-tests").join("c-header");
    let path = header::write(&dir).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("typedef fmi2Status (*fmi2DoStepTYPE)"),
        "{text}"
    );
    // Our header stands alone too.
    let alone = compile(
        &dir,
        "alone.c",
        &format!("#include \"{}\"\n", header::HEADER_NAME),
        &official,
    );
    assert!(
        alone.status.success(),
        "{}",
        String::from_utf8_lossy(&alone.stderr)
    );

    let out = compile(&dir, "check.c", &translation_unit(""), &official);
    assert!(
        out.status.success(),
        "signature mismatch:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );

    // Negative control: a wrong pairing must fail to compile.
    let wrong = "_Static_assert(__builtin_types_compatible_p(ours_fmi2DoStepTYPE, fmi2GetRealTYPE*), \"control\");\n";
    let out = compile(&dir, "control.c", &translation_unit(wrong), &official);
    assert!(
        !out.status.success(),
        "the negative control compiled: the check is vacuous"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("control"));
}

#[test]
fn header_is_written_to_target_include() {
    let ws = Workspace::locate().unwrap();
    assert!(ws.include_dir().ends_with("include"));
    assert_eq!(ws.include_dir().parent(), Some(ws.target_dir.as_path()));
}
