//! `fmu-master check` (scenarios, systems and campaigns validated without a run) and the one version a
//! user can cite: the workspace's `[workspace.package] version`, read here from the root Cargo.toml, is
//! what `fmu-master --version` prints, what both packaged FMUs carry (`version`, `generationTool`) and
//! what the packaged .ssp's SystemStructure.ssd names as its `generationTool`.
//!
//! Needs the packaged FMUs and .ssp (`cargo run --release -p packaging`, as ./run-tests does first).
mod common;

use std::io::Read;
use std::path::{Path, PathBuf};

use common::fmu_master;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_owned()
}

/// `[workspace.package] version` of the root Cargo.toml.
fn workspace_version() -> String {
    let text = std::fs::read_to_string(workspace().join("Cargo.toml")).unwrap();
    let manifest: toml::Table = text.parse().unwrap();
    manifest["workspace"]["package"]["version"]
        .as_str()
        .unwrap()
        .to_owned()
}

/// One entry of a zip archive, as text.
fn zip_entry(archive: &Path, name: &str) -> String {
    let file = std::fs::File::open(archive).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (package first: cargo run --release -p packaging)",
            archive.display()
        )
    });
    let mut zip = zip::ZipArchive::new(file).unwrap();
    let mut text = String::new();
    zip.by_name(name)
        .unwrap()
        .read_to_string(&mut text)
        .unwrap();
    text
}

/// The value of `attribute` on the element `<element ...>` (its first occurrence).
fn attribute(xml: &str, element: &str, attribute: &str) -> String {
    let open = xml
        .find(&format!("<{element} "))
        .unwrap_or_else(|| panic!("no <{element}> in {}", &xml[..xml.len().min(400)]));
    let tag = &xml[open..open + xml[open..].find('>').unwrap()];
    let start = tag
        .find(&format!(" {attribute}=\""))
        .unwrap_or_else(|| panic!("no {attribute} in {tag}"))
        + attribute.len()
        + 3;
    tag[start..start + tag[start..].find('"').unwrap()].to_owned()
}

#[test]
fn one_version_everywhere() {
    let version = workspace_version();
    let out = fmu_master(&["--version"], &workspace());
    assert!(out.status.success());
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        format!("fmu-master {version}")
    );
    for fmu in ["AuvPlant.fmu", "AuvController.fmu"] {
        let md = zip_entry(
            &workspace().join("target/fmu").join(fmu),
            "modelDescription.xml",
        );
        assert_eq!(
            attribute(&md, "fmiModelDescription", "version"),
            version,
            "{fmu}"
        );
        assert_eq!(
            attribute(&md, "fmiModelDescription", "generationTool"),
            format!("auv-fmu fmi2 {version}"),
            "{fmu}"
        );
    }
    let ssd = zip_entry(
        &workspace().join("target/ssp/AuvClosedLoop.ssp"),
        "SystemStructure.ssd",
    );
    assert_eq!(
        attribute(&ssd, "ssd:SystemStructureDescription", "generationTool"),
        format!("auv-fmu {version}")
    );
}

#[test]
fn check_accepts_the_shipped_scenarios_systems_and_campaigns() {
    let root = workspace();
    let out = fmu_master(
        &[
            "check",
            "scenarios/paper-bstsmc.toml",
            "scenarios/hil/paper-abstsmc-controller-udp.toml",
            "scenarios/campaigns/adaptation-rate.toml",
            "target/ssp/AuvClosedLoop.ssp",
        ],
        &root,
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // adaptation-rate.toml: 13 levels of omega1 x 4 current directions x 2 controllers.
    let expected = [
        "scenario (2 units) scenarios/paper-bstsmc.toml: ok",
        "scenario (2 units) scenarios/hil/paper-abstsmc-controller-udp.toml: ok",
        "campaign (104 runs) scenarios/campaigns/adaptation-rate.toml: ok",
        "system (2 units) target/ssp/AuvClosedLoop.ssp: ok",
    ];
    assert_eq!(stdout.lines().collect::<Vec<_>>(), expected);
}

#[test]
fn check_names_the_file_and_key_of_each_mistake_and_fails() {
    let dir = tempfile::tempdir().unwrap();
    let plant = workspace().join("target/fmu/AuvPlant.fmu");
    let typo = dir.path().join("typo.toml");
    std::fs::write(
        &typo,
        format!(
            "stop_time = 1.0\nstep = 0.1\n[units.plant]\nfmu = {:?}\n[units.plant.parameters]\ncurent_speed = 0.2\n",
            plant.to_str().unwrap()
        ),
    )
    .unwrap();
    let range = dir.path().join("range.toml");
    std::fs::write(
        &range,
        format!(
            "stop_time = 1.0\nstep = 0.1\n[units.plant]\nfmu = {:?}\n[units.plant.parameters]\nfault_thruster = 3.5\n",
            plant.to_str().unwrap()
        ),
    )
    .unwrap();
    let good = workspace().join("scenarios/paper-abstsmc.toml");
    let out = fmu_master(
        &[
            "check",
            typo.to_str().unwrap(),
            good.to_str().unwrap(),
            range.to_str().unwrap(),
        ],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains(&format!(
            "{}: units.plant.parameters.curent_speed",
            typo.display()
        )),
        "{stderr}"
    );
    assert!(
        stderr.contains(&format!(
            "{}: units.plant.parameters.fault_thruster",
            range.display()
        )),
        "{stderr}"
    );
    assert!(stderr.contains("2 of 3 files failed the check"), "{stderr}");
    // The good file in between is still checked and reported.
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        format!("scenario (2 units) {}: ok", good.display())
    );
}

/// An unpacked archive named by a path relative to the working directory: its FMUs (`resources/…`,
/// relative to the .ssd) were once joined to the .ssd's folder twice (`dir/dir/resources/…`), which the
/// manual's `run results/unpacked/SystemStructure.ssd` found.
#[test]
fn an_unpacked_system_given_by_a_relative_path_finds_its_fmus() {
    let dir = tempfile::tempdir().unwrap();
    let archive = std::fs::File::open(workspace().join("target/ssp/AuvClosedLoop.ssp"))
        .expect("target/ssp/AuvClosedLoop.ssp (cargo run --release -p packaging)");
    zip::ZipArchive::new(archive)
        .unwrap()
        .extract(dir.path().join("unpacked"))
        .unwrap();
    let out = fmu_master(&["check", "unpacked/SystemStructure.ssd"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        "system (2 units) unpacked/SystemStructure.ssd: ok"
    );
}
