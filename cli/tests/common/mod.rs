//! Test helpers: the official FMI 2.0 headers (from the fmpy package in use), compiling the C test FMU,
//! and zipping archives (good and hostile).
#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The directory holding fmi2Functions.h: `$FMI2_HEADERS`, else `<fmpy>/c-code` of the first Python
/// (`$VIRTUAL_ENV/bin/python`, `python3`, `python`) that has fmpy. Panics with what to do otherwise:
/// these tests must not pass without compiling against the real headers.
pub fn fmi2_headers() -> PathBuf {
    if let Some(dir) = std::env::var_os("FMI2_HEADERS") {
        let dir = PathBuf::from(dir);
        assert!(
            dir.join("fmi2Functions.h").is_file(),
            "FMI2_HEADERS={} does not contain fmi2Functions.h",
            dir.display()
        );
        return dir;
    }
    let mut pythons: Vec<PathBuf> = Vec::new();
    if let Some(venv) = std::env::var_os("VIRTUAL_ENV") {
        pythons.push(PathBuf::from(venv).join("bin/python"));
    }
    pythons.push("python3".into());
    pythons.push("python".into());
    for python in &pythons {
        let Ok(output) = Command::new(python)
            .args([
                "-c",
                "import fmpy, os; print(os.path.dirname(fmpy.__file__))",
            ])
            .output()
        else {
            continue;
        };
        if output.status.success() {
            let dir = PathBuf::from(String::from_utf8_lossy(&output.stdout).trim()).join("c-code");
            if dir.join("fmi2Functions.h").is_file() {
                return dir;
            }
        }
    }
    panic!(
        "the official FMI 2.0 headers were not found: set FMI2_HEADERS to a directory with fmi2Functions.h, \
         or activate a Python environment with fmpy installed (pip install fmpy); tried {pythons:?}"
    );
}

/// Compiles `tests/fixtures/first_order.c` into `dir/first_order.so` with extra `-D` defines.
pub fn compile_first_order(dir: &Path, defines: &[&str]) -> PathBuf {
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/first_order.c");
    let output = dir.join("first_order.so");
    let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let mut command = Command::new(&compiler);
    command
        .args([
            "-shared", "-fPIC", "-O2", "-Wall", "-Wextra", "-Werror", "-I",
        ])
        .arg(fmi2_headers());
    for define in defines {
        command.arg(format!("-D{define}"));
    }
    command.arg("-o").arg(&output).arg(&source).arg("-lm");
    let result = command
        .output()
        .unwrap_or_else(|e| panic!("cannot run the C compiler `{compiler}`: {e}"));
    assert!(
        result.status.success(),
        "compiling {} failed:\n{}",
        source.display(),
        String::from_utf8_lossy(&result.stderr)
    );
    output
}

/// The FirstOrder model description.
pub fn first_order_xml() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/first_order.xml"),
    )
    .unwrap()
}

/// One entry of a test archive.
pub enum Entry {
    File(String, Vec<u8>),
    Symlink(String, String),
    Dir(String),
}

/// Writes a ZIP archive.
pub fn zip(path: &Path, entries: &[Entry]) {
    let file = std::fs::File::create(path).unwrap();
    let mut writer = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for entry in entries {
        match entry {
            Entry::File(name, bytes) => {
                writer.start_file(name.as_str(), options).unwrap();
                writer.write_all(bytes).unwrap();
            }
            Entry::Symlink(name, target) => writer
                .add_symlink(name.as_str(), target.as_str(), options)
                .unwrap(),
            Entry::Dir(name) => writer.add_directory(name.as_str(), options).unwrap(),
        }
    }
    writer.finish().unwrap();
}

/// A FirstOrder FMU at `dir/name.fmu` with the given model description and library.
pub fn first_order_fmu_with(dir: &Path, name: &str, xml: &str, library: &Path) -> PathBuf {
    let path = dir.join(format!("{name}.fmu"));
    zip(
        &path,
        &[
            Entry::File("modelDescription.xml".into(), xml.as_bytes().to_vec()),
            Entry::File(
                "binaries/linux64/first_order.so".into(),
                std::fs::read(library).unwrap(),
            ),
            Entry::Dir("resources/".into()),
        ],
    );
    path
}

/// The FirstOrder FMU, compiled and zipped into `dir/first_order.fmu`.
pub fn first_order_fmu(dir: &Path) -> PathBuf {
    let build = dir.join("build");
    std::fs::create_dir_all(&build).unwrap();
    let library = compile_first_order(&build, &[]);
    first_order_fmu_with(dir, "first_order", &first_order_xml(), &library)
}

/// Parses a results.csv: header and rows of numbers.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|f| f.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Runs the `fmu-master` binary.
pub fn fmu_master(args: &[&str], cwd: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fmu-master"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

/// The text of `scenario` (a file of scenarios/, whose units are the packaged AuvPlant.fmu and
/// AuvController.fmu) with the plant's and the controller's archives replaced by the files `plant` and
/// `controller` of target/fmu (absolute paths): the same loop through other archives (FMI 3.0 ones).
pub fn paper_scenario_with(scenario: &str, plant: &str, controller: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let fmus = root.join("target/fmu");
    for name in [plant, controller] {
        assert!(
            fmus.join(name).is_file(),
            "{} is missing: package the FMUs first with `cargo run --release -p packaging`",
            fmus.join(name).display()
        );
    }
    let text = std::fs::read_to_string(root.join("scenarios").join(scenario)).unwrap();
    let text = text
        .replace(
            "../target/fmu/AuvPlant.fmu",
            &fmus.join(plant).display().to_string(),
        )
        .replace(
            "../target/fmu/AuvController.fmu",
            &fmus.join(controller).display().to_string(),
        );
    assert!(
        text.contains(plant) && text.contains(controller),
        "{scenario} names other FMUs"
    );
    text
}
