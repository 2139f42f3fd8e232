//! Loading an FMI 3.0 co-simulation FMU: the same archive checks as FMI 2.0 ([`crate::fmu::archive`]),
//! `modelDescription.xml` read with [`model_description::fmi3`] and validated (errors refuse the FMU,
//! warnings are printed, or refuse it too when strict), `binaries/<platform tuple>/<modelIdentifier>`
//! opened ([`PLATFORM_TUPLE`], [`library`]), instances made ([`instance`]).
//!
//! The scenario core sees an FMI 3.0 FMU through its FMI 2.0-shaped [`view::View`] and drives its
//! instances as [`unit::Fmi3Unit`]s behind [`crate::unit::ExternalUnit`], so scheduling, recording,
//! SSP import and the Python API need nothing FMI 3.0-specific. [`load_any`] reads the `fmiVersion`
//! and loads either version.

pub mod ffi;
pub mod instance;
pub mod library;
pub mod unit;
pub mod view;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use model_description::fmi3::{self, Severity};

use crate::fmu::archive::{self, Limits};
use crate::fmu::{CallLog, Fmu, FmuError, LoadOptions};
pub use instance::{Fmi3CallError, Instance3, StepOutcome};
pub use unit::Fmi3Unit;
pub use view::View;

/// The `binaries/` folder of this platform (FMI 3.0 §2.5.1.1: `<arch>-<os>`).
pub const PLATFORM_TUPLE: &str = if cfg!(all(windows, target_arch = "x86_64")) {
    "x86_64-windows"
} else if cfg!(all(windows, target_arch = "x86")) {
    "x86-windows"
} else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
    "aarch64-darwin"
} else if cfg!(target_os = "macos") {
    "x86_64-darwin"
} else if cfg!(target_arch = "aarch64") {
    "aarch64-linux"
} else {
    "x86_64-linux"
};

/// The library and, after it (drop order), the unpacked files.
pub(crate) struct Binary3 {
    library: library::Library,
    unpacked: archive::Unpacked,
}

/// A loaded FMI 3.0 co-simulation FMU.
pub struct Fmu3 {
    path: PathBuf,
    model_description: fmi3::ModelDescription,
    view: Arc<View>,
    binary: Arc<Binary3>,
    warnings: Vec<fmi3::Violation>,
}

/// An FMU of either version, as [`load_any`] found it.
// One per unit, made once per load: the size does not matter.
#[allow(clippy::large_enum_variant)]
pub enum AnyFmu {
    /// `fmiVersion="2.0"`.
    Fmi2(Fmu),
    /// `fmiVersion="3.0"` (3.x).
    Fmi3(Fmu3),
}

impl AnyFmu {
    /// The model description as the master sees it (an FMI 3.0 FMU's through its FMI 2.0-shaped
    /// view, [`View`]).
    pub fn model_description(&self) -> &model_description::ModelDescription {
        match self {
            AnyFmu::Fmi2(fmu) => fmu.model_description(),
            AnyFmu::Fmi3(fmu) => fmu.model_description(),
        }
    }

    /// The archive it was loaded from.
    pub fn path(&self) -> &Path {
        match self {
            AnyFmu::Fmi2(fmu) => fmu.path(),
            AnyFmu::Fmi3(fmu) => fmu.path(),
        }
    }
}

/// Unpacks `path` once and loads it as FMI 2.0 or FMI 3.0, as its `fmiVersion` says.
pub fn load_any(path: &Path, options: &LoadOptions) -> Result<AnyFmu, FmuError> {
    let unpacked = archive::unpack(path, &options.limits)?;
    let bytes = read_description(path, unpacked.root())?;
    let version =
        model_description::fmi_version_of(&bytes).map_err(|e| FmuError::ModelDescription {
            fmu: path.to_owned(),
            message: e.to_string(),
        })?;
    if version.starts_with("3.") {
        Fmu3::from_unpacked(path, unpacked, &bytes, options.strict).map(AnyFmu::Fmi3)
    } else {
        Fmu::from_unpacked(path, unpacked, options.strict).map(AnyFmu::Fmi2)
    }
}

/// A model description of either version, read without loading the binary (for `info` and
/// `simulate`, which need the description before or instead of an instance).
pub enum AnyDescription {
    /// `fmiVersion="2.0"`: the description and the rules it breaks.
    Fmi2(crate::fmu::Description),
    /// `fmiVersion="3.0"`.
    Fmi3 {
        /// The FMI 3.0 description as read.
        model_description: Box<fmi3::ModelDescription>,
        /// Its FMI 2.0-shaped view (what a scenario sees of it).
        view: View,
        /// The FMI 3.0 rules it breaks, errors and warnings.
        violations: Vec<fmi3::Violation>,
    },
}

impl AnyDescription {
    /// The FMI 2.0-shaped description the scenario core works with (for FMI 3.0, the view's).
    pub fn scenario_description(&self) -> &model_description::ModelDescription {
        match self {
            AnyDescription::Fmi2(d) => &d.model_description,
            AnyDescription::Fmi3 { view, .. } => &view.model_description,
        }
    }
}

/// Unpacks `path` and reads its description as its `fmiVersion` says, without opening the binary.
pub fn read_any_description(path: &Path) -> Result<AnyDescription, FmuError> {
    let unpacked = archive::unpack(path, &Limits::default())?;
    let bytes = read_description(path, unpacked.root())?;
    let version =
        model_description::fmi_version_of(&bytes).map_err(|e| FmuError::ModelDescription {
            fmu: path.to_owned(),
            message: e.to_string(),
        })?;
    if version.starts_with("3.") {
        fmi3_description(path, &bytes)
    } else {
        Fmu::read_unpacked_description(path, unpacked.root()).map(AnyDescription::Fmi2)
    }
}

/// An FMI 3.0 description from the bytes of its modelDescription.xml (`path`, the FMU, names it in
/// errors): the description, its view and the rules it breaks (also for SSP import, which reads the
/// bytes out of the archive without unpacking it).
pub fn fmi3_description(path: &Path, bytes: &[u8]) -> Result<AnyDescription, FmuError> {
    let problem = |message: String| FmuError::ModelDescription {
        fmu: path.to_owned(),
        message,
    };
    let md = fmi3::ModelDescription::from_xml_bytes(bytes).map_err(|e| problem(e.to_string()))?;
    let violations = md.validate();
    let view = View::new(&md).map_err(problem)?;
    Ok(AnyDescription::Fmi3 {
        model_description: Box::new(md),
        view,
        violations,
    })
}

fn read_description(fmu: &Path, root: &Path) -> Result<Vec<u8>, FmuError> {
    let file = root.join("modelDescription.xml");
    std::fs::read(&file).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            FmuError::ModelDescription {
                fmu: fmu.to_owned(),
                message: "has no modelDescription.xml at the top of the archive".into(),
            }
        } else {
            FmuError::Io {
                path: file,
                source: e,
            }
        }
    })
}

impl Fmu3 {
    /// Loads an FMI 3.0 FMU; with `strict`, warnings of the validation refuse it too.
    pub fn load(path: &Path, limits: &Limits, strict: bool) -> Result<Fmu3, FmuError> {
        let unpacked = archive::unpack(path, limits)?;
        let bytes = read_description(path, unpacked.root())?;
        Self::from_unpacked(path, unpacked, &bytes, strict)
    }

    fn from_unpacked(
        path: &Path,
        unpacked: archive::Unpacked,
        bytes: &[u8],
        strict: bool,
    ) -> Result<Fmu3, FmuError> {
        let problem = |message: String| FmuError::ModelDescription {
            fmu: path.to_owned(),
            message,
        };
        let md =
            fmi3::ModelDescription::from_xml_bytes(bytes).map_err(|e| problem(e.to_string()))?;
        let Some(cs) = &md.co_simulation else {
            let has = [
                md.model_exchange.as_ref().map(|_| "ModelExchange"),
                md.scheduled_execution
                    .as_ref()
                    .map(|_| "ScheduledExecution"),
            ];
            let has: Vec<&str> = has.into_iter().flatten().collect();
            return Err(problem(format!(
                "modelDescription.xml: no <CoSimulation> element (it offers {}); fmu-master runs FMI 3.0 \
                 co-simulation FMUs only",
                if has.is_empty() { "no interface".to_string() } else { has.join(" and ") }
            )));
        };
        if cs.has_event_mode {
            eprintln!(
                "note: {}: hasEventMode=\"true\", but fmu-master instantiates with eventModeUsed=false \
                 (the FMU handles its events inside fmi3DoStep)",
                path.display()
            );
        }
        let violations = md.validate();
        let refused: Vec<&fmi3::Violation> = violations
            .iter()
            .filter(|v| strict || v.severity == Severity::Error)
            .collect();
        if !refused.is_empty() {
            let list: Vec<String> = refused.iter().map(|v| format!("  - {v}")).collect();
            return Err(problem(format!(
                "modelDescription.xml breaks {} rule{} of FMI 3.0 that {}:\n{}",
                refused.len(),
                if refused.len() == 1 { "" } else { "s" },
                if strict {
                    "a strict import refuses"
                } else {
                    "make a co-simulation wrong"
                },
                list.join("\n")
            )));
        }
        let warnings: Vec<fmi3::Violation> = violations
            .into_iter()
            .filter(|v| v.severity == Severity::Warning)
            .collect();
        for w in &warnings {
            eprintln!("{}: modelDescription.xml: {w}", path.display());
        }
        let view = View::new(&md).map_err(problem)?;
        let identifier = &cs.interface.model_identifier;
        let file = format!("{identifier}.{}", crate::fmu::LIBRARY_EXTENSION);
        let library_path = unpacked
            .root()
            .join("binaries")
            .join(PLATFORM_TUPLE)
            .join(&file);
        if !library_path.is_file() {
            return Err(FmuError::Archive {
                fmu: path.to_owned(),
                message: format!(
                    "has no binaries/{PLATFORM_TUPLE}/{file} (the CoSimulation modelIdentifier, for this \
                     platform); binaries/ holds [{}]",
                    crate::fmu::listing(&unpacked.root().join("binaries")).join(", ")
                ),
            });
        }
        let library = library::Library::open(&library_path)?;
        let version = library.version();
        if !version.starts_with("3.") {
            return Err(FmuError::Library {
                path: library_path,
                message: format!("fmi3GetVersion() returned \"{version}\", expected \"3.0\""),
            });
        }
        Ok(Fmu3 {
            path: path.to_owned(),
            model_description: md,
            view: Arc::new(view),
            binary: Arc::new(Binary3 { library, unpacked }),
            warnings,
        })
    }

    /// The `.fmu` file loaded.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The FMI 3.0 description as read.
    pub fn fmi3_model_description(&self) -> &fmi3::ModelDescription {
        &self.model_description
    }

    /// The FMI 2.0-shaped interface the scenario core works with (see [`view`]).
    pub fn model_description(&self) -> &model_description::ModelDescription {
        &self.view.model_description
    }

    /// The view: the FMI 2.0-shaped description and the element table mapping it to FMI 3.0 variables.
    pub fn view(&self) -> &View {
        &self.view
    }

    /// What the validation reported without refusing the FMU.
    pub fn warnings(&self) -> &[fmi3::Violation] {
        &self.warnings
    }

    /// The `resourcePath` of fmi3Instantiate*: the unpacked `resources/` folder as a native path
    /// with a trailing separator (FMI 3.0 §2.3.1 passes a path, not FMI 2.0's URI).
    pub fn resource_path(&self) -> String {
        let mut path = self
            .binary
            .unpacked
            .root()
            .join("resources")
            .to_string_lossy()
            .into_owned();
        path.push(std::path::MAIN_SEPARATOR);
        path
    }

    /// The bare instance (for calls outside a scenario, such as tests and fmu-master info).
    pub fn instantiate_raw(
        &self,
        name: &str,
        logging_on: bool,
        call_log: Option<CallLog>,
    ) -> Result<Instance3, FmuError> {
        Instance3::new(
            Arc::clone(&self.binary),
            &self.path,
            name,
            &self.model_description.instantiation_token,
            &self.resource_path(),
            logging_on,
            call_log,
        )
    }

    /// An instance behind the scenario's unit interface.
    pub fn instantiate(
        &self,
        name: &str,
        logging_on: bool,
        call_log: Option<CallLog>,
    ) -> Result<Fmi3Unit, FmuError> {
        let instance = self.instantiate_raw(name, logging_on, call_log)?;
        Ok(Fmi3Unit::new(
            instance,
            Arc::clone(&self.view),
            &self.model_description,
        ))
    }
}
