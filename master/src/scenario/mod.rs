//! Scenario files: which FMUs to run as which units, how they are wired, and what to record.
//!
//! # Format (TOML)
//!
//! ```toml
//! # Top-level keys must come before the first [table] (a TOML rule).
//! start_time = 0.0       # s, default 0
//! stop_time = 180.0      # s (or --stop-time)
//! step = 0.01            # s, communication step (or --step)
//! # tolerance = 1e-6     # optional, passed to fmi2SetupExperiment
//! # exchange = "ordered" # or "jacobi" (or --exchange): see [`Exchange`]
//! # strict = true        # refuse an FMU for every FMI 2.0 rule its description breaks (or --strict);
//!                        # by default only for those a co-simulation cannot run with (Rule::severity)
//!
//! # "unit.variable -> unit.variable". A family base name (`eta` for eta[1]…eta[6]) connects every
//! # element with the same index; single elements (`plant.eta[3]`) connect one-to-one.
//! connections = [
//!     "plant.eta -> controller.eta",
//!     "plant.nu -> controller.nu",
//!     "controller.thruster_cmd -> plant.thruster_cmd",
//! ]
//!
//! # Columns of DIR/results.csv after `time`, named `unit.variable` (families expand to their elements),
//! # of any type (Strings quoted per RFC 4180). Without `record`: every output of every unit.
//! record = ["plant.eta", "controller.eta_d", "plant.thrust"]
//!
//! [units.plant]                           # the unit name is the table key
//! fmu = "../target/fmu/AuvPlant.fmu"      # relative to this file
//! # instance = "plant"                    # fmi2Instantiate instanceName, default the unit name
//! # logging = true                        # loggingOn: the FMU's default categories (not logCalls)
//! # log_categories = ["logStatusWarning"] # or loggingOn with these <LogCategories> only
//! # input = "plant-inputs.csv"            # drive inputs from a CSV (time, then one column per
//!                                         # input name; see crate::input), relative to this file
//!
//! [units.plant.parameters]                # causality="parameter", set before initialisation
//! fault_thruster = 3                      # Integer / Enumeration: an integer (or an item name)
//! current_speed = 0.2                     # Real: a number
//! disturbance_bias = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]   # a family: one value per element
//! thruster_position = [[0.156, 0.111, 0.085], ...]   # a 2-D family [i,j]: nested arrays
//!
//! [units.plant.start]                     # start values of inputs (used where not connected)
//! thruster_cmd = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
//!
//! [units.controller.udp]                  # instead of `fmu`: a unit of another kind (a remote
//! peer = "127.0.0.1:40000"                # unit over UDP here), its table parsed by its kind's
//!                                         # crate (see crate::kind)
//! ```
//!
//! Checks (each error names the file and the key): unknown unit or variable; a connection whose source
//! is not an output or whose target is not an input; connected types that differ; an input connected
//! twice; families of different sizes; a value of the wrong type or outside the variable's min/max; a
//! parameter table entry that is not a parameter (an output, say), a start entry that is not an input;
//! a constant. An input left unconnected is a warning (it keeps its start value).

// 19 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

mod resolve;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

pub use resolve::{
    resolve, setting_value, Connection, Overrides, Port, Resolved, Setting, SettingValue, TextPort,
    UnitPlan, ValueKind,
};

/// A scenario file as written (see the module documentation for the format).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    #[serde(default)]
    pub start_time: Option<f64>,
    #[serde(default)]
    pub stop_time: Option<f64>,
    #[serde(default)]
    pub step: Option<f64>,
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// How values cross connections at a communication point (or --exchange); default ordered.
    #[serde(default)]
    pub exchange: Option<Exchange>,
    /// Refuse an FMU for every rule its description breaks (or --strict), not only for those a
    /// co-simulation cannot run with ([`model_description::Rule::severity`]).
    #[serde(default)]
    pub strict: bool,
    #[serde(default)]
    pub connections: Vec<String>,
    /// Empty: every output of every unit.
    #[serde(default)]
    pub record: Vec<String>,
    pub units: BTreeMap<String, UnitFile>,
}

/// How a master exchanges values between units at a communication point t_k.
///
/// - `ordered` (the default, Gauss–Seidel style): outputs are read and inputs set in the order of the
///   units' ModelStructure dependencies, so an output with direct feedthrough (the controller's
///   command) already reflects the inputs set at t_k (the plant's state at t_k). Inputs are
///   consistent from initialisation on.
/// - `jacobi`: every output is read first (as the last step left it), then every input is set, then
///   all units step: each connection carries a one-step delay, also through direct feedthrough (the
///   plant steps over [t_k, t_k+1) on the command computed from its state at t_k−1). There is no
///   exchange before the first step: inputs keep their start values over [t_0, t_1). This is what
///   fmpy.ssp's `simulate_ssp` does (with start values of 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Exchange {
    #[default]
    Ordered,
    Jacobi,
}

impl Exchange {
    pub fn as_str(self) -> &'static str {
        match self {
            Exchange::Ordered => "ordered",
            Exchange::Jacobi => "jacobi",
        }
    }
}

impl std::str::FromStr for Exchange {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "ordered" => Ok(Exchange::Ordered),
            "jacobi" => Ok(Exchange::Jacobi),
            other => Err(format!(
                "`{other}` is not an exchange order (ordered, jacobi)"
            )),
        }
    }
}

/// One `[units.NAME]` table.
#[derive(Debug, Clone, Deserialize)]
pub struct UnitFile {
    /// The .fmu; empty for a unit of another kind.
    #[serde(default)]
    pub fmu: PathBuf,
    #[serde(default)]
    pub instance: Option<String>,
    #[serde(default)]
    pub logging: bool,
    #[serde(default)]
    pub log_categories: Vec<String>,
    #[serde(default)]
    pub parameters: BTreeMap<String, toml::Value>,
    #[serde(default)]
    pub start: BTreeMap<String, toml::Value>,
    /// A CSV whose columns drive the unit's inputs ([`crate::input`]), relative to the scenario file.
    #[serde(default)]
    pub input: Option<PathBuf>,
    /// Every other key: the table of a unit kind (`[units.NAME.udp]`, …, see [`crate::kind`]),
    /// parsed by the kind's crate. (Serde's `deny_unknown_fields` cannot be combined with this;
    /// [`Scenario::parse`] refuses keys that are not tables.)
    #[serde(flatten)]
    pub kinds: BTreeMap<String, toml::Value>,
}

/// The keys of a unit table that are not a kind's table.
const UNIT_KEYS: &str =
    "`fmu`, `instance`, `logging`, `log_categories`, `parameters`, `start`, `input`";

/// What is wrong with a scenario: the file, the key path and the problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {key}: {message}", file.display())]
pub struct ScenarioError {
    pub file: PathBuf,
    /// TOML key path (`units.plant.parameters.K1`, `connections[2]`, …), or "" for the whole file.
    pub key: String,
    pub message: String,
}

/// A parsed (not yet validated) scenario and where it came from.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub path: PathBuf,
    pub file: ScenarioFile,
}

impl Scenario {
    /// Reads and parses a scenario file.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            file: path.to_owned(),
            key: String::new(),
            message: format!("cannot read: {e}"),
        })?;
        Self::parse(path, &text)
    }

    /// Parses scenario text; `path` names it in errors and anchors relative FMU paths.
    pub fn parse(path: &Path, text: &str) -> Result<Scenario, ScenarioError> {
        let file: ScenarioFile = toml::from_str(text).map_err(|e| ScenarioError {
            file: path.to_owned(),
            key: String::new(),
            message: e.to_string().trim_end().replace('\n', "\n    "),
        })?;
        for name in file.units.keys() {
            if name.is_empty() || name.contains('.') || name.contains(char::is_whitespace) {
                return Err(ScenarioError {
                    file: path.to_owned(),
                    key: format!("units.{name}"),
                    message: "a unit name must be non-empty, without dots or spaces".into(),
                });
            }
        }
        let scenario = Scenario {
            path: path.to_owned(),
            file,
        };
        for (name, unit) in &scenario.file.units {
            scenario.check_unit_kind(name, unit)?;
        }
        Ok(scenario)
    }

    /// Checks that a unit is exactly one of an FMU (`fmu = "…"`) or a unit of another kind (one
    /// `[units.NAME.KIND]` table), and that FMU-only keys are not given to another kind. Which
    /// kinds exist is known when the scenario is loaded ([`crate::simulation::load_with`]).
    fn check_unit_kind(&self, name: &str, unit: &UnitFile) -> Result<(), ScenarioError> {
        for (key, value) in &unit.kinds {
            if !value.is_table() {
                return Err(self.error(
                    format!("units.{name}.{key}"),
                    format!("unknown field `{key}`, expected one of {UNIT_KEYS}, or a unit kind's table [units.{name}.KIND]"),
                ));
            }
        }
        let has_fmu = !unit.fmu.as_os_str().is_empty();
        let kinds = usize::from(has_fmu) + unit.kinds.len();
        if kinds > 1 {
            let tables: Vec<String> = unit.kinds.keys().map(|k| format!("`{k}`")).collect();
            return Err(self.error(
                format!("units.{name}"),
                format!("unknown field {} next to the others: give either `fmu = \"…\"` (an FMU) or one table [units.NAME.KIND] of another unit kind (a remote unit), not both", tables.join(", ")),
            ));
        }
        if kinds == 0 {
            return Err(self.error(
                format!("units.{name}"),
                "missing `fmu = \"path.fmu\"` (or a table [units.NAME.KIND] of another unit kind for a remote unit)",
            ));
        }
        if !has_fmu && unit.instance.is_some() {
            return Err(self.error(
                format!("units.{name}.instance"),
                "a remote unit has no FMU instance name (remove `instance`)",
            ));
        }
        if !has_fmu && unit.input.is_some() {
            return Err(self.error(
                format!("units.{name}.input"),
                "an input file drives an FMU unit's inputs; a remote unit's inputs come from its connections",
            ));
        }
        if !has_fmu && (unit.logging || !unit.log_categories.is_empty()) {
            return Err(self.error(
                format!("units.{name}.logging"),
                "`logging` is for FMU units; a remote unit's link is reported at the end of the run",
            ));
        }
        Ok(())
    }

    /// The kind table `[units.NAME.<table>]` of unit `name`, parsed as `T`; errors name the table.
    pub fn unit_table<T: serde::de::DeserializeOwned>(
        &self,
        name: &str,
        unit: &UnitFile,
        table: &str,
    ) -> Result<T, ScenarioError> {
        let key = format!("units.{name}.{table}");
        let value = unit
            .kinds
            .get(table)
            .ok_or_else(|| self.error(&key, format!("missing [{key}]")))?;
        T::deserialize(value.clone())
            .map_err(|e| self.error(&key, e.to_string().trim_end().replace('\n', "\n    ")))
    }

    /// The unit kind table of a unit that is not an FMU: its key (`udp`, `dcp`, …).
    pub fn kind_of(unit: &UnitFile) -> Option<&str> {
        unit.kinds.keys().next().map(String::as_str)
    }

    /// The FMU path of a unit, resolved against the scenario file's directory.
    pub fn fmu_path(&self, unit: &UnitFile) -> PathBuf {
        self.relative_path(&unit.fmu)
    }

    /// How the scenario's FMUs load (`fmu-master run`, campaigns alike): `strict = true` refuses every
    /// broken rule of a model description, not only those that stop a co-simulation.
    pub fn load_options(&self) -> crate::fmu::LoadOptions {
        crate::fmu::LoadOptions {
            strict: self.file.strict,
            ..Default::default()
        }
    }

    /// A path the scenario names (an FMU, an input file), resolved against the file's directory.
    pub fn relative_path(&self, path: &Path) -> PathBuf {
        if path.is_absolute() {
            path.to_owned()
        } else {
            self.path.parent().unwrap_or(Path::new(".")).join(path)
        }
    }

    /// A duration in milliseconds at `key` of a unit kind's table (`timeout = 1000`): `default` when
    /// absent; 0 and more than an hour are refused (a typo, not a wish).
    pub fn milliseconds(
        &self,
        key: impl Into<String>,
        value: Option<u64>,
        default: u64,
    ) -> Result<std::time::Duration, ScenarioError> {
        match value.unwrap_or(default) {
            0 => Err(self.error(key, "must be at least 1 ms")),
            v if v > 3_600_000 => Err(self.error(key, "must be at most one hour")),
            v => Ok(std::time::Duration::from_millis(v)),
        }
    }

    /// An error at `key` of this scenario file.
    pub fn error(&self, key: impl Into<String>, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            file: self.path.clone(),
            key: key.into(),
            message: message.into(),
        }
    }
}
