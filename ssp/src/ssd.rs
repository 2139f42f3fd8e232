//! SystemStructure.ssd (SSP 1.0 §5): the system, its elements, connectors, connections, parameter
//! bindings, default experiment and annotations.

// 73 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::path::Path;

use crate::ssm::{transformation, ParameterMapping, Transformation};
use crate::ssv::ParameterSet;
use crate::xml::Element;
use crate::{format_double, Ctx, SspError, NS_SSC, NS_SSD, NS_SSM, NS_SSV};

/// The MIME type of an FMU component (the default of `Component/@type`).
pub const FMU_TYPE: &str = "application/x-fmu-sharedlibrary";
/// The MIME type of a parameter set (the default of `ParameterBinding/@type`).
pub const PARAMETER_SET_TYPE: &str = "application/x-ssp-parameter-set";
/// The MIME type of a parameter mapping.
pub const PARAMETER_MAPPING_TYPE: &str = "application/x-ssp-parameter-mapping";

#[derive(Debug, Clone, PartialEq)]
pub struct SystemStructureDescription {
    pub name: String,
    pub version: String,
    /// The tool that wrote the file (`generationTool`, optional), e.g. "auv-fmu 0.1.0".
    pub generation_tool: Option<String>,
    pub system: System,
    pub default_experiment: Option<DefaultExperiment>,
    pub annotations: Vec<Annotation>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct System {
    pub name: String,
    pub connectors: Vec<Connector>,
    pub parameter_bindings: Vec<ParameterBinding>,
    pub elements: Vec<SystemElement>,
    pub connections: Vec<Connection>,
    pub annotations: Vec<Annotation>,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub enum SystemElement {
    Component(Component),
    System(System),
    SignalDictionaryReference { name: String, line: usize },
}

impl SystemElement {
    pub fn name(&self) -> &str {
        match self {
            SystemElement::Component(c) => &c.name,
            SystemElement::System(s) => &s.name,
            SystemElement::SignalDictionaryReference { name, .. } => name,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    pub name: String,
    /// URI of the component, relative to the SSD (`resources/AuvPlant.fmu`).
    pub source: String,
    /// MIME type, [`FMU_TYPE`] by default.
    pub component_type: String,
    /// `any`, `ModelExchange` or `CoSimulation`.
    pub implementation: String,
    pub connectors: Vec<Connector>,
    pub parameter_bindings: Vec<ParameterBinding>,
    pub line: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConnectorKind {
    Input,
    Output,
    Parameter,
    CalculatedParameter,
    Inout,
}

impl ConnectorKind {
    pub fn as_str(self) -> &'static str {
        match self {
            ConnectorKind::Input => "input",
            ConnectorKind::Output => "output",
            ConnectorKind::Parameter => "parameter",
            ConnectorKind::CalculatedParameter => "calculatedParameter",
            ConnectorKind::Inout => "inout",
        }
    }
}

/// The type of a connector (`ssc:` type choice).
#[derive(Debug, Clone, PartialEq)]
pub enum ConnectorType {
    Real { unit: Option<String> },
    Integer,
    Boolean,
    String,
    Enumeration { name: String },
    Binary,
}

impl ConnectorType {
    pub fn type_name(&self) -> &'static str {
        match self {
            ConnectorType::Real { .. } => "Real",
            ConnectorType::Integer => "Integer",
            ConnectorType::Boolean => "Boolean",
            ConnectorType::String => "String",
            ConnectorType::Enumeration { .. } => "Enumeration",
            ConnectorType::Binary => "Binary",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    pub name: String,
    pub kind: ConnectorKind,
    pub connector_type: Option<ConnectorType>,
    pub line: usize,
}

/// `startElement.startConnector` → `endElement.endConnector` (no element: the system's own connector).
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub start_element: Option<String>,
    pub start_connector: String,
    pub end_element: Option<String>,
    pub end_connector: String,
    pub suppress_unit_conversion: bool,
    pub transformation: Option<Transformation>,
    pub line: usize,
}

impl Connection {
    pub fn start(&self) -> String {
        dotted(&self.start_element, &self.start_connector)
    }
    pub fn end(&self) -> String {
        dotted(&self.end_element, &self.end_connector)
    }
}

fn dotted(element: &Option<String>, connector: &str) -> String {
    match element {
        Some(e) => format!("{e}.{connector}"),
        None => connector.to_owned(),
    }
}

/// Values for the connectors of an element: from a file (`source`) or inline, optionally mapped.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterBinding {
    /// URI of the .ssv, relative to the SSD (or to the component, with `source_base_component`).
    pub source: Option<String>,
    pub source_base_component: bool,
    pub binding_type: String,
    /// Prepended to the names in the set before they are matched (`plant.`).
    pub prefix: String,
    pub values: Option<ParameterSet>,
    pub mapping: Option<MappingReference>,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct MappingReference {
    pub source: Option<String>,
    pub source_base_component: bool,
    pub mapping_type: String,
    pub inline: Option<ParameterMapping>,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub annotations: Vec<Annotation>,
}

/// `ssc:Annotation`: a tool's data, identified by `type` (a reverse domain name); kept as elements.
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    pub annotation_type: String,
    pub content: Vec<Element>,
}

impl SystemStructureDescription {
    /// Reads an SSD; `file` names it in errors.
    pub fn from_xml(file: &Path, text: &str) -> Result<SystemStructureDescription, SspError> {
        let ctx = Ctx { file };
        let root = ctx.parse(text)?;
        ctx.expect(&root, NS_SSD, "SystemStructureDescription")?;
        let version = ctx.required(&root, "version")?;
        if !version.starts_with("1.") {
            return Err(ctx.error(
                &root,
                Some("version"),
                format!("SSP version `{version}` is not supported; this reader reads SSP 1.x"),
            ));
        }
        let name = ctx.required(&root, "name")?.to_owned();
        let system = root
            .first(NS_SSD, "System")
            .ok_or_else(|| ctx.error(&root, None, "no <ssd:System>"))?;
        let system = read_system(&ctx, system)?;
        let default_experiment = root
            .first(NS_SSD, "DefaultExperiment")
            .map(|e| {
                Ok::<_, SspError>(DefaultExperiment {
                    start_time: ctx.double(e, "startTime")?,
                    stop_time: ctx.double(e, "stopTime")?,
                    annotations: read_annotations(&ctx, e)?,
                })
            })
            .transpose()?;
        Ok(SystemStructureDescription {
            name,
            version: version.to_owned(),
            generation_tool: root.get("generationTool").map(str::to_owned),
            system,
            default_experiment,
            annotations: read_annotations(&ctx, &root)?,
        })
    }

    /// The document (`version` as set, "1.0" for what we write).
    pub fn to_xml(&self) -> String {
        let mut root = Element::new("ssd:SystemStructureDescription")
            .attr("xmlns:ssc", NS_SSC)
            .attr("xmlns:ssd", NS_SSD)
            .attr("xmlns:ssv", NS_SSV)
            .attr("xmlns:ssm", NS_SSM);
        for annotation in self.all_annotations() {
            for element in &annotation.content {
                if let Some((prefix, uri)) = namespace_of(element) {
                    if !root
                        .attrs
                        .iter()
                        .any(|(n, _)| n == &format!("xmlns:{prefix}"))
                    {
                        root = root.attr(&format!("xmlns:{prefix}"), uri);
                    }
                }
            }
        }
        root = root
            .attr("version", self.version.clone())
            .attr("name", self.name.clone())
            .opt_attr("generationTool", self.generation_tool.clone())
            .child(write_system(&self.system));
        if let Some(e) = &self.default_experiment {
            let mut de = Element::new("ssd:DefaultExperiment")
                .opt_attr("startTime", e.start_time.map(format_double))
                .opt_attr("stopTime", e.stop_time.map(format_double));
            if !e.annotations.is_empty() {
                de = de.child(write_annotations(&e.annotations));
            }
            root = root.child(de);
        }
        if !self.annotations.is_empty() {
            root = root.child(write_annotations(&self.annotations));
        }
        crate::xml::write(&root)
    }

    fn all_annotations(&self) -> Vec<&Annotation> {
        let mut all: Vec<&Annotation> = self.annotations.iter().collect();
        all.extend(self.system.annotations.iter());
        if let Some(e) = &self.default_experiment {
            all.extend(e.annotations.iter());
        }
        all
    }
}

/// The (prefix, URI) an annotation element built in memory declares through its `ns` field.
fn namespace_of(element: &Element) -> Option<(String, String)> {
    let (prefix, _) = element.qname.split_once(':')?;
    (!element.ns.is_empty()).then(|| (prefix.to_owned(), element.ns.clone()))
}

fn read_annotations(ctx: &Ctx, parent: &Element) -> Result<Vec<Annotation>, SspError> {
    let mut out = Vec::new();
    for list in parent.children_named(NS_SSD, "Annotations") {
        for a in list.children_named(NS_SSC, "Annotation") {
            out.push(Annotation {
                annotation_type: ctx.required(a, "type")?.to_owned(),
                content: a.children.clone(),
            });
        }
    }
    Ok(out)
}

fn write_annotations(annotations: &[Annotation]) -> Element {
    let mut list = Element::new("ssd:Annotations");
    for a in annotations {
        let mut element = Element::new("ssc:Annotation").attr("type", a.annotation_type.clone());
        element.children = a.content.clone();
        list = list.child(element);
    }
    list
}

fn read_connectors(ctx: &Ctx, parent: &Element) -> Result<Vec<Connector>, SspError> {
    let mut out = Vec::new();
    for list in parent.children_named(NS_SSD, "Connectors") {
        for c in list.children_named(NS_SSD, "Connector") {
            let name = ctx.required(c, "name")?.to_owned();
            let kind = match ctx.required(c, "kind")? {
                "input" => ConnectorKind::Input,
                "output" => ConnectorKind::Output,
                "parameter" => ConnectorKind::Parameter,
                "calculatedParameter" => ConnectorKind::CalculatedParameter,
                "inout" => ConnectorKind::Inout,
                other => {
                    return Err(ctx.error(
                        c,
                        Some("kind"),
                        format!("`{other}` is not a connector kind (input, output, parameter, calculatedParameter, inout)"),
                    ))
                }
            };
            let connector_type = c
                .children
                .iter()
                .filter(|t| t.ns == NS_SSC)
                .find_map(|t| match t.name.as_str() {
                    "Real" => Some(ConnectorType::Real {
                        unit: t.get("unit").map(str::to_owned),
                    }),
                    "Integer" => Some(ConnectorType::Integer),
                    "Boolean" => Some(ConnectorType::Boolean),
                    "String" => Some(ConnectorType::String),
                    "Enumeration" => Some(ConnectorType::Enumeration {
                        name: t.get("name").unwrap_or_default().to_owned(),
                    }),
                    "Binary" => Some(ConnectorType::Binary),
                    _ => None,
                });
            out.push(Connector {
                name,
                kind,
                connector_type,
                line: c.line,
            });
        }
    }
    Ok(out)
}

fn read_bindings(ctx: &Ctx, parent: &Element) -> Result<Vec<ParameterBinding>, SspError> {
    let mut out = Vec::new();
    let base = |e: &Element, attribute: &str| -> Result<bool, SspError> {
        match e.get(attribute) {
            None | Some("SSD") => Ok(false),
            Some("component") => Ok(true),
            Some(other) => Err(ctx.error(
                e,
                Some(attribute),
                format!("`{other}` is not SSD or component"),
            )),
        }
    };
    for list in parent.children_named(NS_SSD, "ParameterBindings") {
        for b in list.children_named(NS_SSD, "ParameterBinding") {
            let values = match b.first(NS_SSD, "ParameterValues") {
                Some(v) => {
                    let set = v.first(NS_SSV, "ParameterSet").ok_or_else(|| {
                        ctx.error(v, None, "expected an <ssv:ParameterSet> inside")
                    })?;
                    Some(ParameterSet::from_element(ctx, set)?)
                }
                None => None,
            };
            let mapping = match b.first(NS_SSD, "ParameterMapping") {
                Some(m) => Some(MappingReference {
                    source: m.get("source").map(str::to_owned),
                    source_base_component: base(m, "sourceBase")?,
                    mapping_type: m.get("type").unwrap_or(PARAMETER_MAPPING_TYPE).to_owned(),
                    inline: m
                        .first(NS_SSM, "ParameterMapping")
                        .map(|inner| ParameterMapping::from_element(ctx, inner))
                        .transpose()?,
                    line: m.line,
                }),
                None => None,
            };
            out.push(ParameterBinding {
                source: b.get("source").map(str::to_owned),
                source_base_component: base(b, "sourceBase")?,
                binding_type: b.get("type").unwrap_or(PARAMETER_SET_TYPE).to_owned(),
                prefix: b.get("prefix").unwrap_or_default().to_owned(),
                values,
                mapping,
                line: b.line,
            });
        }
    }
    Ok(out)
}

fn read_system(ctx: &Ctx, element: &Element) -> Result<System, SspError> {
    let mut system = System {
        name: ctx.required(element, "name")?.to_owned(),
        connectors: read_connectors(ctx, element)?,
        parameter_bindings: read_bindings(ctx, element)?,
        annotations: read_annotations(ctx, element)?,
        line: element.line,
        ..System::default()
    };
    for list in element.children_named(NS_SSD, "Elements") {
        for child in list.children.iter().filter(|c| c.ns == NS_SSD) {
            match child.name.as_str() {
                "Component" => system.elements.push(SystemElement::Component(Component {
                    name: ctx.required(child, "name")?.to_owned(),
                    source: ctx.required(child, "source")?.to_owned(),
                    component_type: child.get("type").unwrap_or(FMU_TYPE).to_owned(),
                    implementation: child.get("implementation").unwrap_or("any").to_owned(),
                    connectors: read_connectors(ctx, child)?,
                    parameter_bindings: read_bindings(ctx, child)?,
                    line: child.line,
                })),
                "System" => system
                    .elements
                    .push(SystemElement::System(read_system(ctx, child)?)),
                "SignalDictionaryReference" => {
                    system
                        .elements
                        .push(SystemElement::SignalDictionaryReference {
                            name: ctx.required(child, "name")?.to_owned(),
                            line: child.line,
                        })
                }
                _ => {}
            }
        }
    }
    for list in element.children_named(NS_SSD, "Connections") {
        for c in list.children_named(NS_SSD, "Connection") {
            let optional = |name: &str| c.get(name).filter(|s| !s.is_empty()).map(str::to_owned);
            system.connections.push(Connection {
                start_element: optional("startElement"),
                start_connector: ctx.required(c, "startConnector")?.to_owned(),
                end_element: optional("endElement"),
                end_connector: ctx.required(c, "endConnector")?.to_owned(),
                suppress_unit_conversion: ctx
                    .boolean(c, "suppressUnitConversion")?
                    .unwrap_or(false),
                transformation: transformation(ctx, c, NS_SSD)?,
                line: c.line,
            });
        }
    }
    Ok(system)
}

fn write_connectors(connectors: &[Connector]) -> Option<Element> {
    if connectors.is_empty() {
        return None;
    }
    let mut list = Element::new("ssd:Connectors");
    for c in connectors {
        let mut element = Element::new("ssd:Connector")
            .attr("name", c.name.clone())
            .attr("kind", c.kind.as_str());
        if let Some(t) = &c.connector_type {
            element = element.child(match t {
                ConnectorType::Real { unit } => {
                    Element::new("ssc:Real").opt_attr("unit", unit.clone())
                }
                ConnectorType::Integer => Element::new("ssc:Integer"),
                ConnectorType::Boolean => Element::new("ssc:Boolean"),
                ConnectorType::String => Element::new("ssc:String"),
                ConnectorType::Enumeration { name } => {
                    Element::new("ssc:Enumeration").attr("name", name.clone())
                }
                ConnectorType::Binary => Element::new("ssc:Binary"),
            });
        }
        list = list.child(element);
    }
    Some(list)
}

fn write_bindings(bindings: &[ParameterBinding]) -> Option<Element> {
    if bindings.is_empty() {
        return None;
    }
    let mut list = Element::new("ssd:ParameterBindings");
    for b in bindings {
        let mut element = Element::new("ssd:ParameterBinding")
            .opt_attr("source", b.source.clone())
            .opt_attr("prefix", (!b.prefix.is_empty()).then(|| b.prefix.clone()));
        if b.source_base_component {
            element = element.attr("sourceBase", "component");
        }
        if let Some(set) = &b.values {
            element = element.child(Element::new("ssd:ParameterValues").child(set.to_element()));
        }
        if let Some(m) = &b.mapping {
            let mut reference =
                Element::new("ssd:ParameterMapping").opt_attr("source", m.source.clone());
            if m.source_base_component {
                reference = reference.attr("sourceBase", "component");
            }
            element = element.child(reference);
        }
        list = list.child(element);
    }
    Some(list)
}

fn write_system(system: &System) -> Element {
    let mut element = Element::new("ssd:System").attr("name", system.name.clone());
    element
        .children
        .extend(write_connectors(&system.connectors));
    element
        .children
        .extend(write_bindings(&system.parameter_bindings));
    if !system.elements.is_empty() {
        let mut list = Element::new("ssd:Elements");
        for e in &system.elements {
            list = list.child(match e {
                SystemElement::Component(c) => {
                    let mut component = Element::new("ssd:Component")
                        .attr("name", c.name.clone())
                        .attr("type", c.component_type.clone())
                        .attr("source", c.source.clone());
                    if c.implementation != "any" {
                        component = component.attr("implementation", c.implementation.clone());
                    }
                    component.children.extend(write_connectors(&c.connectors));
                    component
                        .children
                        .extend(write_bindings(&c.parameter_bindings));
                    component
                }
                SystemElement::System(s) => write_system(s),
                SystemElement::SignalDictionaryReference { name, .. } => {
                    Element::new("ssd:SignalDictionaryReference")
                        .attr("name", name.clone())
                        .attr("dictionary", name.clone())
                }
            });
        }
        element = element.child(list);
    }
    if !system.connections.is_empty() {
        let mut list = Element::new("ssd:Connections");
        for c in &system.connections {
            let mut connection = Element::new("ssd:Connection")
                .opt_attr("startElement", c.start_element.clone())
                .attr("startConnector", c.start_connector.clone())
                .opt_attr("endElement", c.end_element.clone())
                .attr("endConnector", c.end_connector.clone());
            if c.suppress_unit_conversion {
                connection = connection.attr("suppressUnitConversion", "true");
            }
            if let Some(Transformation::Linear { factor, offset }) = c.transformation {
                connection = connection.child(
                    Element::new("ssc:LinearTransformation")
                        .attr("factor", format_double(factor))
                        .attr("offset", format_double(offset)),
                );
            }
            list = list.child(connection);
        }
        element = element.child(list);
    }
    if !system.annotations.is_empty() {
        element = element.child(write_annotations(&system.annotations));
    }
    element
}
