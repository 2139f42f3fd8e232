//! Reader: FMI 3.0 modelDescription.xml -> [`ModelDescription`].
//!
//! The same machinery as the FMI 2.0 reader (`crate::reader`: the element tree with byte offsets,
//! attribute normalisation, errors with line and column); only the mapping onto the types is new.
//! Elements without a type here (Annotations, TerminalsAndIcons, BuildConfiguration, ...) are skipped.
use super::number::{parse_hex, XsdNumber};
use super::{
    Alias, Causality, ClockAttributes, CoSimulation, Dimension, DisplayUnit, EnumerationItem,
    FloatType, FloatVariable, IntType, IntVariable, InterfaceType, IntervalVariability,
    ModelDescription, ModelExchange, ModelStructure, ScheduledExecution, TypeDefinition, TypeKind,
    Unit, Unknown, Variable, VariableKind, VariableType,
};
use crate::reader::{decode_utf8, parse_bool, Document, El, Node};
use crate::{
    DefaultExperiment, DependencyKind, Initial, LogCategory, ParseError, Variability,
    VariableNamingConvention,
};

impl ModelDescription {
    /// Parses an FMI 3.0 modelDescription.xml.
    ///
    /// Rejects files that are not well-formed XML, whose root is not `fmiModelDescription`, whose
    /// `fmiVersion` is not 3.x, that lack a required attribute or element, or whose attribute values
    /// do not have their XSD type (each integer type is range-checked: `xs:byte` for Int8, ...).
    pub fn from_xml(xml: &str) -> Result<Self, ParseError> {
        let doc = Document { input: xml };
        let root = doc.parse_tree()?;
        model_description(&doc, &root)
    }

    /// Parses modelDescription.xml as stored in an .fmu (UTF-8, see [`crate::fmi_version_of`]).
    pub fn from_xml_bytes(bytes: &[u8]) -> Result<Self, ParseError> {
        Self::from_xml(decode_utf8(bytes, "FMI 3.0")?)
    }
}

/// `3.<minor>[.<patch>][-suffix]`, the XSD's pattern for `fmiVersion`.
fn is_fmi3_version(s: &str) -> bool {
    let core = s.split_once('-').map_or(s, |(core, _)| core);
    let parts: Vec<&str> = core.split('.').collect();
    let number = |p: &str| {
        !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()) && (p == "0" || !p.starts_with('0'))
    };
    parts.first() == Some(&"3")
        && (2..=3).contains(&parts.len())
        && parts[1..].iter().all(|p| number(p))
}

fn model_description(doc: &Document<'_>, root: &Node) -> Result<ModelDescription, ParseError> {
    if root.name != "fmiModelDescription" {
        return Err(doc.error(
            root.pos,
            format!(
                "root element is <{}>, expected <fmiModelDescription>",
                root.name
            ),
        ));
    }
    let el = doc.el(root, "fmiModelDescription");
    let fmi_version = el.req_str("fmiVersion")?;
    if !is_fmi3_version(&fmi_version) {
        return Err(el.attr_error(
            "fmiVersion",
            format!(
                "fmiVersion is '{fmi_version}', but this reader reads FMI 3.0 (fmiVersion=\"3.0\")"
            ),
        ));
    }
    let variable_naming_convention = match el.opt_str("variableNamingConvention")? {
        None => None,
        Some(s) => Some(match s.as_str() {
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
        }),
    };
    let list = |name| children_of(&el, name);
    let model_exchange = el
        .opt_single("ModelExchange")?
        .map(|n| {
            let e = doc.el(n, "ModelExchange");
            Ok::<_, ParseError>(ModelExchange {
                interface: interface_type(&e)?,
                needs_completed_integrator_step: e.flag("needsCompletedIntegratorStep")?,
                provides_evaluate_discrete_states: e.flag("providesEvaluateDiscreteStates")?,
            })
        })
        .transpose()?;
    let co_simulation = el
        .opt_single("CoSimulation")?
        .map(|n| co_simulation(&doc.el(n, "CoSimulation")))
        .transpose()?;
    let scheduled_execution = el
        .opt_single("ScheduledExecution")?
        .map(|n| {
            Ok::<_, ParseError>(ScheduledExecution {
                interface: interface_type(&doc.el(n, "ScheduledExecution"))?,
            })
        })
        .transpose()?;
    let unit_definitions = list("UnitDefinitions")?
        .into_iter()
        .filter(|n| n.name == "Unit")
        .map(|n| unit(doc, n))
        .collect::<Result<_, _>>()?;
    let type_definitions = list("TypeDefinitions")?
        .into_iter()
        .filter(|n| n.name != "Annotations")
        .map(|n| type_definition(doc, n))
        .collect::<Result<_, _>>()?;
    let log_categories = list("LogCategories")?
        .into_iter()
        .filter(|n| n.name == "Category")
        .map(|c| {
            let name = doc.el(c, "Category").req_str("name")?;
            let el = doc.el(c, format!("Category '{name}'"));
            Ok(LogCategory {
                name,
                description: el.opt_str("description")?,
            })
        })
        .collect::<Result<_, ParseError>>()?;
    let default_experiment = el
        .opt_single("DefaultExperiment")?
        .map(|n| {
            let el = doc.el(n, "DefaultExperiment");
            Ok::<_, ParseError>(DefaultExperiment {
                start_time: el.opt_f64("startTime")?,
                stop_time: el.opt_f64("stopTime")?,
                tolerance: el.opt_f64("tolerance")?,
                step_size: el.opt_f64("stepSize")?,
            })
        })
        .transpose()?;
    let model_variables = doc
        .el(el.req_single("ModelVariables")?, "ModelVariables")
        .node
        .children
        .iter()
        .filter(|n| n.name != "Annotations")
        .map(|n| variable(doc, n))
        .collect::<Result<_, _>>()?;
    let ms = el.req_single("ModelStructure")?;
    let unknowns = |name: &str| -> Result<Vec<Unknown>, ParseError> {
        ms.children(name)
            .enumerate()
            .map(|(i, n)| unknown(doc, n, &format!("ModelStructure <{name}> #{}", i + 1)))
            .collect()
    };
    let model_structure = ModelStructure {
        outputs: unknowns("Output")?,
        continuous_state_derivatives: unknowns("ContinuousStateDerivative")?,
        clocked_states: unknowns("ClockedState")?,
        initial_unknowns: unknowns("InitialUnknown")?,
        event_indicators: unknowns("EventIndicator")?,
    };
    Ok(ModelDescription {
        fmi_version,
        model_name: el.req_str("modelName")?,
        instantiation_token: el.req_str("instantiationToken")?,
        description: el.opt_str("description")?,
        author: el.opt_str("author")?,
        version: el.opt_str("version")?,
        copyright: el.opt_str("copyright")?,
        license: el.opt_str("license")?,
        generation_tool: el.opt_str("generationTool")?,
        generation_date_and_time: el.opt_str("generationDateAndTime")?,
        variable_naming_convention,
        model_exchange,
        co_simulation,
        scheduled_execution,
        unit_definitions,
        type_definitions,
        log_categories,
        default_experiment,
        model_variables,
        model_structure,
    })
}

/// The children of the only `name` element of `el` (none if absent).
fn children_of<'s>(el: &'s El<'_, '_>, name: &'s str) -> Result<Vec<&'s Node>, ParseError> {
    Ok(el
        .opt_single(name)?
        .map(|n| n.children.iter().collect())
        .unwrap_or_default())
}

fn interface_type(el: &El<'_, '_>) -> Result<InterfaceType, ParseError> {
    Ok(InterfaceType {
        model_identifier: el.req_str("modelIdentifier")?,
        needs_execution_tool: el.flag("needsExecutionTool")?,
        can_be_instantiated_only_once_per_process: el
            .flag("canBeInstantiatedOnlyOncePerProcess")?,
        can_get_and_set_fmu_state: el.flag("canGetAndSetFMUState")?,
        can_serialize_fmu_state: el.flag("canSerializeFMUState")?,
        provides_directional_derivatives: el.flag("providesDirectionalDerivatives")?,
        provides_adjoint_derivatives: el.flag("providesAdjointDerivatives")?,
        provides_per_element_dependencies: el.flag("providesPerElementDependencies")?,
    })
}

fn co_simulation(el: &El<'_, '_>) -> Result<CoSimulation, ParseError> {
    Ok(CoSimulation {
        interface: interface_type(el)?,
        can_handle_variable_communication_step_size: el
            .flag("canHandleVariableCommunicationStepSize")?,
        fixed_internal_step_size: el.opt_f64("fixedInternalStepSize")?,
        max_output_derivative_order: el.opt_u32("maxOutputDerivativeOrder")?.unwrap_or(0),
        recommended_intermediate_input_smoothness: el
            .opt_i32("recommendedIntermediateInputSmoothness")?
            .unwrap_or(0),
        provides_intermediate_update: el.flag("providesIntermediateUpdate")?,
        might_return_early_from_do_step: el.flag("mightReturnEarlyFromDoStep")?,
        can_return_early_after_intermediate_update: el
            .flag("canReturnEarlyAfterIntermediateUpdate")?,
        has_event_mode: el.flag("hasEventMode")?,
        provides_evaluate_discrete_states: el.flag("providesEvaluateDiscreteStates")?,
    })
}

fn unit(doc: &Document<'_>, n: &Node) -> Result<Unit, ParseError> {
    let name = doc.el(n, "Unit").req_str("name")?;
    let el = doc.el(n, format!("Unit '{name}'"));
    let base_unit = el
        .opt_single("BaseUnit")?
        .map(|b| doc.base_unit(b, &name))
        .transpose()?;
    let display_units = n
        .children("DisplayUnit")
        .map(|d| {
            let dname = doc
                .el(d, format!("Unit '{name}' DisplayUnit"))
                .req_str("name")?;
            let d = doc.el(d, format!("Unit '{name}' DisplayUnit '{dname}'"));
            Ok(DisplayUnit {
                name: dname,
                factor: d.opt_f64("factor")?.unwrap_or(1.0),
                offset: d.opt_f64("offset")?.unwrap_or(0.0),
                inverse: d.flag("inverse")?,
            })
        })
        .collect::<Result<_, ParseError>>()?;
    Ok(Unit {
        name,
        base_unit,
        display_units,
    })
}

/// Typed attribute access on top of the FMI 2.0 reader's `El`.
trait Attributes {
    fn number<T: XsdNumber>(&self, name: &str) -> Result<Option<T>, ParseError>;
    fn number_list<T: XsdNumber>(&self, name: &str) -> Result<Option<Vec<T>>, ParseError>;
    fn u32_list(&self, name: &str) -> Result<Option<Vec<u32>>, ParseError>;
    fn float_type<T: XsdNumber>(&self) -> Result<FloatType<T>, ParseError>;
    fn int_type<T: XsdNumber>(&self) -> Result<IntType<T>, ParseError>;
    fn clock(&self) -> Result<ClockAttributes, ParseError>;
}

impl Attributes for El<'_, '_> {
    fn number<T: XsdNumber>(&self, name: &str) -> Result<Option<T>, ParseError> {
        self.opt_parsed(name, &format!("an {}", T::XSD), T::parse_xsd)
    }

    fn number_list<T: XsdNumber>(&self, name: &str) -> Result<Option<Vec<T>>, ParseError> {
        let Some(s) = self.opt_str(name)? else {
            return Ok(None);
        };
        s.split_whitespace()
            .map(|item| {
                T::parse_xsd(item).ok_or_else(|| {
                    self.attr_error(
                        name,
                        format!("{}: {name} entry '{item}' is not an {}", self.ctx, T::XSD),
                    )
                })
            })
            .collect::<Result<_, _>>()
            .map(Some)
    }

    fn u32_list(&self, name: &str) -> Result<Option<Vec<u32>>, ParseError> {
        self.number_list::<u32>(name)
    }

    fn float_type<T: XsdNumber>(&self) -> Result<FloatType<T>, ParseError> {
        Ok(FloatType {
            quantity: self.opt_str("quantity")?,
            unit: self.opt_str("unit")?,
            display_unit: self.opt_str("displayUnit")?,
            relative_quantity: self.opt_bool("relativeQuantity")?,
            unbounded: self.opt_bool("unbounded")?,
            min: self.number("min")?,
            max: self.number("max")?,
            nominal: self.number("nominal")?,
        })
    }

    fn int_type<T: XsdNumber>(&self) -> Result<IntType<T>, ParseError> {
        Ok(IntType {
            quantity: self.opt_str("quantity")?,
            min: self.number("min")?,
            max: self.number("max")?,
        })
    }

    fn clock(&self) -> Result<ClockAttributes, ParseError> {
        Ok(ClockAttributes {
            can_be_deactivated: self.opt_bool("canBeDeactivated")?,
            priority: self.opt_u32("priority")?,
            interval_variability: self.req(
                |e| {
                    e.opt_enum(
                        "intervalVariability",
                        IntervalVariability::from_xml_str,
                        IntervalVariability::expected,
                    )
                },
                "intervalVariability",
            )?,
            interval_decimal: self.number("intervalDecimal")?,
            shift_decimal: self.number("shiftDecimal")?,
            supports_fraction: self.opt_bool("supportsFraction")?,
            resolution: self.number("resolution")?,
            interval_counter: self.number("intervalCounter")?,
            shift_counter: self.number("shiftCounter")?,
        })
    }
}

fn type_definition(doc: &Document<'_>, n: &Node) -> Result<TypeDefinition, ParseError> {
    let name = doc.el(n, format!("<{}>", n.name)).req_str("name")?;
    let el = doc.el(n, format!("<{}> '{name}'", n.name));
    let kind = match n.name.as_str() {
        "Float32Type" => TypeKind::Float32(el.float_type()?),
        "Float64Type" => TypeKind::Float64(el.float_type()?),
        "Int8Type" => TypeKind::Int8(el.int_type()?),
        "UInt8Type" => TypeKind::UInt8(el.int_type()?),
        "Int16Type" => TypeKind::Int16(el.int_type()?),
        "UInt16Type" => TypeKind::UInt16(el.int_type()?),
        "Int32Type" => TypeKind::Int32(el.int_type()?),
        "UInt32Type" => TypeKind::UInt32(el.int_type()?),
        "Int64Type" => TypeKind::Int64(el.int_type()?),
        "UInt64Type" => TypeKind::UInt64(el.int_type()?),
        "BooleanType" => TypeKind::Boolean,
        "StringType" => TypeKind::String,
        "BinaryType" => TypeKind::Binary {
            mime_type: el.opt_str("mimeType")?,
            max_size: el.number("maxSize")?,
        },
        "EnumerationType" => TypeKind::Enumeration {
            attributes: el.int_type()?,
            items: n
                .children("Item")
                .map(|i| {
                    let iname = doc.el(i, format!("{} Item", el.ctx)).req_str("name")?;
                    let i = doc.el(i, format!("{} Item '{iname}'", el.ctx));
                    Ok(EnumerationItem {
                        name: iname,
                        value: i.req(|e| e.number("value"), "value")?,
                        description: i.opt_str("description")?,
                    })
                })
                .collect::<Result<_, ParseError>>()?,
        },
        "ClockType" => TypeKind::Clock(el.clock()?),
        other => {
            return Err(doc.error(
                n.pos,
                format!(
                "TypeDefinitions: unknown element <{other}> (expected Float64Type, Int32Type, ...)"
            ),
            ))
        }
    };
    Ok(TypeDefinition {
        name,
        description: el.opt_str("description")?,
        kind,
    })
}

fn variable(doc: &Document<'_>, n: &Node) -> Result<Variable, ParseError> {
    let Some(t) = VariableType::from_xml_str(&n.name) else {
        return Err(doc.error(
            n.pos,
            format!(
                "ModelVariables: unknown element <{}> (expected one of {})",
                n.name,
                VariableType::expected()
            ),
        ));
    };
    let name = doc.el(n, format!("<{}>", n.name)).req_str("name")?;
    let el = doc.el(n, format!("<{}> '{name}'", n.name));
    let float = |el: &El<'_, '_>| -> Result<_, ParseError> {
        Ok((el.opt_u32("derivative")?, el.opt_bool("reinit")?))
    };
    let start_elements = || -> Result<Vec<String>, ParseError> {
        n.children("Start")
            .map(|s| {
                Ok(doc
                    .el(s, format!("{} <Start>", el.ctx))
                    .opt_str("value")?
                    .unwrap_or_default())
            })
            .collect()
    };
    macro_rules! float_var {
        ($variant:ident) => {{
            let (derivative, reinit) = float(&el)?;
            VariableKind::$variant(FloatVariable {
                attributes: el.float_type()?,
                start: el.number_list("start")?,
                derivative,
                reinit,
            })
        }};
    }
    macro_rules! int_var {
        ($variant:ident) => {
            VariableKind::$variant(IntVariable {
                attributes: el.int_type()?,
                start: el.number_list("start")?,
            })
        };
    }
    let kind = match t {
        VariableType::Float32 => float_var!(Float32),
        VariableType::Float64 => float_var!(Float64),
        VariableType::Int8 => int_var!(Int8),
        VariableType::UInt8 => int_var!(UInt8),
        VariableType::Int16 => int_var!(Int16),
        VariableType::UInt16 => int_var!(UInt16),
        VariableType::Int32 => int_var!(Int32),
        VariableType::UInt32 => int_var!(UInt32),
        VariableType::Int64 => int_var!(Int64),
        VariableType::UInt64 => int_var!(UInt64),
        VariableType::Enumeration => {
            el.req_str("declaredType")?;
            int_var!(Enumeration)
        }
        VariableType::Boolean => VariableKind::Boolean {
            start: match el.opt_str("start")? {
                None => None,
                Some(s) => Some(
                    s.split_whitespace()
                        .map(|item| {
                            parse_bool(item).ok_or_else(|| {
                                el.attr_error(
                                    "start",
                                    format!(
                                        "{}: start entry '{item}' is not an xs:boolean",
                                        el.ctx
                                    ),
                                )
                            })
                        })
                        .collect::<Result<_, _>>()?,
                ),
            },
        },
        VariableType::String => VariableKind::String {
            start: start_elements()?,
        },
        VariableType::Binary => VariableKind::Binary {
            mime_type: el.opt_str("mimeType")?,
            max_size: el.number("maxSize")?,
            start: n
                .children("Start")
                .map(|s| {
                    let value = doc
                        .el(s, format!("{} <Start>", el.ctx))
                        .opt_str("value")?
                        .unwrap_or_default();
                    parse_hex(&value).ok_or_else(|| {
                        doc.error(
                            s.pos,
                            format!("{}: <Start value='{value}'> is not xs:hexBinary", el.ctx),
                        )
                    })
                })
                .collect::<Result<_, _>>()?,
        },
        VariableType::Clock => VariableKind::Clock(el.clock()?),
    };
    let dimensions = n
        .children("Dimension")
        .enumerate()
        .map(|(i, d)| {
            let d = doc.el(d, format!("{} <Dimension> #{}", el.ctx, i + 1));
            Ok(Dimension {
                start: d.number("start")?,
                value_reference: d.opt_u32("valueReference")?,
            })
        })
        .collect::<Result<_, ParseError>>()?;
    let aliases = n
        .children("Alias")
        .map(|a| {
            let aname = doc.el(a, format!("{} <Alias>", el.ctx)).req_str("name")?;
            let a = doc.el(a, format!("{} <Alias> '{aname}'", el.ctx));
            Ok(Alias {
                name: aname,
                description: a.opt_str("description")?,
                display_unit: a.opt_str("displayUnit")?,
            })
        })
        .collect::<Result<_, ParseError>>()?;
    Ok(Variable {
        value_reference: el.req(|e| e.opt_u32("valueReference"), "valueReference")?,
        description: el.opt_str("description")?,
        causality: el
            .opt_enum("causality", Causality::from_xml_str, Causality::expected)?
            .unwrap_or_default(),
        variability: el.opt_enum(
            "variability",
            Variability::from_xml_str,
            Variability::expected,
        )?,
        can_handle_multiple_set_per_time_instant: el
            .opt_bool("canHandleMultipleSetPerTimeInstant")?,
        clocks: el.u32_list("clocks")?,
        declared_type: el.opt_str("declaredType")?,
        initial: el.opt_enum("initial", Initial::from_xml_str, Initial::expected)?,
        intermediate_update: el.opt_bool("intermediateUpdate")?,
        previous: el.opt_u32("previous")?,
        dimensions,
        aliases,
        kind,
        name,
    })
}

fn unknown(doc: &Document<'_>, n: &Node, ctx: &str) -> Result<Unknown, ParseError> {
    let el = doc.el(n, ctx);
    let value_reference = el.req(|e| e.opt_u32("valueReference"), "valueReference")?;
    let el = doc.el(n, format!("{ctx} (valueReference {value_reference})"));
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
        value_reference,
        dependencies: el.u32_list("dependencies")?,
        dependencies_kind,
    })
}
