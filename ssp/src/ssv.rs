//! Parameter values (SSP 1.0 §6, `ssv:ParameterSet`): a .ssv file, or inline in a ParameterBinding.

// 12 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::path::Path;

use crate::xml::Element;
use crate::{format_double, parse_boolean, parse_double, Ctx, SspError, NS_SSV};

/// A named set of parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterSet {
    pub name: String,
    pub parameters: Vec<Parameter>,
}

/// One value, named as the connector (or, through a mapping, the mapping's source) it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub value: ParameterValue,
    /// 1-based line in its file (0 for values built in memory).
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ParameterValue {
    Real {
        value: f64,
        unit: Option<String>,
    },
    Integer(i32),
    Boolean(bool),
    String(String),
    /// An enumeration item by name.
    Enumeration(String),
    /// Binary data (hex); carried, but no FMI 2.0 variable takes it.
    Binary(String),
}

impl ParameterValue {
    pub fn type_name(&self) -> &'static str {
        match self {
            ParameterValue::Real { .. } => "Real",
            ParameterValue::Integer(_) => "Integer",
            ParameterValue::Boolean(_) => "Boolean",
            ParameterValue::String(_) => "String",
            ParameterValue::Enumeration(_) => "Enumeration",
            ParameterValue::Binary(_) => "Binary",
        }
    }
}

impl ParameterSet {
    /// Reads a .ssv document; `file` names it in errors.
    pub fn from_xml(file: &Path, text: &str) -> Result<ParameterSet, SspError> {
        let ctx = Ctx { file };
        let root = ctx.parse(text)?;
        Self::from_element(&ctx, &root)
    }

    pub(crate) fn from_element(ctx: &Ctx, root: &Element) -> Result<ParameterSet, SspError> {
        ctx.expect(root, NS_SSV, "ParameterSet")?;
        let version = ctx.required(root, "version")?;
        if !version.starts_with("1.") {
            return Err(ctx.error(
                root,
                Some("version"),
                format!("SSP version `{version}` is not supported; this reader reads SSP 1.x"),
            ));
        }
        let name = ctx.required(root, "name")?.to_owned();
        let mut parameters = Vec::new();
        for list in root.children_named(NS_SSV, "Parameters") {
            for p in list.children_named(NS_SSV, "Parameter") {
                let pname = ctx.required(p, "name")?.to_owned();
                let typed = p.children.iter().find(|c| c.ns == NS_SSV).ok_or_else(|| {
                    ctx.error(p, None, "no value: expected one of <ssv:Real>, <ssv:Integer>, <ssv:Boolean>, <ssv:String>, <ssv:Enumeration>, <ssv:Binary>")
                })?;
                let text = ctx.required(typed, "value")?;
                let bad =
                    |what: &str| ctx.error(typed, Some("value"), format!("`{text}` is not {what}"));
                let value = match typed.name.as_str() {
                    "Real" => ParameterValue::Real {
                        value: parse_double(text).ok_or_else(|| bad("an xs:double"))?,
                        unit: typed.get("unit").map(str::to_owned),
                    },
                    "Integer" => ParameterValue::Integer(
                        text.trim().parse().map_err(|_| bad("a 32-bit xs:int"))?,
                    ),
                    "Boolean" => ParameterValue::Boolean(
                        parse_boolean(text).ok_or_else(|| bad("an xs:boolean"))?,
                    ),
                    "String" => ParameterValue::String(text.to_owned()),
                    "Enumeration" => ParameterValue::Enumeration(text.to_owned()),
                    "Binary" => ParameterValue::Binary(text.to_owned()),
                    other => {
                        return Err(ctx.error(typed, None, format!("unknown value type <{other}>")))
                    }
                };
                parameters.push(Parameter {
                    name: pname,
                    value,
                    line: p.line,
                });
            }
        }
        Ok(ParameterSet { name, parameters })
    }

    /// The document, with its namespace declaration (a .ssv file).
    pub fn to_xml(&self) -> String {
        crate::xml::write(&self.to_element().attr("xmlns:ssv", NS_SSV))
    }

    /// `<ssv:ParameterSet>` (the caller declares the `ssv` prefix).
    pub fn to_element(&self) -> Element {
        let mut list = Element::new("ssv:Parameters");
        for p in &self.parameters {
            let value = match &p.value {
                ParameterValue::Real { value, unit } => Element::new("ssv:Real")
                    .attr("value", format_double(*value))
                    .opt_attr("unit", unit.clone()),
                ParameterValue::Integer(v) => {
                    Element::new("ssv:Integer").attr("value", v.to_string())
                }
                ParameterValue::Boolean(v) => {
                    Element::new("ssv:Boolean").attr("value", v.to_string())
                }
                ParameterValue::String(v) => Element::new("ssv:String").attr("value", v.clone()),
                ParameterValue::Enumeration(v) => {
                    Element::new("ssv:Enumeration").attr("value", v.clone())
                }
                ParameterValue::Binary(v) => Element::new("ssv:Binary").attr("value", v.clone()),
            };
            list = list.child(
                Element::new("ssv:Parameter")
                    .attr("name", p.name.clone())
                    .child(value),
            );
        }
        Element::new("ssv:ParameterSet")
            .attr("version", "1.0")
            .attr("name", self.name.clone())
            .child(list)
    }
}
