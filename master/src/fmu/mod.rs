//! Loading an FMI 2.0 co-simulation FMU: unpack ([`archive`]), read `modelDescription.xml`, open
//! `binaries/<platform>/<modelIdentifier>.<so|dll|dylib>` for the platform this master runs on
//! ([`PLATFORMS`], [`library`]) and instantiate ([`instance`]).
//!
//! Everything an FMU brings is checked before it is used: a bad archive, a model description that is
//! not FMI 2.0 co-simulation, a missing library or a missing `fmi2*` function each give an error that
//! names the file and the problem. Dropping the last [`Instance`] and the [`Fmu`] closes the library
//! and removes the unpacked files.

// 22 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

pub mod archive;
pub(crate) mod callbacks;
pub mod ffi;
pub mod instance;
pub mod library;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use model_description::{ModelDescription, Severity, Violation};

pub use archive::Limits;
pub use instance::{CallError, CallLog, Instance};

/// Why an FMU could not be loaded or instantiated.
#[derive(Debug, thiserror::Error)]
pub enum FmuError {
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: {message}", fmu.display())]
    Archive { fmu: PathBuf, message: String },
    #[error("{}: {message}", fmu.display())]
    ModelDescription { fmu: PathBuf, message: String },
    #[error("{}: {message}", path.display())]
    Library { path: PathBuf, message: String },
    #[error("{}: the FMU does not export `{symbol}`, which FMI 2.0 co-simulation requires ({detail})", library.display())]
    MissingSymbol {
        library: PathBuf,
        symbol: &'static str,
        detail: String,
    },
    #[error("{}: cannot instantiate `{instance}`: {message}", fmu.display())]
    Instantiate {
        fmu: PathBuf,
        instance: String,
        message: String,
    },
    #[error(transparent)]
    Call(#[from] CallError),
}

/// The parts of an FMU that instances share: the library, and after it (drop order) the unpacked files.
pub(crate) struct Binary {
    library: library::Library,
    unpacked: archive::Unpacked,
}

/// A loaded FMU: its model description and its opened library, ready to instantiate.
pub struct Fmu {
    path: PathBuf,
    model_description: ModelDescription,
    /// The rules the description breaks that do not stop a co-simulation ([`Severity::Warn`]).
    warnings: Vec<Violation>,
    binary: Arc<Binary>,
}

/// How strictly [`Fmu::load_with_options`] holds a model description to FMI 2.0.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    pub limits: Limits,
    /// Refuse every broken rule, also those that do not stop a co-simulation (`--strict`).
    pub strict: bool,
}

/// A model description read from an FMU without opening its library (`fmu-master info`), with
/// every rule it breaks.
pub struct Description {
    pub model_description: ModelDescription,
    pub violations: Vec<Violation>,
}

/// `modelDescription.xml: FMI 2.0 rule NAME: message`, the form of every broken rule in messages.
pub fn describe_violation(violation: &Violation) -> String {
    format!(
        "modelDescription.xml: FMI 2.0 rule {}: {}",
        violation.rule.name(),
        violation.message
    )
}

/// The folders of `binaries/` this master loads from, in the order tried: FMI 2.0's names for the
/// platform it runs on (§2.3: win64, linux64, darwin64). FMI 2.0 names no ARM Linux folder: fmpy and
/// FMIL load `linux64` there too, which an FMU with an x86_64 `linux64` cannot serve, so this project's
/// FMUs put their aarch64 binary under FMI 3.0's name `aarch64-linux`, tried first; `linux64` after it
/// loads an FMU built for ARM only. A darwin64 dylib is universal (x86_64 and arm64), as fmpy, FMIL and
/// OMSimulator load `darwin64` on both.
pub const PLATFORMS: &[&str] = if cfg!(windows) {
    &["win64"]
} else if cfg!(target_os = "macos") {
    &["darwin64"]
} else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
    &["aarch64-linux", "linux64"]
} else {
    &["linux64"]
};

/// The file extension of an FMU's library on this platform (FMI 2.0 §2.3): `dll`, `dylib` or `so`.
pub const LIBRARY_EXTENSION: &str = std::env::consts::DLL_EXTENSION;

/// `binaries/<platform>/<identifier>.<extension>` in `root` for the first of [`PLATFORMS`] that has
/// it, or the message that says what `binaries/` holds instead.
fn library_path(root: &Path, identifier: &str) -> Result<PathBuf, String> {
    let file = format!("{identifier}.{LIBRARY_EXTENSION}");
    let binaries = root.join("binaries");
    if let Some(found) = PLATFORMS
        .iter()
        .map(|platform| binaries.join(platform).join(&file))
        .find(|path| path.is_file())
    {
        return Ok(found);
    }
    let held = listing(&binaries);
    let wanted: Vec<String> = PLATFORMS
        .iter()
        .map(|platform| format!("binaries/{platform}/{file}"))
        .collect();
    Err(format!(
        "has no {} (the CoSimulation modelIdentifier, for this platform); binaries/ holds [{}]",
        wanted.join(" or "),
        held.join(", ")
    ))
}

/// The names in `dir`, sorted (empty if it cannot be read): what an FMU's `binaries/` holds, for
/// the message when this platform's library is missing.
pub(crate) fn listing(dir: &Path) -> Vec<String> {
    let mut held = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect::<Vec<_>>()
        })
        .unwrap_or_default();
    held.sort();
    held
}

impl Fmu {
    /// Loads `path` with the default archive [`Limits`], leniently (see [`LoadOptions`]).
    pub fn load(path: &Path) -> Result<Fmu, FmuError> {
        Self::load_with_limits(path, &Limits::default())
    }

    /// Loads `path`: unpack, read and check the model description, open the library.
    pub fn load_with_limits(path: &Path, limits: &Limits) -> Result<Fmu, FmuError> {
        Self::load_with_options(
            path,
            &LoadOptions {
                limits: limits.clone(),
                strict: false,
            },
        )
    }

    /// Loads `path`: unpack, read and check the model description (a rule whose
    /// [`Rule::severity`](model_description::Rule::severity) is `Refuse` refuses it, any rule with
    /// `strict`), open the library. The other broken rules are kept as [`Fmu::warnings`].
    pub fn load_with_options(path: &Path, options: &LoadOptions) -> Result<Fmu, FmuError> {
        Self::from_unpacked(
            path,
            archive::unpack(path, &options.limits)?,
            options.strict,
        )
    }

    /// Loads an FMU unpacked already ([`crate::fmu3::load_any`] unpacks once for either version).
    pub(crate) fn from_unpacked(
        path: &Path,
        unpacked: archive::Unpacked,
        strict: bool,
    ) -> Result<Fmu, FmuError> {
        let (model_description, warnings) = read_model_description(path, unpacked.root(), strict)?;
        let co_simulation = model_description
            .co_simulation
            .as_ref()
            .expect("checked by read_model_description");
        let library_path =
            library_path(unpacked.root(), &co_simulation.model_identifier).map_err(|message| {
                FmuError::Archive {
                    fmu: path.to_owned(),
                    message,
                }
            })?;
        let library = library::Library::open(&library_path)?;
        let version = library.version();
        if version != "2.0" {
            return Err(FmuError::Library {
                path: library_path,
                message: format!("fmi2GetVersion() returned \"{version}\", expected \"2.0\""),
            });
        }
        Ok(Fmu {
            path: path.to_owned(),
            model_description,
            warnings,
            binary: Arc::new(Binary { library, unpacked }),
        })
    }

    /// Reads the model description of `path` without checking it against a co-simulation's needs
    /// or opening the library: for describing an FMU whatever it holds (`fmu-master info`).
    pub fn read_description(path: &Path) -> Result<Description, FmuError> {
        let unpacked = archive::unpack(path, &Limits::default())?;
        Self::read_unpacked_description(path, unpacked.root())
    }

    /// [`Fmu::read_description`] of an FMU already unpacked into `root`.
    pub(crate) fn read_unpacked_description(
        path: &Path,
        root: &Path,
    ) -> Result<Description, FmuError> {
        let model_description = parse_model_description(path, root)?;
        let violations = model_description.validate().err().unwrap_or_default();
        Ok(Description {
            model_description,
            violations,
        })
    }

    /// The rules the model description breaks that were let through (none when loaded strictly).
    pub fn warnings(&self) -> &[Violation] {
        &self.warnings
    }

    /// The `.fmu` file this was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn model_description(&self) -> &ModelDescription {
        &self.model_description
    }

    /// The directory the FMU was unpacked to (removed when the FMU and its instances are dropped).
    pub fn unpacked_root(&self) -> &Path {
        self.binary.unpacked.root()
    }

    /// `file:///…/resources` of the unpacked FMU, the `fmi2Instantiate` resourceLocation.
    pub fn resource_location(&self) -> String {
        file_uri(&self.unpacked_root().join("resources"))
    }

    /// Instantiates a co-simulation slave called `name`. `logging_on` is passed to the FMU and makes
    /// the master print its OK-status messages too.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Instance, FmuError> {
        self.instantiate_logged(name, logging_on, None)
    }

    /// [`Fmu::instantiate`] with every FMI call of the instance (fmi2Instantiate included) written to
    /// `call_log`.
    pub fn instantiate_logged(
        &self,
        name: &str,
        logging_on: bool,
        call_log: Option<CallLog>,
    ) -> Result<Instance, FmuError> {
        Instance::new(
            Arc::clone(&self.binary),
            &self.path,
            name,
            &self.model_description.guid,
            &self.resource_location(),
            logging_on,
            call_log,
        )
    }
}

/// Reads `modelDescription.xml` of an unpacked FMU.
fn parse_model_description(fmu: &Path, root: &Path) -> Result<ModelDescription, FmuError> {
    let problem = |message: String| FmuError::ModelDescription {
        fmu: fmu.to_owned(),
        message,
    };
    let file = root.join("modelDescription.xml");
    let xml = match std::fs::read(&file) {
        Ok(bytes) => String::from_utf8(bytes)
            .map_err(|e| problem(format!("modelDescription.xml is not UTF-8: {e}")))?,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(problem(
                "has no modelDescription.xml at the top of the archive".into(),
            ))
        }
        Err(e) => {
            return Err(FmuError::Io {
                path: file,
                source: e,
            })
        }
    };
    ModelDescription::from_xml(&xml).map_err(|e| problem(e.to_string()))
}

/// Reads `modelDescription.xml` of an unpacked FMU and checks it is FMI 2.0 with co-simulation and
/// breaks no rule that a co-simulation cannot run with (with `strict`, no rule at all). Returns the
/// description and the rules it breaks that were let through.
fn read_model_description(
    fmu: &Path,
    root: &Path,
    strict: bool,
) -> Result<(ModelDescription, Vec<Violation>), FmuError> {
    let problem = |message: String| FmuError::ModelDescription {
        fmu: fmu.to_owned(),
        message,
    };
    let model_description = parse_model_description(fmu, root)?;
    // The reader already refuses other versions; this keeps the check visible where it matters.
    if model_description.fmi_version != "2.0" {
        return Err(problem(format!(
            "modelDescription.xml: fmiVersion is \"{}\"; this master runs FMI 2.0 FMUs",
            model_description.fmi_version
        )));
    }
    if model_description.co_simulation.is_none() {
        return Err(problem(format!(
            "has no co-simulation interface (modelDescription.xml has no <CoSimulation> element{}); \
             fmu-master is a co-simulation master and runs an FMU through fmi2DoStep only",
            if model_description.model_exchange.is_some() {
                ": it is a Model Exchange-only FMU, which needs an importer with its own solver"
            } else {
                ""
            }
        )));
    }
    let (refused, warnings): (Vec<Violation>, Vec<Violation>) = model_description
        .validate()
        .err()
        .unwrap_or_default()
        .into_iter()
        .partition(|v| strict || v.rule.severity() == Severity::Refuse);
    if !refused.is_empty() {
        let list: Vec<String> = refused
            .iter()
            .map(|v| format!("  - rule {}: {}", v.rule.name(), v.message))
            .collect();
        return Err(problem(format!(
            "modelDescription.xml breaks {} rule{} of FMI 2.0 {}:\n{}",
            refused.len(),
            if refused.len() == 1 { "" } else { "s" },
            if strict {
                "(refused: strict)"
            } else {
                "that a co-simulation cannot run with"
            },
            list.join("\n")
        )));
    }
    Ok((model_description, warnings))
}

/// A `file://` URI for an absolute path, percent-encoding everything but RFC 3986 unreserved characters
/// and `/`. On Windows (RFC 8089 Appendix E) `C:\dir` becomes `file:///C:/dir` and the share
/// `\\server\share\dir` `file://server/share/dir`.
pub fn file_uri(path: &Path) -> String {
    encode_file_uri(path.as_os_str().as_encoded_bytes(), cfg!(windows))
}

/// [`file_uri`] of a path in Windows (`windows`) or POSIX syntax, apart from the platform so that both
/// are tested on every host.
fn encode_file_uri(path: &[u8], windows: bool) -> String {
    let mut path = path.to_vec();
    let mut uri = String::from("file://");
    if windows {
        // Verbatim paths (canonicalize returns them): \\?\C:\x and \\?\UNC\server\share.
        if let Some(rest) = path.strip_prefix(br"\\?\UNC\") {
            path = [br"\\".as_slice(), rest].concat();
        } else if let Some(rest) = path.strip_prefix(br"\\?\") {
            path = rest.to_vec();
        }
        for b in path.iter_mut().filter(|b| **b == b'\\') {
            *b = b'/';
        }
        if let Some(share) = path.strip_prefix(b"//") {
            // The server is the URI's authority: file://server/share/dir.
            path = share.to_vec();
        } else if path.len() >= 2 && path[0].is_ascii_alphabetic() && path[1] == b':' {
            uri.push('/');
            uri.push(path[0] as char);
            uri.push(':');
            path.drain(..2);
        }
    }
    for &byte in &path {
        match byte {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => {
                uri.push(byte as char)
            }
            _ => uri.push_str(&format!("%{byte:02X}")),
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_are_percent_encoded() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/résumé")),
            "file:///tmp/a%20b/r%C3%A9sum%C3%A9"
        );
        assert_eq!(file_uri(Path::new("/x/y_z-1.2~")), "file:///x/y_z-1.2~");
        assert_eq!(encode_file_uri(b"/a:b", false), "file:///a%3Ab");
    }

    /// RFC 8089 Appendix E.2 and E.3: the forms an FMU on Windows receives (and fmi2::resource reads).
    #[test]
    fn windows_paths_become_drive_and_unc_uris() {
        let uri = |p: &str| encode_file_uri(p.as_bytes(), true);
        assert_eq!(
            uri(r"C:\Users\A B\Temp\fmu\resources"),
            "file:///C:/Users/A%20B/Temp/fmu/resources"
        );
        assert_eq!(uri(r"\\?\D:\x"), "file:///D:/x");
        assert_eq!(uri(r"\\server\share\r x"), "file://server/share/r%20x");
        assert_eq!(uri(r"\\?\UNC\server\share\r"), "file://server/share/r");
    }

    /// A one-output co-simulation description; `output_index` is the ModelStructure index of its
    /// Outputs entry, `k_variability` the variability of its parameter `k`.
    fn description(output_index: u32, k_variability: &str) -> String {
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{{0}}">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="1" causality="parameter" variability="{k_variability}" initial="exact"><Real start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="{output_index}" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="1" dependencies=""/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#
        )
    }

    /// Two rules a co-simulation cannot run with refuse the FMU even when not strict: a ModelStructure
    /// index that names no variable (FMI 2.0 §2.2.8: indices count ScalarVariables from 1; the
    /// schedule would follow it past the variables) and a parameter declared continuous (§2.2.7's
    /// table: a parameter is fixed or tunable); the same description with both right loads.
    #[test]
    fn rules_a_cosimulation_cannot_run_with_refuse_the_fmu() {
        let dir = tempfile::tempdir().unwrap();
        let read = |xml: String| {
            std::fs::write(dir.path().join("modelDescription.xml"), xml).unwrap();
            read_model_description(Path::new("m.fmu"), dir.path(), false)
        };
        let (_, warnings) = read(description(1, "fixed")).expect("a valid description loads");
        assert!(warnings.is_empty(), "{warnings:?}");
        for (xml, rule) in [
            (description(3, "fixed"), "rule StructureIndex: "),
            (description(1, "continuous"), "rule CausalityVariability: "),
        ] {
            let message = read(xml).expect_err(rule).to_string();
            assert!(
                message.contains("that a co-simulation cannot run with") && message.contains(rule),
                "{message}"
            );
        }
    }

    /// The platform folders: FMI 2.0's name for this host first.
    #[test]
    fn library_is_looked_up_in_this_platforms_folder() {
        let dir = tempfile::tempdir().unwrap();
        let error = library_path(dir.path(), "M").unwrap_err();
        assert!(
            error.contains(&format!("binaries/{}/M.{LIBRARY_EXTENSION}", PLATFORMS[0])),
            "{error}"
        );
        for other in ["win64", "darwin64", "linux64", "aarch64-linux"] {
            std::fs::create_dir_all(dir.path().join("binaries").join(other)).unwrap();
        }
        std::fs::write(dir.path().join("binaries/win64/M.dll"), b"").unwrap();
        std::fs::write(dir.path().join("binaries/darwin64/M.dylib"), b"").unwrap();
        std::fs::write(dir.path().join("binaries/linux64/M.so"), b"").unwrap();
        std::fs::write(dir.path().join("binaries/aarch64-linux/M.so"), b"").unwrap();
        let found = library_path(dir.path(), "M").unwrap();
        let expected = if cfg!(windows) {
            "binaries/win64/M.dll"
        } else if cfg!(target_os = "macos") {
            "binaries/darwin64/M.dylib"
        } else if cfg!(target_arch = "aarch64") {
            "binaries/aarch64-linux/M.so"
        } else {
            "binaries/linux64/M.so"
        };
        assert_eq!(found, dir.path().join(expected));
    }
}
