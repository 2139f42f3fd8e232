//! The FMI 2.0 rules a modelDescription must obey beyond the XSD, checked on the Rust types.
//!
//! Section numbers are those of the FMI 2.0.x standard document ("Functional Mock-up Interface for
//! Model Exchange and Co-Simulation", version 2.0.x): §2.2.1 root element, §2.2.2 UnitDefinitions,
//! §2.2.3 TypeDefinitions, §2.2.4 LogCategories, §2.2.5 DefaultExperiment, §2.2.7 ModelVariables,
//! §2.2.8 ModelStructure, §2.2.9 variable naming conventions.
//!
//! Value references and aliases (§2.2.7, valueReference): a value reference is unique per base type
//! of the C API (Real, Integer/Enumeration, Boolean, String) except for *alias* variables, which
//! have identical values. So two variables with the same value reference are fine when their API
//! types differ, and are an alias set when they are the same; an alias set is reported only when
//! its members contradict each other as views of one value: different variability, different start
//! values, different units (Real) or different enumeration types. (A description or display unit
//! may differ; an alias that is an output of an input is a legal direct connection.)
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt;

use crate::lookup::BaseType;
use crate::naming::is_structured_name;
use crate::rules::{combination_reason, initial_rule, is_c_identifier};
use crate::{
    Causality, DependencyKind, Initial, ModelDescription, ScalarVariable, SimpleTypeKind, Unknown,
    VariableKind, VariableNamingConvention,
};

/// Which rule a [`Violation`] breaks (one per check, so tests and tools can match on it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Rule {
    /// §2.2.1: `fmiVersion` must be "2.0".
    FmiVersion,
    /// §2.2.1: at least one of `<ModelExchange>` and `<CoSimulation>`.
    NoInterfaceType,
    /// §2.2.1, §3.3, §4.3.1: `modelIdentifier` is the prefix of the C functions and the name of the
    /// shared library, so it must be a C identifier.
    ModelIdentifier,
    /// §3.3, §4.3.1: `canSerializeFMUstate` needs `canGetAndSetFMUstate` ("then flag
    /// canGetAndSetFMUstate must be true as well").
    Capabilities,
    /// XML 1.0 §2.2: a string holds a control character that no XML 1.0 document can carry.
    XmlCharacters,
    /// XSD: names, identifiers, units, quantities, declaredType, guid, version and generationTool
    /// are `xs:normalizedString`, which excludes tab, line feed and carriage return.
    NormalizedString,
    /// XSD: `generationDateAndTime` is an `xs:dateTime`, e.g. `2026-12-13T12:00:00Z`.
    DateTime,
    /// §2.2.2: unit names are unique.
    DuplicateUnit,
    /// §2.2.2: display unit names are unique within their unit.
    DuplicateDisplayUnit,
    /// §2.2.2: a conversion `factor` must be finite and non-zero (it is inverted), `offset` finite.
    UnitConversion,
    /// §2.2.2, §2.2.3, §2.2.7: `unit` refers to a `<Unit>`, `displayUnit` to one of its `<DisplayUnit>`s.
    UndefinedUnit,
    /// §2.2.3: SimpleType names are unique.
    DuplicateTypeName,
    /// §2.2.3: a SimpleType name differs from every ScalarVariable name.
    TypeNameIsVariableName,
    /// §2.2.3 (XSD): an enumeration has at least one item; item names and values are unique.
    EnumerationItems,
    /// §2.2.3, §2.2.7: `min <= max`, and `min <= start <= max` (with the declared type's defaults).
    Range,
    /// §2.2.4: log category names are unique.
    DuplicateLogCategory,
    /// §2.2.5: times and tolerance finite, `stopTime >= startTime`, `tolerance > 0`, `stepSize > 0`.
    DefaultExperiment,
    /// §2.2.1 (XSD): ModelVariables holds at least one ScalarVariable.
    NoVariables,
    /// §2.2.7: variable names are unique.
    DuplicateName,
    /// §2.2.9: the name is legal under the declared `variableNamingConvention`.
    VariableName,
    /// §2.2.7: same value reference and API base type, but not a consistent alias (see module doc).
    ValueReferenceConflict,
    /// §2.2.7, first table: the causality × variability combination is not allowed.
    CausalityVariability,
    /// §2.2.7: only a Real variable can be continuous.
    ContinuousNotReal,
    /// §2.2.7, second table: `initial` not allowed for this causality × variability.
    Initial,
    /// §2.2.7: a start value is required when initial is exact or approx, or causality is input.
    StartMissing,
    /// §2.2.7: no start value when initial is calculated or causality is independent.
    StartForbidden,
    /// §2.2.7: at most one independent variable, and it is Real.
    Independent,
    /// §2.2.7: `declaredType` names an existing SimpleType of the same base type.
    DeclaredType,
    /// §2.2.3, §2.2.7: an enumeration's start value is one of its type's item values.
    EnumerationStart,
    /// §2.2.7: `derivative` is the index of another, continuous Real variable.
    Derivative,
    /// §2.2.7: `canHandleMultipleSetPerTimeInstant` only for inputs.
    InputOnlyAttribute,
    /// §2.2.7: `reinit="true"` only for a continuous-time state.
    Reinit,
    /// §2.2.8: an index or dependency is not a ScalarVariable index (1..=number of variables).
    StructureIndex,
    /// §2.2.8: Outputs lists exactly the variables with causality output, each once.
    Outputs,
    /// §2.2.8: Derivatives lists Real variables with a `derivative` attribute, each once (and, for
    /// Model Exchange, all of them).
    Derivatives,
    /// §2.2.8: InitialUnknowns lists exactly the required variables, once each, by ascending index.
    InitialUnknowns,
    /// §2.2.8: dependencies are ordered by size (ascending, so without duplicates).
    DependencyOrder,
    /// §2.2.8: `dependenciesKind` needs `dependencies` of the same length; for InitialUnknowns only
    /// dependent or constant; any kind but dependent only between Real variables.
    DependenciesKind,
    /// §2.2.8: a dependency names a variable that is not a known of that list (Outputs, Derivatives:
    /// inputs, continuous states, the independent variable; InitialUnknowns: inputs, variables with
    /// initial exact, the independent variable).
    DependencyKnown,
}

/// What an importer does with a description that breaks a [`Rule`] (see [`Rule::severity`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Severity {
    /// The co-simulation would be wrong or impossible: the FMU is refused.
    Refuse,
    /// The rule is broken but a master can still run the FMU correctly: loaded, with a warning
    /// (refused only when asked to be strict).
    Warn,
}

impl Rule {
    /// How an importer treats a broken rule: refused where the master could not run the FMU right
    /// (it would call the wrong library, address the wrong variable, read a type that is not the
    /// one it is, or index past the variables), a warning where the master does not use what the
    /// rule constrains or can honour the description anyway. The one table of this split; the
    /// manual's chapter "Importing other tools' FMUs" gives each rule's reason.
    pub fn severity(self) -> Severity {
        use Rule as R;
        match self {
            // The version, the interface and the library name decide what is loaded and called.
            R::FmiVersion | R::NoInterfaceType | R::ModelIdentifier => Severity::Refuse,
            // Names address variables, declared types give an Enumeration its items and a variable
            // its base type; two types of one name make both ambiguous.
            R::DuplicateName | R::DeclaredType | R::DuplicateTypeName => Severity::Refuse,
            // The causality × variability combination decides what may be set, and when.
            R::CausalityVariability => Severity::Refuse,
            // The schedule follows ModelStructure indices: one that names no variable cannot be
            // followed.
            R::StructureIndex => Severity::Refuse,
            // Text, units and types the master only displays or checks settings against.
            R::Capabilities
            | R::XmlCharacters
            | R::NormalizedString
            | R::DateTime
            | R::DuplicateUnit
            | R::DuplicateDisplayUnit
            | R::UnitConversion
            | R::UndefinedUnit
            | R::TypeNameIsVariableName
            | R::EnumerationItems
            | R::Range
            | R::DuplicateLogCategory
            | R::DefaultExperiment
            | R::NoVariables
            | R::VariableName => Severity::Warn,
            // An alias set whose members disagree still has one value: the FMU's.
            R::ValueReferenceConflict => Severity::Warn,
            // Attribute combinations the master honours by what it does with the causality alone
            // (a continuous Integer is sampled like a discrete one; a missing start keeps the FMU's).
            R::ContinuousNotReal
            | R::Initial
            | R::StartMissing
            | R::StartForbidden
            | R::Independent
            | R::EnumerationStart
            | R::Derivative
            | R::InputOnlyAttribute
            | R::Reinit => Severity::Warn,
            // Dependency information: an output missing from Outputs, or with dependencies that are
            // not the standard's knowns, is scheduled as depending on every input (conservative).
            R::Outputs
            | R::Derivatives
            | R::InitialUnknowns
            | R::DependencyOrder
            | R::DependenciesKind
            | R::DependencyKnown => Severity::Warn,
        }
    }

    /// The rule's name in messages (`DependencyKnown`), as the enum variant reads.
    pub fn name(self) -> String {
        format!("{self:?}")
    }
}

/// One broken rule, with a message that names the element (and index) concerned.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Violation {
    pub rule: Rule,
    pub message: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl ModelDescription {
    /// Checks the rules of the FMI 2.0 standard that the XSD cannot express (see [`Rule`]).
    /// Returns every violation found, not just the first.
    pub fn validate(&self) -> Result<(), Vec<Violation>> {
        let mut c = Checker {
            md: self,
            out: Vec::new(),
        };
        c.root();
        c.units();
        c.types();
        c.log_categories();
        c.default_experiment();
        c.variables();
        c.value_references();
        c.model_structure();
        if c.out.is_empty() {
            Ok(())
        } else {
            Err(c.out)
        }
    }
}

struct Checker<'a> {
    md: &'a ModelDescription,
    out: Vec<Violation>,
}

/// Effective type-specific attributes of a variable (own value, else its declared type's).
struct Effective<'a> {
    unit: Option<&'a str>,
    display_unit: Option<&'a str>,
    min: Option<f64>,
    max: Option<f64>,
    start: Option<f64>,
}

fn xml_representable(s: &str) -> bool {
    s.chars().all(|c| {
        matches!(c, '\t' | '\n' | '\r') || (c >= ' ' && c != '\u{FFFE}' && c != '\u{FFFF}')
    })
}

/// `xs:dateTime`: `-?YYYY-MM-DDThh:mm:ss(.s+)?(Z|(+|-)hh:mm)?`, years of four or more digits, real
/// calendar dates, `24:00:00` as the end of a day.
fn is_xsd_date_time(s: &str) -> bool {
    fn digits(s: &str, n: usize) -> Option<u32> {
        (s.len() == n && s.bytes().all(|b| b.is_ascii_digit()))
            .then(|| s.parse().ok())
            .flatten()
    }
    let s = s.strip_prefix('-').unwrap_or(s);
    let Some((date, time)) = s.split_once('T') else {
        return false;
    };
    let mut d = date.rsplitn(3, '-');
    let (Some(day), Some(month), Some(year)) = (d.next(), d.next(), d.next()) else {
        return false;
    };
    let year_ok = year.len() >= 4
        && year.bytes().all(|b| b.is_ascii_digit())
        && !(year.len() > 4 && year.starts_with('0'));
    let (Some(day), Some(month), Some(y)) =
        (digits(day, 2), digits(month, 2), year.parse::<u64>().ok())
    else {
        return false;
    };
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let month_days = [
        31,
        if leap { 29 } else { 28 },
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ];
    if !year_ok || !(1..=12).contains(&month) || day == 0 || day > month_days[month as usize - 1] {
        return false;
    }
    let (clock, zone) = match time.find(['Z', '+', '-']) {
        Some(i) => time.split_at(i),
        None => (time, ""),
    };
    let zone_ok = match zone {
        "" | "Z" => true,
        z => {
            let (h, m) = (
                z.get(1..3).and_then(|h| digits(h, 2)),
                z.get(4..6).and_then(|m| digits(m, 2)),
            );
            z.len() == 6
                && &z[3..4] == ":"
                && matches!((h, m), (Some(h), Some(m)) if (h < 14 && m < 60) || (h == 14 && m == 0))
        }
    };
    let (hms, fraction) = match clock.split_once('.') {
        Some((hms, f)) => (hms, Some(f)),
        None => (clock, None),
    };
    let fraction_ok =
        fraction.is_none_or(|f| !f.is_empty() && f.bytes().all(|b| b.is_ascii_digit()));
    let parts: Vec<Option<u32>> = hms.split(':').map(|p| digits(p, 2)).collect();
    let clock_ok = match parts.as_slice() {
        [Some(h), Some(m), Some(s)] => {
            (*h < 24 && *m < 60 && *s < 60)
                || (*h == 24
                    && *m == 0
                    && *s == 0
                    && fraction.is_none_or(|f| f.bytes().all(|b| b == b'0')))
        }
        _ => false,
    };
    zone_ok && fraction_ok && clock_ok
}

impl<'a> Checker<'a> {
    fn report(&mut self, rule: Rule, message: impl Into<String>) {
        self.out.push(Violation {
            rule,
            message: message.into(),
        });
    }

    /// "variable 'x' (index 3)".
    fn var(&self, i: usize) -> String {
        format!(
            "variable '{}' (index {})",
            self.md.model_variables[i].name,
            i + 1
        )
    }

    fn text(&mut self, what: &str, s: &str) {
        if !xml_representable(s) {
            self.report(
                Rule::XmlCharacters,
                format!("{what} {s:?} contains a character XML 1.0 cannot represent"),
            );
        }
    }

    fn normalized(&mut self, what: &str, s: &str) {
        if s.contains(['\t', '\n', '\r']) {
            self.report(
                Rule::NormalizedString,
                format!("{what} {s:?} contains a tab or line break, which an xs:normalizedString cannot hold"),
            );
        }
    }

    fn opt_normalized(&mut self, what: &str, s: Option<&str>) {
        if let Some(s) = s {
            self.normalized(what, s);
        }
    }

    fn opt_text(&mut self, what: &str, s: &Option<String>) {
        if let Some(s) = s {
            self.text(what, s);
        }
    }

    fn root(&mut self) {
        let md = self.md;
        if md.fmi_version != "2.0" {
            self.report(
                Rule::FmiVersion,
                format!("fmiVersion is '{}', must be '2.0'", md.fmi_version),
            );
        }
        if md.model_exchange.is_none() && md.co_simulation.is_none() {
            self.report(
                Rule::NoInterfaceType,
                "neither <ModelExchange> nor <CoSimulation> is present",
            );
        }
        let ids = [
            (
                "ModelExchange",
                md.model_exchange.as_ref().map(|m| &m.model_identifier),
            ),
            (
                "CoSimulation",
                md.co_simulation.as_ref().map(|c| &c.model_identifier),
            ),
        ];
        for (element, id) in ids {
            if let Some(id) = id.filter(|id| !is_c_identifier(id)) {
                self.report(
                    Rule::ModelIdentifier,
                    format!("{element} modelIdentifier '{id}' is not a C identifier ([A-Za-z_][A-Za-z0-9_]*)"),
                );
            }
        }
        let flags = [
            (
                "ModelExchange",
                md.model_exchange
                    .as_ref()
                    .map(|m| (m.can_serialize_fmu_state, m.can_get_and_set_fmu_state)),
            ),
            (
                "CoSimulation",
                md.co_simulation
                    .as_ref()
                    .map(|c| (c.can_serialize_fmu_state, c.can_get_and_set_fmu_state)),
            ),
        ];
        for (element, flags) in flags {
            if flags == Some((true, false)) {
                self.report(
                    Rule::Capabilities,
                    format!("{element}: canSerializeFMUstate is true, so canGetAndSetFMUstate must be true as well"),
                );
            }
        }
        self.text("modelName", &md.model_name);
        self.text("guid", &md.guid);
        self.normalized("guid", &md.guid);
        for (what, s) in [
            ("version", &md.version),
            ("generationTool", &md.generation_tool),
        ] {
            if let Some(s) = s {
                self.normalized(what, s);
            }
        }
        if let Some(t) = &md.generation_date_and_time {
            if !is_xsd_date_time(t) {
                self.report(
                    Rule::DateTime,
                    format!("generationDateAndTime '{t}' is not an xs:dateTime (YYYY-MM-DDThh:mm:ss[.s][Z|±hh:mm])"),
                );
            }
        }
        for (what, s) in [
            ("description", &md.description),
            ("author", &md.author),
            ("version", &md.version),
            ("copyright", &md.copyright),
            ("license", &md.license),
            ("generationTool", &md.generation_tool),
            ("generationDateAndTime", &md.generation_date_and_time),
        ] {
            self.opt_text(what, s);
        }
    }

    fn conversion(&mut self, what: &str, factor: f64, offset: f64) {
        if !factor.is_finite() || factor == 0.0 || !offset.is_finite() {
            self.report(
                Rule::UnitConversion,
                format!(
                    "{what}: factor {factor} must be finite and non-zero, offset {offset} finite"
                ),
            );
        }
    }

    fn units(&mut self) {
        let mut seen = BTreeSet::new();
        for u in &self.md.unit_definitions {
            self.text("Unit name", &u.name);
            self.normalized("Unit name", &u.name);
            if !seen.insert(u.name.as_str()) {
                self.report(
                    Rule::DuplicateUnit,
                    format!("Unit '{}' is defined more than once", u.name),
                );
            }
            if let Some(b) = &u.base_unit {
                self.conversion(&format!("Unit '{}' BaseUnit", u.name), b.factor, b.offset);
            }
            let mut display = BTreeSet::new();
            for d in &u.display_units {
                self.text("DisplayUnit name", &d.name);
                self.normalized("DisplayUnit name", &d.name);
                if !display.insert(d.name.as_str()) {
                    self.report(
                        Rule::DuplicateDisplayUnit,
                        format!(
                            "Unit '{}': DisplayUnit '{}' is defined more than once",
                            u.name, d.name
                        ),
                    );
                }
                self.conversion(
                    &format!("Unit '{}' DisplayUnit '{}'", u.name, d.name),
                    d.factor,
                    d.offset,
                );
            }
        }
    }

    /// `unit` must be defined, `display_unit` must be one of its display units.
    fn unit_refs(&mut self, what: &str, unit: Option<&str>, display_unit: Option<&str>) {
        let defined = unit.and_then(|u| self.md.unit(u));
        if let (Some(u), None) = (unit, defined) {
            self.report(
                Rule::UndefinedUnit,
                format!("{what}: unit '{u}' is not defined in UnitDefinitions"),
            );
        }
        if let Some(d) = display_unit {
            match (unit, defined) {
                (None, _) => self.report(
                    Rule::UndefinedUnit,
                    format!("{what}: displayUnit '{d}' without a unit"),
                ),
                (Some(u), Some(def)) if !def.display_units.iter().any(|x| x.name == d) => self
                    .report(
                        Rule::UndefinedUnit,
                        format!("{what}: displayUnit '{d}' is not a DisplayUnit of unit '{u}'"),
                    ),
                _ => {}
            }
        }
    }

    fn range<T: PartialOrd + fmt::Display + Copy>(
        &mut self,
        what: &str,
        min: Option<T>,
        max: Option<T>,
        start: Option<T>,
    ) {
        if let (Some(lo), Some(hi)) = (min, max) {
            if lo > hi {
                self.report(Rule::Range, format!("{what}: min {lo} > max {hi}"));
            }
        }
        if let Some(s) = start {
            if min.is_some_and(|lo| s < lo) || max.is_some_and(|hi| s > hi) {
                let show = |x: Option<T>| x.map_or("-".to_string(), |x| x.to_string());
                self.report(
                    Rule::Range,
                    format!(
                        "{what}: start {s} is outside [min {}, max {}]",
                        show(min),
                        show(max)
                    ),
                );
            }
        }
    }

    fn types(&mut self) {
        let md = self.md;
        let variable_names: BTreeSet<&str> =
            md.model_variables.iter().map(|v| v.name.as_str()).collect();
        let mut seen = BTreeSet::new();
        for t in &md.type_definitions {
            let what = format!("SimpleType '{}'", t.name);
            self.text("SimpleType name", &t.name);
            self.normalized("SimpleType name", &t.name);
            let (quantity, unit, display_unit) = match &t.kind {
                SimpleTypeKind::Real {
                    quantity,
                    unit,
                    display_unit,
                    ..
                } => (
                    quantity.as_deref(),
                    unit.as_deref(),
                    display_unit.as_deref(),
                ),
                SimpleTypeKind::Integer { quantity, .. }
                | SimpleTypeKind::Enumeration { quantity, .. } => (quantity.as_deref(), None, None),
                SimpleTypeKind::Boolean | SimpleTypeKind::String => (None, None, None),
            };
            self.opt_normalized(&format!("{what}: quantity"), quantity);
            self.opt_normalized(&format!("{what}: unit"), unit);
            self.opt_normalized(&format!("{what}: displayUnit"), display_unit);
            self.opt_text("SimpleType description", &t.description);
            if !seen.insert(t.name.as_str()) {
                self.report(
                    Rule::DuplicateTypeName,
                    format!("{what} is defined more than once"),
                );
            }
            if variable_names.contains(t.name.as_str()) {
                self.report(
                    Rule::TypeNameIsVariableName,
                    format!("{what} has the name of a ScalarVariable"),
                );
            }
            match &t.kind {
                SimpleTypeKind::Real {
                    unit,
                    display_unit,
                    min,
                    max,
                    ..
                } => {
                    self.unit_refs(&what, unit.as_deref(), display_unit.as_deref());
                    self.range(&what, *min, *max, None);
                }
                SimpleTypeKind::Integer { min, max, .. } => self.range(&what, *min, *max, None),
                SimpleTypeKind::Boolean | SimpleTypeKind::String => {}
                SimpleTypeKind::Enumeration { items, .. } => {
                    if items.is_empty() {
                        self.report(
                            Rule::EnumerationItems,
                            format!("{what}: an enumeration needs at least one Item"),
                        );
                    }
                    let mut names = BTreeSet::new();
                    let mut values = BTreeSet::new();
                    for item in items {
                        self.text("Item name", &item.name);
                        self.normalized(&format!("{what}: Item name"), &item.name);
                        if !names.insert(item.name.as_str()) {
                            self.report(
                                Rule::EnumerationItems,
                                format!("{what}: Item name '{}' is not unique", item.name),
                            );
                        }
                        if !values.insert(item.value) {
                            self.report(
                                Rule::EnumerationItems,
                                format!("{what}: Item value {} is not unique", item.value),
                            );
                        }
                    }
                }
            }
        }
    }

    fn log_categories(&mut self) {
        let mut seen = BTreeSet::new();
        for c in &self.md.log_categories {
            self.text("Category name", &c.name);
            self.normalized("Category name", &c.name);
            self.opt_text("Category description", &c.description);
            if !seen.insert(c.name.as_str()) {
                self.report(
                    Rule::DuplicateLogCategory,
                    format!("log category '{}' is defined more than once", c.name),
                );
            }
        }
    }

    fn default_experiment(&mut self) {
        let Some(de) = &self.md.default_experiment else {
            return;
        };
        for (name, value) in [
            ("startTime", de.start_time),
            ("stopTime", de.stop_time),
            ("tolerance", de.tolerance),
            ("stepSize", de.step_size),
        ] {
            if value.is_some_and(|x| !x.is_finite()) {
                self.report(
                    Rule::DefaultExperiment,
                    format!("DefaultExperiment {name} must be finite"),
                );
            }
        }
        if let (Some(start), Some(stop)) = (de.start_time, de.stop_time) {
            if stop < start {
                self.report(
                    Rule::DefaultExperiment,
                    format!("DefaultExperiment stopTime {stop} < startTime {start}"),
                );
            }
        }
        if de.tolerance.is_some_and(|t| t <= 0.0) {
            self.report(
                Rule::DefaultExperiment,
                "DefaultExperiment tolerance must be > 0",
            );
        }
        if de.step_size.is_some_and(|h| h <= 0.0) {
            self.report(
                Rule::DefaultExperiment,
                "DefaultExperiment stepSize must be > 0",
            );
        }
    }

    fn effective(&self, v: &'a ScalarVariable) -> Effective<'a> {
        let declared = v
            .declared_type()
            .and_then(|t| self.md.simple_type(t))
            .map(|t| &t.kind);
        match (&v.kind, declared) {
            (VariableKind::Real(r), d) => {
                let (tu, td, tmin, tmax) = match d {
                    Some(SimpleTypeKind::Real {
                        unit,
                        display_unit,
                        min,
                        max,
                        ..
                    }) => (unit.as_deref(), display_unit.as_deref(), *min, *max),
                    _ => (None, None, None, None),
                };
                Effective {
                    unit: r.unit.as_deref().or(tu),
                    display_unit: r.display_unit.as_deref().or(td),
                    min: r.min.or(tmin),
                    max: r.max.or(tmax),
                    start: r.start,
                }
            }
            _ => Effective {
                unit: None,
                display_unit: None,
                min: None,
                max: None,
                start: None,
            },
        }
    }

    fn variables(&mut self) {
        let md = self.md;
        if md.model_variables.is_empty() {
            self.report(Rule::NoVariables, "ModelVariables holds no ScalarVariable");
        }
        let mut names: HashMap<&str, usize> = HashMap::new();
        let mut independent: Option<usize> = None;
        let states: BTreeSet<u32> = md
            .model_variables
            .iter()
            .filter_map(|v| match &v.kind {
                VariableKind::Real(r) => r.derivative,
                _ => None,
            })
            .collect();
        for (i, v) in md.model_variables.iter().enumerate() {
            let who = self.var(i);
            self.variable_name(i, v, &mut names);
            self.opt_text(&format!("{who}: description"), &v.description);
            if let VariableKind::String { start: Some(s), .. } = &v.kind {
                self.text(&format!("{who}: start"), s);
            }

            let rule = initial_rule(v.causality, v.variability);
            if rule.is_none() {
                self.report(
                    Rule::CausalityVariability,
                    format!(
                        "{who}: causality {} with variability {} is not allowed ({})",
                        v.causality,
                        v.variability,
                        combination_reason(v.causality, v.variability)
                    ),
                );
            }
            if v.variability == crate::Variability::Continuous && v.base_type() != BaseType::Real {
                self.report(
                    Rule::ContinuousNotReal,
                    format!(
                        "{who}: a {} variable cannot be continuous (only Real can)",
                        v.base_type()
                    ),
                );
            }
            if let (Some(rule), Some(initial)) = (rule, v.initial) {
                if !rule.allowed.contains(&initial) {
                    let allowed: Vec<&str> = rule.allowed.iter().map(|i| i.as_str()).collect();
                    let allowed = if allowed.is_empty() {
                        "initial must not be given".to_string()
                    } else {
                        format!("allowed: {}", allowed.join(", "))
                    };
                    self.report(
                        Rule::Initial,
                        format!(
                            "{who}: initial {initial} is not allowed for causality {} with variability {} ({allowed})",
                            v.causality, v.variability
                        ),
                    );
                }
            }
            let effective_initial = v.effective_initial();
            let start_required =
                matches!(effective_initial, Some(Initial::Exact | Initial::Approx))
                    || v.causality == Causality::Input;
            let start_forbidden = effective_initial == Some(Initial::Calculated)
                || v.causality == Causality::Independent;
            if start_required && !v.has_start() {
                let why = match effective_initial {
                    Some(i) if v.causality != Causality::Input => format!("initial is {i}"),
                    _ => "causality is input".to_string(),
                };
                self.report(
                    Rule::StartMissing,
                    format!("{who}: a start value is required ({why})"),
                );
            } else if start_forbidden && v.has_start() {
                let why = if v.causality == Causality::Independent {
                    "causality is independent".to_string()
                } else {
                    "initial is calculated".to_string()
                };
                self.report(
                    Rule::StartForbidden,
                    format!("{who}: a start value is not allowed ({why})"),
                );
            }
            if v.causality == Causality::Independent {
                if let Some(first) = independent {
                    self.report(
                        Rule::Independent,
                        format!(
                            "{who}: a second independent variable (the first is {})",
                            self.var(first)
                        ),
                    );
                } else {
                    independent = Some(i);
                }
                if v.base_type() != BaseType::Real {
                    self.report(
                        Rule::Independent,
                        format!("{who}: the independent variable must be Real"),
                    );
                }
            }
            self.opt_normalized(&format!("{who}: declaredType"), v.declared_type());
            let (quantity, unit, display_unit) = match &v.kind {
                VariableKind::Real(r) => (
                    r.quantity.as_deref(),
                    r.unit.as_deref(),
                    r.display_unit.as_deref(),
                ),
                VariableKind::Integer(x) => (x.quantity.as_deref(), None, None),
                VariableKind::Enumeration(e) => (e.quantity.as_deref(), None, None),
                VariableKind::Boolean { .. } | VariableKind::String { .. } => (None, None, None),
            };
            self.opt_normalized(&format!("{who}: quantity"), quantity);
            self.opt_normalized(&format!("{who}: unit"), unit);
            self.opt_normalized(&format!("{who}: displayUnit"), display_unit);
            self.declared_type(i, v);
            self.type_attributes(i, v, &states);
            if v.can_handle_multiple_set_per_time_instant.is_some()
                && v.causality != Causality::Input
            {
                self.report(
                    Rule::InputOnlyAttribute,
                    format!("{who}: canHandleMultipleSetPerTimeInstant is only for inputs"),
                );
            }
        }
    }

    fn variable_name<'m>(
        &mut self,
        i: usize,
        v: &'m ScalarVariable,
        names: &mut HashMap<&'m str, usize>,
    ) {
        let who = self.var(i);
        self.text("variable name", &v.name);
        if let Some(&first) = names.get(v.name.as_str()) {
            self.report(
                Rule::DuplicateName,
                format!("{who}: the name is already used by index {}", first + 1),
            );
        } else {
            names.insert(&v.name, i);
        }
        let legal = match self.md.variable_naming_convention {
            VariableNamingConvention::Flat => {
                !v.name.is_empty() && !v.name.contains(['\r', '\n', '\t'])
            }
            VariableNamingConvention::Structured => is_structured_name(&v.name),
        };
        if !legal {
            let convention = match self.md.variable_naming_convention {
                VariableNamingConvention::Flat => "flat (non-empty, no CR, LF or TAB)",
                VariableNamingConvention::Structured => "structured",
            };
            self.report(
                Rule::VariableName,
                format!("{who}: not a legal name for the {convention} naming convention"),
            );
        }
    }

    fn declared_type(&mut self, i: usize, v: &ScalarVariable) {
        let Some(name) = v.declared_type() else {
            return;
        };
        let who = self.var(i);
        let Some(t) = self.md.simple_type(name) else {
            self.report(
                Rule::DeclaredType,
                format!("{who}: declaredType '{name}' is not defined in TypeDefinitions"),
            );
            return;
        };
        let type_base = match t.kind {
            SimpleTypeKind::Real { .. } => BaseType::Real,
            SimpleTypeKind::Integer { .. } => BaseType::Integer,
            SimpleTypeKind::Boolean => BaseType::Boolean,
            SimpleTypeKind::String => BaseType::String,
            SimpleTypeKind::Enumeration { .. } => BaseType::Enumeration,
        };
        if type_base != v.base_type() {
            self.report(
                Rule::DeclaredType,
                format!(
                    "{who}: declaredType '{name}' is a {type_base} type, but the variable is {}",
                    v.base_type()
                ),
            );
        }
    }

    fn type_attributes(&mut self, i: usize, v: &'a ScalarVariable, states: &BTreeSet<u32>) {
        let who = self.var(i);
        match &v.kind {
            VariableKind::Real(r) => {
                let eff = self.effective(v);
                // Own unit attributes are checked here; inherited ones with the SimpleType.
                if r.unit.is_some() || r.display_unit.is_some() {
                    self.unit_refs(
                        &who,
                        eff.unit,
                        r.display_unit.as_deref().or(eff.display_unit),
                    );
                }
                self.range(&who, eff.min, eff.max, eff.start);
                if let Some(d) = r.derivative {
                    match self.md.variable_by_index(d) {
                        None => self.report(
                            Rule::Derivative,
                            format!("{who}: derivative {d} is not a ScalarVariable index (1..={})", self.md.model_variables.len()),
                        ),
                        Some(_) if d as usize == i + 1 => {
                            self.report(Rule::Derivative, format!("{who}: derivative refers to the variable itself"))
                        }
                        Some(s) if s.base_type() != BaseType::Real || s.variability != crate::Variability::Continuous => {
                            self.report(
                                Rule::Derivative,
                                format!("{who}: derivative {d} refers to '{}', which is not a continuous Real", s.name),
                            )
                        }
                        Some(_) => {}
                    }
                    if v.variability != crate::Variability::Continuous {
                        self.report(
                            Rule::Derivative,
                            format!("{who}: a state derivative must be continuous"),
                        );
                    }
                }
                if r.reinit == Some(true) && !states.contains(&(i as u32 + 1)) {
                    self.report(
                        Rule::Reinit,
                        format!("{who}: reinit is only for continuous-time states"),
                    );
                }
            }
            VariableKind::Integer(x) => {
                let (tmin, tmax) = match v
                    .declared_type()
                    .and_then(|t| self.md.simple_type(t))
                    .map(|t| &t.kind)
                {
                    Some(SimpleTypeKind::Integer { min, max, .. }) => (*min, *max),
                    _ => (None, None),
                };
                self.range(&who, x.min.or(tmin), x.max.or(tmax), x.start);
            }
            VariableKind::Enumeration(e) => {
                self.range(&who, e.min, e.max, e.start);
                if let (Some(start), Some(SimpleTypeKind::Enumeration { items, .. })) = (
                    e.start,
                    self.md.simple_type(&e.declared_type).map(|t| &t.kind),
                ) {
                    if !items.iter().any(|it| it.value == start) {
                        let values: Vec<String> =
                            items.iter().map(|it| it.value.to_string()).collect();
                        self.report(
                            Rule::EnumerationStart,
                            format!(
                                "{who}: start {start} is not a value of enumeration '{}' ({})",
                                e.declared_type,
                                values.join(", ")
                            ),
                        );
                    }
                }
            }
            VariableKind::Boolean { .. } | VariableKind::String { .. } => {}
        }
    }

    fn start_text(v: &ScalarVariable) -> Option<String> {
        match &v.kind {
            VariableKind::Real(r) => r.start.map(crate::format_real),
            VariableKind::Integer(x) => x.start.map(|s| s.to_string()),
            VariableKind::Boolean { start, .. } => start.map(|s| s.to_string()),
            VariableKind::String { start, .. } => start.clone(),
            VariableKind::Enumeration(e) => e.start.map(|s| s.to_string()),
        }
    }

    fn value_references(&mut self) {
        let md = self.md;
        let mut sets: BTreeMap<(u8, u32), Vec<usize>> = BTreeMap::new();
        for (i, v) in md.model_variables.iter().enumerate() {
            let space = v.base_type().api_type() as u8;
            sets.entry((space, v.value_reference)).or_default().push(i);
        }
        for members in sets.values().filter(|m| m.len() > 1) {
            let first = members[0];
            let a = &md.model_variables[first];
            for &j in &members[1..] {
                let b = &md.model_variables[j];
                let mut conflicts = Vec::new();
                if a.variability != b.variability {
                    conflicts.push(format!(
                        "variability {} vs {}",
                        a.variability, b.variability
                    ));
                }
                if let (Some(sa), Some(sb)) = (Self::start_text(a), Self::start_text(b)) {
                    if sa != sb {
                        conflicts.push(format!("start {sa} vs {sb}"));
                    }
                }
                if a.base_type() == BaseType::Real && md.unit_of(a) != md.unit_of(b) {
                    conflicts.push(format!(
                        "unit {} vs {}",
                        md.unit_of(a).unwrap_or("(none)"),
                        md.unit_of(b).unwrap_or("(none)")
                    ));
                }
                if let (VariableKind::Enumeration(ea), VariableKind::Enumeration(eb)) =
                    (&a.kind, &b.kind)
                {
                    if ea.declared_type != eb.declared_type {
                        conflicts.push(format!(
                            "enumeration type {} vs {}",
                            ea.declared_type, eb.declared_type
                        ));
                    }
                }
                if !conflicts.is_empty() {
                    self.report(
                        Rule::ValueReferenceConflict,
                        format!(
                            "{} and {} share {} value reference {}, so they are aliases of one value, but differ: {}",
                            self.var(first),
                            self.var(j),
                            a.base_type().api_type(),
                            a.value_reference,
                            conflicts.join("; ")
                        ),
                    );
                }
            }
        }
    }

    fn model_structure(&mut self) {
        let md = self.md;
        let ms = &md.model_structure;
        let n = md.model_variables.len();
        let in_range = |i: u32| i >= 1 && (i as usize) <= n;

        // Continuous states: the variables the listed derivatives are derivatives of.
        let states: BTreeSet<u32> = ms
            .derivatives
            .iter()
            .filter_map(|u| match &md.variable_by_index(u.index)?.kind {
                VariableKind::Real(r) => r.derivative,
                _ => None,
            })
            .collect();
        let is_input_or_time = |i: u32| {
            md.variable_by_index(i)
                .is_some_and(|v| matches!(v.causality, Causality::Input | Causality::Independent))
        };
        let step_known = |i: u32| is_input_or_time(i) || states.contains(&i);
        let initial_known = |i: u32| {
            is_input_or_time(i)
                || md
                    .variable_by_index(i)
                    .is_some_and(|v| v.effective_initial() == Some(Initial::Exact))
        };

        for (list, unknowns, rule) in [
            ("Outputs", &ms.outputs, Rule::Outputs),
            ("Derivatives", &ms.derivatives, Rule::Derivatives),
            (
                "InitialUnknowns",
                &ms.initial_unknowns,
                Rule::InitialUnknowns,
            ),
        ] {
            let mut seen = BTreeSet::new();
            for (k, u) in unknowns.iter().enumerate() {
                let at = format!(
                    "ModelStructure/{list} Unknown #{} (index {})",
                    k + 1,
                    u.index
                );
                if !in_range(u.index) {
                    self.report(
                        Rule::StructureIndex,
                        format!("{at}: index is not a ScalarVariable index (1..={n})"),
                    );
                    continue;
                }
                if !seen.insert(u.index) {
                    self.report(
                        rule,
                        format!(
                            "{at}: {} is listed more than once",
                            self.var(u.index as usize - 1)
                        ),
                    );
                }
                let known: &dyn Fn(u32) -> bool = if list == "InitialUnknowns" {
                    &initial_known
                } else {
                    &step_known
                };
                self.dependencies(&at, list, u, known);
            }
        }

        // Outputs: exactly the outputs.
        for u in ms.outputs.iter().filter(|u| in_range(u.index)) {
            let i = u.index as usize - 1;
            if md.model_variables[i].causality != Causality::Output {
                self.report(
                    Rule::Outputs,
                    format!(
                        "ModelStructure/Outputs lists {}, whose causality is {}",
                        self.var(i),
                        md.model_variables[i].causality
                    ),
                );
            }
        }
        let listed: BTreeSet<u32> = ms.outputs.iter().map(|u| u.index).collect();
        for (index, _) in md.variables_with_causality(Causality::Output) {
            if !listed.contains(&index) {
                self.report(
                    Rule::Outputs,
                    format!(
                        "{} has causality output but is not listed in ModelStructure/Outputs",
                        self.var(index as usize - 1)
                    ),
                );
            }
        }

        // Derivatives: Real variables with a derivative attribute (all of them for Model Exchange).
        for u in ms.derivatives.iter().filter(|u| in_range(u.index)) {
            let v = &md.model_variables[u.index as usize - 1];
            if !matches!(&v.kind, VariableKind::Real(r) if r.derivative.is_some()) {
                self.report(
                    Rule::Derivatives,
                    format!(
                        "ModelStructure/Derivatives lists {}, which has no derivative attribute",
                        self.var(u.index as usize - 1)
                    ),
                );
            }
        }
        if md.model_exchange.is_some() {
            let listed: BTreeSet<u32> = ms.derivatives.iter().map(|u| u.index).collect();
            for (i, v) in md.model_variables.iter().enumerate() {
                if matches!(&v.kind, VariableKind::Real(r) if r.derivative.is_some())
                    && !listed.contains(&(i as u32 + 1))
                {
                    self.report(
                        Rule::Derivatives,
                        format!("{} is a state derivative but not listed in ModelStructure/Derivatives (required for Model Exchange)", self.var(i)),
                    );
                }
            }
        }

        self.initial_unknowns();
    }

    fn initial_unknowns(&mut self) {
        let md = self.md;
        let ms = &md.model_structure;
        let not_exact = |v: &ScalarVariable| {
            matches!(
                v.effective_initial(),
                Some(Initial::Approx | Initial::Calculated)
            )
        };
        let mut expected: BTreeMap<u32, &str> = BTreeMap::new();
        for (i, v) in (1u32..).zip(&md.model_variables) {
            if v.causality == Causality::Output && not_exact(v) {
                expected.insert(i, "an output with initial approx or calculated");
            }
            if v.causality == Causality::CalculatedParameter {
                expected.insert(i, "a calculatedParameter");
            }
        }
        for u in &ms.derivatives {
            let candidates = [
                (Some(u.index), "a state derivative"),
                (self.derivative_of(u.index), "a continuous state"),
            ];
            for (i, what) in candidates {
                if let Some(i) = i.filter(|&i| md.variable_by_index(i).is_some_and(not_exact)) {
                    expected.entry(i).or_insert(what);
                }
            }
        }
        let listed: BTreeSet<u32> = ms.initial_unknowns.iter().map(|u| u.index).collect();
        for (&i, why) in &expected {
            if !listed.contains(&i) {
                self.report(
                    Rule::InitialUnknowns,
                    format!(
                        "{} must be listed in ModelStructure/InitialUnknowns ({why}, initial {})",
                        self.var(i as usize - 1),
                        md.model_variables[i as usize - 1]
                            .effective_initial()
                            .map_or("-", |x| x.as_str())
                    ),
                );
            }
        }
        for &i in &listed {
            if md.variable_by_index(i).is_some() && !expected.contains_key(&i) {
                self.report(
                    Rule::InitialUnknowns,
                    format!(
                        "ModelStructure/InitialUnknowns lists {}, which is not an initial unknown (only outputs and states/derivatives with initial approx or calculated, and calculatedParameters are)",
                        self.var(i as usize - 1)
                    ),
                );
            }
        }
        if ms
            .initial_unknowns
            .windows(2)
            .any(|w| w[0].index > w[1].index)
        {
            self.report(
                Rule::InitialUnknowns,
                "ModelStructure/InitialUnknowns must be ordered by ascending ScalarVariable index",
            );
        }
    }

    /// The index of the state whose derivative is the variable at `index`.
    fn derivative_of(&self, index: u32) -> Option<u32> {
        match &self.md.variable_by_index(index)?.kind {
            VariableKind::Real(r) => r.derivative,
            _ => None,
        }
    }

    fn dependencies(&mut self, at: &str, list: &str, u: &Unknown, known: &dyn Fn(u32) -> bool) {
        let md = self.md;
        let n = md.model_variables.len();
        match (&u.dependencies, &u.dependencies_kind) {
            (None, Some(_)) => {
                self.report(
                    Rule::DependenciesKind,
                    format!("{at}: dependenciesKind without dependencies"),
                );
            }
            (Some(d), Some(k)) if d.len() != k.len() => self.report(
                Rule::DependenciesKind,
                format!(
                    "{at}: {} dependencies but {} dependenciesKind entries",
                    d.len(),
                    k.len()
                ),
            ),
            _ => {}
        }
        let Some(deps) = &u.dependencies else { return };
        if deps.windows(2).any(|w| w[0] >= w[1]) {
            self.report(
                Rule::DependencyOrder,
                format!("{at}: dependencies must be in ascending order without duplicates"),
            );
        }
        let unknown_is_real = md
            .variable_by_index(u.index)
            .is_some_and(|v| v.base_type() == BaseType::Real);
        for (k, &d) in deps.iter().enumerate() {
            let Some(dv) = md.variable_by_index(d) else {
                self.report(
                    Rule::StructureIndex,
                    format!("{at}: dependency {d} is not a ScalarVariable index (1..={n})"),
                );
                continue;
            };
            if !known(d) {
                let knowns = if list == "InitialUnknowns" {
                    "inputs, variables with initial exact and the independent variable"
                } else {
                    "inputs, continuous states (of listed Derivatives) and the independent variable"
                };
                self.report(
                    Rule::DependencyKnown,
                    format!(
                        "{at}: depends on {} (causality {}), which is not a known here; the knowns are {knowns}",
                        self.var(d as usize - 1),
                        dv.causality
                    ),
                );
            }
            if let Some(kind) = u
                .dependencies_kind
                .as_ref()
                .and_then(|ks| ks.get(k))
                .copied()
            {
                if list == "InitialUnknowns"
                    && !matches!(kind, DependencyKind::Dependent | DependencyKind::Constant)
                {
                    self.report(
                        Rule::DependenciesKind,
                        format!("{at}: dependenciesKind {kind} is not allowed in InitialUnknowns (only dependent or constant)"),
                    );
                }
                if kind != DependencyKind::Dependent
                    && !(unknown_is_real && dv.base_type() == BaseType::Real)
                {
                    self.report(
                        Rule::DependenciesKind,
                        format!(
                            "{at}: dependenciesKind {kind} on {} is only for Real variables",
                            self.var(d as usize - 1)
                        ),
                    );
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::is_xsd_date_time;

    /// Both lists agree with libxml2's `xs:dateTime` (checked with lxml against a one-attribute schema).
    #[test]
    fn date_times() {
        for ok in [
            "2026-12-13T12:00:00Z",
            "2026-12-13T12:00:00",
            "2024-02-29T23:59:59.123+01:00",
            "-0044-03-15T00:00:00-14:00",
            "12026-01-01T00:00:00Z",
            "2026-01-01T24:00:00Z",
        ] {
            assert!(is_xsd_date_time(ok), "{ok}");
        }
        for bad in [
            "",
            "2026-12-13",
            "2026-12-13 12:00:00",
            "2026-13-01T00:00:00Z",
            "2023-02-29T00:00:00Z",
            "2026-04-31T00:00:00Z",
            "2026-1-01T00:00:00Z",
            "026-01-01T00:00:00Z",
            "02026-01-01T00:00:00Z",
            "2026-01-01T25:00:00Z",
            "2026-01-01T24:00:01Z",
            "2026-01-01T12:60:00Z",
            "2026-01-01T12:00:00.Z",
            "2026-01-01T12:00:00+1:00",
            "2026-01-01T12:00:00+15:00",
            "2026-01-01T12:00:00z",
        ] {
            assert!(!is_xsd_date_time(bad), "{bad}");
        }
    }
}
