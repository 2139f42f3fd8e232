//! The platforms an FMU carries binaries for, the folder of `binaries/` that FMI 2.0 importers load
//! on each, and the toolchain that cross-builds for it on a Debian machine.
//!
//! Folder names: FMI 2.0 §2.3 names `win64`, `linux64` and `darwin64`. fmpy (`fmpy/__init__.py`:
//! `platform = system + '64'` for x86_64 *and* aarch64) and FMIL (`fmi_platform()`: the OS name and
//! the pointer size) load `darwin64` on Intel and Apple-silicon Macs alike, and so does OMSimulator,
//! which loads through FMIL: so `darwin64` holds one universal (x86_64 + arm64) dylib. On ARM Linux
//! the same importers load `linux64`, which holds the x86_64 binary and cannot hold a second one:
//! FMI 2.0 has no name for it, so the aarch64 binary goes under FMI 3.0's `aarch64-linux`, where
//! this project's master (`cosim::fmu::PLATFORMS`) looks first on ARM Linux.

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};

/// A platform an FMU carries a binary for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
    Aarch64Linux,
}

impl Platform {
    pub const ALL: [Platform; 4] = [
        Platform::Linux64,
        Platform::Win64,
        Platform::Darwin64,
        Platform::Aarch64Linux,
    ];

    /// The folder of `binaries/`.
    pub fn directory(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
            Platform::Aarch64Linux => "aarch64-linux",
        }
    }

    /// The FMI 3.0 platform tuples (`binaries/<tuple>/`, FMI 3.0 §2.5.1.1) of this platform's binary, each
    /// with the image it gets: the binary itself, or for `darwin64`'s universal dylib its x86_64 and arm64
    /// slices under `x86_64-darwin` and `aarch64-darwin`.
    pub fn fmi3_binaries(self, binary: &[u8]) -> Result<Vec<(&'static str, Vec<u8>)>> {
        Ok(match self {
            Platform::Linux64 => vec![("x86_64-linux", binary.to_vec())],
            Platform::Win64 => vec![("x86_64-windows", binary.to_vec())],
            Platform::Aarch64Linux => vec![("aarch64-linux", binary.to_vec())],
            Platform::Darwin64 => {
                let mut out = Vec::new();
                for (arch, image) in crate::symbols::thin_images(binary)? {
                    let tuple = match arch {
                        object::Architecture::X86_64 => "x86_64-darwin",
                        object::Architecture::Aarch64 => "aarch64-darwin",
                        other => bail!("darwin64 binary holds an image for {other:?}"),
                    };
                    out.push((tuple, image));
                }
                out.sort_by_key(|(tuple, _)| *tuple);
                out
            }
        })
    }

    /// The shared library's file extension (FMI 2.0 §2.3).
    pub fn extension(self) -> &'static str {
        match self {
            Platform::Win64 => "dll",
            Platform::Darwin64 => "dylib",
            Platform::Linux64 | Platform::Aarch64Linux => "so",
        }
    }

    /// The platform this program runs on, whose binary a plain `cargo build` makes.
    pub fn host() -> Option<Platform> {
        match (std::env::consts::OS, std::env::consts::ARCH) {
            ("linux", "x86_64") => Some(Platform::Linux64),
            ("linux", "aarch64") => Some(Platform::Aarch64Linux),
            ("windows", "x86_64") => Some(Platform::Win64),
            ("macos", _) => Some(Platform::Darwin64),
            _ => None,
        }
    }

    /// `all`, or a comma-separated list of folder names (`win64,linux64`).
    pub fn parse_list(list: &str) -> Result<Vec<Platform>> {
        if list == "all" {
            return Ok(Platform::ALL.to_vec());
        }
        let mut out = Vec::new();
        for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            let Some(platform) = Platform::ALL.iter().find(|p| p.directory() == name) else {
                bail!(
                    "unknown platform `{name}`: use `all` or some of {}",
                    Platform::ALL.map(Platform::directory).join(", ")
                );
            };
            if !out.contains(platform) {
                out.push(*platform);
            }
        }
        if out.is_empty() {
            bail!("--platforms names no platform");
        }
        out.sort();
        Ok(out)
    }

    /// How this machine builds the platform's binary.
    pub fn route(self) -> Route {
        match self {
            // rustup's own toolchain, linked by zig against glibc 2.17's symbols.
            Platform::Linux64 => Route {
                debian_rust: false,
                zig: true,
                targets: &[("x86_64-unknown-linux-gnu.2.17", None)],
                linker: None,
                lipo: false,
            },
            // Windows 7's std (RtlGenRandom for random numbers, where the Windows 10 std imports
            // ProcessPrng from bcryptprimitives.dll, which Wine before 8.13 lacks): the same DLL loads
            // on every Windows since 7 and in Debian 12's Wine, which runs the tests.
            Platform::Win64 => Route {
                debian_rust: true,
                zig: false,
                targets: &[("x86_64-win7-windows-gnu", None)],
                linker: Some(("x86_64-w64-mingw32-gcc", "gcc-mingw-w64-x86-64")),
                lipo: false,
            },
            Platform::Darwin64 => Route {
                debian_rust: true,
                zig: true,
                targets: &[
                    ("x86_64-apple-darwin", Some("10.12")),
                    ("aarch64-apple-darwin", Some("11.0")),
                ],
                linker: None,
                lipo: true,
            },
            Platform::Aarch64Linux => Route {
                debian_rust: true,
                zig: true,
                targets: &[("aarch64-unknown-linux-gnu.2.17", None)],
                linker: None,
                lipo: false,
            },
        }
    }
}

/// How a platform's binary is built here.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Route {
    /// Debian's `rustc-web`/`cargo-web` with `rust-web-src`: std built from source (`-Zbuild-std`)
    /// for a target that rustup cannot fetch here.
    pub debian_rust: bool,
    /// Linked by zig through `cargo-zigbuild` (glibc 2.17 symbols, Mach-O).
    pub zig: bool,
    /// The rustc targets, each with its `MACOSX_DEPLOYMENT_TARGET`.
    pub targets: &'static [(&'static str, Option<&'static str>)],
    /// A GCC cross linker and the Debian package that has it.
    pub linker: Option<(&'static str, &'static str)>,
    /// The targets' dylibs are joined into one universal file by `llvm-lipo` (Debian `llvm`).
    pub lipo: bool,
}

/// The installed tools a cross build runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Toolchain {
    /// Debian's cargo and rustc (`/usr/bin/cargo`, `/usr/bin/rustc` of cargo-web and rustc-web).
    pub debian_cargo: PathBuf,
    pub debian_rustc: PathBuf,
    /// The directory holding `cargo-zigbuild` (and the Python whose `ziglang` gives zig).
    pub zig_bin: Option<PathBuf>,
    pub lipo: Option<PathBuf>,
}

/// What to install for each tool, printed when it is missing.
pub const INSTALL_HINT: &str = "packaging/install-cross.sh installs every cross toolchain";

impl Toolchain {
    /// Finds the tools on this machine: `PATH` (through `find`), the Debian Rust at
    /// `/usr/bin`, cargo-zigbuild on PATH or in the workspace's `.venv`.
    pub fn locate(root: &Path, find: impl Fn(&str) -> Option<PathBuf>) -> Toolchain {
        let lipo = std::iter::once("llvm-lipo".to_owned())
            .chain((14..=30).rev().map(|v| format!("llvm-lipo-{v}")))
            .find_map(|name| find(&name));
        let zig_bin = find("cargo-zigbuild")
            .and_then(|p| p.parent().map(Path::to_owned))
            .or_else(|| {
                let venv = root.join(".venv").join("bin");
                venv.join("cargo-zigbuild").is_file().then_some(venv)
            });
        Toolchain {
            debian_cargo: PathBuf::from("/usr/bin/cargo"),
            debian_rustc: PathBuf::from("/usr/bin/rustc"),
            zig_bin,
            lipo,
        }
    }

    /// Errors, naming the packages to install, unless everything `platform` needs is here.
    pub fn check(&self, platform: Platform, find: impl Fn(&str) -> Option<PathBuf>) -> Result<()> {
        let route = platform.route();
        let mut missing = Vec::new();
        if route.debian_rust {
            let src = Path::new("/usr/lib/rustlib/src/rust/library/std");
            if !self.debian_cargo.is_file() || !self.debian_rustc.is_file() {
                missing.push("Debian's Rust with std sources (apt-get install rustc-web cargo-web rust-web-src)");
            } else if !src.is_dir() {
                missing.push("the std sources of Debian's Rust (apt-get install rust-web-src)");
            }
        }
        if route.zig && self.zig_bin.is_none() {
            missing
                .push("cargo-zigbuild and zig (pip install -r packaging/requirements-cross.txt)");
        }
        if let Some((linker, _)) = route.linker {
            if find(linker).is_none() {
                missing.push(match platform {
                    Platform::Win64 => {
                        "the MinGW-w64 linker (apt-get install gcc-mingw-w64-x86-64)"
                    }
                    _ => "the cross linker",
                });
            }
        }
        if route.lipo && self.lipo.is_none() {
            missing.push("llvm-lipo (apt-get install llvm)");
        }
        if !missing.is_empty() {
            bail!(
                "cannot build {}: missing {}; {INSTALL_HINT}",
                platform.directory(),
                missing.join(", ")
            );
        }
        Ok(())
    }
}

/// The first `name` on `PATH`.
pub fn find_on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(name))
        .find(|candidate| candidate.is_file())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists() {
        assert_eq!(Platform::parse_list("all").unwrap(), Platform::ALL.to_vec());
        assert_eq!(
            Platform::parse_list("win64, linux64,win64").unwrap(),
            vec![Platform::Linux64, Platform::Win64]
        );
        let error = Platform::parse_list("linux32").unwrap_err().to_string();
        assert!(error.contains("unknown platform `linux32`"), "{error}");
        assert!(error.contains("aarch64-linux"), "{error}");
        assert!(Platform::parse_list(",").is_err());
    }

    /// The names FMI 2.0 §2.3 gives, and FMI 3.0's for ARM Linux, which FMI 2.0 lacks.
    #[test]
    fn folders_and_extensions() {
        let table: Vec<_> = Platform::ALL
            .iter()
            .map(|p| format!("{}/*.{}", p.directory(), p.extension()))
            .collect();
        assert_eq!(
            table,
            [
                "linux64/*.so",
                "win64/*.dll",
                "darwin64/*.dylib",
                "aarch64-linux/*.so"
            ]
        );
        assert_eq!(Platform::Darwin64.route().targets.len(), 2, "universal");
    }

    /// A missing tool is named with its package; nothing is left out silently.
    #[test]
    fn a_missing_toolchain_is_refused_with_the_package_to_install() {
        let nothing = |_: &str| None;
        let bare = Toolchain {
            debian_cargo: PathBuf::from("/nonexistent/cargo"),
            debian_rustc: PathBuf::from("/nonexistent/rustc"),
            zig_bin: None,
            lipo: None,
        };
        let win = bare
            .check(Platform::Win64, nothing)
            .unwrap_err()
            .to_string();
        assert!(
            win.contains("apt-get install rustc-web cargo-web rust-web-src"),
            "{win}"
        );
        assert!(win.contains("gcc-mingw-w64-x86-64"), "{win}");
        let mac = bare
            .check(Platform::Darwin64, nothing)
            .unwrap_err()
            .to_string();
        assert!(mac.contains("requirements-cross.txt"), "{mac}");
        assert!(mac.contains("apt-get install llvm"), "{mac}");
        let linux = bare
            .check(Platform::Linux64, nothing)
            .unwrap_err()
            .to_string();
        assert!(
            linux.starts_with("cannot build linux64: missing cargo-zigbuild"),
            "{linux}"
        );
        assert!(
            !linux.contains("rustc-web"),
            "linux64 builds with rustup's toolchain"
        );
    }
}
