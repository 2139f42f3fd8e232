//! Building an FMU crate's cdylib with cargo, as a subprocess: for the host in the profile of this
//! build, or cross-built for a [`Platform`] along its route.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use anyhow::{bail, Context, Result};

use crate::platform::{Platform, Toolchain};

/// Which cargo target of a package is the FMU binary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CargoTarget {
    /// The package's `[lib]` (with `crate-type = ["cdylib", ...]`).
    Lib,
    /// An `[[example]]` with `crate-type = ["cdylib"]`.
    Example(String),
}

/// cargo's build profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Profile {
    Release,
    Dev,
}

impl Profile {
    /// The profile this binary was built with (`cargo run --release` → release).
    pub fn current() -> Profile {
        if cfg!(debug_assertions) {
            Profile::Dev
        } else {
            Profile::Release
        }
    }
}

/// The cargo workspace: where sources and build outputs are.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Workspace {
    pub root: PathBuf,
    /// `CARGO_TARGET_DIR` or the workspace's `target/`, as `cargo metadata` reports it.
    pub target_dir: PathBuf,
}

fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

impl Workspace {
    /// Asks `cargo metadata` about the workspace containing this crate.
    pub fn locate() -> Result<Workspace> {
        let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml");
        let out = cargo()
            .args([
                "metadata",
                "--format-version",
                "1",
                "--no-deps",
                "--offline",
                "--manifest-path",
            ])
            .arg(&manifest)
            .stderr(Stdio::inherit())
            .output()
            .context("running cargo metadata")?;
        if !out.status.success() {
            bail!("cargo metadata failed ({})", out.status);
        }
        let meta: serde_json::Value =
            serde_json::from_slice(&out.stdout).context("parsing cargo metadata")?;
        let path = |key: &str| -> Result<PathBuf> {
            meta[key]
                .as_str()
                .map(PathBuf::from)
                .with_context(|| format!("cargo metadata has no {key}"))
        };
        Ok(Workspace {
            root: path("workspace_root")?,
            target_dir: path("target_directory")?,
        })
    }

    /// `target/fmu/`, where the archives go.
    pub fn fmu_dir(&self) -> PathBuf {
        self.target_dir.join("fmu")
    }

    /// `target/include/`, where the C header goes.
    pub fn include_dir(&self) -> PathBuf {
        self.target_dir.join("include")
    }

    /// Builds `package`'s cdylib `target` and returns the path of the shared library, read from
    /// cargo's own artifact messages (no guessing of file names).
    pub fn build_cdylib(
        &self,
        package: &str,
        target: &CargoTarget,
        profile: Profile,
    ) -> Result<PathBuf> {
        let mut cmd = cargo();
        cmd.current_dir(&self.root)
            .args([
                "build",
                "--message-format=json-render-diagnostics",
                "-p",
                package,
            ])
            .env("CARGO_TARGET_DIR", &self.target_dir)
            .stderr(Stdio::inherit());
        if profile == Profile::Release {
            cmd.arg("--release");
        }
        match target {
            CargoTarget::Lib => cmd.arg("--lib"),
            CargoTarget::Example(name) => cmd.args(["--example", name]),
        };
        let out = cmd
            .output()
            .with_context(|| format!("running cargo build -p {package}"))?;
        if !out.status.success() {
            bail!("cargo build -p {package} failed ({})", out.status);
        }
        cdylib_artifact(&out.stdout, package, target)
    }

    /// Cross-builds `package`'s cdylib `target` (always the release profile: these binaries ship) for
    /// `platform` along its [`Route`](crate::platform::Route) and returns the file to put under
    /// `binaries/<platform>/<identifier>.<extension>`: for darwin64 the universal dylib `llvm-lipo`
    /// joined, with the install name `@rpath/<identifier>.dylib` (relocatable: the loader finds it
    /// wherever the importer unpacked it).
    pub fn cross_build_cdylib(
        &self,
        package: &str,
        target: &CargoTarget,
        platform: Platform,
        identifier: &str,
        toolchain: &Toolchain,
    ) -> Result<PathBuf> {
        let route = platform.route();
        // A target directory per platform, so that the platforms build side by side.
        let dir = self.target_dir.join("cross").join(platform.directory());
        let mut built = Vec::new();
        for &(triple, macos_version) in route.targets {
            let mut cmd = if route.zig {
                let bin = toolchain
                    .zig_bin
                    .as_ref()
                    .context("cargo-zigbuild not found")?;
                let mut c = Command::new(bin.join("cargo-zigbuild"));
                // cargo-zigbuild runs zig as `python3 -m ziglang` from the same environment.
                let path = std::env::var_os("PATH").unwrap_or_default();
                let mut paths = vec![bin.clone()];
                paths.extend(std::env::split_paths(&path));
                c.env("PATH", std::env::join_paths(paths)?);
                c
            } else if route.debian_rust {
                Command::new(&toolchain.debian_cargo)
            } else {
                cargo()
            };
            cmd.arg("rustc");
            if route.debian_rust {
                cmd.env("CARGO", &toolchain.debian_cargo)
                    .env("RUSTC", &toolchain.debian_rustc)
                    .env_remove("RUSTUP_TOOLCHAIN")
                    .env_remove("RUSTDOC")
                    // -Zbuild-std: std for a target rustup cannot fetch, from rust-web-src.
                    .env("RUSTC_BOOTSTRAP", "1")
                    .arg("-Zbuild-std=std,panic_abort");
            }
            if let Some((linker, _)) = route.linker {
                cmd.env(target_variable(triple, "LINKER"), linker);
            }
            if let Some(version) = macos_version {
                cmd.env("MACOSX_DEPLOYMENT_TARGET", version);
            }
            if platform == Platform::Darwin64 {
                // zig's Mach-O linker ignores `-exported_symbols_list`, through which rustc limits
                // a cdylib's exports on every other platform, so each of the ~2200 Rust symbols of
                // std and our crates would be exported. Hidden visibility at codegen (std included:
                // it is built here with build-std) leaves only the C-level symbols visible: the
                // `fmi2*` functions and the runtime's few (symbols::MACHO_RUNTIME_EXPORTS).
                cmd.env(
                    target_variable(triple, "RUSTFLAGS"),
                    "-Zdefault-visibility=hidden",
                );
            }
            cmd.current_dir(&self.root)
                .env("CARGO_TARGET_DIR", &dir)
                .args([
                    "--message-format=json-render-diagnostics",
                    "--release",
                    "--target",
                    triple,
                    "-p",
                    package,
                ])
                .stderr(Stdio::inherit());
            match target {
                CargoTarget::Lib => cmd.arg("--lib"),
                CargoTarget::Example(name) => cmd.args(["--example", name]),
            };
            if platform == Platform::Darwin64 {
                cmd.args([
                    "--",
                    "-C",
                    &format!("link-arg=-Wl,-install_name,@rpath/{identifier}.dylib"),
                ]);
            }
            let out = cmd.output().with_context(|| {
                format!("running the {} build of {package}", platform.directory())
            })?;
            if !out.status.success() {
                bail!(
                    "the {} build of {package} ({triple}) failed ({})",
                    platform.directory(),
                    out.status
                );
            }
            built.push(cdylib_artifact(&out.stdout, package, target)?);
        }
        if !route.lipo {
            return built.pop().context("no target built");
        }
        let lipo = toolchain.lipo.as_ref().context("llvm-lipo not found")?;
        let universal = dir
            .join("universal")
            .join(format!("{identifier}.{}", platform.extension()));
        std::fs::create_dir_all(universal.parent().expect("has a parent"))?;
        let status = Command::new(lipo)
            .arg("-create")
            .args(&built)
            .arg("-output")
            .arg(&universal)
            .status()
            .with_context(|| format!("running {}", lipo.display()))?;
        if !status.success() {
            bail!("{} -create failed ({status})", lipo.display());
        }
        Ok(universal)
    }
}

/// Cargo's per-target configuration variable `CARGO_TARGET_<TRIPLE>_<key>` for `triple`.
fn target_variable(triple: &str, key: &str) -> String {
    format!(
        "CARGO_TARGET_{}_{key}",
        triple.to_uppercase().replace(['-', '.'], "_")
    )
}

/// The shared library (`.so`, `.dll`, `.dylib`) cargo built for `package`'s cdylib `target`, read from
/// cargo's own artifact messages (no guessing of file names; a Windows build also lists the import
/// library `.dll.a`, which is not it).
fn cdylib_artifact(stdout: &[u8], package: &str, target: &CargoTarget) -> Result<PathBuf> {
    let mut found = None;
    for line in stdout.split(|b| *b == b'\n').filter(|l| !l.is_empty()) {
        let Ok(msg) = serde_json::from_slice::<serde_json::Value>(line) else {
            continue;
        };
        if msg["reason"] != "compiler-artifact" {
            continue;
        }
        let crate_types = msg["target"]["crate_types"]
            .as_array()
            .cloned()
            .unwrap_or_default();
        let wanted_target = match target {
            CargoTarget::Lib => msg["package_id"]
                .as_str()
                .is_some_and(|id| package_matches(id, package)),
            CargoTarget::Example(name) => {
                msg["target"]["name"] == name.as_str()
                    && msg["package_id"]
                        .as_str()
                        .is_some_and(|id| package_matches(id, package))
            }
        };
        if !wanted_target || !crate_types.iter().any(|k| k == "cdylib") {
            continue;
        }
        for f in msg["filenames"].as_array().into_iter().flatten() {
            let is_library = f.as_str().map(Path::new).is_some_and(|p| {
                p.extension()
                    .is_some_and(|e| e == "so" || e == "dll" || e == "dylib")
            });
            if is_library {
                found = f.as_str().map(PathBuf::from);
            }
        }
    }
    found.with_context(|| {
        format!(
            "cargo built no cdylib (.so, .dll, .dylib) for {package} {target:?}; is crate-type cdylib set?"
        )
    })
}

/// Whether a cargo package id (`path+file:///…/fmu-plant#0.1.0` or the older
/// `fmu-plant 0.1.0 (path+…)`) names `package`.
fn package_matches(id: &str, package: &str) -> bool {
    if let Some(rest) = id.split('#').nth(1) {
        // path+file:///dir/fmu-plant#0.1.0, or …#fmu-plant@0.1.0 when the dir differs.
        let before = id.split('#').next().unwrap_or("");
        return rest.split('@').next() == Some(package)
            || before.rsplit('/').next() == Some(package);
    }
    id.split(' ').next() == Some(package)
}

#[cfg(test)]
mod tests {
    use super::package_matches;

    #[test]
    fn package_ids() {
        assert!(package_matches(
            "path+file:///w/fmu-plant#0.1.0",
            "fmu-plant"
        ));
        assert!(package_matches("path+file:///w/fmi2#fmi2@0.1.0", "fmi2"));
        assert!(package_matches(
            "path+file:///w/modelDescription#model-description@0.1.0",
            "model-description"
        ));
        assert!(!package_matches(
            "path+file:///w/fmu-plant#0.1.0",
            "fmu-controller"
        ));
        assert!(package_matches(
            "fmu-plant 0.1.0 (path+file:///w/fmu-plant)",
            "fmu-plant"
        ));
    }
}
