//! Building an FMU crate's cdylib with cargo, as a subprocess, in the profile of this build.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use anyhow::{bail, Context, Result};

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
        let mut found = None;
        for line in out.stdout.split(|b| *b == b'\n').filter(|l| !l.is_empty()) {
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
                if let Some(f) = f.as_str().filter(|f| f.ends_with(".so")) {
                    found = Some(PathBuf::from(f));
                }
            }
        }
        found.with_context(|| {
            format!(
                "cargo built no cdylib (.so) for {package} {target:?}; is crate-type cdylib set?"
            )
        })
    }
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
