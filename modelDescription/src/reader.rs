//! Reader: modelDescription.xml -> [`ModelDescription`]. (Being written: see issue 2.)
use crate::ModelDescription;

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
    pub fn from_xml(_xml: &str) -> Result<Self, ParseError> {
        todo!("reader")
    }
}
