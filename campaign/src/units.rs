//! The units the summary puts on its axes and in its tables: each metric column's from the metric
//! provider ([`Metrics::unit`]), each factor's from the model description of the FMU it targets (the
//! `unit` of the Real variable, its own or its declared type's). A factor that scales its targets'
//! base values is a dimensionless multiplier (`×`). Where nothing is known there is no unit: an
//! Integer or Boolean target, a Real without a unit, targets whose units differ.

use std::sync::Arc;

use cosim::variables::VariableTable;
use model_description::ModelDescription;

use crate::file::{Campaign, CampaignError, Factor};
use crate::metrics::Metrics;
use crate::worker::Worker;

/// The unit of a factor that multiplies its targets' base values.
pub const SCALE: &str = "×";

/// Per metric column and per factor, the unit or `None`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Units {
    /// Parallel to the metric names.
    pub metrics: Vec<Option<String>>,
    /// Parallel to the campaign's factors.
    pub factors: Vec<Option<String>>,
}

impl Units {
    /// No unit anywhere.
    pub fn none(campaign: &Campaign, names: &[String]) -> Units {
        Units {
            metrics: vec![None; names.len()],
            factors: vec![None; campaign.factors.len()],
        }
    }

    /// The metric columns' units from `metrics`, the factors' from `models` (each unit of the base
    /// scenario by name, with its FMU's model description).
    pub fn new(
        metrics: &dyn Metrics,
        names: &[String],
        campaign: &Campaign,
        models: &[(&str, &ModelDescription)],
    ) -> Units {
        Units {
            metrics: names
                .iter()
                .map(|n| metrics.unit(n).filter(|u| !u.is_empty()))
                .collect(),
            factors: campaign
                .factors
                .iter()
                .map(|f| factor_unit(f, models))
                .collect(),
        }
    }

    /// Loads the campaign's base scenario and FMUs (a [`Worker`], nothing run) to read the factors'
    /// units. Errors are the worker's (a missing FMU, a bad target).
    pub fn load(
        campaign: Arc<Campaign>,
        metrics: Arc<dyn Metrics>,
    ) -> Result<Units, CampaignError> {
        Ok(Worker::new(campaign, metrics)?.units())
    }

    /// The unit of metric column `m`.
    pub fn metric(&self, m: usize) -> Option<&str> {
        self.metrics.get(m).and_then(|u| u.as_deref())
    }

    /// The unit of factor `f`.
    pub fn factor(&self, f: usize) -> Option<&str> {
        self.factors.get(f).and_then(|u| u.as_deref())
    }
}

/// `name [unit]`, or `name` without a unit.
pub fn label(name: &str, unit: Option<&str>) -> String {
    match unit {
        Some(u) => format!("{name} [{u}]"),
        None => name.to_owned(),
    }
}

/// The unit of the values of `factor`: [`SCALE`] when it scales, else the unit every variable it
/// targets shares (a family's elements included), `None` when one has none or they differ.
pub fn factor_unit(factor: &Factor, models: &[(&str, &ModelDescription)]) -> Option<String> {
    if factor.scale {
        return Some(SCALE.to_owned());
    }
    let mut unit: Option<&str> = None;
    for target in &factor.targets {
        let (_, model) = models.iter().find(|(name, _)| *name == target.unit)?;
        let table = VariableTable::new(model);
        for index in table.select(&target.variable)?.indices() {
            let this = model
                .unit_of(table.variable(index))
                .filter(|u| !u.is_empty())?;
            match unit {
                Some(u) if u != this => return None,
                _ => unit = Some(this),
            }
        }
    }
    unit.map(str::to_owned)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Distribution;
    use crate::Target;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{00000000-0000-0000-0000-000000000000}">
  <CoSimulation modelIdentifier="m"/>
  <UnitDefinitions>
    <Unit name="m/s"/><Unit name="rad"/><Unit name="1/s"/>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle"><Real unit="rad" displayUnit="deg"/></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="speed" valueReference="0" causality="parameter" variability="tunable"><Real unit="m/s" start="0.5"/></ScalarVariable>
    <ScalarVariable name="heading" valueReference="1" causality="parameter" variability="tunable"><Real declaredType="Angle" start="0"/></ScalarVariable>
    <ScalarVariable name="gain" valueReference="2" causality="parameter" variability="tunable"><Real start="2"/></ScalarVariable>
    <ScalarVariable name="count" valueReference="3" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
    <ScalarVariable name="k[1]" valueReference="4" causality="parameter" variability="tunable"><Real unit="1/s" start="1"/></ScalarVariable>
    <ScalarVariable name="k[2]" valueReference="5" causality="parameter" variability="tunable"><Real unit="1/s" start="1"/></ScalarVariable>
    <ScalarVariable name="w[1]" valueReference="6" causality="parameter" variability="tunable"><Real unit="1/s" start="1"/></ScalarVariable>
    <ScalarVariable name="w[2]" valueReference="7" causality="parameter" variability="tunable"><Real start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
"#;

    fn factor(targets: &[&str], scale: bool) -> Factor {
        Factor {
            name: "f".into(),
            targets: targets
                .iter()
                .map(|t| {
                    let (unit, variable) = t.split_once('.').unwrap();
                    Target {
                        unit: unit.into(),
                        variable: variable.into(),
                    }
                })
                .collect(),
            distribution: Distribution::Values(vec![1.0, 2.0]),
            levels: None,
            scale,
        }
    }

    /// The factor's unit is the target's `unit` attribute in the model description (own or the
    /// declared type's, never the display unit); a scaling factor is `×` whatever its targets; no
    /// unit where the description gives none or the targets disagree.
    #[test]
    fn a_factors_unit_is_read_from_the_model_description() {
        let md = ModelDescription::from_xml(XML).unwrap();
        let models = [("u", &md)];
        let unit = |targets: &[&str], scale| factor_unit(&factor(targets, scale), &models);
        assert_eq!(unit(&["u.speed"], false).as_deref(), Some("m/s"));
        assert_eq!(unit(&["u.heading"], false).as_deref(), Some("rad"));
        assert_eq!(unit(&["u.k"], false).as_deref(), Some("1/s"));
        assert_eq!(unit(&["u.k[2]"], false).as_deref(), Some("1/s"));
        assert_eq!(unit(&["u.k", "u.w[1]"], false).as_deref(), Some("1/s"));
        // Scaled: a multiplier of the base value, even of a variable with a unit.
        assert_eq!(unit(&["u.speed"], true).as_deref(), Some("×"));
        assert_eq!(unit(&["u.gain"], true).as_deref(), Some("×"));
        // Nothing known: no unit attribute, an Integer, a family with one element without, units
        // that differ, a unit or variable that is not there.
        assert_eq!(unit(&["u.gain"], false), None);
        assert_eq!(unit(&["u.count"], false), None);
        assert_eq!(unit(&["u.w"], false), None);
        assert_eq!(unit(&["u.speed", "u.heading"], false), None);
        assert_eq!(unit(&["other.speed"], false), None);
        assert_eq!(unit(&["u.nope"], false), None);
    }

    #[test]
    fn labels_carry_the_unit_in_brackets_or_nothing() {
        assert_eq!(label("miae_x", Some("m")), "miae_x [m]");
        assert_eq!(label("omega1", None), "omega1");
    }
}
