//! An SSP system as a `cosim` scenario: components that are FMI 2.0 co-simulation FMUs, their
//! connections, parameter bindings (.ssv files and inline values, mapped by .ssm), the default
//! experiment. The scenario then goes through the master's own validation and run, so an .ssp runs
//! exactly as the TOML scenario of the same system does.
//!
//! Checked against each FMU's modelDescription.xml, every problem naming the SSD, .ssv or .ssm file,
//! line, element and attribute: a component that is not an FMU or not FMI 2.0 co-simulation, a
//! missing resource, a connector the FMU lacks or whose kind or type differs from the variable's, a
//! connection to a connector the component does not declare, an input connected twice, a value of the
//! wrong type. What the master cannot run is refused, never dropped: nested systems, signal
//! dictionaries, connections to the system's own connectors, transformations other than the identity
//! (and any unit conversion). Parameters that name no variable are ignored, as SSP 1.0 says, and
//! reported as warnings.

// 1 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::collections::{BTreeMap, HashMap};
use std::io::Read;
use std::path::{Path, PathBuf};

use cosim::scenario::{Exchange, Scenario, ScenarioFile, UnitFile};
use model_description::{Causality, ModelDescription, ScalarVariable, VariableKind};

use crate::archive::{self, UnpackedSsp, DEFAULT_SSD};
use crate::ssd::{
    Component, Connection, ConnectorKind, ConnectorType, ParameterBinding, SystemElement,
    SystemStructureDescription, FMU_TYPE, PARAMETER_MAPPING_TYPE, PARAMETER_SET_TYPE,
};
use crate::ssm::{ParameterMapping, Transformation};
use crate::ssv::{ParameterSet, ParameterValue};
use crate::SspError;

/// The annotation type under which fmu-master keeps what SSP 1.0 has no place for (the step, the
/// tolerance, the exchange order, the recorded variables). Written in the system's `ssd:Annotations`,
/// after OMSimulator's (which rejects any element but System, Units, Enumerations and DefaultExperiment
/// directly under the root); read there, in DefaultExperiment's, and at the root, where archives
/// written by earlier versions have it (valid SSP 1.0, so those archives keep running unchanged).
pub const COSIM_ANNOTATION: &str = "org.auv-fmu.cosim";
/// Its XML namespace.
pub const NS_COSIM: &str = "urn:auv-fmu:cosim";
pub use crate::oms::{NS_OMS, OMS_ANNOTATION};

/// Choices made when importing.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// A parameter set in the archive (`resources/paper-abstsmc.ssv`) to bind at the system level
    /// instead of the system's own bindings (as fmpy.ssp's `parameter_set`).
    pub parameter_set: Option<String>,
}

/// An imported system: the scenario (its `path` is the .ssd) and the unpacked archive it refers to.
pub struct Imported {
    pub scenario: Scenario,
    /// Parameters that name no variable (ignored, as SSP 1.0 says).
    pub warnings: Vec<String>,
    _unpacked: Option<UnpackedSsp>,
}

/// Whether `path` names an SSP system this module imports (an .ssp archive or an unpacked .ssd) rather
/// than, say, a TOML scenario: by its extension, in any case.
pub fn is_system(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ssp") || e.eq_ignore_ascii_case("ssd"))
}

/// Imports an .ssp archive or an unpacked SystemStructure.ssd (with its resources beside it).
pub fn import(path: &Path, options: &Options) -> Result<Imported, SspError> {
    let is_ssp = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
    let (unpacked, ssd_path) = if is_ssp {
        let unpacked = archive::unpack(path)?;
        let ssd = unpacked.root().join(DEFAULT_SSD);
        (Some(unpacked), ssd)
    } else {
        (None, path.to_owned())
    };
    // Errors name the file as the user knows it: `X.ssp!/SystemStructure.ssd`.
    let shown = |inner: &Path| -> PathBuf {
        match &unpacked {
            Some(u) => match inner.strip_prefix(u.root()) {
                Ok(rel) => PathBuf::from(format!("{}!/{}", path.display(), rel.display())),
                Err(_) => inner.to_owned(),
            },
            None => inner.to_owned(),
        }
    };
    let text = std::fs::read_to_string(&ssd_path)
        .map_err(|e| SspError::file(&shown(&ssd_path), format!("cannot read: {e}")))?;
    let ssd = SystemStructureDescription::from_xml(&shown(&ssd_path), &text)?;
    let base = ssd_path.parent().unwrap_or(Path::new(".")).to_owned();
    let mut importer = Importer {
        ssd_file: shown(&ssd_path),
        base,
        shown: &shown,
        warnings: Vec::new(),
    };
    let scenario = importer.scenario(&ssd, &ssd_path, options)?;
    Ok(Imported {
        scenario,
        warnings: importer.warnings,
        _unpacked: unpacked,
    })
}

struct Importer<'a> {
    ssd_file: PathBuf,
    base: PathBuf,
    shown: &'a dyn Fn(&Path) -> PathBuf,
    warnings: Vec<String>,
}

/// A component as loaded: its declaration and its FMU's model description.
struct Unit<'s> {
    component: &'s Component,
    fmu: PathBuf,
    model: ModelDescription,
}

impl Unit<'_> {
    fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.model.model_variables.iter().find(|v| v.name == name)
    }
}

fn type_name(kind: &VariableKind) -> &'static str {
    match kind {
        VariableKind::Real(_) => "Real",
        VariableKind::Integer(_) => "Integer",
        VariableKind::Enumeration(_) => "Enumeration",
        VariableKind::Boolean { .. } => "Boolean",
        VariableKind::String { .. } => "String",
    }
}

impl Importer<'_> {
    fn at(
        &self,
        line: usize,
        element: String,
        attribute: Option<&str>,
        message: String,
    ) -> SspError {
        SspError {
            file: self.ssd_file.clone(),
            line,
            column: 0,
            element,
            attribute: attribute.map(str::to_owned),
            message,
        }
    }

    fn resolve_source(&self, source: &str, component_fmu: Option<&Path>) -> PathBuf {
        let source = source.strip_prefix("file:").unwrap_or(source);
        let source = source.strip_prefix("./").unwrap_or(source);
        match component_fmu {
            Some(fmu) => fmu.parent().unwrap_or(&self.base).join(source),
            None => self.base.join(source),
        }
    }

    fn scenario(
        &mut self,
        ssd: &SystemStructureDescription,
        ssd_path: &Path,
        options: &Options,
    ) -> Result<Scenario, SspError> {
        let system = &ssd.system;
        let system_label = format!("<ssd:System name=\"{}\">", system.name);
        // ---- elements ----
        let mut units: Vec<Unit> = Vec::new();
        for element in &system.elements {
            match element {
                SystemElement::Component(component) => units.push(self.unit(component)?),
                SystemElement::System(nested) => {
                    return Err(self.at(
                        nested.line,
                        format!("<ssd:System name=\"{}\">", nested.name),
                        None,
                        "a nested system: this master runs one flat system of FMUs; flatten it (move its elements and connections into the top-level system)".into(),
                    ))
                }
                SystemElement::SignalDictionaryReference { name, line } => {
                    return Err(self.at(
                        *line,
                        format!("<ssd:SignalDictionaryReference name=\"{name}\">"),
                        None,
                        "signal dictionaries are not supported by this master".into(),
                    ))
                }
            }
        }
        let mut seen = HashMap::new();
        for unit in &units {
            let name = &unit.component.name;
            if name.is_empty() || name.contains('.') || name.contains(char::is_whitespace) {
                return Err(self.at(
                    unit.component.line,
                    format!("<ssd:Component name=\"{name}\">"),
                    Some("name"),
                    "this master needs component names without dots or spaces (they name CSV columns `component.variable`)".into(),
                ));
            }
            if let Some(line) = seen.insert(name.clone(), unit.component.line) {
                return Err(self.at(
                    unit.component.line,
                    format!("<ssd:Component name=\"{name}\">"),
                    Some("name"),
                    format!("a second element of this name (the first is on line {line})"),
                ));
            }
        }
        let unit_of = |name: &str| units.iter().position(|u| u.component.name == name);

        // ---- connections ----
        let mut connections = Vec::new();
        let mut fed: HashMap<String, usize> = HashMap::new();
        for connection in &system.connections {
            let label = format!(
                "<ssd:Connection {} -> {}>",
                connection.start(),
                connection.end()
            );
            let (from, to) = self.connection_ends(&units, &unit_of, connection, &label)?;
            if let Some(first) = fed.insert(to.clone(), connection.line) {
                return Err(self.at(
                    connection.line,
                    label,
                    None,
                    format!("input `{to}` is already connected (line {first}); an input takes one source"),
                ));
            }
            connections.push(format!("{from} -> {to}"));
        }

        // ---- parameters: component bindings first, the system's override them ----
        let mut values: BTreeMap<(usize, String), (toml::Value, bool)> = BTreeMap::new();
        for (u, unit) in units.iter().enumerate() {
            for binding in &unit.component.parameter_bindings {
                let prefix = format!("{}.", unit.component.name);
                self.bind(&units, binding, Some((u, &unit.fmu)), &prefix, &mut values)?;
            }
        }
        match &options.parameter_set {
            Some(source) => {
                let binding = ParameterBinding {
                    source: Some(source.clone()),
                    source_base_component: false,
                    binding_type: PARAMETER_SET_TYPE.into(),
                    prefix: String::new(),
                    values: None,
                    mapping: None,
                    line: 0,
                };
                self.bind(&units, &binding, None, "", &mut values)?;
            }
            None => {
                for binding in &system.parameter_bindings {
                    self.bind(&units, binding, None, "", &mut values)?;
                }
            }
        }

        // ---- experiment and this master's annotation ----
        let experiment = ssd.default_experiment.clone().unwrap_or_default();
        let mut file = ScenarioFile {
            start_time: experiment.start_time,
            stop_time: experiment.stop_time,
            step: None,
            tolerance: None,
            exchange: None,
            strict: false,
            connections,
            record: Vec::new(),
            units: BTreeMap::new(),
        };
        let mut recorded = false;
        for annotation in ssd
            .annotations
            .iter()
            .chain(&experiment.annotations)
            .chain(&system.annotations)
        {
            if annotation.annotation_type == COSIM_ANNOTATION {
                for run in annotation
                    .content
                    .iter()
                    .filter(|e| e.ns == NS_COSIM && e.name == "Run")
                {
                    let ctx = crate::Ctx {
                        file: &self.ssd_file,
                    };
                    file.step = ctx.double(run, "stepSize")?.or(file.step);
                    file.tolerance = ctx.double(run, "tolerance")?.or(file.tolerance);
                    if let Some(exchange) = run.get("exchange") {
                        file.exchange = Some(match exchange {
                            "ordered" => Exchange::Ordered,
                            "jacobi" => Exchange::Jacobi,
                            other => {
                                return Err(ctx.error(
                                    run,
                                    Some("exchange"),
                                    format!("`{other}` is not ordered or jacobi"),
                                ))
                            }
                        });
                    }
                    for record in run
                        .children
                        .iter()
                        .filter(|e| e.ns == NS_COSIM && e.name == "Record")
                    {
                        file.record
                            .push(ctx.required(record, "variable")?.to_owned());
                        recorded = true;
                    }
                }
            } else if annotation.annotation_type == OMS_ANNOTATION && file.step.is_none() {
                file.step = crate::oms::fixed_step(&annotation.content);
            }
        }
        if !recorded {
            // Another tool's system: record every output connector, in element order.
            for unit in &units {
                for connector in &unit.component.connectors {
                    if connector.kind == ConnectorKind::Output {
                        file.record
                            .push(format!("{}.{}", unit.component.name, connector.name));
                    }
                }
            }
        }
        for (u, unit) in units.iter().enumerate() {
            let mut unit_file = UnitFile {
                // The scenario resolves a relative `fmu` against its own folder, which is the SSD's: a
                // path already relative to the working directory (an unpacked .ssd given as
                // `dir/SystemStructure.ssd`) is made absolute so that it is not joined twice.
                fmu: std::path::absolute(&unit.fmu).unwrap_or_else(|_| unit.fmu.clone()),
                instance: None,
                logging: false,
                log_categories: Vec::new(),
                parameters: BTreeMap::new(),
                start: BTreeMap::new(),
                input: None,
                kinds: BTreeMap::new(),
            };
            for ((owner, name), (value, is_parameter)) in &values {
                if *owner == u {
                    let table = if *is_parameter {
                        &mut unit_file.parameters
                    } else {
                        &mut unit_file.start
                    };
                    table.insert(name.clone(), value.clone());
                }
            }
            file.units.insert(unit.component.name.clone(), unit_file);
        }
        if file.units.is_empty() {
            return Err(self.at(
                system.line,
                system_label,
                None,
                "the system has no components".into(),
            ));
        }
        Ok(Scenario {
            path: ssd_path.to_owned(),
            file,
        })
    }

    fn unit<'s>(&self, component: &'s Component) -> Result<Unit<'s>, SspError> {
        let label = format!("<ssd:Component name=\"{}\">", component.name);
        if component.component_type != FMU_TYPE {
            return Err(self.at(
                component.line,
                label,
                Some("type"),
                format!(
                    "`{}` is not an FMU ({FMU_TYPE}); this master runs FMU components only",
                    component.component_type
                ),
            ));
        }
        if component.implementation == "ModelExchange" {
            return Err(self.at(
                component.line,
                label,
                Some("implementation"),
                "ModelExchange: this master runs FMUs as co-simulation only".into(),
            ));
        }
        let fmu = self.resolve_source(&component.source, None);
        if !fmu.is_file() {
            return Err(self.at(
                component.line,
                label,
                Some("source"),
                format!(
                    "`{}`: no such resource ({} does not exist)",
                    component.source,
                    (self.shown)(&fmu).display()
                ),
            ));
        }
        let model = read_model_description(&fmu).map_err(|message| {
            self.at(
                component.line,
                label.clone(),
                Some("source"),
                format!("{}: {message}", component.source),
            )
        })?;
        if model.co_simulation.is_none() {
            return Err(self.at(
                component.line,
                label.clone(),
                Some("source"),
                format!(
                    "{}: the FMU does not support co-simulation",
                    component.source
                ),
            ));
        }
        let unit = Unit {
            component,
            fmu,
            model,
        };
        for connector in &component.connectors {
            let clabel = format!(
                "<ssd:Connector name=\"{}\"> of component `{}`",
                connector.name, component.name
            );
            let variable = unit.variable(&connector.name).ok_or_else(|| {
                self.at(
                    connector.line,
                    clabel.clone(),
                    Some("name"),
                    format!("the FMU {} has no variable of this name", component.source),
                )
            })?;
            let causality = match connector.kind {
                ConnectorKind::Input => Causality::Input,
                ConnectorKind::Output => Causality::Output,
                ConnectorKind::Parameter => Causality::Parameter,
                ConnectorKind::CalculatedParameter => Causality::CalculatedParameter,
                ConnectorKind::Inout => {
                    return Err(self.at(
                        connector.line,
                        clabel,
                        Some("kind"),
                        "inout connectors are not supported (an FMI 2.0 variable is an input or an output)".into(),
                    ))
                }
            };
            if variable.causality != causality {
                return Err(self.at(
                    connector.line,
                    clabel,
                    Some("kind"),
                    format!(
                        "declared `{}`, but the FMU's variable has causality {:?}",
                        connector.kind.as_str(),
                        variable.causality
                    ),
                ));
            }
            if let Some(t) = &connector.connector_type {
                let fits = matches!(
                    (t, &variable.kind),
                    (ConnectorType::Real { .. }, VariableKind::Real(_))
                        | (ConnectorType::Integer, VariableKind::Integer(_))
                        | (ConnectorType::Integer, VariableKind::Enumeration(_))
                        | (
                            ConnectorType::Enumeration { .. },
                            VariableKind::Enumeration(_)
                        )
                        | (ConnectorType::Boolean, VariableKind::Boolean { .. })
                        | (ConnectorType::String, VariableKind::String { .. })
                );
                if !fits {
                    return Err(self.at(
                        connector.line,
                        clabel,
                        None,
                        format!(
                            "declared {}, but the FMU's variable is {}",
                            t.type_name(),
                            type_name(&variable.kind)
                        ),
                    ));
                }
            }
        }
        Ok(unit)
    }

    /// The (source, target) `component.connector` of a connection, in data-flow order.
    fn connection_ends(
        &self,
        units: &[Unit],
        unit_of: &dyn Fn(&str) -> Option<usize>,
        connection: &Connection,
        label: &str,
    ) -> Result<(String, String), SspError> {
        let error = |attribute: &str, message: String| {
            self.at(connection.line, label.to_owned(), Some(attribute), message)
        };
        let end = |element: &Option<String>,
                   connector: &str,
                   element_attr: &str,
                   connector_attr: &str|
         -> Result<(usize, ConnectorKind, Option<ConnectorType>), SspError> {
            let Some(element) = element else {
                return Err(error(element_attr, "a connection to the system's own connector: this master runs closed systems (connect the components directly)".into()));
            };
            let u = unit_of(element)
                .ok_or_else(|| error(element_attr, format!("no element named `{element}`")))?;
            let declared = units[u]
                .component
                .connectors
                .iter()
                .find(|c| c.name == connector)
                .ok_or_else(|| {
                    error(
                        connector_attr,
                        format!("component `{element}` declares no connector `{connector}`"),
                    )
                })?;
            Ok((u, declared.kind, declared.connector_type.clone()))
        };
        let a = end(
            &connection.start_element,
            &connection.start_connector,
            "startElement",
            "startConnector",
        )?;
        let b = end(
            &connection.end_element,
            &connection.end_connector,
            "endElement",
            "endConnector",
        )?;
        let (start, end) = (connection.start(), connection.end());
        // SSP 1.0: start and end do not imply a direction.
        let ((from, from_type), (to, to_type)) = match (a.1, b.1) {
            (ConnectorKind::Output, ConnectorKind::Input) => ((start, a.2), (end, b.2)),
            (ConnectorKind::Input, ConnectorKind::Output) => ((end, b.2), (start, a.2)),
            (x, y) => {
                return Err(error(
                    "startConnector",
                    format!(
                        "connects a{} `{}` connector to a{} `{}` one; this master connects an output to an input",
                        if x == ConnectorKind::Input || x == ConnectorKind::Output { "n" } else { "" },
                        x.as_str(),
                        if y == ConnectorKind::Input || y == ConnectorKind::Output { "n" } else { "" },
                        y.as_str()
                    ),
                ))
            }
        };
        match &connection.transformation {
            None => {}
            Some(Transformation::Linear { factor, offset }) if *factor == 1.0 && *offset == 0.0 => {}
            Some(other) => {
                return Err(error(
                    "startConnector",
                    format!("a {} on the connection: this master passes values unchanged and does not apply transformations", match other {
                        Transformation::Linear { factor, offset } => format!("LinearTransformation (factor {factor}, offset {offset})"),
                        Transformation::Other(name) => name.clone(),
                    }),
                ))
            }
        }
        if let (
            Some(ConnectorType::Real { unit: Some(u1) }),
            Some(ConnectorType::Real { unit: Some(u2) }),
        ) = (&from_type, &to_type)
        {
            if u1 != u2 && !connection.suppress_unit_conversion {
                return Err(error(
                    "startConnector",
                    format!("connects unit `{u1}` to unit `{u2}`: this master does not convert units (set suppressUnitConversion=\"true\" if the values are meant as they are)"),
                ));
            }
        }
        Ok((from, to))
    }

    /// Applies one binding: `prefix` is the owner's hierarchical name with a dot ("" for the system).
    fn bind(
        &mut self,
        units: &[Unit],
        binding: &ParameterBinding,
        component: Option<(usize, &Path)>,
        prefix: &str,
        values: &mut BTreeMap<(usize, String), (toml::Value, bool)>,
    ) -> Result<(), SspError> {
        let binding_label = "<ssd:ParameterBinding>".to_string();
        if binding.binding_type != PARAMETER_SET_TYPE {
            return Err(self.at(
                binding.line,
                binding_label,
                Some("type"),
                format!(
                    "`{}`: only {PARAMETER_SET_TYPE} (.ssv) parameter sources are supported",
                    binding.binding_type
                ),
            ));
        }
        let component_fmu = if binding.source_base_component {
            component.map(|(_, p)| p)
        } else {
            None
        };
        let (set, set_file) = match (&binding.source, &binding.values) {
            (Some(source), _) => {
                let path = self.resolve_source(source, component_fmu);
                let shown = (self.shown)(&path);
                let text = std::fs::read_to_string(&path).map_err(|e| {
                    self.at(
                        binding.line,
                        binding_label.clone(),
                        Some("source"),
                        format!("`{source}`: no such resource ({}: {e})", shown.display()),
                    )
                })?;
                (ParameterSet::from_xml(&shown, &text)?, shown)
            }
            (None, Some(set)) => (set.clone(), self.ssd_file.clone()),
            (None, None) => return Ok(()),
        };
        let mapping = match &binding.mapping {
            None => None,
            Some(reference) => {
                if reference.mapping_type != PARAMETER_MAPPING_TYPE {
                    return Err(self.at(
                        reference.line,
                        "<ssd:ParameterMapping>".into(),
                        Some("type"),
                        format!(
                            "`{}`: only {PARAMETER_MAPPING_TYPE} (.ssm) is supported",
                            reference.mapping_type
                        ),
                    ));
                }
                match (&reference.source, &reference.inline) {
                    (Some(source), _) => {
                        let base = if reference.source_base_component {
                            component.map(|(_, p)| p)
                        } else {
                            None
                        };
                        let path = self.resolve_source(source, base);
                        let shown = (self.shown)(&path);
                        let text = std::fs::read_to_string(&path).map_err(|e| {
                            self.at(
                                reference.line,
                                "<ssd:ParameterMapping>".into(),
                                Some("source"),
                                format!("`{source}`: no such resource ({}: {e})", shown.display()),
                            )
                        })?;
                        Some((ParameterMapping::from_xml(&shown, &text)?, shown))
                    }
                    (None, Some(inline)) => Some((inline.clone(), self.ssd_file.clone())),
                    (None, None) => None,
                }
            }
        };
        for parameter in &set.parameters {
            let name = format!("{}{}", binding.prefix, parameter.name);
            let mut value = parameter.value.clone();
            let mut target = name.clone();
            if let Some((mapping, mapping_file)) = &mapping {
                if let Some(entry) = mapping.entries.iter().find(|e| e.source == name) {
                    target = entry.target.clone();
                    match (&entry.transformation, &mut value) {
                        (None, _) => {}
                        (
                            Some(Transformation::Linear { factor, offset }),
                            ParameterValue::Real { value, .. },
                        ) => {
                            *value = *value * factor + offset;
                        }
                        (Some(t), _) => {
                            return Err(SspError {
                                file: mapping_file.clone(),
                                line: entry.line,
                                column: 0,
                                element: format!("<ssm:MappingEntry source=\"{}\">", entry.source),
                                attribute: None,
                                message: format!(
                                    "{t:?} cannot be applied to a {} value",
                                    value.type_name()
                                ),
                            })
                        }
                    }
                }
            }
            let hierarchical = format!("{prefix}{target}");
            let found = hierarchical
                .split_once('.')
                .and_then(|(element, variable)| {
                    let u = units.iter().position(|u| u.component.name == element)?;
                    Some((u, units[u].variable(variable)?, variable))
                });
            let Some((u, variable, variable_name)) = found else {
                self.warnings.push(format!(
                    "{}:{}: parameter `{}` names no variable of the system (`{hierarchical}`); ignored, as SSP 1.0 says",
                    set_file.display(),
                    parameter.line,
                    parameter.name
                ));
                continue;
            };
            let wrong = |expected: &str| SspError {
                file: set_file.clone(),
                line: parameter.line,
                column: 0,
                element: format!("<ssv:Parameter name=\"{}\">", parameter.name),
                attribute: None,
                message: format!(
                    "a {} value for `{hierarchical}`, which is {} (give {expected})",
                    value.type_name(),
                    type_name(&variable.kind)
                ),
            };
            let toml_value = match (&variable.kind, &value) {
                (VariableKind::Real(_), ParameterValue::Real { value, .. }) => {
                    toml::Value::Float(*value)
                }
                (VariableKind::Real(_), _) => return Err(wrong("<ssv:Real>")),
                (VariableKind::Integer(_), ParameterValue::Integer(i)) => {
                    toml::Value::Integer((*i).into())
                }
                (VariableKind::Integer(_), _) => return Err(wrong("<ssv:Integer>")),
                (VariableKind::Enumeration(_), ParameterValue::Integer(i)) => {
                    toml::Value::Integer((*i).into())
                }
                (VariableKind::Enumeration(_), ParameterValue::Enumeration(item)) => {
                    toml::Value::String(item.clone())
                }
                (VariableKind::Enumeration(_), _) => {
                    return Err(wrong("<ssv:Enumeration> or <ssv:Integer>"))
                }
                (VariableKind::Boolean { .. }, ParameterValue::Boolean(b)) => {
                    toml::Value::Boolean(*b)
                }
                (VariableKind::Boolean { .. }, _) => return Err(wrong("<ssv:Boolean>")),
                (VariableKind::String { .. }, ParameterValue::String(s)) => {
                    toml::Value::String(s.clone())
                }
                (VariableKind::String { .. }, _) => return Err(wrong("<ssv:String>")),
            };
            let is_parameter = match variable.causality {
                Causality::Parameter => true,
                Causality::Input => false,
                other => {
                    return Err(SspError {
                        file: set_file.clone(),
                        line: parameter.line,
                        column: 0,
                        element: format!("<ssv:Parameter name=\"{}\">", parameter.name),
                        attribute: None,
                        message: format!("`{hierarchical}` has causality {other:?}: only parameters and inputs (start values) can be set"),
                    })
                }
            };
            values.insert((u, variable_name.to_owned()), (toml_value, is_parameter));
        }
        Ok(())
    }
}

/// Reads an FMU's modelDescription.xml as the master sees it: an FMI 2.0 description as it is, an
/// FMI 3.0 one through the master's FMI 2.0-shaped view (`cosim::fmu3::View`), whose arrays are scalar
/// elements `eta[1]` … `eta[6]` (SSP 1.0 connectors are scalars); says clearly when it is neither.
pub fn read_model_description(fmu: &Path) -> Result<ModelDescription, String> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("cannot open: {e}"))?;
    let mut zip = zip::ZipArchive::new(std::io::BufReader::new(file))
        .map_err(|e| format!("not a ZIP archive: {e}"))?;
    let mut entry = zip
        .by_name("modelDescription.xml")
        .map_err(|_| "has no modelDescription.xml at its root".to_string())?;
    let mut bytes = Vec::new();
    (&mut entry)
        .take(64 << 20)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("modelDescription.xml: {e}"))?;
    let version = model_description::fmi_version_of(&bytes).map_err(|e| e.to_string())?;
    if version.starts_with("3.") {
        let description = cosim::fmu3::fmi3_description(fmu, &bytes).map_err(|e| e.to_string())?;
        return Ok(description.scenario_description().clone());
    }
    ModelDescription::from_xml_bytes(&bytes).map_err(|e| {
        if e.message.contains("fmiVersion") {
            format!("{e} — only FMI 2.0 and FMI 3.0 FMUs can be run by this master")
        } else {
            e.to_string()
        }
    })
}
