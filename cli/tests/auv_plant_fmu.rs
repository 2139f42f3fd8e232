//! The AuvPlant FMU (target/fmu, from `cargo run --release -p packaging`) run open loop by the master, against
//! `auv::plant::Plant` stepped directly with the configuration the master's independent parameter
//! mapping (auv_study::direct::plant_config) reads from the same scenario: every number must agree
//! bit for bit, which checks the FMU's variable table, the master's value transport and the mapping.
mod common;

use std::path::{Path, PathBuf};

use auv::plant::Plant;
use cosim::scenario::Scenario;

/// The packaged AuvPlant (`cargo run --release -p packaging`, as ./run-tests does before the tests).
/// Not packaged here: a test build would replace the release FMU that `paper` uses with a debug one.
fn auv_plant() -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fmu/AuvPlant.fmu");
    assert!(
        path.is_file(),
        "{} is missing: package the FMUs first with `cargo run --release -p packaging` (./run-tests does)",
        path.display()
    );
    path
}

const SCENARIO: &str = r#"
stop_time = 20.0
step = 0.05
record = ["plant.eta", "plant.nu", "plant.thrust", "plant.tau"]

[units.plant]
fmu = "AuvPlant.fmu"

[units.plant.parameters]
fault_thruster = 3
fault_time = 4.975
fault_effectiveness = 0.25
current_speed = 0.2
current_direction = 0.5
disturbance_bias = [1.0, -0.5, 0.3, 0.01, -0.02, 0.03]
disturbance_amplitude = [2.0, 1.0, 0.5, 0.05, 0.05, 0.05]
disturbance_frequency = [0.1, 0.2, 0.3, 0.1, 0.2, 0.3]
eta0 = [1.0, -2.0, 0.5, 0.1, -0.05, 0.3]
max_step = 0.01

[units.plant.start]
thruster_cmd = [10.0, 8.0, 60.0, -6.0, 3.0, -3.0, 2.0, -45.0]
"#;

#[test]
fn auv_plant_fmu_equals_auv_plant_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(auv_plant(), dir.path().join("AuvPlant.fmu")).unwrap();
    let path = dir.path().join("open_loop.toml");
    std::fs::write(&path, SCENARIO).unwrap();
    let output = common::fmu_master(&["run", "open_loop.toml", "--out", "out"], dir.path());
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (header, rows) = common::read_csv(&dir.path().join("out/results.csv"));
    assert_eq!(rows.len(), 401);
    let column = |name: String| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no {name}"))
    };

    let scenario = Scenario::parse(&path, SCENARIO).unwrap();
    let config = auv_study::direct::plant_config(&scenario).unwrap();
    let mut plant = Plant::new(&config, 0.0).unwrap();
    let command = [10.0, 8.0, 60.0, -6.0, 3.0, -3.0, 2.0, -45.0];
    for (k, row) in rows.iter().enumerate() {
        let check = |name: String, expected: f64| {
            let got = row[column(name.clone())];
            assert_eq!(
                got.to_bits(),
                expected.to_bits(),
                "{name} at t = {}: FMU {got:e}, auv {expected:e}",
                row[0]
            );
        };
        for i in 0..6 {
            check(format!("plant.eta[{}]", i + 1), plant.eta()[i]);
            check(format!("plant.nu[{}]", i + 1), plant.nu()[i]);
            check(format!("plant.tau[{}]", i + 1), plant.tau()[i]);
        }
        for i in 0..auv::THRUSTERS {
            check(format!("plant.thrust[{}]", i + 1), plant.thrust()[i]);
        }
        if k + 1 < rows.len() {
            plant.step(&command, 0.05).unwrap();
        }
    }
    // The run did something: the vehicle moved, and thruster 3, commanded 60 N, gave the T200's 51.4 N
    // until the fault at 4.975 s, then 0.25 · 60 = 15 N (by hand, f = clamp(e · cmd, min, max)); at t = 0,
    // before the first step, no force yet.
    let last = rows.last().unwrap();
    assert!((last[column("plant.eta[1]".into())] - 1.0).abs() > 0.1);
    let thrust3 = column("plant.thrust[3]".into());
    for row in &rows {
        let expected = if row[0] == 0.0 {
            0.0
        } else if row[0] < 4.975 {
            51.4
        } else {
            15.0
        };
        assert_eq!(row[thrust3], expected, "thrust[3] at t = {}", row[0]);
    }
}
