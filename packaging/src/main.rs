//! `cargo run --release -p packaging`: writes `target/fmu/AuvPlant.fmu`, `target/fmu/AuvController.fmu`
//! and `target/include/auv_fmu_fmi2.h`, then `target/ssp/AuvClosedLoop.ssp`: the paper's closed loop
//! (scenarios/paper-bstsmc.toml, with paper-abstsmc.toml as a second parameter set) as SSP 1.0.

use std::process::ExitCode;

use anyhow::Result;
use packaging::{header, package, CargoTarget, FmuSource, Profile, Workspace};

/// The FMUs of this project: (source, its modelDescription from the FMU crate itself).
fn fmus() -> Vec<(FmuSource, model_description::ModelDescription)> {
    let source = |id: &str, package: &str| FmuSource {
        model_identifier: id.into(),
        package: package.into(),
        target: CargoTarget::Lib,
    };
    vec![
        (
            source("AuvPlant", "fmu-plant"),
            fmu_plant::model_description(),
        ),
        (
            source("AuvController", "fmu-controller"),
            fmu_controller::model_description(),
        ),
    ]
}

fn run() -> Result<()> {
    let ws = Workspace::locate()?;
    let profile = Profile::current();
    let h = header::write(&ws.include_dir())?;
    println!("wrote {}", h.display());
    let list = fmus();
    for (source, md) in &list {
        let path = package(&ws, source, md, profile)?;
        println!(
            "wrote {} ({}, GUID {})",
            path.display(),
            source.package,
            md.guid
        );
    }
    let scenarios = ws.root.join("scenarios");
    let runs = ["paper-bstsmc.toml", "paper-abstsmc.toml"]
        .iter()
        .map(|file| ssp::export::Run::load(&scenarios.join(file)))
        .collect::<Result<Vec<_>, _>>()?;
    let ssp_path = ws.target_dir.join("ssp").join("AuvClosedLoop.ssp");
    ssp::export::export(runs, &ssp_path)?;
    println!(
        "wrote {} (the paper loop; parameter sets resources/paper-bstsmc.ssv, resources/paper-abstsmc.ssv)",
        ssp_path.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(_) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("packaging failed: {e:#}");
            ExitCode::FAILURE
        }
    }
}
