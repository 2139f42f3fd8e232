//! OMSimulator's vendor annotations (`org.openmodelica`), written as its 3.0 importer reads them and its
//! exporter writes them, so that an .ssp from this crate loads there without a warning:
//!
//! - in the system's `ssd:Annotations`, first: `oms:Annotations/oms:SimulationInformation/
//!   oms:FixedStepMaster` with the communication step (SSP 1.0 has no step size);
//! - in `ssd:DefaultExperiment`'s `ssd:Annotations`: `oms:Annotations/oms:SimulationInformation` with
//!   the result file, logging interval, buffer size and the signal filter, a resource listing the
//!   recorded variables (OMSimulator logs an error for a signal filter it cannot find, and a warning
//!   for a DefaultExperiment without this annotation).
//!
//! OMSimulator matches elements by their qualified names, so the prefixes `ssd:`, `ssc:` and `oms:`
//! are part of the contract here, not a choice.

// 3 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use crate::ssd::Annotation;
use crate::xml::Element;

/// OMSimulator's annotation type.
pub const OMS_ANNOTATION: &str = "org.openmodelica";
/// The namespace OMSimulator declares for its `oms:` prefix.
pub const NS_OMS: &str =
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";
/// Where OMSimulator's exporter puts the signal filter of the default variant.
pub const SIGNAL_FILTER: &str = "resources/signalFilter.xml";

/// The system's annotation: a weakly coupled system with OMSimulator's fixed-step master (`oms-ma`)
/// at `step`; `tolerance` (if the scenario sets one) as its absolute and relative tolerance.
pub fn system_annotation(step: f64, tolerance: Option<f64>) -> Annotation {
    let tolerance = tolerance.map(crate::format_double);
    let master = Element::new("oms:FixedStepMaster")
        .attr("description", "oms-ma")
        .attr("stepSize", crate::format_double(step))
        .opt_attr("absoluteTolerance", tolerance.clone())
        .opt_attr("relativeTolerance", tolerance);
    wrap(Element::new("oms:SimulationInformation").child(master))
}

/// The default experiment's annotation: results into `result_file` at every step (`loggingInterval`
/// 0), OMSimulator's default buffer of 10 steps, and the variables of [`SIGNAL_FILTER`].
pub fn experiment_annotation(result_file: &str) -> Annotation {
    wrap(
        Element::new("oms:SimulationInformation")
            .attr("resultFile", result_file)
            .attr("loggingInterval", "0.0")
            .attr("bufferSize", "10")
            .attr("signalFilter", SIGNAL_FILTER),
    )
}

/// One recorded variable of the signal filter: its name in OMSimulator (`Model.system.element.variable`),
/// its type (`Real`, `Integer`, `Bool`) and causality (`input`, `output`, `parameter`, ...).
pub struct Signal {
    pub name: String,
    pub signal_type: &'static str,
    pub kind: &'static str,
}

/// The signal filter document (`oms:SignalFilter`): the variables OMSimulator writes to its result file.
pub fn signal_filter(signals: &[Signal]) -> String {
    let mut root = Element::new("oms:SignalFilter")
        .attr("xmlns:oms", NS_OMS)
        .attr("version", "1.0");
    for signal in signals {
        root = root.child(
            Element::new("oms:Variable")
                .attr("name", signal.name.clone())
                .attr("type", signal.signal_type)
                .attr("kind", signal.kind),
        );
    }
    crate::xml::write(&root)
}

fn wrap(information: Element) -> Annotation {
    let mut annotations = Element::new("oms:Annotations").child(information);
    annotations.ns = NS_OMS.into();
    Annotation {
        annotation_type: OMS_ANNOTATION.into(),
        content: vec![annotations],
    }
}

/// The step size of an `oms:FixedStepMaster` anywhere in an `org.openmodelica` annotation's content.
pub fn fixed_step(content: &[Element]) -> Option<f64> {
    for element in content {
        if element.ns == NS_OMS && element.name == "FixedStepMaster" {
            if let Some(step) = element.get("stepSize").and_then(crate::parse_double) {
                return Some(step);
            }
        }
        if let Some(step) = fixed_step(&element.children) {
            return Some(step);
        }
    }
    None
}
