//! `cargo run --release -p packaging`: writes `target/fmu/AuvPlant.fmu`, `target/fmu/AuvController.fmu`
//! (FMI 2.0), `target/fmu/AuvPlant-fmi3.fmu`, `target/fmu/AuvController-fmi3.fmu` (FMI 3.0, the same
//! binaries) and `target/include/auv_fmu_fmi2.h`, then `target/ssp/AuvClosedLoop.ssp`: the paper's closed loop
//! (scenarios/paper-bstsmc.toml, with paper-abstsmc.toml as a second parameter set) as SSP 1.0.
//!
//! `-- --platforms all` (or a list such as `win64,linux64`) puts a binary for each platform into
//! both FMUs (and so the .ssp): see the manual's Platforms chapter (docs/src/platforms.md) for the toolchains.

use std::process::ExitCode;

use anyhow::bail;
use anyhow::Result;
use packaging::{
    header, package_fmi2_and_fmi3, CargoTarget, FmuSource, Platform, Profile, Workspace,
};

/// The FMUs of this project: (source, its FMI 2.0 and FMI 3.0 modelDescriptions from the FMU crate
/// itself).
fn fmus() -> Vec<(
    FmuSource,
    model_description::ModelDescription,
    model_description::fmi3::ModelDescription,
)> {
    let source = |id: &str, package: &str| FmuSource {
        model_identifier: id.into(),
        package: package.into(),
        target: CargoTarget::Lib,
    };
    vec![
        (
            source("AuvPlant", "fmu-plant"),
            fmu_plant::model_description(),
            fmu_plant::model_description_fmi3(),
        ),
        (
            source("AuvController", "fmu-controller"),
            fmu_controller::model_description(),
            fmu_controller::model_description_fmi3(),
        ),
    ]
}

/// `--platforms LIST` (or `--platforms=LIST`); none: the host's binary only.
fn platforms(args: &[String]) -> Result<Vec<Platform>> {
    match args {
        [] => Ok(Vec::new()),
        [flag, list] if flag == "--platforms" => Platform::parse_list(list),
        [flag] if flag.starts_with("--platforms=") => {
            Platform::parse_list(&flag["--platforms=".len()..])
        }
        _ => bail!("usage: cargo run --release -p packaging [-- --platforms all|win64,linux64,darwin64,aarch64-linux]"),
    }
}

fn run() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let platforms = platforms(&args)?;
    let ws = Workspace::locate()?;
    let profile = Profile::current();
    let h = header::write(&ws.include_dir())?;
    println!("wrote {}", h.display());
    let list = fmus();
    for (source, md, md3) in &list {
        let (path, path3) = package_fmi2_and_fmi3(&ws, source, md, md3, profile, &platforms)?;
        let held: Vec<&str> = if platforms.is_empty() {
            Platform::host()
                .into_iter()
                .map(Platform::directory)
                .collect()
        } else {
            platforms.iter().map(|p| p.directory()).collect()
        };
        println!(
            "wrote {} ({}, GUID {}, binaries/{{{}}})",
            path.display(),
            source.package,
            md.guid,
            held.join(",")
        );
        println!(
            "wrote {} (FMI 3.0, instantiationToken {})",
            path3.display(),
            md3.instantiation_token
        );
    }
    if !platforms.is_empty() && !Platform::host().is_some_and(|h| platforms.contains(&h)) {
        // The SSP export loads both FMUs to read them, which needs this machine's binary.
        bail!(
            "wrote the FMUs, but not the .ssp: its export loads the FMUs, so --platforms must include this machine's ({})",
            Platform::host().map_or("none", Platform::directory)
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
