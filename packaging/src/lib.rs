//! Packaging FMI 2.0 co-simulation FMUs: build an FMU crate's cdylib in the current profile,
//! check it exports exactly the `fmi2*` API, and zip it with the `modelDescription.xml` and
//! `documentation/index.html` generated from the same variable table (`model_description()` of
//! the FMU crate). Also writes the C header of the fmi2 types (cbindgen). An FMU crate that exports
//! the FMI 3.0 API too gets a second archive from the same binaries ([`package_fmi2_and_fmi3`]).
//!
//! Generic over the FMU: [`FmuSource`] names the cargo package/target and the model identifier;
//! `main.rs` applies it to AuvPlant and AuvController.
//!
//! ```no_run
//! use packaging::{package, CargoTarget, FmuSource, Profile, Workspace};
//!
//! /// Packages the FMU that crate `my-fmu` exports for model `M` (its `[lib]` is a cdylib).
//! fn package_my_fmu<M: fmi2::Model>() -> anyhow::Result<std::path::PathBuf> {
//!     let ws = Workspace::locate()?;
//!     let source = FmuSource {
//!         model_identifier: "MyFmu".into(),
//!         package: "my-fmu".into(),
//!         target: CargoTarget::Lib,
//!     };
//!     let md = fmi2::describe::<M>().map_err(anyhow::Error::msg)?;
//!     package(&ws, &source, &md, Profile::current())
//! }
//! ```

pub mod archive;
pub mod cargo;
pub mod documentation;
pub mod header;
pub mod platform;
pub mod symbols;

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use model_description::ModelDescription;

pub use cargo::{CargoTarget, Profile, Workspace};
pub use platform::{Platform, Toolchain};

/// Where an FMU's binary comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FmuSource {
    /// `modelIdentifier`: the archive is `<id>.fmu`, the binaries `binaries/<platform>/<id>.<ext>`.
    pub model_identifier: String,
    /// The cargo package that exports the FMU (`fmi2::export_fmu!`).
    pub package: String,
    pub target: CargoTarget,
}

/// Builds `source` for the host, checks its exports and writes `target/fmu/<modelIdentifier>.fmu` with
/// `md` (which must be the package's own `model_description()`). Returns the archive's path.
pub fn package(
    ws: &Workspace,
    source: &FmuSource,
    md: &ModelDescription,
    profile: Profile,
) -> Result<PathBuf> {
    package_for(ws, source, md, profile, &[])
}

/// As [`package`], with a binary for each of `platforms`, cross-built in the release profile (empty:
/// the host's binary, built with this cargo in `profile`). Every toolchain is checked before anything
/// is built: a missing one is an error that names what to install, never a platform left out.
pub fn package_for(
    ws: &Workspace,
    source: &FmuSource,
    md: &ModelDescription,
    profile: Profile,
    platforms: &[Platform],
) -> Result<PathBuf> {
    let binaries = build_binaries(ws, source, md, profile, platforms, false)?;
    let path = ws
        .fmu_dir()
        .join(format!("{}.fmu", source.model_identifier));
    archive::write_fmu(&path, md, &binaries, &documentation::index_html(md))?;
    Ok(path)
}

/// As [`package_for`] for an FMU crate that also invokes `fmi3::export_fmu3!`: one build per platform
/// serves two archives, `target/fmu/<id>.fmu` with `md` (FMI 2.0) and `target/fmu/<id>-fmi3.fmu` with
/// `md3` (FMI 3.0, binaries under the platform tuples); each binary must export both APIs. Returns the
/// two paths.
pub fn package_fmi2_and_fmi3(
    ws: &Workspace,
    source: &FmuSource,
    md: &ModelDescription,
    md3: &model_description::fmi3::ModelDescription,
    profile: Profile,
    platforms: &[Platform],
) -> Result<(PathBuf, PathBuf)> {
    let identifier3 = md3
        .co_simulation
        .as_ref()
        .map(|cs| cs.interface.model_identifier.as_str());
    if identifier3 != Some(source.model_identifier.as_str()) {
        bail!(
            "{}: the FMI 3.0 modelDescription's CoSimulation modelIdentifier is {identifier3:?}",
            source.model_identifier
        );
    }
    let errors: Vec<String> = md3
        .validate()
        .into_iter()
        .filter(|v| v.severity == model_description::fmi3::Severity::Error)
        .map(|v| v.message)
        .collect();
    if !errors.is_empty() {
        bail!(
            "{}: invalid FMI 3.0 modelDescription: {}",
            source.model_identifier,
            errors.join("; ")
        );
    }
    let binaries = build_binaries(ws, source, md, profile, platforms, true)?;
    let path = ws
        .fmu_dir()
        .join(format!("{}.fmu", source.model_identifier));
    archive::write_fmu(&path, md, &binaries, &documentation::index_html(md))?;
    let path3 = ws
        .fmu_dir()
        .join(format!("{}-fmi3.fmu", source.model_identifier));
    archive::write_fmu3(&path3, md3, &binaries)?;
    Ok((path, path3))
}

/// The checked binary of `source` for each platform (the host's when `platforms` is empty); with
/// `fmi3`, each must export the FMI 3.0 API too.
fn build_binaries(
    ws: &Workspace,
    source: &FmuSource,
    md: &ModelDescription,
    profile: Profile,
    platforms: &[Platform],
    fmi3: bool,
) -> Result<Vec<(Platform, Vec<u8>)>> {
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
    let mut binaries = Vec::new();
    if platforms.is_empty() {
        let platform = Platform::host().context("this host is none of the FMU platforms")?;
        let so = ws.build_cdylib(&source.package, &source.target, profile)?;
        binaries.push((platform, so));
    } else {
        let toolchain = Toolchain::locate(&ws.root, platform::find_on_path);
        for &platform in platforms {
            toolchain.check(platform, platform::find_on_path)?;
        }
        // One cargo per platform, side by side (each in its own target directory): most of a
        // build is std's and nalgebra's single-unit codegen, which keeps one core busy, so the
        // platforms' builds overlap on a small machine. Every build runs to its end; the first
        // failure, in the platforms' order, is reported.
        let results: Vec<Result<PathBuf>> = std::thread::scope(|scope| {
            let builds: Vec<_> = platforms
                .iter()
                .map(|&platform| {
                    let toolchain = &toolchain;
                    scope.spawn(move || {
                        ws.cross_build_cdylib(
                            &source.package,
                            &source.target,
                            platform,
                            &source.model_identifier,
                            toolchain,
                        )
                    })
                })
                .collect();
            builds
                .into_iter()
                .map(|build| {
                    build
                        .join()
                        .unwrap_or_else(|_| Err(anyhow::anyhow!("a cross build thread panicked")))
                })
                .collect()
        });
        for (&platform, built) in platforms.iter().zip(results) {
            binaries.push((platform, built?));
        }
    }
    let mut contents = Vec::new();
    for (platform, file) in binaries {
        if fmi3 {
            symbols::check_exports_fmi2_and_fmi3(&file)?;
        } else {
            symbols::check_exports(&file)?;
        }
        if matches!(platform, Platform::Linux64 | Platform::Aarch64Linux) && !platforms.is_empty() {
            // The point of the Linux cross builds (both linked against glibc 2.17's symbols): they
            // load on every maintained Linux, x86_64 and aarch64 alike.
            symbols::check_glibc_ceiling(&file)?;
        }
        if platform == Platform::Darwin64 && !platforms.is_empty() {
            let want = format!("@rpath/{}.dylib", source.model_identifier);
            let names = symbols::install_names(&file)?;
            if names.iter().any(|n| *n != want) {
                bail!(
                    "{}: install names {names:?}, expected {want}",
                    file.display()
                );
            }
        }
        let bytes = std::fs::read(&file).with_context(|| format!("reading {}", file.display()))?;
        contents.push((platform, bytes));
    }
    Ok(contents)
}
