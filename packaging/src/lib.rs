//! Packaging FMI 2.0 co-simulation FMUs: build an FMU crate's cdylib in the current profile,
//! check it exports exactly the `fmi2*` API, and zip it with the `modelDescription.xml` and
//! `documentation/index.html` generated from the same variable table (`model_description()` of
//! the FMU crate). Also writes the C header of the fmi2 types (cbindgen).
//!
//! Generic over the FMU: [`FmuSource`] names the cargo package/target and the model identifier;
//! `main.rs` applies it to AuvPlant and AuvController.
//!
//! ```no_run
//! use packaging::{package, CargoTarget, FmuSource, Profile, Workspace};
//! let ws = Workspace::locate()?;
//! let source = FmuSource { model_identifier: "Integrator".into(), package: "fmi2".into(),
//!                          target: CargoTarget::Example("integrator_fmu".into()) };
//! let md = fmi2::describe::<MyModel>().map_err(anyhow::Error::msg)?;
//! # struct MyModel;
//! let fmu = package(&ws, &source, &md, Profile::current())?;
//! # Ok::<(), anyhow::Error>(())
//! ```

pub mod archive;
pub mod cargo;
pub mod documentation;
pub mod header;
pub mod symbols;

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use model_description::ModelDescription;

pub use cargo::{CargoTarget, Profile, Workspace};

/// Where an FMU's binary comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FmuSource {
    /// `modelIdentifier`: the archive is `<id>.fmu`, the binary `binaries/linux64/<id>.so`.
    pub model_identifier: String,
    /// The cargo package that exports the FMU (`fmi2::export_fmu!`).
    pub package: String,
    pub target: CargoTarget,
}

/// Builds `source`, checks its exports and writes `target/fmu/<modelIdentifier>.fmu` with `md`
/// (which must be the package's own `model_description()`). Returns the archive's path.
pub fn package(
    ws: &Workspace,
    source: &FmuSource,
    md: &ModelDescription,
    profile: Profile,
) -> Result<PathBuf> {
    let identifier = md
        .co_simulation
        .as_ref()
        .map(|cs| cs.model_identifier.as_str());
    if identifier != Some(source.model_identifier.as_str()) {
        bail!(
            "{}: the modelDescription's CoSimulation modelIdentifier is {identifier:?}",
            source.model_identifier
        );
    }
    if let Err(violations) = md.validate() {
        let all: Vec<String> = violations.iter().map(|v| v.message.clone()).collect();
        bail!(
            "{}: invalid modelDescription: {}",
            source.model_identifier,
            all.join("; ")
        );
    }
    let so = ws.build_cdylib(&source.package, &source.target, profile)?;
    symbols::check_exports(&so)?;
    let binary = std::fs::read(&so).with_context(|| format!("reading {}", so.display()))?;
    let path = ws
        .fmu_dir()
        .join(format!("{}.fmu", source.model_identifier));
    archive::write_fmu(&path, md, &binary, &documentation::index_html(md))?;
    Ok(path)
}
