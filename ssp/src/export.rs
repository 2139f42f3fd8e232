//! A `cosim` scenario as an .ssp: one component per FMU unit (its inputs, outputs and the parameters
//! the scenario sets as connectors), one connection per connected variable, and the scenario's values
//! as a parameter set (.ssv) bound at the system level. Several scenarios of the same system (same
//! units, FMUs and connections; other values) become several .ssv files in one archive, the first
//! bound by default. Times go into DefaultExperiment; the step into OMSimulator's annotation (SSP 1.0
//! has no step size) and, with the tolerance, the exchange order and the recorded variables, into
//! this master's own annotation, so that `fmu-master run` of the .ssp repeats the scenario exactly.
//! The layout is the one OMSimulator 3.0 loads without a warning (see [`crate::oms`]): both
//! annotations in the system's list, OMSimulator's first; its result settings in DefaultExperiment;
//! the recorded variables also as its signal filter.

// 7 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use cosim::scenario::{Overrides, Scenario, SettingValue};
use cosim::simulation::{self, Loaded, LoadedUnit};
use model_description::{Causality, VariableKind};

use crate::archive::{pack, Entry, DEFAULT_SSD};
use crate::import::{COSIM_ANNOTATION, NS_COSIM};
use crate::oms;
use crate::ssd::{
    Annotation, Component, Connection, Connector, ConnectorKind, ConnectorType, DefaultExperiment,
    ParameterBinding, System, SystemElement, SystemStructureDescription, FMU_TYPE,
    PARAMETER_SET_TYPE,
};
use crate::ssv::{Parameter, ParameterSet, ParameterValue};
use crate::xml::Element;

/// The `generationTool` of what we write: this crate's version is the workspace's, which
/// `fmu-master --version` and the FMUs' `generationTool` also carry.
pub const GENERATION_TOOL: &str = concat!("auv-fmu ", env!("CARGO_PKG_VERSION"));

/// Why a scenario could not be exported.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error(transparent)]
    Load(#[from] simulation::SimulationError),
    #[error("{}: {message}", scenario.display())]
    Unsupported { scenario: PathBuf, message: String },
    #[error(transparent)]
    Write(#[from] crate::SspError),
}

/// One scenario to export, and the name of its parameter set (`resources/NAME.ssv`).
pub struct Run {
    pub name: String,
    pub scenario: Scenario,
}

impl Run {
    /// A scenario file, its set named after the file stem.
    pub fn load(path: &Path) -> Result<Run, ExportError> {
        let scenario = Scenario::load(path).map_err(simulation::SimulationError::from)?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "parameters".into());
        Ok(Run { name, scenario })
    }
}

/// Writes `out` (an .ssp) from `runs` (at least one); the SSD is named after `out`'s file stem.
pub fn export(runs: Vec<Run>, out: &Path) -> Result<(), ExportError> {
    let name = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "System".into());
    let mut loaded: Vec<(String, Loaded)> = Vec::new();
    for run in runs {
        loaded.push((
            run.name,
            simulation::load_scenario(run.scenario, Overrides::default())?,
        ));
    }
    let (first_name, first) = loaded.first().expect("at least one run");
    let unsupported = |loaded: &Loaded, message: String| ExportError::Unsupported {
        scenario: loaded.scenario.path.clone(),
        message,
    };

    // ---- components and their FMUs as resources ----
    let mut entries = Vec::new();
    let mut resource_of: HashMap<PathBuf, String> = HashMap::new();
    let mut components = Vec::new();
    for (plan, unit) in first.resolved.units.iter().zip(&first.units) {
        // FMI 2.0 and FMI 3.0 FMUs alike (an FMI 3.0 array's elements are scalar connectors
        // `eta[1]` … `eta[6]`: SSP 1.0 connectors are scalars).
        let (LoadedUnit::Fmu(_) | LoadedUnit::Fmi3(_)) = unit else {
            return Err(unsupported(
                first,
                format!(
                    "unit `{}` is a remote (UDP or DCP) unit; an SSP component must be an FMU",
                    plan.name
                ),
            ));
        };
        let canonical = plan.fmu.canonicalize().unwrap_or_else(|_| plan.fmu.clone());
        let source = match resource_of.get(&canonical) {
            Some(source) => source.clone(),
            None => {
                let file = plan
                    .fmu
                    .file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_else(|| format!("{}.fmu", plan.name));
                let mut source = format!("resources/{file}");
                if resource_of.values().any(|s| s == &source) {
                    source = format!("resources/{}-{file}", plan.name);
                }
                resource_of.insert(canonical, source.clone());
                entries.push(Entry::File(source.clone(), plan.fmu.clone()));
                source
            }
        };
        let model = unit.model_description();
        let set_by_any: Vec<u32> = loaded
            .iter()
            .flat_map(|(_, l)| l.resolved.units.iter().filter(|p| p.name == plan.name))
            .flat_map(|p| p.settings.iter().map(|s| s.value_reference))
            .collect();
        let connectors = model
            .model_variables
            .iter()
            .filter_map(|v| {
                let kind = match v.causality {
                    Causality::Input => ConnectorKind::Input,
                    Causality::Output => ConnectorKind::Output,
                    Causality::Parameter if set_by_any.contains(&v.value_reference) => {
                        ConnectorKind::Parameter
                    }
                    _ => return None,
                };
                let connector_type = match &v.kind {
                    VariableKind::Real(_) => ConnectorType::Real { unit: None },
                    // Enumerations travel as integers (ssc:Enumeration would need an
                    // ssd:Enumerations definition; fmpy and OMSimulator read them as integers).
                    VariableKind::Integer(_) | VariableKind::Enumeration(_) => {
                        ConnectorType::Integer
                    }
                    VariableKind::Boolean { .. } => ConnectorType::Boolean,
                    VariableKind::String { .. } => ConnectorType::String,
                };
                Some(Connector {
                    name: v.name.clone(),
                    kind,
                    connector_type: Some(connector_type),
                    line: 0,
                })
            })
            .collect();
        components.push(SystemElement::Component(Component {
            name: plan.name.clone(),
            source,
            component_type: FMU_TYPE.into(),
            implementation: "CoSimulation".into(),
            connectors,
            parameter_bindings: Vec::new(),
            line: 0,
        }));
    }

    // ---- connections: the same in every run ----
    let variable_name = |l: &Loaded, p: &cosim::scenario::Port| {
        l.units[p.unit].model_description().model_variables[p.variable]
            .name
            .clone()
    };
    let connections_of = |l: &Loaded| -> Vec<(String, String, String, String)> {
        l.resolved
            .connections
            .iter()
            .map(|c| {
                (
                    l.resolved.units[c.from.unit].name.clone(),
                    variable_name(l, &c.from),
                    l.resolved.units[c.to.unit].name.clone(),
                    variable_name(l, &c.to),
                )
            })
            .collect()
    };
    let connections = connections_of(first);
    for (name, other) in &loaded[1..] {
        let units_of = |l: &Loaded| -> Vec<(String, PathBuf)> {
            l.resolved
                .units
                .iter()
                .map(|u| {
                    (
                        u.name.clone(),
                        u.fmu.canonicalize().unwrap_or(u.fmu.clone()),
                    )
                })
                .collect()
        };
        if units_of(other) != units_of(first) || connections_of(other) != connections {
            return Err(unsupported(
                other,
                format!("`{name}` is not the same system as `{first_name}` (units, FMUs or connections differ); one .ssp holds one system"),
            ));
        }
    }

    // ---- one parameter set per run ----
    let mut sets = Vec::new();
    for (name, l) in &loaded {
        let mut parameters = Vec::new();
        for plan in &l.resolved.units {
            for setting in &plan.settings {
                let value = match &setting.value {
                    SettingValue::Real(v) => ParameterValue::Real {
                        value: *v,
                        unit: None,
                    },
                    SettingValue::Integer(v) => ParameterValue::Integer(*v),
                    SettingValue::Boolean(v) => ParameterValue::Boolean(*v),
                    SettingValue::String(v) => ParameterValue::String(v.clone()),
                };
                parameters.push(Parameter {
                    name: setting.label.clone(),
                    value,
                    line: 0,
                });
            }
        }
        let source = format!("resources/{name}.ssv");
        sets.push((
            source,
            ParameterSet {
                name: name.clone(),
                parameters,
            },
        ));
    }

    // ---- the document ----
    let resolved = &first.resolved;
    let mut run = Element::new("cosim:Run")
        .attr("stepSize", crate::format_double(resolved.step))
        .opt_attr("tolerance", resolved.tolerance.map(crate::format_double))
        .attr("exchange", resolved.exchange.as_str());
    run.ns = NS_COSIM.into();
    for record in &first.scenario.file.record {
        run = run.child(Element::new("cosim:Record").attr("variable", record.clone()));
    }
    let result_file = format!("{name}_res.csv");
    let ssd = SystemStructureDescription {
        name,
        version: "1.0".into(),
        generation_tool: Some(GENERATION_TOOL.into()),
        system: System {
            name: "root".into(),
            connectors: Vec::new(),
            parameter_bindings: vec![ParameterBinding {
                source: Some(sets[0].0.clone()),
                source_base_component: false,
                binding_type: PARAMETER_SET_TYPE.into(),
                prefix: String::new(),
                values: None,
                mapping: None,
                line: 0,
            }],
            elements: components,
            connections: connections
                .into_iter()
                .map(|(a, b, c, d)| Connection {
                    start_element: Some(a),
                    start_connector: b,
                    end_element: Some(c),
                    end_connector: d,
                    suppress_unit_conversion: false,
                    transformation: None,
                    line: 0,
                })
                .collect(),
            // OMSimulator reads only the first annotation of a list as its own: it goes first.
            annotations: vec![
                oms::system_annotation(resolved.step, resolved.tolerance),
                Annotation {
                    annotation_type: COSIM_ANNOTATION.into(),
                    content: vec![run],
                },
            ],
            line: 0,
        },
        default_experiment: Some(DefaultExperiment {
            start_time: Some(resolved.start_time),
            stop_time: Some(resolved.stop_time),
            annotations: vec![oms::experiment_annotation(&result_file)],
        }),
        // Nothing but System, Units, Enumerations and DefaultExperiment under the root (OMSimulator).
        annotations: Vec::new(),
    };
    let signals: Vec<oms::Signal> = resolved
        .record
        .iter()
        .map(|port| {
            let variable =
                &first.units[port.unit].model_description().model_variables[port.variable];
            oms::Signal {
                name: format!(
                    "{}.{}.{}.{}",
                    ssd.name, ssd.system.name, resolved.units[port.unit].name, variable.name
                ),
                signal_type: match variable.kind {
                    VariableKind::Real(_) => "Real",
                    VariableKind::Integer(_) => "Integer",
                    VariableKind::Enumeration(_) => "Enumeration",
                    VariableKind::Boolean { .. } => "Bool",
                    VariableKind::String { .. } => "String",
                },
                kind: match variable.causality {
                    Causality::Parameter => "parameter",
                    Causality::CalculatedParameter => "calculatedParameter",
                    Causality::Input => "input",
                    Causality::Output => "output",
                    Causality::Local => "local",
                    Causality::Independent => "independent",
                },
            }
        })
        .collect();
    let mut all = vec![
        Entry::Bytes(DEFAULT_SSD.into(), ssd.to_xml().into_bytes()),
        Entry::Bytes(
            oms::SIGNAL_FILTER.into(),
            oms::signal_filter(&signals).into_bytes(),
        ),
    ];
    for (source, set) in &sets {
        all.push(Entry::Bytes(source.clone(), set.to_xml().into_bytes()));
    }
    all.extend(entries);
    pack(out, &all)?;
    Ok(())
}
