//! Writer: [`ModelDescription`] -> modelDescription.xml. (Being written: see issue 2.)
use crate::ModelDescription;

impl ModelDescription {
    /// Writes the FMI 2.0 modelDescription.xml (UTF-8, with XML declaration).
    pub fn to_xml(&self) -> String {
        todo!("writer")
    }
}
