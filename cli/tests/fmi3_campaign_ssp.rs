//! Campaigns and SSP with FMI 3.0 units (issue 31, item 3): the FMI 3.0 archives must give what the
//! FMI 2.0 ones give, bit for bit, because both serve one implementation of each model and the paper
//! loop through either is byte-identical (tests/fmi3_paper.rs). So the FMI 2.0 run is the independent
//! reference here:
//! - a campaign whose base scenario names the FMI 3.0 archives (or mixes the versions) writes the
//!   FMI 2.0 campaign's runs.csv bytes, with instances reset between runs (`fmi3Reset`) and with fresh
//!   instances for each run;
//! - `fmu-master export-ssp` of the FMI 3.0 scenario writes an SSP 1.0 system whose components are the
//!   FMI 3.0 archives (arrays as scalar connectors `eta[1]` …), and `fmu-master run` of that .ssp gives
//!   the FMI 2.0 scenario's results.csv bytes.
//!
//! Needs the packaged FMUs (`cargo run --release -p packaging`, as ./run-tests does before the tests).
mod common;

use std::io::Read;
use std::path::{Path, PathBuf};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_owned()
}

/// scenarios/paper-abstsmc.toml written into `dir` as `name`, its plant and controller archives as
/// given (files of target/fmu).
fn scenario(dir: &Path, name: &str, plant: &str, controller: &str) -> PathBuf {
    let path = dir.join(name);
    let text = common::paper_scenario_with("paper-abstsmc.toml", plant, controller);
    std::fs::write(&path, text).unwrap();
    path
}

/// The paper scenario through the FMI 2.0 archives and through the FMI 3.0 ones, written into `dir`.
fn both_versions(dir: &Path) -> (PathBuf, PathBuf) {
    (
        scenario(dir, "fmi2.toml", "AuvPlant.fmu", "AuvController.fmu"),
        scenario(
            dir,
            "fmi3.toml",
            "AuvPlant-fmi3.fmu",
            "AuvController-fmi3.fmu",
        ),
    )
}

/// A campaign over `base`: 6 LHS samples × 2 controllers of 40 s, a Real, an Integer (the failed
/// thruster: an FMI 3.0 Int32) and a scaled Real factor.
fn campaign(base: &Path, instances: &str) -> String {
    format!(
        r#"base = "{}"
instances = "{instances}"
stop_time = 40.0
plan = "lhs"
samples = 6
seed = 31
metrics = "auv"
[[factors]]
target = "plant.current_speed"
uniform = [0.0, 0.3]
[[factors]]
target = "plant.fault_thruster"
values = [0, 3, 5, 8]
[[factors]]
target = "plant.disturbance_amplitude"
uniform = [0.0, 2.0]
scale = true
[paired]
target = "controller.controller"
values = [1, 2]
labels = ["BSTSMC", "ABSTSMC"]
"#,
        base.display()
    )
}

fn ok(output: &std::process::Output, what: &str) {
    assert!(
        output.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
}

/// `fmu-master sweep` of `text` (written as `dir/name.toml`); the bytes of its runs.csv.
fn sweep(dir: &Path, name: &str, text: &str) -> Vec<u8> {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    let out = dir.join(name);
    let output = common::fmu_master(
        &[
            "sweep",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "1",
        ],
        dir,
    );
    ok(&output, name);
    std::fs::read(out.join("runs.csv")).unwrap()
}

#[test]
fn a_campaign_over_fmi3_units_gives_the_fmi2_rows() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (fmi2, fmi3) = both_versions(d);
    let mixed = scenario(d, "mixed.toml", "AuvPlant-fmi3.fmu", "AuvController.fmu");
    let reference = sweep(d, "c2", &campaign(&fmi2, "reset"));
    let text = String::from_utf8(reference.clone()).unwrap();
    assert_eq!(text.lines().count(), 1 + 12, "{text}");
    // Every run ran to its end, and the runs differ (else equal rows would prove little).
    assert!(text.lines().skip(1).all(|l| l.contains(",ok,")), "{text}");
    let distinct: std::collections::BTreeSet<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap())
        .collect();
    assert!(
        distinct.len() > 6,
        "the runs' last metric hardly varies: {text}"
    );
    for (name, base, instances) in [
        ("c3-reset", &fmi3, "reset"),
        ("c3-fresh", &fmi3, "instantiate"),
        ("mixed-reset", &mixed, "reset"),
    ] {
        let rows = sweep(d, name, &campaign(base, instances));
        assert!(
            rows == reference,
            "{name}: runs.csv differs from the FMI 2.0 campaign's:\n{}\n--- FMI 2.0:\n{text}",
            String::from_utf8_lossy(&rows)
        );
    }
}

/// The names and bytes of an archive's entries.
fn entries(archive: &Path) -> Vec<(String, Vec<u8>)> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(archive).unwrap()).unwrap();
    (0..zip.len())
        .map(|i| {
            let mut entry = zip.by_index(i).unwrap();
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).unwrap();
            (entry.name().unwrap().into_owned(), bytes)
        })
        .collect()
}

#[test]
fn an_ssp_of_fmi3_units_runs_to_the_fmi2_results() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (fmi2, fmi3) = both_versions(d);
    let ssp = d.join("fmi3.ssp");
    ok(
        &common::fmu_master(
            &["export-ssp", fmi3.to_str().unwrap(), ssp.to_str().unwrap()],
            d,
        ),
        "export-ssp",
    );
    // The components are the FMI 3.0 archives themselves, byte for byte, and the connectors the
    // arrays' elements.
    let files = entries(&ssp);
    let packaged = std::fs::read(workspace().join("target/fmu/AuvPlant-fmi3.fmu")).unwrap();
    assert!(
        files.iter().any(|(_, bytes)| *bytes == packaged),
        "the plant's FMI 3.0 archive is not in the .ssp: {:?}",
        files.iter().map(|(n, _)| n).collect::<Vec<_>>()
    );
    let ssd = files
        .iter()
        .find(|(name, _)| name == "SystemStructure.ssd")
        .map(|(_, bytes)| String::from_utf8(bytes.clone()).unwrap())
        .expect("SystemStructure.ssd");
    for connector in [
        "name=\"eta[1]\"",
        "name=\"eta[6]\"",
        "name=\"thruster_cmd[8]\"",
    ] {
        assert!(ssd.contains(connector), "no connector {connector}:\n{ssd}");
    }
    let run = |input: &Path, out: &str| {
        ok(
            &common::fmu_master(
                &[
                    "run",
                    input.to_str().unwrap(),
                    "--stop-time",
                    "30",
                    "--out",
                    out,
                ],
                d,
            ),
            out,
        );
        std::fs::read(d.join(out).join("results.csv")).unwrap()
    };
    let reference = run(&fmi2, "toml2");
    assert_eq!(
        reference.iter().filter(|&&b| b == b'\n').count(),
        1 + 3001,
        "header + 3001 rows"
    );
    let from_ssp = run(&ssp, "ssp3");
    assert!(
        from_ssp == reference,
        "the FMI 3.0 .ssp's results.csv differs from the FMI 2.0 scenario's"
    );
}

/// A run of `simulation` (of `rows` communication points), every column in memory.
fn record(
    simulation: &mut cosim::simulation::Simulation,
    rows: usize,
) -> cosim::recorder::MemoryRecorder {
    let mut recorder = cosim::recorder::MemoryRecorder::with_capacity(rows);
    simulation.run(&mut recorder, None).unwrap();
    recorder
}

/// What a campaign worker does between runs, through the master's API: the FMI 3.0 instances reset
/// (fmi3Reset, and the importer's own copy of each array back to its start values) and run again
/// give the first run's rows exactly — the second run starts where the first one did, not where it
/// ended — and so do fresh instances. A reset that failed would be an error here, not a silent
/// fallback to new instances as in a campaign.
#[test]
fn fmi3_instances_reset_run_again_from_the_start() {
    use cosim::fmu3::{load_any, AnyFmu};
    use cosim::scenario::{resolve, Overrides, Scenario};
    use cosim::simulation::Simulation;

    let dir = tempfile::tempdir().unwrap();
    let path = scenario(
        dir.path(),
        "fmi3.toml",
        "AuvPlant-fmi3.fmu",
        "AuvController-fmi3.fmu",
    );
    let scenario = Scenario::load(&path).unwrap();
    let fmus: Vec<AnyFmu> = scenario
        .file
        .units
        .values()
        .map(|unit| load_any(&scenario.fmu_path(unit), &Default::default()).unwrap())
        .collect();
    assert!(fmus.iter().all(|f| matches!(f, AnyFmu::Fmi3(_))));
    let models: Vec<_> = fmus.iter().map(AnyFmu::model_description).collect();
    let overrides = Overrides {
        stop_time: Some(20.0),
        ..Default::default()
    };
    let resolved = resolve(&scenario, &models, overrides).unwrap();
    let units = resolved.units.clone();
    let mut simulation = Simulation::from_fmus(&path, &fmus, resolved.clone()).unwrap();
    let first = record(&mut simulation, 2001);
    assert_eq!(first.time.len(), 2001);
    let eta = first
        .columns
        .iter()
        .position(|c| c == "plant.eta[1]")
        .unwrap();
    let moved = first.values[eta].last().unwrap() - first.values[eta][0];
    assert!(
        moved.abs() > 0.1,
        "the vehicle hardly moved ({moved} m): a reset would prove little"
    );
    simulation.reset(&path, &units).unwrap();
    let again = record(&mut simulation, 2001);
    assert_eq!(again.columns, first.columns);
    assert!(
        again.time == first.time && again.values == first.values,
        "the run after fmi3Reset differs"
    );
    let mut fresh = Simulation::from_fmus(&path, &fmus, resolved).unwrap();
    let fresh = record(&mut fresh, 2001);
    assert!(
        fresh.values == first.values,
        "fresh instances differ from the first run"
    );
}

/// The importer writes an FMI 3.0 array whole, the elements a scenario does not set taken from its
/// own copy of the array: after a reset that copy must be the start values again, not the last run's.
/// A run with `omega1 = [0.5, …]`, reset into a run that sets only `omega1[2]`, must give what fresh
/// instances give for that run (the other five elements at the FMU's start values, not 0.5).
#[test]
fn after_a_reset_unset_array_elements_are_at_their_start_values() {
    use cosim::fmu3::{load_any, AnyFmu};
    use cosim::scenario::{resolve, Overrides, Scenario};
    use cosim::simulation::Simulation;

    let dir = tempfile::tempdir().unwrap();
    let text = common::paper_scenario_with(
        "paper-abstsmc.toml",
        "AuvPlant-fmi3.fmu",
        "AuvController-fmi3.fmu",
    );
    let line = "omega1 = [0.01, 0.01, 0.01, 0.01, 0.01, 0.01]";
    assert_eq!(
        text.matches(line).count(),
        1,
        "paper-abstsmc.toml has no line `{line}`"
    );
    let write = |name: &str, replacement: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text.replace(line, replacement)).unwrap();
        Scenario::load(&path).unwrap()
    };
    let whole = write("whole.toml", "omega1 = [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]");
    let element = write("element.toml", "\"omega1[2]\" = 0.3");
    // What the run after the reset would be if the other elements kept the first run's 0.5.
    let stale = write("stale.toml", "omega1 = [0.5, 0.3, 0.5, 0.5, 0.5, 0.5]");
    let fmus: Vec<AnyFmu> = whole
        .file
        .units
        .values()
        .map(|unit| load_any(&whole.fmu_path(unit), &Default::default()).unwrap())
        .collect();
    let models: Vec<_> = fmus.iter().map(AnyFmu::model_description).collect();
    let overrides = Overrides {
        stop_time: Some(20.0),
        ..Default::default()
    };
    let resolved_whole = resolve(&whole, &models, overrides).unwrap();
    let resolved_element = resolve(&element, &models, overrides).unwrap();
    let resolved_stale = resolve(&stale, &models, overrides).unwrap();
    let mut simulation = Simulation::from_fmus(&whole.path, &fmus, resolved_whole).unwrap();
    let first = record(&mut simulation, 2001);
    simulation
        .reset(&element.path, &resolved_element.units)
        .unwrap();
    let after_reset = record(&mut simulation, 2001);
    let mut fresh = Simulation::from_fmus(&element.path, &fmus, resolved_element).unwrap();
    let fresh = record(&mut fresh, 2001);
    let stale = record(
        &mut Simulation::from_fmus(&stale.path, &fmus, resolved_stale).unwrap(),
        2001,
    );
    assert!(
        fresh.values != first.values && fresh.values != stale.values,
        "omega1 changed nothing: the test proves little"
    );
    assert!(
        after_reset.values == fresh.values,
        "after fmi3Reset the unset elements of omega1 kept the last run's values"
    );
}
