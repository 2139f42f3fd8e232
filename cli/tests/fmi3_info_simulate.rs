//! `fmu-master info` and `fmu-master simulate` on an FMI 3.0 FMU (AuvPlant-fmi3.fmu): `info` shows
//! the array variables with their dimensions, and `simulate` gives the same bytes as the same model
//! through its FMI 2.0 archive (AuvPlant.fmu, one implementation behind both APIs; the FMI 3.0
//! array `eta` of size 6 is the FMI 2.0 family eta[1]..eta[6]).
//!
//! Needs the packaged FMUs (`cargo run --release -p packaging`, as ./run-tests does before the tests).
mod common;

use std::path::{Path, PathBuf};

fn fmu(name: &str) -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .join("target/fmu")
        .join(name);
    assert!(
        path.is_file(),
        "{} is missing: package the FMUs first with `cargo run --release -p packaging`",
        path.display()
    );
    path
}

#[test]
fn info_lists_the_arrays_with_their_dimensions() {
    let dir = tempfile::tempdir().unwrap();
    let plant = fmu("AuvPlant-fmi3.fmu");
    let output = common::fmu_master(&["info", plant.to_str().unwrap()], dir.path());
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("FMI version  3.0"), "{text}");
    // The paper's pose η = [x y z φ θ ψ]: six elements, one dimension of fixed size 6.
    assert!(text.contains("Float64 eta [6]: shape 6"), "{text}");
    // The elements as a scenario names them, the same as the FMI 2.0 archive's variables.
    let fmi2 = common::fmu_master(&["info", fmu("AuvPlant.fmu").to_str().unwrap()], dir.path());
    let fmi2 = String::from_utf8_lossy(&fmi2.stdout);
    for i in 1..=6 {
        let name = format!("eta[{i}]");
        assert!(
            fmi2.contains(&name) && text.contains(&name),
            "{name}: {text}"
        );
    }
}

#[test]
fn simulate_gives_the_same_bytes_as_through_fmi2() {
    let dir = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for name in ["AuvPlant.fmu", "AuvPlant-fmi3.fmu"] {
        let out = dir.path().join(format!("{name}.csv"));
        let output = common::fmu_master(
            &[
                "simulate",
                fmu(name).to_str().unwrap(),
                "--stop-time",
                "2",
                "--output",
                out.to_str().unwrap(),
            ],
            dir.path(),
        );
        assert!(
            output.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        outputs.push(std::fs::read(&out).unwrap());
    }
    let header = String::from_utf8_lossy(outputs[0].split(|&b| b == b'\n').next().unwrap());
    assert!(header.contains("eta[1]"), "{header}");
    assert!(outputs[0].iter().filter(|&&b| b == b'\n').count() > 2);
    assert!(
        outputs[0] == outputs[1],
        "FMI 2.0:\n{}\nFMI 3.0:\n{}",
        String::from_utf8_lossy(&outputs[0]),
        String::from_utf8_lossy(&outputs[1])
    );
}
