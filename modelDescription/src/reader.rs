//! Reader: modelDescription.xml -> [`ModelDescription`].
//!
//! Two passes: quick-xml events become a small element tree (names, raw attribute values and their
//! byte offsets), then the tree is mapped onto the types. The reader accepts any well-formed FMI 2.0
//! file: attributes in any order, comments, processing instructions, character and predefined entity
//! references, and it skips elements it has no type for (VendorAnnotations, Annotations, SourceFiles,
//! and anything a tool adds). Attribute values are normalised as XML 1.0 §3.3.3 says (literal tab,
//! line feed and carriage return become a space; `&#10;` stays a line feed). Structural errors carry the
//! 1-based line and column (in characters) of the offending element or attribute; whether the content
//! obeys the standard's rules is [`ModelDescription::validate`]'s job.
use quick_xml::events::attributes::AttrError;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use crate::{
    BaseUnit, Causality, CoSimulation, DefaultExperiment, DependencyKind, DisplayUnit,
    EnumerationAttributes, EnumerationItem, Initial, IntegerAttributes, LogCategory,
    ModelDescription, ModelExchange, ModelStructure, RealAttributes, ScalarVariable, SimpleType,
    SimpleTypeKind, Unit, Unknown, Variability, VariableKind, VariableNamingConvention,
};

/// What is wrong with a modelDescription.xml and where (1-based line and column).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("modelDescription.xml:{line}:{column}: {message}")]
pub struct ParseError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

impl ModelDescription {
    /// Parses an FMI 2.0 modelDescription.xml.
    ///
    /// Rejects files that are not well-formed XML, whose root is not `fmiModelDescription`, whose
    /// `fmiVersion` is not "2.0", that lack a required attribute or element, or whose attribute
    /// values do not have the XSD type (unsigned integer, integer, double, boolean, enumeration).
    pub fn from_xml(xml: &str) -> Result<Self, ParseError> {
        let doc = Document { input: xml };
        let root = doc.parse_tree()?;
        doc.model_description(&root)
    }

    /// Parses modelDescription.xml as stored in an .fmu. FMI 2.0 files are UTF-8: a UTF-8 byte
    /// order mark is skipped; UTF-16, a declared encoding other than UTF-8 and invalid UTF-8 are
    /// rejected (the last with the line and column of the first bad byte).
    pub fn from_xml_bytes(bytes: &[u8]) -> Result<Self, ParseError> {
        Self::from_xml(decode_utf8(bytes, "FMI 2.0")?)
    }
}

/// The text of a modelDescription.xml as stored in an .fmu: FMI 2.0 and 3.0 files are both UTF-8
/// (`standard` names the version in the messages). A UTF-8 byte order mark is skipped; UTF-16, a
/// declared encoding other than UTF-8 and invalid UTF-8 are rejected (the last with the line and
/// column of the first bad byte).
pub(crate) fn decode_utf8<'b>(bytes: &'b [u8], standard: &str) -> Result<&'b str, ParseError> {
    let at_start = |message: &str| ParseError {
        line: 1,
        column: 1,
        message: message.to_string(),
    };
    if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
        return Err(at_start(&format!(
            "the file is UTF-16; {standard} requires UTF-8"
        )));
    }
    let bytes = bytes.strip_prefix(&[0xEF, 0xBB, 0xBF]).unwrap_or(bytes);
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let valid = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or_default();
        let mut err = Document { input: valid }.error(valid.len(), "");
        err.message = format!(
            "invalid UTF-8 (byte 0x{:02X}); {standard} requires UTF-8",
            bytes[e.valid_up_to()]
        );
        err
    })?;
    if let Some(encoding) = declared_encoding(text) {
        if !encoding.eq_ignore_ascii_case("utf-8") && !encoding.eq_ignore_ascii_case("utf8") {
            let pos = text.find(encoding).unwrap_or(0);
            return Err(Document { input: text }.error(
                pos,
                format!(
                    "the XML declaration says encoding '{encoding}'; {standard} requires UTF-8"
                ),
            ));
        }
    }
    Ok(text)
}

/// The `fmiVersion` attribute of a modelDescription.xml as stored in an .fmu: what an importer reads
/// first, to choose between the FMI 2.0 reader ([`ModelDescription::from_xml_bytes`]) and the FMI 3.0
/// one ([`crate::fmi3::ModelDescription::from_xml_bytes`]).
pub fn fmi_version_of(bytes: &[u8]) -> Result<String, ParseError> {
    let text = decode_utf8(bytes, "FMI")?;
    let doc = Document { input: text };
    let root = doc.parse_tree()?;
    if root.name != "fmiModelDescription" {
        return Err(doc.error(
            root.pos,
            format!(
                "root element is <{}>, expected <fmiModelDescription>",
                root.name
            ),
        ));
    }
    doc.el(&root, "fmiModelDescription").req_str("fmiVersion")
}

/// The `encoding` of the XML declaration, if the document starts with one that names it.
fn declared_encoding(text: &str) -> Option<&str> {
    let decl = &text[..text.find("?>")?];
    if !decl.starts_with("<?xml") || !decl[5..].starts_with(char::is_whitespace) {
        return None;
    }
    let rest = &decl[decl.find("encoding")? + "encoding".len()..];
    let rest = rest.trim_start().strip_prefix('=')?.trim_start();
    let quote = rest.chars().next().filter(|c| *c == '"' || *c == '\'')?;
    let value = &rest[1..];
    Some(&value[..value.find(quote)?])
}

/// One element of the parsed tree.
pub(crate) struct Node {
    pub(crate) name: String,
    /// Byte offset of the element's `<`.
    pub(crate) pos: usize,
    attrs: Vec<RawAttr>,
    pub(crate) children: Vec<Node>,
}

/// An attribute as written (not yet normalised or unescaped).
pub(crate) struct RawAttr {
    name: String,
    raw: String,
    /// Byte offset of the attribute name.
    pos: usize,
}

impl Node {
    pub(crate) fn children<'n>(&'n self, name: &'n str) -> impl Iterator<Item = &'n Node> + 'n {
        self.children.iter().filter(move |c| c.name == name)
    }
}

pub(crate) struct Document<'a> {
    pub(crate) input: &'a str,
}

/// An element with the name it is reported under, e.g. `ScalarVariable 'x'`.
pub(crate) struct El<'d, 'n> {
    pub(crate) doc: &'d Document<'d>,
    pub(crate) node: &'n Node,
    pub(crate) ctx: String,
}

impl<'a> Document<'a> {
    pub(crate) fn error(&self, offset: usize, message: impl Into<String>) -> ParseError {
        let offset = offset.min(self.input.len());
        // Step back to a char boundary: offsets from quick-xml errors can point inside a character.
        let mut offset = offset;
        while !self.input.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &self.input[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        // A byte order mark is not a column.
        let line_text = before[line_start..].trim_start_matches('\u{feff}');
        let column = line_text.chars().count() + 1;
        ParseError {
            line,
            column,
            message: message.into(),
        }
    }

    /// Byte offset of `bytes` within the input, if it is a slice of it (quick-xml borrows from a `&str`).
    fn offset_of(&self, text: &str) -> Option<usize> {
        let start = self.input.as_ptr() as usize;
        let p = text.as_ptr() as usize;
        (p >= start && p <= start + self.input.len()).then(|| p - start)
    }

    fn node(&self, e: &BytesStart<'_>, fallback_pos: usize) -> Result<Node, ParseError> {
        let name_bytes = e.name();
        let pos = self
            .offset_of(name_bytes.as_ref())
            .map_or(fallback_pos, |p| p.saturating_sub(1));
        let name = name_bytes.as_ref().to_string();
        let mut attrs = Vec::new();
        for a in e.attributes() {
            let a = a.map_err(|err| self.attribute_syntax_error(pos, &name, err))?;
            let key = a.key.as_ref();
            let apos = self.offset_of(key).unwrap_or(pos);
            attrs.push(RawAttr {
                name: key.to_string(),
                raw: a.value.to_string(),
                pos: apos,
            });
        }
        Ok(Node {
            name,
            pos,
            attrs,
            children: Vec::new(),
        })
    }

    /// quick-xml reports attribute syntax errors relative to the tag content (after `<`).
    fn attribute_syntax_error(
        &self,
        element_pos: usize,
        element: &str,
        err: AttrError,
    ) -> ParseError {
        let at = |rel: usize| element_pos + 1 + rel;
        let (offset, what) = match err {
            AttrError::ExpectedEq(p) => {
                // quick-xml points past the name; point at the name itself.
                let before = &self.input[..at(p).min(self.input.len())];
                let trimmed = before.trim_end();
                let start = trimmed
                    .rfind(|c: char| c.is_whitespace())
                    .map_or(0, |i| i + 1);
                (
                    start,
                    format!("attribute {} must be followed by `=`", &trimmed[start..]),
                )
            }
            AttrError::ExpectedValue(p) => {
                (at(p), "`=` must be followed by a quoted value".to_string())
            }
            AttrError::UnquotedValue(p) => (
                at(p),
                "attribute value must be enclosed in quotes".to_string(),
            ),
            AttrError::ExpectedQuote(p, q) => (
                at(p),
                format!("attribute value is not closed by {}", q as char),
            ),
            AttrError::Duplicated(p, _) => {
                let key: String = self.input[at(p).min(self.input.len())..]
                    .chars()
                    .take_while(|c| *c != '=' && !c.is_whitespace())
                    .collect();
                (at(p), format!("attribute {key} is given more than once"))
            }
        };
        self.error(offset, format!("<{element}>: malformed attribute: {what}"))
    }

    pub(crate) fn parse_tree(&self) -> Result<Node, ParseError> {
        let mut reader = Reader::from_str(self.input);
        let mut stack: Vec<Node> = Vec::new();
        let mut root: Option<Node> = None;
        loop {
            let before = reader.buffer_position() as usize;
            let event = reader.read_event().map_err(|e| {
                self.error(
                    reader.error_position() as usize,
                    format!("XML syntax error: {e}"),
                )
            })?;
            let finished = match event {
                Event::Start(e) => {
                    stack.push(self.node(&e, before)?);
                    None
                }
                Event::Empty(e) => Some(self.node(&e, before)?),
                Event::End(_) => match stack.pop() {
                    Some(node) => Some(node),
                    None => return Err(self.error(before, "closing tag without an opening tag")),
                },
                Event::Eof => break,
                // Text, comments, CDATA, processing instructions, the declaration and a DOCTYPE carry
                // nothing FMI 2.0 defines (modelDescription has no text content outside annotations).
                _ => None,
            };
            if let Some(node) = finished {
                if let Some(parent) = stack.last_mut() {
                    parent.children.push(node);
                } else if root.is_some() {
                    return Err(
                        self.error(node.pos, format!("second root element <{}>", node.name))
                    );
                } else {
                    root = Some(node);
                }
            }
        }
        if let Some(open) = stack.last() {
            let opened = self.error(open.pos, "");
            return Err(self.error(
                self.input.len(),
                format!(
                    "unexpected end of file: <{}> (opened at line {}, column {}) is not closed",
                    open.name, opened.line, opened.column
                ),
            ));
        }
        root.ok_or_else(|| self.error(self.input.len(), "no root element: the file is empty"))
    }

    pub(crate) fn el<'d, 'n>(&'d self, node: &'n Node, ctx: impl Into<String>) -> El<'d, 'n> {
        El {
            doc: self,
            node,
            ctx: ctx.into(),
        }
    }

    fn model_description(&self, root: &Node) -> Result<ModelDescription, ParseError> {
        if root.name != "fmiModelDescription" {
            return Err(self.error(
                root.pos,
                format!(
                    "root element is <{}>, expected <fmiModelDescription>",
                    root.name
                ),
            ));
        }
        let el = self.el(root, "fmiModelDescription");
        let fmi_version = el.req_str("fmiVersion")?;
        if fmi_version != "2.0" {
            let at = el.attr("fmiVersion").map_or(root.pos, |a| a.pos);
            return Err(self.error(
                at,
                format!("fmiVersion is '{fmi_version}', but only FMI 2.0 (fmiVersion=\"2.0\") is supported"),
            ));
        }
        let variable_naming_convention = match el.opt_str("variableNamingConvention")? {
            None => VariableNamingConvention::Flat,
            Some(s) => match s.as_str() {
                "flat" => VariableNamingConvention::Flat,
                "structured" => VariableNamingConvention::Structured,
                _ => {
                    return Err(el.attr_error(
                        "variableNamingConvention",
                        format!(
                        "unknown variableNamingConvention '{s}' (expected one of flat, structured)"
                    ),
                    ))
                }
            },
        };
        let model_name = el.req_str("modelName")?;
        let guid = el.req_str("guid")?;

        let model_exchange = el
            .opt_single("ModelExchange")?
            .map(|n| self.model_exchange(n))
            .transpose()?;
        let co_simulation = el
            .opt_single("CoSimulation")?
            .map(|n| self.co_simulation(n))
            .transpose()?;
        let unit_definitions = match el.opt_single("UnitDefinitions")? {
            None => Vec::new(),
            Some(n) => n
                .children("Unit")
                .map(|u| self.unit(u))
                .collect::<Result<_, _>>()?,
        };
        let type_definitions = match el.opt_single("TypeDefinitions")? {
            None => Vec::new(),
            Some(n) => n
                .children("SimpleType")
                .map(|t| self.simple_type(t))
                .collect::<Result<_, _>>()?,
        };
        let log_categories = match el.opt_single("LogCategories")? {
            None => Vec::new(),
            Some(n) => n
                .children("Category")
                .map(|c| {
                    let el = self.el(c, "Category");
                    let name = el.req_str("name")?;
                    let el = self.el(c, format!("Category '{name}'"));
                    Ok(LogCategory {
                        name,
                        description: el.opt_str("description")?,
                    })
                })
                .collect::<Result<_, ParseError>>()?,
        };
        let default_experiment = match el.opt_single("DefaultExperiment")? {
            None => None,
            Some(n) => {
                let el = self.el(n, "DefaultExperiment");
                Some(DefaultExperiment {
                    start_time: el.opt_f64("startTime")?,
                    stop_time: el.opt_f64("stopTime")?,
                    tolerance: el.opt_f64("tolerance")?,
                    step_size: el.opt_f64("stepSize")?,
                })
            }
        };
        let model_variables = self
            .el(el.req_single("ModelVariables")?, "ModelVariables")
            .node
            .children("ScalarVariable")
            .map(|v| self.scalar_variable(v))
            .collect::<Result<_, _>>()?;
        let model_structure = self.model_structure(el.req_single("ModelStructure")?)?;

        Ok(ModelDescription {
            fmi_version,
            model_name,
            guid,
            description: el.opt_str("description")?,
            author: el.opt_str("author")?,
            version: el.opt_str("version")?,
            copyright: el.opt_str("copyright")?,
            license: el.opt_str("license")?,
            generation_tool: el.opt_str("generationTool")?,
            generation_date_and_time: el.opt_str("generationDateAndTime")?,
            variable_naming_convention,
            number_of_event_indicators: el.opt_u32("numberOfEventIndicators")?,
            model_exchange,
            co_simulation,
            unit_definitions,
            type_definitions,
            log_categories,
            default_experiment,
            model_variables,
            model_structure,
        })
    }

    fn model_exchange(&self, n: &Node) -> Result<ModelExchange, ParseError> {
        let el = self.el(n, "ModelExchange");
        Ok(ModelExchange {
            model_identifier: el.req_str("modelIdentifier")?,
            needs_execution_tool: el.flag("needsExecutionTool")?,
            completed_integrator_step_not_needed: el.flag("completedIntegratorStepNotNeeded")?,
            can_be_instantiated_only_once_per_process: el
                .flag("canBeInstantiatedOnlyOncePerProcess")?,
            can_not_use_memory_management_functions: el
                .flag("canNotUseMemoryManagementFunctions")?,
            can_get_and_set_fmu_state: el.flag("canGetAndSetFMUstate")?,
            can_serialize_fmu_state: el.flag("canSerializeFMUstate")?,
            provides_directional_derivative: el.flag("providesDirectionalDerivative")?,
        })
    }

    fn co_simulation(&self, n: &Node) -> Result<CoSimulation, ParseError> {
        let el = self.el(n, "CoSimulation");
        Ok(CoSimulation {
            model_identifier: el.req_str("modelIdentifier")?,
            needs_execution_tool: el.flag("needsExecutionTool")?,
            can_handle_variable_communication_step_size: el
                .flag("canHandleVariableCommunicationStepSize")?,
            can_interpolate_inputs: el.flag("canInterpolateInputs")?,
            max_output_derivative_order: el.opt_u32("maxOutputDerivativeOrder")?.unwrap_or(0),
            can_run_asynchronuously: el.flag("canRunAsynchronuously")?,
            can_be_instantiated_only_once_per_process: el
                .flag("canBeInstantiatedOnlyOncePerProcess")?,
            can_not_use_memory_management_functions: el
                .flag("canNotUseMemoryManagementFunctions")?,
            can_get_and_set_fmu_state: el.flag("canGetAndSetFMUstate")?,
            can_serialize_fmu_state: el.flag("canSerializeFMUstate")?,
            provides_directional_derivative: el.flag("providesDirectionalDerivative")?,
        })
    }

    fn unit(&self, n: &Node) -> Result<Unit, ParseError> {
        let name = self.el(n, "Unit").req_str("name")?;
        let el = self.el(n, format!("Unit '{name}'"));
        let base_unit = el
            .opt_single("BaseUnit")?
            .map(|b| self.base_unit(b, &name))
            .transpose()?;
        let display_units = n
            .children("DisplayUnit")
            .map(|d| {
                let dname = self
                    .el(d, format!("Unit '{name}' DisplayUnit"))
                    .req_str("name")?;
                let d = self.el(d, format!("Unit '{name}' DisplayUnit '{dname}'"));
                Ok(DisplayUnit {
                    name: dname,
                    factor: d.opt_f64("factor")?.unwrap_or(1.0),
                    offset: d.opt_f64("offset")?.unwrap_or(0.0),
                })
            })
            .collect::<Result<_, ParseError>>()?;
        Ok(Unit {
            name,
            base_unit,
            display_units,
        })
    }

    /// `<BaseUnit>` of the unit called `unit` (the same element in FMI 2.0 and 3.0).
    pub(crate) fn base_unit(&self, n: &Node, unit: &str) -> Result<BaseUnit, ParseError> {
        let b = self.el(n, format!("Unit '{unit}' BaseUnit"));
        let exp = |key: &str| b.opt_i32(key).map(|v| v.unwrap_or(0));
        Ok(BaseUnit {
            kg: exp("kg")?,
            m: exp("m")?,
            s: exp("s")?,
            a: exp("A")?,
            k: exp("K")?,
            mol: exp("mol")?,
            cd: exp("cd")?,
            rad: exp("rad")?,
            factor: b.opt_f64("factor")?.unwrap_or(1.0),
            offset: b.opt_f64("offset")?.unwrap_or(0.0),
        })
    }

    fn simple_type(&self, n: &Node) -> Result<SimpleType, ParseError> {
        let name = self.el(n, "SimpleType").req_str("name")?;
        let el = self.el(n, format!("SimpleType '{name}'"));
        let child = el.type_child()?;
        let t = self.el(child, format!("SimpleType '{name}' <{}>", child.name));
        let kind = match child.name.as_str() {
            "Real" => SimpleTypeKind::Real {
                quantity: t.opt_str("quantity")?,
                unit: t.opt_str("unit")?,
                display_unit: t.opt_str("displayUnit")?,
                relative_quantity: t.opt_bool("relativeQuantity")?,
                min: t.opt_f64("min")?,
                max: t.opt_f64("max")?,
                nominal: t.opt_f64("nominal")?,
                unbounded: t.opt_bool("unbounded")?,
            },
            "Integer" => SimpleTypeKind::Integer {
                quantity: t.opt_str("quantity")?,
                min: t.opt_i32("min")?,
                max: t.opt_i32("max")?,
            },
            "Boolean" => SimpleTypeKind::Boolean,
            "String" => SimpleTypeKind::String,
            _ => SimpleTypeKind::Enumeration {
                quantity: t.opt_str("quantity")?,
                items: child
                    .children("Item")
                    .map(|i| {
                        let iname = self
                            .el(i, format!("SimpleType '{name}' Item"))
                            .req_str("name")?;
                        let i = self.el(i, format!("SimpleType '{name}' Item '{iname}'"));
                        Ok(EnumerationItem {
                            name: iname,
                            value: i.req(|e| e.opt_i32("value"), "value")?,
                            description: i.opt_str("description")?,
                        })
                    })
                    .collect::<Result<_, ParseError>>()?,
            },
        };
        Ok(SimpleType {
            name,
            description: el.opt_str("description")?,
            kind,
        })
    }

    fn scalar_variable(&self, n: &Node) -> Result<ScalarVariable, ParseError> {
        let name = self.el(n, "ScalarVariable").req_str("name")?;
        let el = self.el(n, format!("ScalarVariable '{name}'"));
        let value_reference = el.req(|e| e.opt_u32("valueReference"), "valueReference")?;
        let causality = el
            .opt_enum("causality", Causality::from_xml_str, Causality::expected)?
            .unwrap_or_default();
        let variability = el
            .opt_enum(
                "variability",
                Variability::from_xml_str,
                Variability::expected,
            )?
            .unwrap_or_default();
        let initial = el.opt_enum("initial", Initial::from_xml_str, Initial::expected)?;
        let child = el.type_child()?;
        let t = self.el(child, format!("ScalarVariable '{name}' <{}>", child.name));
        let kind = match child.name.as_str() {
            "Real" => VariableKind::Real(RealAttributes {
                declared_type: t.opt_str("declaredType")?,
                quantity: t.opt_str("quantity")?,
                unit: t.opt_str("unit")?,
                display_unit: t.opt_str("displayUnit")?,
                relative_quantity: t.opt_bool("relativeQuantity")?,
                min: t.opt_f64("min")?,
                max: t.opt_f64("max")?,
                nominal: t.opt_f64("nominal")?,
                unbounded: t.opt_bool("unbounded")?,
                start: t.opt_f64("start")?,
                derivative: t.opt_u32("derivative")?,
                reinit: t.opt_bool("reinit")?,
            }),
            "Integer" => VariableKind::Integer(IntegerAttributes {
                declared_type: t.opt_str("declaredType")?,
                quantity: t.opt_str("quantity")?,
                min: t.opt_i32("min")?,
                max: t.opt_i32("max")?,
                start: t.opt_i32("start")?,
            }),
            "Boolean" => VariableKind::Boolean {
                declared_type: t.opt_str("declaredType")?,
                start: t.opt_bool("start")?,
            },
            "String" => VariableKind::String {
                declared_type: t.opt_str("declaredType")?,
                start: t.opt_str("start")?,
            },
            _ => VariableKind::Enumeration(EnumerationAttributes {
                declared_type: t.req_str("declaredType")?,
                quantity: t.opt_str("quantity")?,
                min: t.opt_i32("min")?,
                max: t.opt_i32("max")?,
                start: t.opt_i32("start")?,
            }),
        };
        Ok(ScalarVariable {
            name,
            value_reference,
            description: el.opt_str("description")?,
            causality,
            variability,
            initial,
            can_handle_multiple_set_per_time_instant: el
                .opt_bool("canHandleMultipleSetPerTimeInstant")?,
            kind,
        })
    }

    fn model_structure(&self, n: &Node) -> Result<ModelStructure, ParseError> {
        let el = self.el(n, "ModelStructure");
        let list = |name: &str| -> Result<Vec<Unknown>, ParseError> {
            match el.opt_single(name)? {
                None => Ok(Vec::new()),
                Some(l) => l
                    .children("Unknown")
                    .enumerate()
                    .map(|(i, u)| {
                        self.unknown(u, &format!("ModelStructure {name} Unknown #{}", i + 1))
                    })
                    .collect(),
            }
        };
        Ok(ModelStructure {
            outputs: list("Outputs")?,
            derivatives: list("Derivatives")?,
            initial_unknowns: list("InitialUnknowns")?,
        })
    }

    fn unknown(&self, n: &Node, ctx: &str) -> Result<Unknown, ParseError> {
        let el = self.el(n, ctx);
        let index = el.req(|e| e.opt_u32("index"), "index")?;
        let el = self.el(n, format!("{ctx} (index {index})"));
        let dependencies = match el.opt_str("dependencies")? {
            None => None,
            Some(s) => Some(
                s.split_whitespace()
                    .map(|item| {
                        parse_u32(item).ok_or_else(|| {
                            el.attr_error(
                                "dependencies",
                                format!(
                                    "{}: dependencies entry '{item}' is not an unsigned integer",
                                    el.ctx
                                ),
                            )
                        })
                    })
                    .collect::<Result<Vec<u32>, _>>()?,
            ),
        };
        let dependencies_kind = match el.opt_str("dependenciesKind")? {
            None => None,
            Some(s) => Some(
                s.split_whitespace()
                    .map(|item| {
                        DependencyKind::from_xml_str(item).ok_or_else(|| {
                            el.attr_error(
                                "dependenciesKind",
                                format!(
                                    "{}: unknown dependenciesKind '{item}' (expected one of {})",
                                    el.ctx,
                                    DependencyKind::expected()
                                ),
                            )
                        })
                    })
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        };
        Ok(Unknown {
            index,
            dependencies,
            dependencies_kind,
        })
    }
}

impl El<'_, '_> {
    pub(crate) fn attr(&self, name: &str) -> Option<&RawAttr> {
        self.node.attrs.iter().find(|a| a.name == name)
    }

    pub(crate) fn attr_error(&self, name: &str, message: String) -> ParseError {
        let pos = self.attr(name).map_or(self.node.pos, |a| a.pos);
        self.doc.error(pos, message)
    }

    /// The attribute's value, normalised and unescaped.
    pub(crate) fn opt_str(&self, name: &str) -> Result<Option<String>, ParseError> {
        let Some(a) = self.attr(name) else {
            return Ok(None);
        };
        attribute_value(&a.raw).map(Some).map_err(|m| {
            self.doc
                .error(a.pos, format!("{}: attribute {name}: {m}", self.ctx))
        })
    }

    pub(crate) fn req_str(&self, name: &str) -> Result<String, ParseError> {
        self.opt_str(name)?.ok_or_else(|| self.missing(name))
    }

    pub(crate) fn missing(&self, name: &str) -> ParseError {
        self.doc.error(
            self.node.pos,
            format!("{}: missing required attribute {name}", self.ctx),
        )
    }

    pub(crate) fn req<T>(
        &self,
        get: impl FnOnce(&Self) -> Result<Option<T>, ParseError>,
        name: &str,
    ) -> Result<T, ParseError> {
        get(self)?.ok_or_else(|| self.missing(name))
    }

    pub(crate) fn opt_parsed<T>(
        &self,
        name: &str,
        what: &str,
        parse: impl Fn(&str) -> Option<T>,
    ) -> Result<Option<T>, ParseError> {
        let Some(s) = self.opt_str(name)? else {
            return Ok(None);
        };
        match parse(&s) {
            Some(v) => Ok(Some(v)),
            None => Err(self.attr_error(name, format!("{}: {name} '{s}' is not {what}", self.ctx))),
        }
    }

    pub(crate) fn opt_u32(&self, name: &str) -> Result<Option<u32>, ParseError> {
        self.opt_parsed(name, "an unsigned integer (xs:unsignedInt)", parse_u32)
    }

    pub(crate) fn opt_i32(&self, name: &str) -> Result<Option<i32>, ParseError> {
        self.opt_parsed(name, "an integer (xs:int)", |s| {
            s.trim().parse::<i32>().ok()
        })
    }

    pub(crate) fn opt_f64(&self, name: &str) -> Result<Option<f64>, ParseError> {
        self.opt_parsed(name, "a number (xs:double)", parse_real)
    }

    pub(crate) fn opt_bool(&self, name: &str) -> Result<Option<bool>, ParseError> {
        self.opt_parsed(name, "a boolean (true, false, 1 or 0)", parse_bool)
    }

    /// A boolean attribute whose XSD default is false.
    pub(crate) fn flag(&self, name: &str) -> Result<bool, ParseError> {
        Ok(self.opt_bool(name)?.unwrap_or(false))
    }

    pub(crate) fn opt_enum<T>(
        &self,
        name: &str,
        parse: impl Fn(&str) -> Option<T>,
        expected: impl Fn() -> String,
    ) -> Result<Option<T>, ParseError> {
        let Some(s) = self.opt_str(name)? else {
            return Ok(None);
        };
        match parse(s.trim()) {
            Some(v) => Ok(Some(v)),
            None => Err(self.attr_error(
                name,
                format!(
                    "{}: unknown {name} '{s}' (expected one of {})",
                    self.ctx,
                    expected()
                ),
            )),
        }
    }

    /// The only child element called `name`, if any.
    pub(crate) fn opt_single<'s>(&'s self, name: &'s str) -> Result<Option<&'s Node>, ParseError> {
        let mut it = self.node.children(name);
        let first = it.next();
        if let Some(second) = it.next() {
            return Err(self
                .doc
                .error(second.pos, format!("{}: more than one <{name}>", self.ctx)));
        }
        Ok(first)
    }

    pub(crate) fn req_single<'s>(&'s self, name: &'s str) -> Result<&'s Node, ParseError> {
        self.opt_single(name)?.ok_or_else(|| {
            self.doc.error(
                self.node.pos,
                format!("{}: missing required element <{name}>", self.ctx),
            )
        })
    }

    /// The one type element (Real, Integer, Boolean, String or Enumeration) of a ScalarVariable or
    /// SimpleType.
    fn type_child(&self) -> Result<&Node, ParseError> {
        const TYPES: [&str; 5] = ["Real", "Integer", "Boolean", "String", "Enumeration"];
        let mut found = self
            .node
            .children
            .iter()
            .filter(|c| TYPES.contains(&c.name.as_str()));
        let first = found.next().ok_or_else(|| {
            self.doc.error(
                self.node.pos,
                format!(
                    "{}: missing type element (Real, Integer, Boolean, String or Enumeration)",
                    self.ctx
                ),
            )
        })?;
        if let Some(second) = found.next() {
            return Err(self.doc.error(
                second.pos,
                format!(
                    "{}: more than one type element (<{}> and <{}>)",
                    self.ctx, first.name, second.name
                ),
            ));
        }
        Ok(first)
    }
}

/// XML 1.0 §3.3.3 attribute-value normalisation (for CDATA attributes), then the predefined entities
/// and character references.
pub(crate) fn attribute_value(raw: &str) -> Result<String, String> {
    let normalised = raw.replace("\r\n", " ").replace(['\t', '\n', '\r'], " ");
    quick_xml::escape::unescape(&normalised)
        .map(|s| s.into_owned())
        .map_err(|e| e.to_string())
}

pub(crate) fn parse_u32(s: &str) -> Option<u32> {
    s.trim().parse::<u32>().ok()
}

pub(crate) fn parse_bool(s: &str) -> Option<bool> {
    match s.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

/// `xs:double`: decimal or scientific notation, `INF`, `-INF`, `+INF`, `NaN` (one parser for FMI 2.0
/// and 3.0 numbers).
pub(crate) fn parse_real(s: &str) -> Option<f64> {
    <f64 as crate::fmi3::number::XsdNumber>::parse_xsd(s)
}
