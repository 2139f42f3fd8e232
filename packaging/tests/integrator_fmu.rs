//! The packaging library on the fmi2 layer's own test model (`fmi2` example `integrator_fmu`):
//! build, export check, archive layout and contents; fmpy validates and simulates the archive.

#[path = "../../fmi2/examples/integrator_model/mod.rs"]
mod integrator_model;

use std::io::Read;
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

use model_description::ModelDescription;
use packaging::{package, symbols, CargoTarget, FmuSource, Profile, Workspace};

fn description() -> ModelDescription {
    fmi2::describe::<integrator_model::Integrator>().unwrap()
}

/// Packages the Integrator once for all tests of this file.
fn fmu() -> &'static PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let ws = Workspace::locate().unwrap();
        let source = FmuSource {
            model_identifier: "Integrator".into(),
            package: "fmi2".into(),
            target: CargoTarget::Example("integrator_fmu".into()),
        };
        package(&ws, &source, &description(), Profile::current()).unwrap()
    })
}

fn entries(path: &PathBuf) -> Vec<(String, Vec<u8>, Option<u32>)> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    (0..zip.len())
        .map(|i| {
            let mut f = zip.by_index(i).unwrap();
            assert_eq!(f.compression(), zip::CompressionMethod::Deflated);
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes).unwrap();
            (f.name().unwrap().into_owned(), bytes, f.unix_mode())
        })
        .collect()
}

#[test]
fn archive_has_the_standard_layout() {
    let path = fmu();
    assert!(path.ends_with("fmu/Integrator.fmu"), "{}", path.display());
    let e = entries(path);
    let names: Vec<&str> = e.iter().map(|(n, _, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/linux64/Integrator.so",
            "documentation/index.html"
        ]
    );
    // modelDescription.xml is the model's own description, byte for byte through the reader.
    let xml = String::from_utf8(e[0].1.clone()).unwrap();
    assert_eq!(ModelDescription::from_xml(&xml).unwrap(), description());
    // The binary is an ELF shared object, executable.
    assert_eq!(&e[1].1[..4], b"\x7fELF");
    assert_eq!(e[1].2.map(|m| m & 0o777), Some(0o755));
    // The documentation lists every variable with unit and description, HTML-escaped.
    let html = String::from_utf8(e[2].1.clone()).unwrap();
    for v in &description().model_variables {
        assert!(
            html.contains(&format!("<code>{}</code>", v.name)),
            "{} missing",
            v.name
        );
    }
    assert!(html.contains("rad (display deg)"));
    assert!(html.contains("failure injection: 0 none"));
    assert!(html.contains("<h3>Direction</h3>"));
    assert!(html.contains("1 (forward)"));
    // The log categories say which ones loggingOn alone enables (not the per-call trace).
    assert!(html.contains("<tr><td><code>logCalls</code></td>"));
    assert!(html.contains("<td>no (fmi2SetDebugLogging)</td>"));
    assert!(html.contains("<tr><td><code>logStatusWarning</code></td><td>calls that return fmi2Warning</td><td>yes</td></tr>"));
    assert!(html.contains("<td>always</td>"));
}

#[test]
fn binary_exports_exactly_the_fmi2_cs_api() {
    let dir = tempdir("exports");
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu()).unwrap()).unwrap();
    let so = dir.join("Integrator.so");
    let mut bytes = Vec::new();
    zip.by_name("binaries/linux64/Integrator.so")
        .unwrap()
        .read_to_end(&mut bytes)
        .unwrap();
    std::fs::write(&so, bytes).unwrap();
    let images = symbols::exported_symbols(&so).unwrap();
    assert_eq!(images.len(), 1, "an ELF file is one image");
    let names = &images[0];
    assert_eq!(names.len(), 34, "{names:?}");
    assert!(names.iter().all(|n| n.starts_with("fmi2")));
    assert_eq!(symbols::check_exports(&so).unwrap(), 34);
}

#[test]
fn check_exports_rejects_a_library_with_extra_or_missing_symbols() {
    // libc exports thousands of non-fmi2 symbols and none of ours.
    let libc = [
        "/lib/x86_64-linux-gnu/libc.so.6",
        "/usr/lib/x86_64-linux-gnu/libc.so.6",
        "/lib/aarch64-linux-gnu/libc.so.6",
    ]
    .into_iter()
    .map(PathBuf::from)
    .find(|p| p.exists())
    .expect("no libc.so.6 found");
    let err = symbols::check_exports(&libc).unwrap_err().to_string();
    assert!(
        err.contains("missing [\"fmi2CancelStep\"") && err.contains("extra"),
        "{err}"
    );
}

#[test]
fn identifier_mismatch_is_rejected_before_building() {
    let ws = Workspace::locate().unwrap();
    let source = FmuSource {
        model_identifier: "Other".into(),
        package: "fmi2".into(),
        target: CargoTarget::Example("integrator_fmu".into()),
    };
    let err = package(&ws, &source, &description(), Profile::current())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("modelIdentifier is Some(\"Integrator\")"),
        "{err}"
    );
}

fn tempdir(name: &str) -> PathBuf {
    let ws = Workspace::locate().unwrap();
    let dir = ws.target_dir.join("packaging-tests").join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The python with fmpy: the one next to FMI2_HEADERS' fmpy, else `python3` on PATH.
fn python_with_fmpy() -> String {
    let python = "python3".to_string();
    let ok = Command::new(&python)
        .args(["-c", "import fmpy"])
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    assert!(
        ok,
        "these tests need fmpy: put a python3 with fmpy on PATH (./run-tests does: .venv/bin)"
    );
    python
}

#[test]
fn fmpy_validates_loads_and_simulates_it() {
    let path = fmu();
    let script = r#"
import sys, fmpy
from fmpy.validation import validate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy import read_model_description, extract, simulate_fmu
path = sys.argv[1]
problems = validate_fmu(path)
assert problems == [], problems
md = read_model_description(path)
d = extract(path)
s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName='i')
s.instantiate()
vr = {v.name: v.valueReference for v in md.modelVariables}
s.setReal([vr['gain']], [2.0])
s.setupExperiment(startTime=0.0)
s.enterInitializationMode(); s.exitInitializationMode()
s.setReal([vr['rate']], [0.5])
t = 0.0
for _ in range(100):
    s.doStep(currentCommunicationPoint=t, communicationStepSize=0.01); t += 0.01
angle = s.getReal([vr['angle']])[0]
assert abs(angle - 1.0) < 1e-12, angle
s.terminate(); s.freeInstance()
r = simulate_fmu(path, stop_time=1.0, output_interval=0.1, start_values={'rate': 2.0, 'gain': 3.0})
assert abs(r['angle'][-1] - 6.0) < 1e-9, r['angle'][-1]
print("fmpy ok", len(problems), angle, r['angle'][-1])
"#;
    let out = Command::new(python_with_fmpy())
        .args(["-c", script])
        .arg(path)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "fmpy failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("fmpy ok 0"), "{stdout}");
}
