//! The paper scenarios through the AuvPlant and AuvController FMUs (`fmu-master run`) against the same
//! loop calling `auv` directly (auv_study::direct): the FMI path must not change a single number.
//!
//! Needs the packaged FMUs (`cargo run --release -p packaging`, as ./run-tests does before the tests).
mod common;

use std::path::{Path, PathBuf};

use auv_study::direct::DirectLoop;
use cosim::scenario::Scenario;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_owned()
}

fn require_fmus() {
    for name in ["AuvPlant.fmu", "AuvController.fmu"] {
        let path = workspace().join("target/fmu").join(name);
        assert!(
            path.is_file(),
            "{} is missing: package the FMUs first with `cargo run --release -p packaging` (./run-tests does)",
            path.display()
        );
    }
}

/// Runs `scenario` for `stop` s through the CLI and directly, and compares every recorded column that
/// the direct loop has, sample by sample.
fn compare(file: &str, stop: f64) {
    require_fmus();
    let scenario_path = workspace().join("scenarios").join(file);
    let out = tempfile::tempdir().unwrap();
    let output = common::fmu_master(
        &[
            "run",
            scenario_path.to_str().unwrap(),
            "--out",
            out.path().to_str().unwrap(),
            "--stop-time",
            &stop.to_string(),
        ],
        &workspace(),
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (header, rows) = common::read_csv(&out.path().join("results.csv"));
    let column = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };

    let mut scenario = Scenario::load(&scenario_path).unwrap();
    scenario.file.stop_time = Some(stop);
    let mut direct = DirectLoop::from_scenario(&scenario).unwrap();
    let mut k = 0;
    let mut previous_thrust = [0.0; auv::THRUSTERS];
    direct
        .run(|sample| {
            let row = &rows[k];
            let t = sample.time;
            // The CSV's time is start + k h; both FMUs, like the direct loop, keep their own clock t + h.
            assert!(
                (row[0] - t).abs() < 1e-9,
                "sample {k}: time {} vs {t}",
                row[0]
            );
            let check = |name: String, expected: f64| {
                let got = row[column(&name)];
                assert!(
                    got.to_bits() == expected.to_bits(),
                    "{file}: {name} at t = {t} s: FMI path {got:e}, direct {expected:e} \
                     (are target/fmu/*.fmu packaged from the current sources? cargo run --release -p packaging)"
                );
            };
            let command = &sample.command;
            for i in 0..6 {
                check(format!("plant.eta[{}]", i + 1), sample.eta[i]);
                check(format!("plant.nu[{}]", i + 1), sample.nu[i]);
                check(format!("controller.eta_d[{}]", i + 1), command.eta_d[i]);
                check(format!("controller.tau_cmd[{}]", i + 1), command.tau_cmd[i]);
                check(
                    format!("controller.sigma[{}]", i + 1),
                    command.errors.sigma[i],
                );
                check(format!("controller.alpha[{}]", i + 1), command.alpha[i]);
                check(format!("controller.beta[{}]", i + 1), command.beta[i]);
            }
            for (i, (cmd, thrust)) in command.thruster_cmd.iter().zip(previous_thrust).enumerate() {
                check(format!("controller.thruster_cmd[{}]", i + 1), *cmd);
                // plant.thrust at t_k is what the thrusters produced over the previous step.
                check(format!("plant.thrust[{}]", i + 1), thrust);
            }
            previous_thrust = sample.thrust;
            k += 1;
        })
        .unwrap();
    assert_eq!(k, rows.len(), "one sample per CSV row");
}

#[test]
fn bstsmc_through_the_fmus_equals_direct_auv() {
    compare("paper-bstsmc.toml", 30.0);
}

#[test]
fn abstsmc_through_the_fmus_equals_direct_auv() {
    compare("paper-abstsmc.toml", 30.0);
}

/// The shipped campaigns' axis units as the summary gets them (`campaign::Units::load`, the packaged
/// FMUs' model descriptions): checked by hand against fmu-plant/src/variables.rs and
/// fmu-controller/src/variables.rs (current_direction in rad, current_speed in m/s, fault_time in s;
/// omega1, fault_effectiveness without a unit, fault_thruster an Integer; scaling factors ×); and
/// the chattering index in N, the unit controller.thruster_cmd is declared in.
#[test]
fn campaign_axes_carry_the_fmus_units() {
    use campaign::Metrics as _;
    require_fmus();
    let units = |file: &str| {
        let path = workspace().join("scenarios/campaigns").join(file);
        let campaign = std::sync::Arc::new(campaign::Campaign::load(&path).unwrap());
        let metrics = auv_study::campaign::metrics_for(&campaign).unwrap();
        let names: Vec<String> = campaign.factors.iter().map(|f| f.name.clone()).collect();
        let units = campaign::Units::load(campaign, metrics).unwrap();
        (names, units)
    };
    let (names, u) = units("adaptation-rate.toml");
    assert_eq!(names, ["omega1", "current_direction"]);
    assert_eq!(u.factors, [None, Some("rad".to_owned())]);
    let (names, u) = units("robustness.toml");
    let expected = [
        ("current_speed", Some("m/s")),
        ("current_direction", Some("rad")),
        ("disturbance_scale", Some("×")),
        ("fault_thruster", None),
        ("fault_time", Some("s")),
        ("fault_effectiveness", None),
    ];
    assert_eq!(names.len(), expected.len());
    for (f, (name, unit)) in expected.iter().enumerate() {
        assert_eq!(names[f], *name);
        assert_eq!(u.factor(f), *unit, "{name}");
    }
    let (_, u) = units("model-mismatch.toml");
    assert_eq!(u.factors, vec![Some("×".to_owned()); 3]);

    let metric_names = auv_study::campaign::AuvMetrics.names();
    let metric = |name: &str| u.metric(metric_names.iter().position(|n| n == name).unwrap());
    assert_eq!(metric("miae_x"), Some("m"));
    assert_eq!(metric("maxae_psi"), Some("deg"));
    let controller =
        cosim::fmu::Fmu::load(&workspace().join("target/fmu/AuvController.fmu")).unwrap();
    let md = controller.model_description();
    let command = md
        .model_variables
        .iter()
        .find(|v| v.name == "thruster_cmd[1]")
        .unwrap();
    assert_eq!(metric("chattering"), md.unit_of(command));
}
