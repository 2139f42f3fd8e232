//! Writer: [`ModelDescription`] -> FMI 3.0 modelDescription.xml, in the element order of
//! `fmi3ModelDescription.xsd` (through the FMI 2.0 writer's `XmlOut`: same escaping, same number
//! formatting, same indentation). Absent attributes are omitted, as are list elements that would be
//! empty (the XSD wants at least one child in UnitDefinitions, TypeDefinitions and LogCategories).
//! Within a variable the children come as the XSD's type extension chain orders them:
//! `<Dimension>`s, then `<Start>`s (String, Binary), then `<Alias>`es.
use std::io::Cursor;

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use super::number::{format_hex, XsdNumber};
use super::{
    ClockAttributes, CoSimulation, FloatType, IntType, InterfaceType, ModelDescription,
    TypeDefinition, TypeKind, Unit, Unknown, Variable, VariableKind,
};
use crate::writer::{Element, XmlOut};
use crate::{DependencyKind, VariableNamingConvention};

impl ModelDescription {
    /// Writes the FMI 3.0 modelDescription.xml (UTF-8, with XML declaration, two-space indent).
    pub fn to_xml(&self) -> String {
        let mut out = XmlOut {
            w: Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2),
        };
        out.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
        model_description(&mut out, self);
        let bytes = out.w.into_inner().into_inner();
        let mut xml = String::from_utf8(bytes).expect("the writer only emits UTF-8");
        xml.push('\n');
        xml
    }
}

/// Typed attribute writing on top of the FMI 2.0 writer's `Element`.
trait Attributes {
    fn number<T: XsdNumber>(&mut self, key: &'static str, value: Option<T>) -> &mut Self;
    fn list<T, F: Fn(&T) -> String>(
        &mut self,
        key: &'static str,
        values: Option<&[T]>,
        f: F,
    ) -> &mut Self;
    fn float_type<T: XsdNumber>(&mut self, t: &FloatType<T>) -> &mut Self;
    fn int_type<T: XsdNumber>(&mut self, t: &IntType<T>) -> &mut Self;
    fn clock(&mut self, c: &ClockAttributes) -> &mut Self;
    fn interface(&mut self, i: &InterfaceType) -> &mut Self;
}

impl Attributes for Element {
    fn number<T: XsdNumber>(&mut self, key: &'static str, value: Option<T>) -> &mut Self {
        if let Some(v) = value {
            self.attr(key, &v.format_xsd());
        }
        self
    }

    fn list<T, F: Fn(&T) -> String>(
        &mut self,
        key: &'static str,
        values: Option<&[T]>,
        f: F,
    ) -> &mut Self {
        if let Some(values) = values {
            let items: Vec<String> = values.iter().map(f).collect();
            self.attr(key, &items.join(" "));
        }
        self
    }

    fn float_type<T: XsdNumber>(&mut self, t: &FloatType<T>) -> &mut Self {
        self.opt_str("quantity", &t.quantity)
            .opt_str("unit", &t.unit)
            .opt_str("displayUnit", &t.display_unit)
            .opt_bool("relativeQuantity", t.relative_quantity)
            .opt_bool("unbounded", t.unbounded)
            .number("min", t.min)
            .number("max", t.max)
            .number("nominal", t.nominal)
    }

    fn int_type<T: XsdNumber>(&mut self, t: &IntType<T>) -> &mut Self {
        self.opt_str("quantity", &t.quantity)
            .number("min", t.min)
            .number("max", t.max)
    }

    fn clock(&mut self, c: &ClockAttributes) -> &mut Self {
        self.opt_bool("canBeDeactivated", c.can_be_deactivated)
            .number("priority", c.priority)
            .attr("intervalVariability", c.interval_variability.as_str())
            .number("intervalDecimal", c.interval_decimal)
            .number("shiftDecimal", c.shift_decimal)
            .opt_bool("supportsFraction", c.supports_fraction)
            .number("resolution", c.resolution)
            .number("intervalCounter", c.interval_counter)
            .number("shiftCounter", c.shift_counter)
    }

    fn interface(&mut self, i: &InterfaceType) -> &mut Self {
        self.attr("modelIdentifier", &i.model_identifier)
            .flag("needsExecutionTool", i.needs_execution_tool)
            .flag(
                "canBeInstantiatedOnlyOncePerProcess",
                i.can_be_instantiated_only_once_per_process,
            )
            .flag("canGetAndSetFMUState", i.can_get_and_set_fmu_state)
            .flag("canSerializeFMUState", i.can_serialize_fmu_state)
            .flag(
                "providesDirectionalDerivatives",
                i.provides_directional_derivatives,
            )
            .flag("providesAdjointDerivatives", i.provides_adjoint_derivatives)
            .flag(
                "providesPerElementDependencies",
                i.provides_per_element_dependencies,
            )
    }
}

fn model_description(out: &mut XmlOut, md: &ModelDescription) {
    let mut root = Element::new("fmiModelDescription");
    root.attr("fmiVersion", &md.fmi_version)
        .attr("modelName", &md.model_name)
        .attr("instantiationToken", &md.instantiation_token)
        .opt_str("description", &md.description)
        .opt_str("author", &md.author)
        .opt_str("version", &md.version)
        .opt_str("copyright", &md.copyright)
        .opt_str("license", &md.license)
        .opt_str("generationTool", &md.generation_tool)
        .opt_str("generationDateAndTime", &md.generation_date_and_time);
    if let Some(convention) = md.variable_naming_convention {
        root.attr(
            "variableNamingConvention",
            match convention {
                VariableNamingConvention::Flat => "flat",
                VariableNamingConvention::Structured => "structured",
            },
        );
    }
    out.open(root);

    if let Some(me) = &md.model_exchange {
        let mut e = Element::new("ModelExchange");
        e.interface(&me.interface)
            .flag(
                "needsCompletedIntegratorStep",
                me.needs_completed_integrator_step,
            )
            .flag(
                "providesEvaluateDiscreteStates",
                me.provides_evaluate_discrete_states,
            );
        out.empty(e);
    }
    if let Some(cs) = &md.co_simulation {
        co_simulation(out, cs);
    }
    if let Some(se) = &md.scheduled_execution {
        let mut e = Element::new("ScheduledExecution");
        e.interface(&se.interface);
        out.empty(e);
    }
    out.list("UnitDefinitions", &md.unit_definitions, unit);
    out.list("TypeDefinitions", &md.type_definitions, type_definition);
    out.list("LogCategories", &md.log_categories, |out, c| {
        let mut e = Element::new("Category");
        e.attr("name", &c.name)
            .opt_str("description", &c.description);
        out.empty(e);
    });
    if let Some(de) = &md.default_experiment {
        let mut e = Element::new("DefaultExperiment");
        e.opt_real("startTime", de.start_time)
            .opt_real("stopTime", de.stop_time)
            .opt_real("tolerance", de.tolerance)
            .opt_real("stepSize", de.step_size);
        out.empty(e);
    }
    out.open(Element::new("ModelVariables"));
    for v in &md.model_variables {
        variable(out, v);
    }
    out.close("ModelVariables");

    let ms = &md.model_structure;
    let lists: [(&'static str, &[Unknown]); 5] = [
        ("Output", &ms.outputs),
        (
            "ContinuousStateDerivative",
            &ms.continuous_state_derivatives,
        ),
        ("ClockedState", &ms.clocked_states),
        ("InitialUnknown", &ms.initial_unknowns),
        ("EventIndicator", &ms.event_indicators),
    ];
    if lists.iter().all(|(_, l)| l.is_empty()) {
        out.empty(Element::new("ModelStructure"));
    } else {
        out.open(Element::new("ModelStructure"));
        for (name, list) in lists {
            for u in list {
                unknown(out, name, u);
            }
        }
        out.close("ModelStructure");
    }
    out.close("fmiModelDescription");
}

fn co_simulation(out: &mut XmlOut, cs: &CoSimulation) {
    let mut e = Element::new("CoSimulation");
    e.interface(&cs.interface)
        .flag(
            "canHandleVariableCommunicationStepSize",
            cs.can_handle_variable_communication_step_size,
        )
        .opt_real("fixedInternalStepSize", cs.fixed_internal_step_size);
    if cs.max_output_derivative_order != 0 {
        e.number(
            "maxOutputDerivativeOrder",
            Some(cs.max_output_derivative_order),
        );
    }
    if cs.recommended_intermediate_input_smoothness != 0 {
        e.number(
            "recommendedIntermediateInputSmoothness",
            Some(cs.recommended_intermediate_input_smoothness),
        );
    }
    // Written also when false: an importer deciding whether to pass an intermediateUpdate callback reads
    // it, and "false" says so where an absent attribute leaves it to the XSD default.
    e.bool(
        "providesIntermediateUpdate",
        cs.provides_intermediate_update,
    )
    .flag(
        "mightReturnEarlyFromDoStep",
        cs.might_return_early_from_do_step,
    )
    .flag(
        "canReturnEarlyAfterIntermediateUpdate",
        cs.can_return_early_after_intermediate_update,
    )
    // Written even when false: our FMUs state it explicitly (issue 31), and a reader that
    // does not know the default sees the answer.
    .bool("hasEventMode", cs.has_event_mode)
    .flag(
        "providesEvaluateDiscreteStates",
        cs.provides_evaluate_discrete_states,
    );
    out.empty(e);
}

fn unit(out: &mut XmlOut, u: &Unit) {
    let mut e = Element::new("Unit");
    e.attr("name", &u.name);
    if u.base_unit.is_none() && u.display_units.is_empty() {
        out.empty(e);
        return;
    }
    out.open(e);
    if let Some(b) = &u.base_unit {
        out.base_unit(b);
    }
    for d in &u.display_units {
        let mut e = Element::new("DisplayUnit");
        e.attr("name", &d.name)
            .real("factor", d.factor)
            .real("offset", d.offset)
            .flag("inverse", d.inverse);
        out.empty(e);
    }
    out.close("Unit");
}

fn type_definition(out: &mut XmlOut, t: &TypeDefinition) {
    let tag: &'static str = match &t.kind {
        TypeKind::Float32(_) => "Float32Type",
        TypeKind::Float64(_) => "Float64Type",
        TypeKind::Int8(_) => "Int8Type",
        TypeKind::UInt8(_) => "UInt8Type",
        TypeKind::Int16(_) => "Int16Type",
        TypeKind::UInt16(_) => "UInt16Type",
        TypeKind::Int32(_) => "Int32Type",
        TypeKind::UInt32(_) => "UInt32Type",
        TypeKind::Int64(_) => "Int64Type",
        TypeKind::UInt64(_) => "UInt64Type",
        TypeKind::Boolean => "BooleanType",
        TypeKind::String => "StringType",
        TypeKind::Binary { .. } => "BinaryType",
        TypeKind::Enumeration { .. } => "EnumerationType",
        TypeKind::Clock(_) => "ClockType",
    };
    let mut e = Element::new(tag);
    e.attr("name", &t.name)
        .opt_str("description", &t.description);
    match &t.kind {
        TypeKind::Float32(f) => {
            e.float_type(f);
        }
        TypeKind::Float64(f) => {
            e.float_type(f);
        }
        TypeKind::Int8(i) => {
            e.int_type(i);
        }
        TypeKind::UInt8(i) => {
            e.int_type(i);
        }
        TypeKind::Int16(i) => {
            e.int_type(i);
        }
        TypeKind::UInt16(i) => {
            e.int_type(i);
        }
        TypeKind::Int32(i) => {
            e.int_type(i);
        }
        TypeKind::UInt32(i) => {
            e.int_type(i);
        }
        TypeKind::Int64(i) => {
            e.int_type(i);
        }
        TypeKind::UInt64(i) => {
            e.int_type(i);
        }
        TypeKind::Boolean | TypeKind::String => {}
        TypeKind::Binary {
            mime_type,
            max_size,
        } => {
            e.opt_str("mimeType", mime_type)
                .number("maxSize", *max_size);
        }
        TypeKind::Enumeration { attributes, items } => {
            e.int_type(attributes);
            // The XSD requires at least one Item; an empty enumeration is written as an empty
            // element (validate() reports it) rather than silently dropped.
            if !items.is_empty() {
                out.open(e);
                for item in items {
                    let mut e = Element::new("Item");
                    e.attr("name", &item.name)
                        .number("value", Some(item.value))
                        .opt_str("description", &item.description);
                    out.empty(e);
                }
                out.close(tag);
                return;
            }
        }
        TypeKind::Clock(c) => {
            e.clock(c);
        }
    }
    out.empty(e);
}

fn variable(out: &mut XmlOut, v: &Variable) {
    let tag: &'static str = v.variable_type().as_str();
    let mut e = Element::new(tag);
    e.attr("name", &v.name)
        .number("valueReference", Some(v.value_reference))
        .opt_str("description", &v.description)
        .attr("causality", v.causality.as_str());
    if let Some(variability) = v.variability {
        e.attr("variability", variability.as_str());
    }
    e.opt_bool(
        "canHandleMultipleSetPerTimeInstant",
        v.can_handle_multiple_set_per_time_instant,
    )
    .list("clocks", v.clocks.as_deref(), u32::to_string)
    .opt_str("declaredType", &v.declared_type);
    if let Some(initial) = v.initial {
        e.attr("initial", initial.as_str());
    }
    e.opt_bool("intermediateUpdate", v.intermediate_update)
        .number("previous", v.previous);
    let mut starts: &[String] = &[];
    let hex: Vec<String>;
    match &v.kind {
        VariableKind::Float32(f) => {
            e.float_type(&f.attributes)
                .list("start", f.start.as_deref(), |x| x.format_xsd())
                .number("derivative", f.derivative)
                .opt_bool("reinit", f.reinit);
        }
        VariableKind::Float64(f) => {
            e.float_type(&f.attributes)
                .list("start", f.start.as_deref(), |x| x.format_xsd())
                .number("derivative", f.derivative)
                .opt_bool("reinit", f.reinit);
        }
        VariableKind::Int8(i) => int_variable(&mut e, &i.attributes, i.start.as_deref()),
        VariableKind::UInt8(i) => int_variable(&mut e, &i.attributes, i.start.as_deref()),
        VariableKind::Int16(i) => int_variable(&mut e, &i.attributes, i.start.as_deref()),
        VariableKind::UInt16(i) => int_variable(&mut e, &i.attributes, i.start.as_deref()),
        VariableKind::Int32(i) => int_variable(&mut e, &i.attributes, i.start.as_deref()),
        VariableKind::UInt32(i) => int_variable(&mut e, &i.attributes, i.start.as_deref()),
        VariableKind::Int64(i) => int_variable(&mut e, &i.attributes, i.start.as_deref()),
        VariableKind::UInt64(i) => int_variable(&mut e, &i.attributes, i.start.as_deref()),
        VariableKind::Enumeration(i) => int_variable(&mut e, &i.attributes, i.start.as_deref()),
        VariableKind::Boolean { start } => {
            e.list("start", start.as_deref(), |b| b.to_string());
        }
        VariableKind::String { start } => starts = start,
        VariableKind::Binary {
            mime_type,
            max_size,
            start,
        } => {
            e.opt_str("mimeType", mime_type)
                .number("maxSize", *max_size);
            hex = start.iter().map(|b| format_hex(b)).collect();
            starts = &hex;
        }
        VariableKind::Clock(c) => {
            e.clock(c);
        }
    }
    if v.dimensions.is_empty() && starts.is_empty() && v.aliases.is_empty() {
        out.empty(e);
        return;
    }
    out.open(e);
    for d in &v.dimensions {
        let mut e = Element::new("Dimension");
        e.number("start", d.start)
            .number("valueReference", d.value_reference);
        out.empty(e);
    }
    for s in starts {
        let mut e = Element::new("Start");
        e.attr("value", s);
        out.empty(e);
    }
    for a in &v.aliases {
        let mut e = Element::new("Alias");
        e.attr("name", &a.name)
            .opt_str("description", &a.description)
            .opt_str("displayUnit", &a.display_unit);
        out.empty(e);
    }
    out.close(tag);
}

fn int_variable<T: XsdNumber>(e: &mut Element, attributes: &IntType<T>, start: Option<&[T]>) {
    e.int_type(attributes)
        .list("start", start, |x| x.format_xsd());
}

fn unknown(out: &mut XmlOut, tag: &'static str, u: &Unknown) {
    let mut e = Element::new(tag);
    e.number("valueReference", Some(u.value_reference))
        .list("dependencies", u.dependencies.as_deref(), u32::to_string)
        .list(
            "dependenciesKind",
            u.dependencies_kind.as_deref(),
            |k: &DependencyKind| k.as_str().to_string(),
        );
    out.empty(e);
}
