//! Scenario and campaign TOML through resolution: parsed, then resolved against the units' model
//! descriptions (a scenario) or expanded into its runs (a campaign). An error names the file and, for a
//! key it can blame, the key.

use std::path::Path;

use campaign::{Campaign, Distribution, Plan};
use cosim::scenario::{resolve, Overrides, Scenario, UnitFile};
use model_description::ModelDescription;

/// The model descriptions units resolve against, by FMU file name (`AuvPlant.fmu`); a unit whose FMU
/// is none of them resolves against the first.
pub type Models = [(&'static str, ModelDescription)];

/// The model description a unit's FMU stands for.
pub(crate) fn model_of<'m>(models: &'m Models, unit: &UnitFile) -> &'m ModelDescription {
    let file = unit
        .fmu
        .file_name()
        .map(|f| f.to_string_lossy().into_owned());
    &models
        .iter()
        .find(|(name, _)| file.as_deref() == Some(*name))
        .unwrap_or(&models[0])
        .1
}

/// Resolves a parsed scenario against `models`; its error names the scenario file.
pub(crate) fn resolve_against(scenario: &Scenario, models: &Models) {
    let units: Vec<&ModelDescription> = scenario
        .file
        .units
        .values()
        .map(|unit| model_of(models, unit))
        .collect();
    match resolve(scenario, &units, Overrides::default()) {
        Ok(resolved) => {
            assert!(resolved.step > 0.0 && resolved.step.is_finite());
            assert!(resolved.stop_time > resolved.start_time);
        }
        Err(e) => {
            assert_eq!(e.file, scenario.path, "{e}");
            assert!(!e.message.is_empty(), "{e}");
        }
    }
}

/// A scenario file's text: parsed and resolved.
pub fn scenario_file(data: &[u8], models: &Models) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz/scenario.toml");
    match Scenario::parse(path, text) {
        Ok(scenario) => resolve_against(&scenario, models),
        Err(e) => {
            assert_eq!(e.file, path);
            assert!(!e.message.is_empty(), "{e}");
        }
    }
}

/// Campaigns with more runs than this are parsed but not expanded (a user's choice, not a bug).
const MAX_EXPANDED_RUNS: u128 = 20_000;

/// A campaign file's text: parsed, then expanded into its runs, each value inside its factor's range.
pub fn campaign_file(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz/campaign.toml");
    let campaign = match Campaign::parse(path, text) {
        Ok(campaign) => campaign,
        Err(e) => {
            assert_eq!(e.file, path, "{e}");
            return;
        }
    };
    let samples: u128 = match campaign.plan {
        Plan::Factorial => campaign
            .factors
            .iter()
            .map(|f| match (&f.distribution, f.levels) {
                (Distribution::Values(v), _) => v.len() as u128,
                (_, Some(n)) => n as u128,
                (_, None) => 0,
            })
            .try_fold(1u128, |a, n| a.checked_mul(n))
            .unwrap_or(u128::MAX),
        Plan::LatinHypercube { samples } | Plan::Sobol { samples } => samples as u128,
    };
    let runs = samples.saturating_mul(campaign.arms() as u128);
    if runs > MAX_EXPANDED_RUNS {
        return;
    }
    let specs = campaign.runs();
    assert_eq!(specs.len() as u128, runs);
    for (i, run) in specs.iter().enumerate() {
        assert_eq!(run.id, i);
        assert_eq!(run.values.len(), campaign.factors.len());
        for (factor, &v) in campaign.factors.iter().zip(&run.values) {
            let inside = match &factor.distribution {
                Distribution::Values(values) => values.iter().any(|x| x.to_bits() == v.to_bits()),
                Distribution::Uniform { min, max }
                | Distribution::LogUniform { min, max }
                | Distribution::Normal { min, max, .. } => {
                    let slack = 1e-12 * (max - min).abs().max(min.abs()).max(max.abs());
                    v >= min - slack && v <= max + slack
                }
            };
            assert!(
                inside,
                "{}: {v} outside {:?}",
                factor.name, factor.distribution
            );
        }
    }
}
