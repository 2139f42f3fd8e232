//! Parameter mappings (SSP 1.0 §7, `ssm:ParameterMapping`): rename the parameters of a set to the
//! connectors they bind, optionally with a transformation.

// 11 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::path::Path;

use crate::xml::Element;
use crate::{Ctx, SspError, NS_SSC, NS_SSM};

#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParameterMapping {
    pub entries: Vec<MappingEntry>,
}

/// `source` (a name in the parameter set) → `target` (a connector name), transformed.
#[derive(Debug, Clone, PartialEq)]
pub struct MappingEntry {
    pub source: String,
    pub target: String,
    pub transformation: Option<Transformation>,
    pub line: usize,
}

/// A value transformation (`ssc:` transformation choice). Only the linear one is applied by the
/// importer; the others are carried by name so that the importer can refuse them clearly.
#[derive(Debug, Clone, PartialEq)]
pub enum Transformation {
    Linear { factor: f64, offset: f64 },
    Other(String),
}

/// Reads the `ssc:` transformation child of `element`, if any.
pub(crate) fn transformation(
    ctx: &Ctx,
    element: &Element,
    ns: &str,
) -> Result<Option<Transformation>, SspError> {
    for child in &element.children {
        if child.ns != ns && child.ns != NS_SSC {
            continue;
        }
        match child.name.as_str() {
            "LinearTransformation" => {
                return Ok(Some(Transformation::Linear {
                    factor: ctx.double(child, "factor")?.unwrap_or(1.0),
                    offset: ctx.double(child, "offset")?.unwrap_or(0.0),
                }))
            }
            "BooleanMappingTransformation"
            | "IntegerMappingTransformation"
            | "EnumerationMappingTransformation" => {
                return Ok(Some(Transformation::Other(child.name.clone())))
            }
            _ => {}
        }
    }
    Ok(None)
}

impl ParameterMapping {
    pub fn from_xml(file: &Path, text: &str) -> Result<ParameterMapping, SspError> {
        let ctx = Ctx { file };
        let root = ctx.parse(text)?;
        Self::from_element(&ctx, &root)
    }

    pub(crate) fn from_element(ctx: &Ctx, root: &Element) -> Result<ParameterMapping, SspError> {
        ctx.expect(root, NS_SSM, "ParameterMapping")?;
        let mut entries = Vec::new();
        for entry in root.children_named(NS_SSM, "MappingEntry") {
            entries.push(MappingEntry {
                source: ctx.required(entry, "source")?.to_owned(),
                target: ctx.required(entry, "target")?.to_owned(),
                transformation: transformation(ctx, entry, NS_SSM)?,
                line: entry.line,
            });
        }
        Ok(ParameterMapping { entries })
    }

    /// The .ssm document.
    pub fn to_xml(&self) -> String {
        let mut root = Element::new("ssm:ParameterMapping")
            .attr("xmlns:ssm", NS_SSM)
            .attr("xmlns:ssc", NS_SSC)
            .attr("version", "1.0");
        for e in &self.entries {
            let mut entry = Element::new("ssm:MappingEntry")
                .attr("source", e.source.clone())
                .attr("target", e.target.clone());
            if let Some(Transformation::Linear { factor, offset }) = e.transformation {
                entry = entry.child(
                    Element::new("ssc:LinearTransformation")
                        .attr("factor", crate::format_double(factor))
                        .attr("offset", crate::format_double(offset)),
                );
            }
            root = root.child(entry);
        }
        crate::xml::write(&root)
    }
}
