//! Writer: [`ModelDescription`] -> modelDescription.xml.
//!
//! Elements and attributes are written in the order of the FMI 2.0 XSD (`fmi2ModelDescription.xsd`);
//! attributes that are `None` are omitted, list elements that would be empty (UnitDefinitions,
//! TypeDefinitions, LogCategories, Outputs, Derivatives, InitialUnknowns) are omitted too, because the
//! XSD requires at least one child in each. Reals are written in Rust's shortest round-trip form, so
//! [`ModelDescription::from_xml`] gives back the identical `f64` (including `-0.0`, subnormals,
//! `INF`, `-INF` and `NaN` in the XSD's spelling).
use std::borrow::Cow;
use std::io::Cursor;

use quick_xml::events::attributes::Attribute;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::name::QName;
use quick_xml::Writer;

use crate::{
    BaseUnit, CoSimulation, DefaultExperiment, DependencyKind, ModelDescription, ModelExchange,
    ScalarVariable, SimpleType, SimpleTypeKind, Unit, Unknown, VariableKind,
    VariableNamingConvention,
};

impl ModelDescription {
    /// Writes the FMI 2.0 modelDescription.xml (UTF-8, with XML declaration, two-space indent).
    pub fn to_xml(&self) -> String {
        let mut out = XmlOut {
            w: Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2),
        };
        out.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
        out.model_description(self);
        let bytes = out.w.into_inner().into_inner();
        let mut xml = String::from_utf8(bytes).expect("the writer only emits UTF-8");
        xml.push('\n');
        xml
    }
}

/// Formats an `f64` as an `xs:double` that parses back to the identical value.
///
/// Rust's `{:?}` prints the shortest digit string that round-trips (`0.1`, `1e-300`, `-0.0`,
/// `1e300`), which is valid `xs:double` lexical form; only the non-finite values need the XSD spelling.
pub fn format_real(x: f64) -> String {
    crate::fmi3::number::XsdNumber::format_xsd(x)
}

/// Escapes an attribute value: the five markup characters, and the whitespace characters that an XML
/// parser would otherwise normalise to a space (XML 1.0 §3.3.3), so descriptions with line breaks or
/// tabs survive a round trip. Other control characters cannot be represented in XML 1.0 at all;
/// they are written as character references and [`ModelDescription::validate`] reports them.
pub(crate) fn escape_attribute(value: &str) -> String {
    let mut s = String::with_capacity(value.len());
    for c in value.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\t' => s.push_str("&#9;"),
            '\n' => s.push_str("&#10;"),
            '\r' => s.push_str("&#13;"),
            c if (c as u32) < 0x20 => s.push_str(&format!("&#{};", c as u32)),
            c => s.push(c),
        }
    }
    s
}

/// One element under construction: its attributes in the order they are pushed.
pub(crate) struct Element {
    pub(crate) start: BytesStart<'static>,
}

impl Element {
    pub(crate) fn new(name: &'static str) -> Self {
        Self {
            start: BytesStart::new(name),
        }
    }

    pub(crate) fn attr(&mut self, key: &'static str, value: &str) -> &mut Self {
        self.start.push_attribute(Attribute {
            key: QName(key),
            value: Cow::Owned(escape_attribute(value)),
        });
        self
    }

    pub(crate) fn opt_str(&mut self, key: &'static str, value: &Option<String>) -> &mut Self {
        if let Some(v) = value {
            self.attr(key, v);
        }
        self
    }

    pub(crate) fn real(&mut self, key: &'static str, value: f64) -> &mut Self {
        self.attr(key, &format_real(value))
    }

    pub(crate) fn opt_real(&mut self, key: &'static str, value: Option<f64>) -> &mut Self {
        if let Some(v) = value {
            self.real(key, v);
        }
        self
    }

    pub(crate) fn opt_int<T: ToString>(
        &mut self,
        key: &'static str,
        value: Option<T>,
    ) -> &mut Self {
        if let Some(v) = value {
            self.attr(key, &v.to_string());
        }
        self
    }

    pub(crate) fn bool(&mut self, key: &'static str, value: bool) -> &mut Self {
        self.attr(key, if value { "true" } else { "false" })
    }

    pub(crate) fn opt_bool(&mut self, key: &'static str, value: Option<bool>) -> &mut Self {
        if let Some(v) = value {
            self.bool(key, v);
        }
        self
    }

    /// A boolean attribute whose XSD default is `false`: written only when `true`.
    pub(crate) fn flag(&mut self, key: &'static str, value: bool) -> &mut Self {
        if value {
            self.bool(key, true);
        }
        self
    }
}

pub(crate) struct XmlOut {
    pub(crate) w: Writer<Cursor<Vec<u8>>>,
}

impl XmlOut {
    pub(crate) fn event(&mut self, e: Event<'_>) {
        self.w
            .write_event(e)
            .expect("writing to a Vec<u8> cannot fail");
    }

    pub(crate) fn empty(&mut self, e: Element) {
        self.event(Event::Empty(e.start));
    }

    pub(crate) fn open(&mut self, e: Element) {
        self.event(Event::Start(e.start));
    }

    pub(crate) fn close(&mut self, name: &'static str) {
        self.event(Event::End(BytesEnd::new(name)));
    }

    /// Writes `<name>` with the given children, or nothing when there are none.
    pub(crate) fn list<T>(
        &mut self,
        name: &'static str,
        items: &[T],
        mut child: impl FnMut(&mut Self, &T),
    ) {
        if items.is_empty() {
            return;
        }
        self.open(Element::new(name));
        for item in items {
            child(self, item);
        }
        self.close(name);
    }

    fn model_description(&mut self, md: &ModelDescription) {
        let mut root = Element::new("fmiModelDescription");
        root.attr("fmiVersion", &md.fmi_version)
            .attr("modelName", &md.model_name)
            .attr("guid", &md.guid)
            .opt_str("description", &md.description)
            .opt_str("author", &md.author)
            .opt_str("version", &md.version)
            .opt_str("copyright", &md.copyright)
            .opt_str("license", &md.license)
            .opt_str("generationTool", &md.generation_tool)
            .opt_str("generationDateAndTime", &md.generation_date_and_time);
        root.attr(
            "variableNamingConvention",
            match md.variable_naming_convention {
                VariableNamingConvention::Flat => "flat",
                VariableNamingConvention::Structured => "structured",
            },
        );
        root.opt_int("numberOfEventIndicators", md.number_of_event_indicators);
        self.open(root);

        if let Some(me) = &md.model_exchange {
            self.model_exchange(me);
        }
        if let Some(cs) = &md.co_simulation {
            self.co_simulation(cs);
        }
        self.list("UnitDefinitions", &md.unit_definitions, Self::unit);
        self.list("TypeDefinitions", &md.type_definitions, Self::simple_type);
        self.list("LogCategories", &md.log_categories, |out, c| {
            let mut e = Element::new("Category");
            e.attr("name", &c.name)
                .opt_str("description", &c.description);
            out.empty(e);
        });
        if let Some(de) = &md.default_experiment {
            self.default_experiment(de);
        }
        self.open(Element::new("ModelVariables"));
        for v in &md.model_variables {
            self.scalar_variable(v);
        }
        self.close("ModelVariables");

        let ms = &md.model_structure;
        if ms.outputs.is_empty() && ms.derivatives.is_empty() && ms.initial_unknowns.is_empty() {
            self.empty(Element::new("ModelStructure"));
        } else {
            self.open(Element::new("ModelStructure"));
            self.list("Outputs", &ms.outputs, Self::unknown);
            self.list("Derivatives", &ms.derivatives, Self::unknown);
            self.list("InitialUnknowns", &ms.initial_unknowns, Self::unknown);
            self.close("ModelStructure");
        }
        self.close("fmiModelDescription");
    }

    fn model_exchange(&mut self, me: &ModelExchange) {
        let mut e = Element::new("ModelExchange");
        e.attr("modelIdentifier", &me.model_identifier)
            .flag("needsExecutionTool", me.needs_execution_tool)
            .flag(
                "completedIntegratorStepNotNeeded",
                me.completed_integrator_step_not_needed,
            )
            .flag(
                "canBeInstantiatedOnlyOncePerProcess",
                me.can_be_instantiated_only_once_per_process,
            )
            .flag(
                "canNotUseMemoryManagementFunctions",
                me.can_not_use_memory_management_functions,
            )
            .flag("canGetAndSetFMUstate", me.can_get_and_set_fmu_state)
            .flag("canSerializeFMUstate", me.can_serialize_fmu_state)
            .flag(
                "providesDirectionalDerivative",
                me.provides_directional_derivative,
            );
        self.empty(e);
    }

    fn co_simulation(&mut self, cs: &CoSimulation) {
        let mut e = Element::new("CoSimulation");
        e.attr("modelIdentifier", &cs.model_identifier)
            .flag("needsExecutionTool", cs.needs_execution_tool)
            .flag(
                "canHandleVariableCommunicationStepSize",
                cs.can_handle_variable_communication_step_size,
            )
            .flag("canInterpolateInputs", cs.can_interpolate_inputs);
        if cs.max_output_derivative_order != 0 {
            e.attr(
                "maxOutputDerivativeOrder",
                &cs.max_output_derivative_order.to_string(),
            );
        }
        e.flag("canRunAsynchronuously", cs.can_run_asynchronuously)
            .flag(
                "canBeInstantiatedOnlyOncePerProcess",
                cs.can_be_instantiated_only_once_per_process,
            )
            .flag(
                "canNotUseMemoryManagementFunctions",
                cs.can_not_use_memory_management_functions,
            )
            .flag("canGetAndSetFMUstate", cs.can_get_and_set_fmu_state)
            .flag("canSerializeFMUstate", cs.can_serialize_fmu_state)
            .flag(
                "providesDirectionalDerivative",
                cs.provides_directional_derivative,
            );
        self.empty(e);
    }

    fn unit(&mut self, u: &Unit) {
        let mut e = Element::new("Unit");
        e.attr("name", &u.name);
        if u.base_unit.is_none() && u.display_units.is_empty() {
            self.empty(e);
            return;
        }
        self.open(e);
        if let Some(b) = &u.base_unit {
            self.base_unit(b);
        }
        for d in &u.display_units {
            let mut e = Element::new("DisplayUnit");
            e.attr("name", &d.name);
            // factor and offset have XSD defaults (1, 0); written always, so the file reads on its own.
            e.real("factor", d.factor).real("offset", d.offset);
            self.empty(e);
        }
        self.close("Unit");
    }

    pub(crate) fn base_unit(&mut self, b: &BaseUnit) {
        let mut e = Element::new("BaseUnit");
        for (key, exp) in [
            ("kg", b.kg),
            ("m", b.m),
            ("s", b.s),
            ("A", b.a),
            ("K", b.k),
            ("mol", b.mol),
            ("cd", b.cd),
            ("rad", b.rad),
        ] {
            if exp != 0 {
                e.attr(key, &exp.to_string());
            }
        }
        // Compare bit patterns, so that a factor of -0.0 or an offset of -0.0 is not lost.
        if b.factor.to_bits() != 1.0f64.to_bits() {
            e.real("factor", b.factor);
        }
        if b.offset.to_bits() != 0.0f64.to_bits() {
            e.real("offset", b.offset);
        }
        self.empty(e);
    }

    fn simple_type(&mut self, t: &SimpleType) {
        let mut e = Element::new("SimpleType");
        e.attr("name", &t.name)
            .opt_str("description", &t.description);
        self.open(e);
        match &t.kind {
            SimpleTypeKind::Real {
                quantity,
                unit,
                display_unit,
                relative_quantity,
                min,
                max,
                nominal,
                unbounded,
            } => {
                let mut e = Element::new("Real");
                e.opt_str("quantity", quantity)
                    .opt_str("unit", unit)
                    .opt_str("displayUnit", display_unit)
                    .opt_bool("relativeQuantity", *relative_quantity)
                    .opt_real("min", *min)
                    .opt_real("max", *max)
                    .opt_real("nominal", *nominal)
                    .opt_bool("unbounded", *unbounded);
                self.empty(e);
            }
            SimpleTypeKind::Integer { quantity, min, max } => {
                let mut e = Element::new("Integer");
                e.opt_str("quantity", quantity)
                    .opt_int("min", *min)
                    .opt_int("max", *max);
                self.empty(e);
            }
            SimpleTypeKind::Boolean => self.empty(Element::new("Boolean")),
            SimpleTypeKind::String => self.empty(Element::new("String")),
            SimpleTypeKind::Enumeration { quantity, items } => {
                let mut e = Element::new("Enumeration");
                e.opt_str("quantity", quantity);
                // The XSD requires at least one Item; an empty enumeration is written as an empty
                // element (validate() reports it) rather than silently dropped.
                if items.is_empty() {
                    self.empty(e);
                } else {
                    self.open(e);
                    for item in items {
                        let mut e = Element::new("Item");
                        e.attr("name", &item.name)
                            .attr("value", &item.value.to_string())
                            .opt_str("description", &item.description);
                        self.empty(e);
                    }
                    self.close("Enumeration");
                }
            }
        }
        self.close("SimpleType");
    }

    fn default_experiment(&mut self, de: &DefaultExperiment) {
        let mut e = Element::new("DefaultExperiment");
        e.opt_real("startTime", de.start_time)
            .opt_real("stopTime", de.stop_time)
            .opt_real("tolerance", de.tolerance)
            .opt_real("stepSize", de.step_size);
        self.empty(e);
    }

    fn scalar_variable(&mut self, v: &ScalarVariable) {
        let mut e = Element::new("ScalarVariable");
        e.attr("name", &v.name)
            .attr("valueReference", &v.value_reference.to_string())
            .opt_str("description", &v.description)
            .attr("causality", v.causality.as_str())
            .attr("variability", v.variability.as_str());
        if let Some(initial) = v.initial {
            e.attr("initial", initial.as_str());
        }
        e.opt_bool(
            "canHandleMultipleSetPerTimeInstant",
            v.can_handle_multiple_set_per_time_instant,
        );
        self.open(e);
        let child = match &v.kind {
            VariableKind::Real(r) => {
                let mut e = Element::new("Real");
                e.opt_str("declaredType", &r.declared_type)
                    .opt_str("quantity", &r.quantity)
                    .opt_str("unit", &r.unit)
                    .opt_str("displayUnit", &r.display_unit)
                    .opt_bool("relativeQuantity", r.relative_quantity)
                    .opt_real("min", r.min)
                    .opt_real("max", r.max)
                    .opt_real("nominal", r.nominal)
                    .opt_bool("unbounded", r.unbounded)
                    .opt_real("start", r.start)
                    .opt_int("derivative", r.derivative)
                    .opt_bool("reinit", r.reinit);
                e
            }
            VariableKind::Integer(i) => {
                let mut e = Element::new("Integer");
                e.opt_str("declaredType", &i.declared_type)
                    .opt_str("quantity", &i.quantity)
                    .opt_int("min", i.min)
                    .opt_int("max", i.max)
                    .opt_int("start", i.start);
                e
            }
            VariableKind::Boolean {
                declared_type,
                start,
            } => {
                let mut e = Element::new("Boolean");
                e.opt_str("declaredType", declared_type)
                    .opt_bool("start", *start);
                e
            }
            VariableKind::String {
                declared_type,
                start,
            } => {
                let mut e = Element::new("String");
                e.opt_str("declaredType", declared_type)
                    .opt_str("start", start);
                e
            }
            VariableKind::Enumeration(en) => {
                let mut e = Element::new("Enumeration");
                e.attr("declaredType", &en.declared_type)
                    .opt_str("quantity", &en.quantity)
                    .opt_int("min", en.min)
                    .opt_int("max", en.max)
                    .opt_int("start", en.start);
                e
            }
        };
        self.empty(child);
        self.close("ScalarVariable");
    }

    fn unknown(&mut self, u: &Unknown) {
        let mut e = Element::new("Unknown");
        e.attr("index", &u.index.to_string());
        if let Some(deps) = &u.dependencies {
            let list: Vec<String> = deps.iter().map(u32::to_string).collect();
            e.attr("dependencies", &list.join(" "));
        }
        if let Some(kinds) = &u.dependencies_kind {
            let list: Vec<&str> = kinds.iter().map(|k| DependencyKind::as_str(*k)).collect();
            e.attr("dependenciesKind", &list.join(" "));
        }
        self.empty(e);
    }
}
