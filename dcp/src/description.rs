//! The DCP slave description (§5, dcpSlaveDescription.xsd): what a master needs to know of a slave
//! before it talks to it — its uuid, operating modes, time resolution, where it listens, its
//! variables with value references, types and start values, and which outputs depend on inputs.
//!
//! Written and read with quick-xml. The subset in use: `OpMode` (SoftRealTime, NonRealTime),
//! `TimeRes/Resolution`, `TransportProtocols/UDP_IPv4` (Control, DAT_input_output AvailablePort),
//! `CapabilityFlags`, `Variables/Variable` with Input, Output (with `Dependencies/Run`) or
//! Parameter and one scalar type element each. Elements outside it are skipped when read.

// 26 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::{Reader, Writer};

use crate::pdu::{DataType, OpMode};
use crate::time::Resolution;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Input,
    Output,
    Parameter,
}

impl Causality {
    fn element(self) -> &'static str {
        match self {
            Causality::Input => "Input",
            Causality::Output => "Output",
            Causality::Parameter => "Parameter",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u64,
    pub description: Option<String>,
    pub causality: Causality,
    pub data_type: DataType,
    /// The start value as written (a number).
    pub start: Option<String>,
    /// Outputs: the value references of the inputs this output depends on while running.
    pub depends_on: Vec<u64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SlaveDescription {
    pub name: String,
    pub uuid: [u8; 16],
    pub description: Option<String>,
    pub generation_tool: Option<String>,
    pub op_modes: Vec<OpMode>,
    pub resolution: Resolution,
    /// The resolution may be changed with CFG_time_res.
    pub resolution_fixed: bool,
    pub control_host: Option<String>,
    pub control_port: Option<u16>,
    /// The UDP port DAT_input_output is received on.
    pub data_port: Option<u16>,
    pub variables: Vec<Variable>,
}

#[derive(Debug, thiserror::Error)]
pub enum DescriptionError {
    #[error("XML: {0}")]
    Xml(String),
    #[error("{element}: {message}")]
    Invalid { element: String, message: String },
}

fn invalid(element: &str, message: impl Into<String>) -> DescriptionError {
    DescriptionError::Invalid {
        element: element.to_owned(),
        message: message.into(),
    }
}

/// The RFC 4122 text form of a uuid (§3.3.3.22).
pub fn uuid_text(uuid: &[u8; 16]) -> String {
    let hex: String = uuid.iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{}-{}-{}-{}-{}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// Reads a uuid from its text form (hyphens and braces ignored, 32 hex digits).
pub fn parse_uuid(text: &str) -> Option<[u8; 16]> {
    let digits: Vec<u8> = text
        .bytes()
        .filter(|b| !matches!(b, b'-' | b'{' | b'}'))
        .collect();
    if digits.len() != 32 {
        return None;
    }
    let mut uuid = [0u8; 16];
    for (i, pair) in digits.chunks(2).enumerate() {
        let s = std::str::from_utf8(pair).ok()?;
        uuid[i] = u8::from_str_radix(s, 16).ok()?;
    }
    Some(uuid)
}

impl SlaveDescription {
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The description as XML.
    pub fn to_xml(&self) -> String {
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        let io = |r: std::io::Result<()>| r.expect("writing XML to memory");
        io(w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))));
        let mut root = BytesStart::new("dcpSlaveDescription");
        root.push_attribute(("dcpMajorVersion", crate::MAJOR_VERSION.to_string().as_str()));
        root.push_attribute(("dcpMinorVersion", crate::MINOR_VERSION.to_string().as_str()));
        root.push_attribute(("dcpSlaveName", self.name.as_str()));
        root.push_attribute(("uuid", uuid_text(&self.uuid).as_str()));
        if let Some(d) = &self.description {
            root.push_attribute(("description", d.as_str()));
        }
        if let Some(g) = &self.generation_tool {
            root.push_attribute(("generationTool", g.as_str()));
        }
        root.push_attribute(("variableNamingConvention", "structured"));
        io(w.write_event(Event::Start(root)));

        io(w.write_event(Event::Start(BytesStart::new("OpMode"))));
        if self.op_modes.contains(&OpMode::Srt) {
            io(w.write_event(Event::Empty(BytesStart::new("SoftRealTime"))));
        }
        if self.op_modes.contains(&OpMode::Nrt) {
            let mut nrt = BytesStart::new("NonRealTime");
            nrt.push_attribute(("defaultSteps", "1"));
            nrt.push_attribute(("fixedSteps", "false"));
            nrt.push_attribute(("minSteps", "1"));
            nrt.push_attribute(("maxSteps", u32::MAX.to_string().as_str()));
            io(w.write_event(Event::Empty(nrt)));
        }
        io(w.write_event(Event::End(BytesEnd::new("OpMode"))));

        io(w.write_event(Event::Start(BytesStart::new("TimeRes"))));
        let mut res = BytesStart::new("Resolution");
        res.push_attribute(("numerator", self.resolution.numerator.to_string().as_str()));
        res.push_attribute((
            "denominator",
            self.resolution.denominator.to_string().as_str(),
        ));
        res.push_attribute((
            "fixed",
            if self.resolution_fixed {
                "true"
            } else {
                "false"
            },
        ));
        io(w.write_event(Event::Empty(res)));
        io(w.write_event(Event::End(BytesEnd::new("TimeRes"))));

        io(w.write_event(Event::Start(BytesStart::new("TransportProtocols"))));
        io(w.write_event(Event::Start(BytesStart::new("UDP_IPv4"))));
        let mut control = BytesStart::new("Control");
        if let Some(h) = &self.control_host {
            control.push_attribute(("host", h.as_str()));
        }
        if let Some(p) = self.control_port {
            control.push_attribute(("port", p.to_string().as_str()));
        }
        io(w.write_event(Event::Empty(control)));
        let mut data = BytesStart::new("DAT_input_output");
        if let Some(h) = &self.control_host {
            data.push_attribute(("host", h.as_str()));
        }
        io(w.write_event(Event::Start(data)));
        if let Some(p) = self.data_port {
            let mut port = BytesStart::new("AvailablePort");
            port.push_attribute(("port", p.to_string().as_str()));
            io(w.write_event(Event::Empty(port)));
        }
        io(w.write_event(Event::End(BytesEnd::new("DAT_input_output"))));
        io(w.write_event(Event::End(BytesEnd::new("UDP_IPv4"))));
        io(w.write_event(Event::End(BytesEnd::new("TransportProtocols"))));

        let mut flags = BytesStart::new("CapabilityFlags");
        flags.push_attribute(("canAcceptConfigPdus", "true"));
        flags.push_attribute(("canHandleReset", "true"));
        flags.push_attribute(("canHandleVariableSteps", "true"));
        flags.push_attribute(("canMonitorHeartbeat", "false"));
        flags.push_attribute(("canProvideLogOnRequest", "false"));
        flags.push_attribute(("canProvideLogOnNotification", "false"));
        io(w.write_event(Event::Empty(flags)));

        io(w.write_event(Event::Start(BytesStart::new("Variables"))));
        for v in &self.variables {
            let mut e = BytesStart::new("Variable");
            e.push_attribute(("name", v.name.as_str()));
            e.push_attribute(("valueReference", v.value_reference.to_string().as_str()));
            if let Some(d) = &v.description {
                e.push_attribute(("description", d.as_str()));
            }
            if v.causality == Causality::Parameter {
                e.push_attribute(("variability", "fixed"));
            }
            io(w.write_event(Event::Start(e)));
            io(w.write_event(Event::Start(BytesStart::new(v.causality.element()))));
            let mut t = BytesStart::new(v.data_type.element());
            if let Some(s) = &v.start {
                t.push_attribute(("start", s.as_str()));
            }
            io(w.write_event(Event::Empty(t)));
            if v.causality == Causality::Output {
                io(w.write_event(Event::Start(BytesStart::new("Dependencies"))));
                io(w.write_event(Event::Start(BytesStart::new("Run"))));
                for vr in &v.depends_on {
                    let mut d = BytesStart::new("Dependency");
                    d.push_attribute(("vr", vr.to_string().as_str()));
                    d.push_attribute(("dependencyKind", "dependent"));
                    io(w.write_event(Event::Empty(d)));
                }
                io(w.write_event(Event::End(BytesEnd::new("Run"))));
                io(w.write_event(Event::End(BytesEnd::new("Dependencies"))));
            }
            io(w.write_event(Event::End(BytesEnd::new(v.causality.element()))));
            io(w.write_event(Event::End(BytesEnd::new("Variable"))));
        }
        io(w.write_event(Event::End(BytesEnd::new("Variables"))));
        io(w.write_event(Event::End(BytesEnd::new("dcpSlaveDescription"))));
        let mut text = String::from_utf8(w.into_inner()).expect("UTF-8 XML");
        text.push('\n');
        text
    }

    /// Reads a description; errors name the element and attribute.
    pub fn from_xml(text: &str) -> Result<SlaveDescription, DescriptionError> {
        let mut reader = Reader::from_str(text);
        reader.config_mut().trim_text(true);
        let mut path: Vec<String> = Vec::new();
        let mut d = SlaveDescription {
            name: String::new(),
            uuid: [0; 16],
            description: None,
            generation_tool: None,
            op_modes: Vec::new(),
            resolution: Resolution {
                numerator: 1,
                denominator: 1000,
            },
            resolution_fixed: true,
            control_host: None,
            control_port: None,
            data_port: None,
            variables: Vec::new(),
        };
        let mut root_seen = false;
        let mut current: Option<Variable> = None;
        loop {
            let event = reader.read_event().map_err(|e| {
                DescriptionError::Xml(format!("at byte {}: {e}", reader.error_position()))
            })?;
            let (start, empty) = match &event {
                Event::Start(e) => (Some(e.clone()), false),
                Event::Empty(e) => (Some(e.clone()), true),
                Event::End(_) => {
                    let name = path.pop().unwrap_or_default();
                    if name == "Variable" {
                        if let Some(v) = current.take() {
                            finish_variable(&mut d, v)?;
                        }
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let e = start.expect("start or empty");
            let name = e.name().as_ref().to_owned();
            let mut attributes = std::collections::HashMap::new();
            for a in e.attributes() {
                let a = a.map_err(|err| DescriptionError::Xml(format!("{name}: {err}")))?;
                let value = a
                    .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                    .map_err(|err| DescriptionError::Xml(format!("{name}: {err}")))?;
                attributes.insert(a.key.as_ref().to_owned(), value.into_owned());
            }
            let at = |k: &str| attributes.get(k).cloned();
            let number = |k: &str| -> Result<Option<u64>, DescriptionError> {
                at(k)
                    .map(|v| {
                        v.trim().parse::<u64>().map_err(|_| {
                            invalid(&name, format!("{k} = \"{v}\" is not an unsigned integer"))
                        })
                    })
                    .transpose()
            };
            let parent = path.last().map(String::as_str).unwrap_or("");
            match (parent, name.as_str()) {
                ("", "dcpSlaveDescription") => {
                    root_seen = true;
                    let major = number("dcpMajorVersion")?;
                    if major != Some(u64::from(crate::MAJOR_VERSION)) {
                        return Err(invalid(
                            &name,
                            format!("dcpMajorVersion {major:?}: only DCP 1 is supported"),
                        ));
                    }
                    d.name =
                        at("dcpSlaveName").ok_or_else(|| invalid(&name, "missing dcpSlaveName"))?;
                    let uuid = at("uuid").ok_or_else(|| invalid(&name, "missing uuid"))?;
                    d.uuid = parse_uuid(&uuid).ok_or_else(|| {
                        invalid(&name, format!("uuid \"{uuid}\" is not 32 hex digits"))
                    })?;
                    d.description = at("description");
                    d.generation_tool = at("generationTool");
                }
                ("", other) => {
                    return Err(invalid(
                        other,
                        "the root element must be dcpSlaveDescription",
                    ))
                }
                ("OpMode", "SoftRealTime") => d.op_modes.push(OpMode::Srt),
                ("OpMode", "NonRealTime") => d.op_modes.push(OpMode::Nrt),
                ("OpMode", "HardRealTime") => d.op_modes.push(OpMode::Hrt),
                ("TimeRes", "Resolution") => {
                    let n = number("numerator")?.unwrap_or(1);
                    let den = number("denominator")?.unwrap_or(1000);
                    if n == 0 || den == 0 || n > u64::from(u32::MAX) || den > u64::from(u32::MAX) {
                        return Err(invalid(
                            &name,
                            "numerator and denominator must be in 1..=4294967295",
                        ));
                    }
                    d.resolution = Resolution {
                        numerator: n as u32,
                        denominator: den as u32,
                    };
                    d.resolution_fixed = at("fixed").is_none_or(|v| v == "true" || v == "1");
                }
                ("UDP_IPv4", "Control") => {
                    d.control_host = at("host");
                    d.control_port = number("port")?
                        .map(|p| u16::try_from(p).map_err(|_| invalid(&name, "port above 65535")))
                        .transpose()?;
                }
                ("DAT_input_output", "AvailablePort") => {
                    d.data_port = number("port")?
                        .map(|p| u16::try_from(p).map_err(|_| invalid(&name, "port above 65535")))
                        .transpose()?;
                }
                ("Variables", "Variable") => {
                    let var_name = at("name").ok_or_else(|| invalid(&name, "missing name"))?;
                    let vr = number("valueReference")?.ok_or_else(|| {
                        invalid(&format!("Variable {var_name}"), "missing valueReference")
                    })?;
                    current = Some(Variable {
                        name: var_name,
                        value_reference: vr,
                        description: at("description"),
                        causality: Causality::Input,
                        data_type: DataType::Binary,
                        start: None,
                        depends_on: Vec::new(),
                    });
                }
                ("Variable", c @ ("Input" | "Output" | "Parameter")) => {
                    if let Some(v) = current.as_mut() {
                        v.causality = match c {
                            "Input" => Causality::Input,
                            "Output" => Causality::Output,
                            _ => Causality::Parameter,
                        };
                    }
                }
                ("Input" | "Output" | "Parameter", t) if DataType::from_element(t).is_some() => {
                    if let Some(v) = current.as_mut() {
                        v.data_type = DataType::from_element(t).expect("checked");
                        v.start = at("start");
                    }
                }
                // What this implementation cannot run is refused by name, never read as something
                // else: a structural parameter sizes other variables, and a variable with
                // Dimensions is an array whose values would not fit a scalar's place in a PDU.
                ("Variable", "StructuralParameter") => {
                    let var = current.as_ref().map_or("?", |v| v.name.as_str());
                    return Err(invalid(
                        &format!("Variable {var}"),
                        "StructuralParameter: structural parameters (§5.13.6, Figure 31) are not supported; this implementation exchanges scalar inputs, outputs and parameters only",
                    ));
                }
                ("Input" | "Output" | "Parameter", "Dimensions") | ("Dimensions", "Dimension")
                    if empty || name == "Dimension" =>
                {
                    let (var, causality) = current
                        .as_ref()
                        .map_or(("?", "?"), |v| (v.name.as_str(), v.causality.element()));
                    let size = match (at("constant"), at("linkedVR")) {
                        (Some(c), _) => format!(" constant=\"{c}\""),
                        (None, Some(l)) => format!(" linkedVR=\"{l}\""),
                        (None, None) => String::new(),
                    };
                    return Err(invalid(
                        &format!("Variable {var}"),
                        format!("{causality}/Dimensions{}{size}: arrays (Dimensions, §5.13.6) are not supported; this implementation exchanges scalar inputs, outputs and parameters only", if name == "Dimension" { "/Dimension" } else { "" }),
                    ));
                }
                ("Run", "Dependency") => {
                    if let Some(v) = current.as_mut() {
                        let vr = number("vr")?.ok_or_else(|| invalid(&name, "missing vr"))?;
                        v.depends_on.push(vr);
                    }
                }
                _ => {}
            }
            if !empty {
                path.push(name);
            } else if name == "Variable" {
                if let Some(v) = current.take() {
                    finish_variable(&mut d, v)?;
                }
            }
        }
        if !root_seen {
            return Err(invalid("dcpSlaveDescription", "missing"));
        }
        if d.op_modes.is_empty() {
            return Err(invalid("OpMode", "no operating mode"));
        }
        Ok(d)
    }
}

fn finish_variable(d: &mut SlaveDescription, v: Variable) -> Result<(), DescriptionError> {
    let element = format!("Variable {}", v.name);
    if v.data_type == DataType::Binary && v.start.is_none() {
        return Err(invalid(
            &element,
            "no Input, Output or Parameter with a type element",
        ));
    }
    if d.variables
        .iter()
        .any(|o| o.value_reference == v.value_reference)
    {
        return Err(invalid(
            &element,
            format!("valueReference {} is used twice", v.value_reference),
        ));
    }
    if d.variables.iter().any(|o| o.name == v.name) {
        return Err(invalid(&element, "the name is used twice"));
    }
    d.variables.push(v);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uuids_round_trip() {
        let text = "b5279485-720d-4542-9f29-bee4d9a75ef9";
        let uuid = parse_uuid(text).unwrap();
        assert_eq!(uuid[0], 0xb5);
        assert_eq!(uuid[15], 0xf9);
        assert_eq!(uuid_text(&uuid), text);
        assert!(parse_uuid("xyz").is_none());
    }

    #[test]
    fn reads_the_dcplib_example_layout() {
        // The layout of DCPLib's example slave description (written here by hand).
        let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<dcpSlaveDescription dcpMajorVersion="1" dcpMinorVersion="0" dcpSlaveName="dcpslave" uuid="b5279485-720d-4542-9f29-bee4d9a75ef9">
  <OpMode><SoftRealTime/></OpMode>
  <TimeRes><Resolution numerator="1" denominator="100" fixed="true" recommended="true"/></TimeRes>
  <TransportProtocols><UDP_IPv4><Control host="127.0.0.1" port="8080"/>
    <DAT_input_output host="127.0.0.1"><AvailablePortRange from="2048" to="65535"/></DAT_input_output>
  </UDP_IPv4></TransportProtocols>
  <CapabilityFlags canAcceptConfigPdus="true"/>
  <Variables>
    <Variable name="y" valueReference="1"><Output><Float64 start="10.0"/></Output></Variable>
    <Variable name="a" valueReference="2"><Input><Float64 start="0"/></Input></Variable>
  </Variables>
</dcpSlaveDescription>"#;
        let d = SlaveDescription::from_xml(xml).unwrap();
        assert_eq!(d.name, "dcpslave");
        assert_eq!(d.op_modes, vec![OpMode::Srt]);
        assert_eq!(
            d.resolution,
            Resolution {
                numerator: 1,
                denominator: 100
            }
        );
        assert_eq!(d.control_port, Some(8080));
        assert_eq!(d.variables.len(), 2);
        assert_eq!(d.variables[0].causality, Causality::Output);
        assert_eq!(d.variables[1].value_reference, 2);
        assert_eq!(d.variables[1].data_type, DataType::Float64);
        // Our writer's output reads back the same.
        assert_eq!(SlaveDescription::from_xml(&d.to_xml()).unwrap(), d);
    }

    #[test]
    fn bad_descriptions_name_the_element() {
        let e = SlaveDescription::from_xml("<fmiModelDescription/>").unwrap_err();
        assert!(e.to_string().contains("dcpSlaveDescription"), "{e}");
        let e = SlaveDescription::from_xml(
            r#"<dcpSlaveDescription dcpMajorVersion="1" dcpMinorVersion="0" dcpSlaveName="s" uuid="1"><OpMode><NonRealTime/></OpMode></dcpSlaveDescription>"#,
        )
        .unwrap_err();
        assert!(e.to_string().contains("uuid"), "{e}");
    }

    /// DCPLib's example/struc_param_master/StrucParam-Slave-Description.xml, its Variables as
    /// written there: an array output and input sized by a structural parameter.
    const STRUC_PARAM_VARIABLES: &str = r#"<Variables>
		<Variable name="y" valueReference="1" >
			<Output>
				<Float64 />
				<Dimensions>
					<Dimension linkedVR="3" />
				</Dimensions>
			</Output>
		</Variable>
		<Variable name="a" valueReference="2" >
			<Input>
				<Float64 start="0 " />
				<Dimensions>
					<Dimension linkedVR="3" />
				</Dimensions>
			</Input>
		</Variable>
		<Variable name="dim" valueReference="3" variability="fixed" >
			<StructuralParameter>
				<Uint16 start="8" />
			</StructuralParameter>
		</Variable>
	</Variables>"#;

    fn with_variables(variables: &str) -> String {
        format!(
            r#"<dcpSlaveDescription dcpMajorVersion="1" dcpMinorVersion="0" dcpSlaveName="s" uuid="b5279485-720d-4542-9f29-bee4d9a75ef9"><OpMode><NonRealTime/></OpMode>{variables}</dcpSlaveDescription>"#
        )
    }

    #[test]
    fn arrays_and_structural_parameters_are_refused_by_name() {
        let e = SlaveDescription::from_xml(&with_variables(STRUC_PARAM_VARIABLES)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "Variable y: Output/Dimensions/Dimension linkedVR=\"3\": arrays (Dimensions, §5.13.6) are not supported; this implementation exchanges scalar inputs, outputs and parameters only"
        );
        // Without the arrays, the structural parameter is named.
        let only_dim = STRUC_PARAM_VARIABLES
            .split("<Variable name=\"dim\"")
            .nth(1)
            .unwrap();
        let e = SlaveDescription::from_xml(&with_variables(&format!(
            "<Variables><Variable name=\"dim\"{only_dim}"
        )))
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("Variable dim: StructuralParameter: structural parameters"),
            "{e}"
        );
        // A constant size is named the same way.
        let e = SlaveDescription::from_xml(&with_variables(
            r#"<Variables><Variable name="v" valueReference="4"><Input><Float64/><Dimensions><Dimension constant="3"/></Dimensions></Input></Variable></Variables>"#,
        ))
        .unwrap_err();
        assert!(
            e.to_string()
                .contains("Input/Dimensions/Dimension constant=\"3\": arrays"),
            "{e}"
        );
    }
}
