//! Loading an FMI 2.0 co-simulation FMU: unpack ([`archive`]), read `modelDescription.xml`, open
//! `binaries/linux64/<modelIdentifier>.so` ([`library`]) and instantiate ([`instance`]).
//!
//! Everything an FMU brings is checked before it is used: a bad archive, a model description that is
//! not FMI 2.0 co-simulation, a missing library or a missing `fmi2*` function each give an error that
//! names the file and the problem. Dropping the last [`Instance`] and the [`Fmu`] closes the library
//! and removes the unpacked files.

pub mod archive;
mod callbacks;
pub mod ffi;
pub mod instance;
pub mod library;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use model_description::ModelDescription;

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
    binary: Arc<Binary>,
}

/// The platform folder of `binaries/` this master loads from.
pub const PLATFORM: &str = "linux64";

impl Fmu {
    /// Loads `path` with the default archive [`Limits`].
    pub fn load(path: &Path) -> Result<Fmu, FmuError> {
        Self::load_with_limits(path, &Limits::default())
    }

    /// Loads `path`: unpack, read and check the model description, open the library.
    pub fn load_with_limits(path: &Path, limits: &Limits) -> Result<Fmu, FmuError> {
        let unpacked = archive::unpack(path, limits)?;
        let model_description = read_model_description(path, unpacked.root())?;
        let co_simulation = model_description
            .co_simulation
            .as_ref()
            .expect("checked by read_model_description");
        let library_path = unpacked
            .root()
            .join("binaries")
            .join(PLATFORM)
            .join(format!("{}.so", co_simulation.model_identifier));
        if !library_path.is_file() {
            let platforms = std::fs::read_dir(unpacked.root().join("binaries"))
                .map(|entries| {
                    entries
                        .filter_map(|e| e.ok())
                        .map(|e| e.file_name().to_string_lossy().into_owned())
                        .collect::<Vec<_>>()
                })
                .unwrap_or_default();
            return Err(FmuError::Archive {
                fmu: path.to_owned(),
                message: format!(
                    "has no binaries/{PLATFORM}/{}.so (the CoSimulation modelIdentifier); binaries/ holds [{}]",
                    co_simulation.model_identifier,
                    platforms.join(", ")
                ),
            });
        }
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
            binary: Arc::new(Binary { library, unpacked }),
        })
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

/// Reads `modelDescription.xml` of an unpacked FMU and checks it is FMI 2.0 with co-simulation.
fn read_model_description(fmu: &Path, root: &Path) -> Result<ModelDescription, FmuError> {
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
    let model_description = ModelDescription::from_xml(&xml).map_err(|e| problem(e.to_string()))?;
    // The reader already refuses other versions; this keeps the check visible where it matters.
    if model_description.fmi_version != "2.0" {
        return Err(problem(format!(
            "modelDescription.xml: fmiVersion is \"{}\"; this master runs FMI 2.0 FMUs",
            model_description.fmi_version
        )));
    }
    if model_description.co_simulation.is_none() {
        return Err(problem(
            "modelDescription.xml: no <CoSimulation> element (a Model Exchange-only FMU cannot be run as a slave)".into(),
        ));
    }
    if let Err(violations) = model_description.validate() {
        let list: Vec<String> = violations.iter().map(|v| format!("  - {v}")).collect();
        return Err(problem(format!(
            "modelDescription.xml breaks {} rule{} of FMI 2.0:\n{}",
            violations.len(),
            if violations.len() == 1 { "" } else { "s" },
            list.join("\n")
        )));
    }
    Ok(model_description)
}

/// A `file://` URI for an absolute path, percent-encoding everything but RFC 3986 unreserved characters
/// and `/`.
pub fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    for &byte in path.as_os_str().as_encoded_bytes() {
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
    }
}
