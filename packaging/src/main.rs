//! `cargo run --release -p packaging`: writes `target/fmu/AuvPlant.fmu`, `target/fmu/AuvController.fmu`
//! and `target/include/auv_fmu_fmi2.h`.

use std::process::ExitCode;

use anyhow::Result;
use packaging::{header, package, CargoTarget, FmuSource, Profile, Workspace};

/// The FMUs of this project: (source, its modelDescription from the FMU crate itself).
#[cfg(feature = "auv-fmus")]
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

#[cfg(not(feature = "auv-fmus"))]
fn fmus() -> Vec<(FmuSource, model_description::ModelDescription)> {
    let _ = CargoTarget::Lib;
    eprintln!("packaging was built without the `auv-fmus` feature: no FMU crates to package");
    Vec::new()
}

fn run() -> Result<usize> {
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
    Ok(list.len())
}

fn main() -> ExitCode {
    match run() {
        Ok(n) if n > 0 => ExitCode::SUCCESS,
        Ok(_) => ExitCode::from(2),
        Err(e) => {
            eprintln!("packaging failed: {e:#}");
            ExitCode::FAILURE
        }
    }
}
