//! `ssp`: the Modelica Association's System Structure and Parameterization standard, version 1.0.
//!
//! - [`ssd`]: SystemStructure.ssd — System, Elements/Component with Connectors, Connections,
//!   ParameterBindings, DefaultExperiment, Annotations;
//! - [`ssv`]: parameter values (.ssv, or inline in a binding);
//! - [`ssm`]: parameter mappings (.ssm, or inline);
//! - [`archive`]: the .ssp ZIP (SystemStructure.ssd at the root, resources/ with FMUs and .ssv files),
//!   unpacked with the master's .fmu rules (no zip-slip, no links, bounded size);
//! - [`import`] and [`export`]: an SSP system as a `cosim` scenario and back.
//!
//! Readers match elements by namespace URI and local name, ignore elements the standard lets tools
//! add (annotations, geometry, graphical elements, signal dictionaries), and report the file, line,
//! element and attribute of every problem. Files are written as `version="1.0"`, which both fmpy.ssp
//! (SSP 1.x only) and OMSimulator load.
//!
//! # Example: a parameter set, written and read back
//! ```
//! use std::path::Path;
//! use ssp::ssv::{Parameter, ParameterSet, ParameterValue};
//!
//! let set = ParameterSet {
//!     name: "paper-abstsmc".into(),
//!     parameters: vec![
//!         Parameter { name: "controller.controller".into(), value: ParameterValue::Integer(2), line: 0 },
//!         Parameter {
//!             name: "plant.current_speed".into(),
//!             value: ParameterValue::Real { value: 0.15, unit: Some("m/s".into()) },
//!             line: 0,
//!         },
//!     ],
//! };
//! let xml = set.to_xml();
//! assert!(xml.contains(r#"<ssv:Parameter name="controller.controller">"#), "{xml}");
//! let back = ParameterSet::from_xml(Path::new("paper-abstsmc.ssv"), &xml).unwrap();
//! assert_eq!(back.name, set.name);
//! assert_eq!(back.parameters[1].value, set.parameters[1].value);
//!
//! // What is wrong is reported with the file, the line and the element.
//! let error = ParameterSet::from_xml(Path::new("x.ssv"), "<ssv:ParameterSet/>").unwrap_err();
//! assert_eq!(error.file, Path::new("x.ssv"));
//! ```

// Every public item says what it is: these crates are built on by others (cargo doc --workspace).
#![warn(missing_docs)]

pub mod archive;
pub mod export;
pub mod import;
pub mod oms;
pub mod ssd;
pub mod ssm;
pub mod ssv;
pub mod xml;

use std::path::{Path, PathBuf};

/// The namespace of SystemStructure.ssd (prefix `ssd`).
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
/// The namespace of the types common to all SSP files (prefix `ssc`).
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
/// The namespace of parameter values, .ssv (prefix `ssv`).
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// The namespace of parameter mappings, .ssm (prefix `ssm`).
pub const NS_SSM: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterMapping";

/// What is wrong with an SSP file: the file, where (line 0 = not a position in the file), the element
/// and attribute, and the problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{}: {}{message}", file.display(), position(*line, *column), location(element, attribute))]
pub struct SspError {
    /// The file as the user knows it (`X.ssp!/SystemStructure.ssd` inside an archive).
    pub file: PathBuf,
    /// 1-based line, 0 when the problem has no position in the file.
    pub line: usize,
    /// 1-based column (with `line`).
    pub column: usize,
    /// The element (`<ssd:Connection>`, `<ssv:Parameter name="K1">`), or "" for the whole file.
    pub element: String,
    /// The attribute at fault, if it is one.
    pub attribute: Option<String>,
    /// What is wrong.
    pub message: String,
}

fn position(line: usize, column: usize) -> String {
    match (line, column) {
        (0, _) => String::new(),
        (line, 0) => format!(":{line}"),
        (line, column) => format!(":{line}:{column}"),
    }
}

/// `<ssd:Connection …> attribute `endConnector`: `, or nothing for the whole file.
fn location(element: &str, attribute: &Option<String>) -> String {
    match (element.is_empty(), attribute) {
        (true, _) => String::new(),
        (false, None) => format!("{element}: "),
        (false, Some(a)) => format!("{element} attribute `{a}`: "),
    }
}

impl SspError {
    /// A problem with the whole file (cannot read it, missing, …).
    pub fn file(file: &Path, message: impl Into<String>) -> SspError {
        SspError {
            file: file.to_owned(),
            line: 0,
            column: 0,
            element: String::new(),
            attribute: None,
            message: message.into(),
        }
    }
}

/// Where a reader is: the file, for errors.
pub(crate) struct Ctx<'a> {
    pub file: &'a Path,
}

impl Ctx<'_> {
    /// An error at `element` (and `attribute`).
    pub fn error(
        &self,
        element: &xml::Element,
        attribute: Option<&str>,
        message: impl Into<String>,
    ) -> SspError {
        let label = match element.get("name") {
            Some(name) => format!("<{} name=\"{name}\">", element.qname),
            None => format!("<{}>", element.qname),
        };
        SspError {
            file: self.file.to_owned(),
            line: element.line,
            column: element.column,
            element: label,
            attribute: attribute.map(str::to_owned),
            message: message.into(),
        }
    }

    pub fn parse(&self, text: &str) -> Result<xml::Element, SspError> {
        xml::parse(text).map_err(|e| SspError {
            file: self.file.to_owned(),
            line: e.line,
            column: e.column,
            element: String::new(),
            attribute: None,
            message: e.message,
        })
    }

    pub fn required<'e>(&self, element: &'e xml::Element, name: &str) -> Result<&'e str, SspError> {
        element
            .get(name)
            .ok_or_else(|| self.error(element, Some(name), "required attribute missing"))
    }

    pub fn double(&self, element: &xml::Element, name: &str) -> Result<Option<f64>, SspError> {
        element
            .get(name)
            .map(|text| {
                parse_double(text).ok_or_else(|| {
                    self.error(element, Some(name), format!("`{text}` is not an xs:double"))
                })
            })
            .transpose()
    }

    pub fn boolean(&self, element: &xml::Element, name: &str) -> Result<Option<bool>, SspError> {
        element
            .get(name)
            .map(|text| {
                parse_boolean(text).ok_or_else(|| {
                    self.error(
                        element,
                        Some(name),
                        format!("`{text}` is not an xs:boolean (true, false, 1, 0)"),
                    )
                })
            })
            .transpose()
    }

    /// Checks that `element` is `ns`:`name`.
    pub fn expect(&self, element: &xml::Element, ns: &str, name: &str) -> Result<(), SspError> {
        if element.ns == ns && element.name == name {
            Ok(())
        } else {
            Err(self.error(
                element,
                None,
                format!(
                    "expected <{name}> in namespace {ns}, found <{}> in namespace `{}`",
                    element.name, element.ns
                ),
            ))
        }
    }
}

/// xs:double: decimal or exponent notation, INF, -INF, NaN.
pub fn parse_double(text: &str) -> Option<f64> {
    let text = text.trim();
    match text {
        "INF" | "+INF" => Some(f64::INFINITY),
        "-INF" => Some(f64::NEG_INFINITY),
        "NaN" => Some(f64::NAN),
        _ if text
            .chars()
            .all(|c| c.is_ascii_digit() || "+-.eE".contains(c)) =>
        {
            text.parse().ok()
        }
        _ => None,
    }
}

/// An f64 as xs:double, with the shortest digits that read back to the same bits.
pub fn format_double(value: f64) -> String {
    if value.is_nan() {
        "NaN".into()
    } else if value.is_infinite() {
        if value > 0.0 { "INF" } else { "-INF" }.into()
    } else {
        format!("{value:?}")
    }
}

/// xs:boolean.
pub fn parse_boolean(text: &str) -> Option<bool> {
    match text.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn doubles_round_trip_bit_for_bit() {
        for value in [
            0.01,
            180.0,
            -1.5e-300,
            std::f64::consts::FRAC_PI_4,
            1e21,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(
                parse_double(&format_double(value)).unwrap().to_bits(),
                value.to_bits()
            );
        }
        assert_eq!(parse_double("INF"), Some(f64::INFINITY));
        assert_eq!(parse_double("inf"), None, "xs:double spells it INF");
        assert_eq!(parse_double("0x10"), None);
    }
}
