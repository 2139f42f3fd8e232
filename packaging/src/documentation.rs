//! `documentation/index.html`: the FMU's interface as a human-readable page (variables with units
//! and descriptions, units, enumerations, capabilities), generated from the modelDescription.

use std::fmt::Write;

use model_description::{
    Causality, Initial, ModelDescription, ScalarVariable, SimpleTypeKind, Variability, VariableKind,
};

/// Escapes text for HTML element content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

fn causality(c: Causality) -> &'static str {
    c.as_str()
}

fn variability(v: Variability) -> &'static str {
    v.as_str()
}

fn initial(i: Option<Initial>) -> &'static str {
    i.map_or("", Initial::as_str)
}

fn number(x: f64) -> String {
    model_description::format_real(x)
}

fn type_and_start(md: &ModelDescription, v: &ScalarVariable) -> (String, String, String) {
    let range = |min: Option<String>, max: Option<String>| match (min, max) {
        (None, None) => String::new(),
        (a, b) => format!(
            "[{}, {}]",
            a.unwrap_or_else(|| "−∞".into()),
            b.unwrap_or_else(|| "∞".into())
        ),
    };
    match &v.kind {
        VariableKind::Real(r) => (
            r.declared_type.clone().unwrap_or_else(|| "Real".into()),
            r.start.map(number).unwrap_or_default(),
            range(r.min.map(number), r.max.map(number)),
        ),
        VariableKind::Integer(i) => (
            i.declared_type.clone().unwrap_or_else(|| "Integer".into()),
            i.start.map(|s| s.to_string()).unwrap_or_default(),
            range(i.min.map(|x| x.to_string()), i.max.map(|x| x.to_string())),
        ),
        VariableKind::Boolean {
            declared_type,
            start,
        } => (
            declared_type.clone().unwrap_or_else(|| "Boolean".into()),
            start.map(|b| b.to_string()).unwrap_or_default(),
            String::new(),
        ),
        VariableKind::String {
            declared_type,
            start,
        } => (
            declared_type.clone().unwrap_or_else(|| "String".into()),
            start
                .as_ref()
                .map(|s| format!("\"{s}\""))
                .unwrap_or_default(),
            String::new(),
        ),
        VariableKind::Enumeration(e) => {
            let item = |value: i32| {
                md.simple_type(&e.declared_type)
                    .and_then(|t| match &t.kind {
                        SimpleTypeKind::Enumeration { items, .. } => {
                            items.iter().find(|i| i.value == value)
                        }
                        _ => None,
                    })
                    .map_or(value.to_string(), |i| format!("{} ({})", value, i.name))
            };
            (
                e.declared_type.clone(),
                e.start.map(item).unwrap_or_default(),
                String::new(),
            )
        }
    }
}

/// The HTML page.
pub fn index_html(md: &ModelDescription) -> String {
    let e = escape;
    let mut h = String::new();
    let title = e(&md.model_name);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n<style>\n\
         body {{ font-family: sans-serif; margin: 2em; }}\n\
         table {{ border-collapse: collapse; margin-bottom: 1.5em; }}\n\
         th, td {{ border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }}\n\
         th {{ background: #eee; }}\n</style>\n</head>\n<body>\n<h1>{title}</h1>\n"
    );
    if let Some(d) = &md.description {
        let _ = writeln!(h, "<p>{}</p>", e(d));
    }
    let _ = writeln!(h, "<table>");
    let mut row = |k: &str, v: String| {
        let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", e(k), e(&v));
    };
    row("FMI version", md.fmi_version.clone());
    row("GUID", md.guid.clone());
    if let Some(cs) = &md.co_simulation {
        row("Co-simulation modelIdentifier", cs.model_identifier.clone());
        row(
            "Capabilities",
            [
                (
                    cs.can_handle_variable_communication_step_size,
                    "canHandleVariableCommunicationStepSize",
                ),
                (cs.can_get_and_set_fmu_state, "canGetAndSetFMUstate"),
                (cs.can_serialize_fmu_state, "canSerializeFMUstate"),
                (
                    cs.can_not_use_memory_management_functions,
                    "canNotUseMemoryManagementFunctions",
                ),
                (cs.can_interpolate_inputs, "canInterpolateInputs"),
                (
                    cs.provides_directional_derivative,
                    "providesDirectionalDerivative",
                ),
                (
                    cs.can_be_instantiated_only_once_per_process,
                    "canBeInstantiatedOnlyOncePerProcess",
                ),
            ]
            .iter()
            .filter(|(on, _)| *on)
            .map(|(_, n)| *n)
            .collect::<Vec<_>>()
            .join(", "),
        );
    }
    for (k, v) in [
        ("Author", &md.author),
        ("Version", &md.version),
        ("Copyright", &md.copyright),
        ("License", &md.license),
        ("Generation tool", &md.generation_tool),
    ] {
        if let Some(v) = v {
            row(k, v.clone());
        }
    }
    if let Some(d) = &md.default_experiment {
        let f = |x: Option<f64>| x.map(number).unwrap_or_else(|| "—".into());
        row(
            "Default experiment",
            format!(
                "start {} s, stop {} s, step {} s",
                f(d.start_time),
                f(d.stop_time),
                f(d.step_size)
            ),
        );
    }
    let _ = writeln!(h, "</table>");

    let _ = writeln!(
        h,
        "<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>valueReference</th><th>causality</th><th>variability</th>\
         <th>initial</th><th>type</th><th>unit</th><th>start</th><th>range</th><th>description</th></tr>"
    );
    for v in &md.model_variables {
        let (ty, start, range) = type_and_start(md, v);
        let unit = match (md.unit_of(v), md.display_unit_of(v)) {
            (Some(u), Some(d)) if d != u => format!("{u} (display {d})"),
            (Some(u), _) => u.to_owned(),
            _ => String::new(),
        };
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            e(&v.name),
            v.value_reference,
            causality(v.causality),
            variability(v.variability),
            initial(v.initial),
            e(&ty),
            e(&unit),
            e(&start),
            e(&range),
            e(v.description.as_deref().unwrap_or(""))
        );
    }
    let _ = writeln!(h, "</table>");

    if !md.unit_definitions.is_empty() {
        let _ = writeln!(h, "<h2>Units</h2>\n<table>\n<tr><th>unit</th><th>SI base units</th><th>display units</th></tr>");
        for u in &md.unit_definitions {
            let base = u.base_unit.as_ref().map_or(String::new(), |b| {
                let parts: Vec<String> = [
                    ("kg", b.kg),
                    ("m", b.m),
                    ("s", b.s),
                    ("A", b.a),
                    ("K", b.k),
                    ("mol", b.mol),
                    ("cd", b.cd),
                    ("rad", b.rad),
                ]
                .iter()
                .filter(|(_, x)| *x != 0)
                .map(|(n, x)| {
                    if *x == 1 {
                        n.to_string()
                    } else {
                        format!("{n}^{x}")
                    }
                })
                .collect();
                let mut s = if parts.is_empty() {
                    "1".to_string()
                } else {
                    parts.join("·")
                };
                if b.factor != 1.0 || b.offset != 0.0 {
                    s = format!("{} × {s} + {}", number(b.factor), number(b.offset));
                }
                s
            });
            let displays: Vec<String> = u
                .display_units
                .iter()
                .map(|d| {
                    format!(
                        "{} = {} × {} + {}",
                        d.name,
                        number(d.factor),
                        u.name,
                        number(d.offset)
                    )
                })
                .collect();
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{}</td></tr>",
                e(&u.name),
                e(&base),
                e(&displays.join("; "))
            );
        }
        let _ = writeln!(h, "</table>");
    }

    let enums: Vec<_> = md
        .type_definitions
        .iter()
        .filter_map(|t| match &t.kind {
            SimpleTypeKind::Enumeration { items, .. } => Some((t, items)),
            _ => None,
        })
        .collect();
    if !enums.is_empty() {
        let _ = writeln!(h, "<h2>Enumerations</h2>");
        for (t, items) in enums {
            let _ = writeln!(h, "<h3>{}</h3>", e(&t.name));
            if let Some(d) = &t.description {
                let _ = writeln!(h, "<p>{}</p>", e(d));
            }
            let _ = writeln!(
                h,
                "<table>\n<tr><th>value</th><th>name</th><th>description</th></tr>"
            );
            for i in items {
                let _ = writeln!(
                    h,
                    "<tr><td>{}</td><td>{}</td><td>{}</td></tr>",
                    i.value,
                    e(&i.name),
                    e(i.description.as_deref().unwrap_or(""))
                );
            }
            let _ = writeln!(h, "</table>");
        }
    }

    if !md.log_categories.is_empty() {
        let _ = writeln!(
            h,
            "<h2>Log categories</h2>\n<p>Messages of fmi2Error and fmi2Fatal are always delivered. \
             <code>loggingOn = fmi2True</code> at fmi2Instantiate alone enables the default categories; the \
             verbose ones (one message per call) only when a master names them, or <code>logAll</code>, in \
             fmi2SetDebugLogging (or calls it with nCategories = 0, which the standard defines as all \
             categories).</p>\n<table>\n<tr><th>category</th><th>description</th><th>with loggingOn alone</th></tr>"
        );
        for c in &md.log_categories {
            let default = match fmi2::Category::parse(&c.name).as_deref() {
                Some([fmi2::Category::StatusError | fmi2::Category::StatusFatal]) => "always",
                Some([one]) if one.is_verbose() => "no (fmi2SetDebugLogging)",
                Some([_]) => "yes",
                _ => "selects every category",
            };
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td><td>{default}</td></tr>",
                e(&c.name),
                e(c.description.as_deref().unwrap_or(""))
            );
        }
        let _ = writeln!(h, "</table>");
    }
    h.push_str("</body>\n</html>\n");
    h
}
