//! Unit kinds other than an FMU of this process. A scenario unit with a table `[units.NAME.KIND]`
//! instead of `fmu = "…"` is of the kind registered under that table's key (`udp`, `dcp`, `ros2`):
//! the kind's crate parses and validates its table ([`UnitKind::declare`]) into a declared
//! interface with a model description, which the scenario core checks like an FMU's (variables,
//! causality, types, double connections, feedthrough and algebraic loops), then connects it for a run
//! ([`DeclaredUnit::connect`]). `cosim` names no kind: the program (the `fmu-master` CLI, the Python
//! package) passes the kinds it links in.

// 2 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use model_description::ModelDescription;

use crate::scenario::{Scenario, ScenarioError, UnitFile};
use crate::unit::{ExternalUnit, UnitError};

/// The times of a run, as a unit connecting for it needs them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunTimes {
    pub start_time: f64,
    pub stop_time: f64,
    /// The communication step, s.
    pub step: f64,
}

/// A kind of unit: the key of its table and how to declare a unit from it.
pub trait UnitKind: Send + Sync {
    /// The table key, `[units.NAME.<table>]`.
    fn table(&self) -> &'static str;
    /// What a unit of this kind is, for error messages ("a HILP remote unit").
    fn what(&self) -> &'static str;
    /// Validates unit `name` of `scenario`, which has this kind's table (read it with
    /// [`Scenario::unit_table`]); every error names the file and key.
    fn declare(
        &self,
        scenario: &Scenario,
        name: &str,
        unit: &UnitFile,
    ) -> Result<Box<dyn DeclaredUnit>, ScenarioError>;
}

/// A unit of some kind, validated, not yet connected.
pub trait DeclaredUnit: Send {
    /// The declared interface as an FMI 2.0 model description (see [`crate::interface`]).
    fn model_description(&self) -> &ModelDescription;
    /// Reaches the unit for a run with these times.
    fn connect(&self, times: RunTimes) -> Result<Box<dyn ExternalUnit>, UnitError>;
}

/// The unit kinds a program knows, by table key.
#[derive(Default)]
pub struct UnitKinds {
    kinds: Vec<Box<dyn UnitKind>>,
}

impl UnitKinds {
    /// No kind but FMUs.
    pub fn new() -> UnitKinds {
        UnitKinds::default()
    }

    /// Adds a kind; a later kind with the same table key replaces the earlier.
    pub fn with(mut self, kind: impl UnitKind + 'static) -> UnitKinds {
        self.kinds.retain(|k| k.table() != kind.table());
        self.kinds.push(Box::new(kind));
        self
    }

    /// The kind whose table key is `table`.
    pub fn get(&self, table: &str) -> Option<&dyn UnitKind> {
        self.kinds
            .iter()
            .find(|k| k.table() == table)
            .map(|k| k.as_ref())
    }

    /// The known table keys, for error messages: "[units.NAME.udp] (a HILP remote unit), …".
    pub fn describe(&self) -> String {
        if self.kinds.is_empty() {
            return "none: this program runs FMU units only".into();
        }
        let list: Vec<String> = self
            .kinds
            .iter()
            .map(|k| format!("[units.NAME.{}] ({})", k.table(), k.what()))
            .collect();
        list.join(", ")
    }
}
