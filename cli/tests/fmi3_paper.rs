//! The paper loop through the FMI 3.0 archives (AuvPlant-fmi3.fmu, AuvController-fmi3.fmu) run by
//! fmu-master's FMI 3.0 import: results.csv must be the same bytes as through the FMI 2.0 archives,
//! and so must a scenario that mixes the two versions (FMI 3.0 plant, FMI 2.0 controller and the
//! other way round). The models are one implementation behind both APIs, and the import's arrays
//! (`eta` of size 6 as eta[1]..eta[6]) carry the same values as the FMI 2.0 families, so any
//! difference is a defect of the import or the export.
//!
//! Needs the packaged FMUs (`cargo run --release -p packaging`, as ./run-tests does before the tests).
mod common;

/// `scenario` (a file of scenarios/) with the plant's and the controller's archives as given, run
/// for its whole 180 s; the bytes of results.csv.
fn results(scenario: &str, plant: &str, controller: &str) -> Vec<u8> {
    let text = common::paper_scenario_with(scenario, plant, controller);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scenario.toml"), text).unwrap();
    let output = common::fmu_master(&["run", "scenario.toml", "--out", "out"], dir.path());
    assert!(
        output.status.success(),
        "{scenario} with {plant} and {controller}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    std::fs::read(dir.path().join("out/results.csv")).unwrap()
}

fn same_bytes(scenario: &str) {
    let fmi2 = results(scenario, "AuvPlant.fmu", "AuvController.fmu");
    assert_eq!(
        fmi2.iter().filter(|&&b| b == b'\n').count(),
        18_002,
        "header + 18001 rows"
    );
    for (plant, controller) in [
        ("AuvPlant-fmi3.fmu", "AuvController-fmi3.fmu"),
        ("AuvPlant-fmi3.fmu", "AuvController.fmu"),
        ("AuvPlant.fmu", "AuvController-fmi3.fmu"),
    ] {
        let other = results(scenario, plant, controller);
        assert!(
            other == fmi2,
            "{scenario}: results.csv with {plant} and {controller} differs from FMI 2.0's"
        );
    }
}

#[test]
fn bstsmc_through_fmi3_is_byte_identical() {
    same_bytes("paper-bstsmc.toml");
}

#[test]
fn abstsmc_through_fmi3_is_byte_identical() {
    same_bytes("paper-abstsmc.toml");
}
