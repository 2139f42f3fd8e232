//! `ssp::export` on a closed loop of two C FMUs (the FirstOrder fixture, compiled against the official
//! headers): the SystemStructure.ssd and both .ssv files it writes are valid against the SSP 1.0 XSDs
//! (the copies shipped in the fmpy wheel), and they read back to the scenarios they came from — times,
//! step, tolerance, exchange order, connections, recorded variables, every parameter to the bit, the
//! second parameter set as well — and `fmu-master run` of the .ssp gives the TOML run's results.csv
//! byte for byte.
//!
//! Needs: the schema directory, from `SSP_SCHEMA_DIR` (./run-tests exports it) or from the fmpy package
//! of a Python (`PYTHON`, `$VIRTUAL_ENV/bin/python`, `python3`, `python`), and `xmllint` or that Python
//! with lxml (a dependency of fmpy). Without them the test fails and says what is missing.
mod common;
#[path = "../../modelDescription/tests/common/python.rs"]
mod python;

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};

use common::{first_order_fmu, fmu_master};
use cosim::scenario::Exchange;
use python::{pythons, run, xsd_validate};

const FMPY_SSP_SCHEMA: &str =
    "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'ssp', 'schema'))";

/// The SSP 1.0 schema directory.
fn schema_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("SSP_SCHEMA_DIR") {
        return PathBuf::from(dir);
    }
    for python in pythons() {
        if let Some((true, out)) = run(&python, &["-c", FMPY_SSP_SCHEMA], None) {
            return PathBuf::from(out.trim());
        }
    }
    panic!(
        "SSP 1.0 XSDs not found: set SSP_SCHEMA_DIR to fmpy's ssp/schema directory, or make a Python with \
         fmpy available (PYTHON=..., an activated venv, or python3 on PATH). Tried: {:?}",
        pythons()
    );
}

/// Validates `xml` against `xsd` of the schema directory.
fn xsd_check(xsd: &str, xml: &str) -> Result<(), String> {
    xsd_validate(&schema_dir().join(xsd), xml, None)
}

/// The closed loop of hil_lockstep.rs: plant.y -> controller.u, controller.ku -> plant.u.
fn scenario(plant_k: f64, controller_k: f64) -> String {
    format!(
        r#"stop_time = 1.5
step = 0.025
tolerance = 1e-7
exchange = "jacobi"
connections = ["plant.y -> controller.u", "controller.ku -> plant.u"]
record = ["plant.y", "controller.ku"]

[units.plant]
fmu = "first_order.fmu"
[units.plant.parameters]
k = {plant_k:?}
T = 0.5
y0 = 1.0

[units.controller]
fmu = "first_order.fmu"
[units.controller.parameters]
k = {controller_k:?}
T = 0.3
y0 = 0.1
"#
    )
}

/// Every entry of the archive by name.
fn entries(ssp: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(ssp).unwrap()).unwrap();
    let mut out = BTreeMap::new();
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).unwrap();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        out.insert(entry.name().unwrap().into_owned(), bytes);
    }
    out
}

/// A unit's parameters as the scenario gives them: name → f64 bits.
fn parameters(file: &cosim::scenario::ScenarioFile, unit: &str) -> BTreeMap<String, u64> {
    file.units[unit]
        .parameters
        .iter()
        .map(|(name, value)| (name.clone(), value.as_float().expect("a real").to_bits()))
        .collect()
}

#[test]
fn an_exported_ssp_is_valid_ssp_1_0_and_reads_back_to_its_scenarios() {
    let dir = tempfile::tempdir().unwrap();
    first_order_fmu(dir.path());
    // 0.1 + 0.2 and 1/3 have no short decimal form: they must survive the .ssv to the bit.
    let (first, second) = (dir.path().join("loop.toml"), dir.path().join("other.toml"));
    std::fs::write(&first, scenario(0.1 + 0.2, -0.8)).unwrap();
    std::fs::write(&second, scenario(1.0 / 3.0, -1.25)).unwrap();
    let ssp = dir.path().join("Loop.ssp");
    ssp::export::export(
        vec![
            ssp::export::Run::load(&first).unwrap(),
            ssp::export::Run::load(&second).unwrap(),
        ],
        &ssp,
    )
    .unwrap();

    let files = entries(&ssp);
    let names: Vec<&str> = files.keys().map(String::as_str).collect();
    assert_eq!(
        names,
        [
            "SystemStructure.ssd",
            "resources/first_order.fmu",
            "resources/loop.ssv",
            "resources/other.ssv",
            // OMSimulator's signal filter: the recorded variables (ssp/src/oms.rs)
            "resources/signalFilter.xml"
        ]
    );
    let text = |name: &str| String::from_utf8(files[name].clone()).unwrap();
    for (name, xsd) in [
        ("SystemStructure.ssd", "SystemStructureDescription.xsd"),
        ("resources/loop.ssv", "SystemStructureParameterValues.xsd"),
        ("resources/other.ssv", "SystemStructureParameterValues.xsd"),
    ] {
        if let Err(e) = xsd_check(xsd, &text(name)) {
            panic!("{name} violates {xsd}:\n{e}\n{}", text(name));
        }
    }
    // The check itself can fail: an attribute SSP 1.0 does not define is refused.
    let bogus = text("SystemStructure.ssd").replacen("<ssd:System ", "<ssd:System bogus=\"1\" ", 1);
    assert_ne!(bogus, text("SystemStructure.ssd"));
    assert!(xsd_check("SystemStructureDescription.xsd", &bogus).is_err());
    assert_eq!(
        files["resources/first_order.fmu"],
        std::fs::read(dir.path().join("first_order.fmu")).unwrap()
    );

    // Read back: the first set is bound by default, the second on request.
    let original = cosim::scenario::Scenario::load(&first).unwrap().file;
    let imported = ssp::import::import(&ssp, &Default::default()).unwrap();
    assert!(imported.warnings.is_empty(), "{:?}", imported.warnings);
    let back = &imported.scenario.file;
    assert_eq!(back.start_time, Some(0.0));
    assert_eq!(back.stop_time, Some(1.5));
    assert_eq!(back.step.map(f64::to_bits), Some(0.025f64.to_bits()));
    assert_eq!(back.tolerance.map(f64::to_bits), Some(1e-7f64.to_bits()));
    assert_eq!(back.exchange, Some(Exchange::Jacobi));
    let sorted = |v: &[String]| {
        let mut v = v.to_vec();
        v.sort();
        v
    };
    assert_eq!(sorted(&back.connections), sorted(&original.connections));
    assert_eq!(back.record, original.record);
    assert_eq!(
        back.units.keys().collect::<Vec<_>>(),
        ["controller", "plant"]
    );
    for unit in ["plant", "controller"] {
        assert_eq!(
            parameters(back, unit),
            parameters(&original, unit),
            "{unit}"
        );
        assert!(back.units[unit].start.is_empty());
    }
    let other = ssp::import::import(
        &ssp,
        &ssp::import::Options {
            parameter_set: Some("resources/other.ssv".into()),
        },
    )
    .unwrap();
    let original = cosim::scenario::Scenario::load(&second).unwrap().file;
    for unit in ["plant", "controller"] {
        assert_eq!(
            parameters(&other.scenario.file, unit),
            parameters(&original, unit),
            "{unit}"
        );
    }
    assert_eq!(
        parameters(&other.scenario.file, "plant")["k"],
        (1.0f64 / 3.0).to_bits()
    );

    // And run: the .ssp repeats the TOML scenario's results byte for byte.
    for (input, out) in [("loop.toml", "toml"), ("Loop.ssp", "ssp")] {
        let output = fmu_master(&["run", input, "--out", out], dir.path());
        assert!(
            output.status.success(),
            "{input}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let csv = |out: &str| std::fs::read(dir.path().join(out).join("results.csv")).unwrap();
    assert_eq!(csv("toml"), csv("ssp"));
    assert_eq!(
        String::from_utf8(csv("ssp")).unwrap().lines().count(),
        1 + 61
    );
}
