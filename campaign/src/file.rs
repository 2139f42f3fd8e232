//! Campaign files.
//!
//! # Format (TOML)
//!
//! ```toml
//! base = "../paper-abstsmc.toml"   # the base scenario, relative to this file: a TOML scenario,
//!                                  # an SSP archive (.ssp) or an unpacked SystemStructure.ssd
//! # parameter_set = "resources/paper-abstsmc.ssv"  # SSP base only: the parameter set to bind
//! stop_time = 180.0                # optional: overrides the base scenario's (s)
//! # step = 0.01                    # optional: overrides the base scenario's communication step (s)
//! plan = "lhs"                     # "factorial", "lhs" (Latin hypercube) or "sobol"
//! samples = 1000                   # lhs / sobol: how many samples (factorial: the product of levels)
//! seed = 1                         # lhs / sobol and the bootstrap: the same seed gives the same rows
//! metrics = "auv"                  # the metric provider (the program running the campaign knows them)
//! # signals = ["unit.y"]           # the `signals` provider's variables
//! # instances = "reset"            # per run: "reset" the worker's FMU instances (fmi2Reset, the
//!                                  # default) or "instantiate" fresh ones (for FMUs whose reset is
//!                                  # not to be trusted); both give the same rows for a correct FMU
//!
//! [[factors]]
//! target = "plant.current_speed"   # unit.parameter; a family element `unit.name[3]`; or a list of them
//! uniform = [0.0, 0.3]             # or log_uniform = [a, b], normal = {mean, sd, min, max},
//!                                  # or values = [...] (a list: a grid, or drawn with equal weights;
//!                                  # nan or ±inf in it give those runs the status `error`)
//! # levels = 5                     # factorial over a range: 5 points (linear, or log for log_uniform)
//! # scale = true                   # the value multiplies the base value (each element of a family)
//! # name = "current"               # the runs.csv column (default: the first target)
//!
//! [paired]                         # optional: every sample runs under each value
//! target = "controller.controller"
//! values = [1, 2]
//! labels = ["BSTSMC", "ABSTSMC"]   # optional; the summary compares each value with the first
//! ```
//!
//! Errors name the file and the key (`factors[2].uniform`, `paired.labels`, …).

// 18 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::plan::{Distribution, Plan};

/// What is wrong with a campaign, or what stopped it: the file, the key path and the problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {key}{}{message}", file.display(), if key.is_empty() { "" } else { ": " })]
pub struct CampaignError {
    pub file: PathBuf,
    /// TOML key path (`factors[0].target`), or "" for the whole file.
    pub key: String,
    pub message: String,
}

impl CampaignError {
    pub fn new(file: &Path, key: impl Into<String>, message: impl Into<String>) -> Self {
        CampaignError {
            file: file.to_owned(),
            key: key.into(),
            message: message.into(),
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum OneOrMany {
    One(String),
    Many(Vec<String>),
}

impl OneOrMany {
    fn into_vec(self) -> Vec<String> {
        match self {
            OneOrMany::One(s) => vec![s],
            OneOrMany::Many(v) => v,
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct NormalFile {
    mean: f64,
    sd: f64,
    min: f64,
    max: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct FactorFile {
    name: Option<String>,
    target: OneOrMany,
    values: Option<Vec<toml::Value>>,
    uniform: Option<[f64; 2]>,
    log_uniform: Option<[f64; 2]>,
    normal: Option<NormalFile>,
    levels: Option<usize>,
    #[serde(default)]
    scale: bool,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PairedFile {
    name: Option<String>,
    target: OneOrMany,
    values: Vec<toml::Value>,
    labels: Option<Vec<String>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignFile {
    base: PathBuf,
    stop_time: Option<f64>,
    step: Option<f64>,
    plan: String,
    samples: Option<usize>,
    #[serde(default)]
    seed: u64,
    metrics: String,
    #[serde(default)]
    signals: Vec<String>,
    parameter_set: Option<String>,
    instances: Option<String>,
    #[serde(default)]
    factors: Vec<FactorFile>,
    paired: Option<PairedFile>,
}

/// How a worker gets the FMU instances of its next run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Instances {
    /// `fmi2Reset` the last run's instances (no instantiation per run: the default).
    #[default]
    Reset,
    /// Free them and `fmi2Instantiate` new ones.
    Instantiate,
}

/// A parameter a factor sets: `unit` and `variable` (a scalar, a family base name, or one element
/// `name[i]`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Target {
    pub unit: String,
    pub variable: String,
}

impl std::fmt::Display for Target {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.unit, self.variable)
    }
}

/// One varied quantity: what it sets, how its values are drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Factor {
    /// The runs.csv column.
    pub name: String,
    pub targets: Vec<Target>,
    pub distribution: Distribution,
    /// Factorial plans over a range: the number of grid points.
    pub levels: Option<usize>,
    /// The value multiplies the base value of each target (and of each element of a family).
    pub scale: bool,
}

/// The paired factor: every sample runs once under each value (an *arm*).
#[derive(Debug, Clone, PartialEq)]
pub struct Paired {
    pub name: String,
    pub targets: Vec<Target>,
    pub values: Vec<f64>,
    pub labels: Vec<String>,
}

/// A validated campaign.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// The campaign file (names it in errors).
    pub path: PathBuf,
    /// The base scenario, resolved against the campaign file's directory.
    pub base: PathBuf,
    pub stop_time: Option<f64>,
    pub step: Option<f64>,
    pub plan: Plan,
    pub seed: u64,
    /// The metric provider's name.
    pub metrics: String,
    /// The `signals` provider's variables.
    pub signals: Vec<String>,
    /// With an SSP base: the parameter set (a path inside the archive) to bind.
    pub parameter_set: Option<String>,
    pub instances: Instances,
    pub factors: Vec<Factor>,
    pub paired: Option<Paired>,
}

fn number(value: &toml::Value) -> Option<f64> {
    match value {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(f) => Some(*f),
        toml::Value::Boolean(b) => Some(f64::from(u8::from(*b))),
        _ => None,
    }
}

fn targets(path: &Path, key: &str, list: Vec<String>) -> Result<Vec<Target>, CampaignError> {
    if list.is_empty() {
        return Err(CampaignError::new(path, key, "needs at least one target"));
    }
    list.into_iter()
        .enumerate()
        .map(|(i, text)| {
            let k = if i == 0 && key.ends_with("target") {
                key.to_owned()
            } else {
                format!("{key}[{i}]")
            };
            let (unit, variable) = text.trim().split_once('.').ok_or_else(|| {
                CampaignError::new(
                    path,
                    &k,
                    format!("`{text}` is not of the form unit.parameter"),
                )
            })?;
            if unit.is_empty() || variable.is_empty() {
                return Err(CampaignError::new(
                    path,
                    &k,
                    format!("`{text}` is not of the form unit.parameter"),
                ));
            }
            Ok(Target {
                unit: unit.to_owned(),
                variable: variable.to_owned(),
            })
        })
        .collect()
}

fn finite(path: &Path, key: &str, values: &[f64]) -> Result<(), CampaignError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(CampaignError::new(
            path,
            key,
            "values must be finite numbers",
        ))
    }
}

impl Campaign {
    /// Reads and validates a campaign file (the base scenario is checked when a [`crate::Worker`]
    /// loads it).
    pub fn load(path: &Path) -> Result<Campaign, CampaignError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CampaignError::new(path, "", format!("cannot read: {e}")))?;
        Self::parse(path, &text)
    }

    /// Parses campaign text; `path` names it in errors and anchors the base scenario's path.
    pub fn parse(path: &Path, text: &str) -> Result<Campaign, CampaignError> {
        let file: CampaignFile = toml::from_str(text).map_err(|e| {
            CampaignError::new(path, "", e.to_string().trim_end().replace('\n', "\n    "))
        })?;
        let err = |key: &str, message: String| CampaignError::new(path, key, message);
        let base = if file.base.is_absolute() {
            file.base.clone()
        } else {
            path.parent().unwrap_or(Path::new(".")).join(&file.base)
        };
        for (key, value) in [("stop_time", file.stop_time), ("step", file.step)] {
            if let Some(v) = value {
                if !(v.is_finite() && v > 0.0) {
                    return Err(err(key, format!("must be a positive number, not {v}")));
                }
            }
        }
        let mut factors = Vec::with_capacity(file.factors.len());
        let mut names = BTreeSet::new();
        for (f, factor) in file.factors.into_iter().enumerate() {
            let key = format!("factors[{f}]");
            let targets = targets(path, &format!("{key}.target"), factor.target.into_vec())?;
            let mut given = Vec::new();
            let mut distribution = None;
            if let Some(values) = &factor.values {
                given.push("values");
                let numbers: Vec<f64> = values
                    .iter()
                    .enumerate()
                    .map(|(i, v)| {
                        number(v).ok_or_else(|| {
                            err(
                                &format!("{key}.values[{i}]"),
                                format!("`{v}` is not a number"),
                            )
                        })
                    })
                    .collect::<Result<_, _>>()?;
                if numbers.is_empty() {
                    return Err(err(&format!("{key}.values"), "is empty".into()));
                }
                // A listed value may be nan or ±inf: it is a value of some runs, each of which the
                // master refuses and records as `error`; the campaign's other runs go on.
                distribution = Some(Distribution::Values(numbers));
            }
            if let Some([min, max]) = factor.uniform {
                given.push("uniform");
                finite(path, &format!("{key}.uniform"), &[min, max])?;
                if max < min {
                    return Err(err(
                        &format!("{key}.uniform"),
                        format!("[{min}, {max}]: the upper bound is below the lower"),
                    ));
                }
                distribution = Some(Distribution::Uniform { min, max });
            }
            if let Some([min, max]) = factor.log_uniform {
                given.push("log_uniform");
                if !(min > 0.0 && max >= min && max.is_finite()) {
                    return Err(err(
                        &format!("{key}.log_uniform"),
                        format!("[{min}, {max}]: needs 0 < min <= max"),
                    ));
                }
                distribution = Some(Distribution::LogUniform { min, max });
            }
            if let Some(n) = &factor.normal {
                given.push("normal");
                finite(
                    path,
                    &format!("{key}.normal"),
                    &[n.mean, n.sd, n.min, n.max],
                )?;
                if !(n.sd > 0.0 && n.min < n.max) {
                    return Err(err(
                        &format!("{key}.normal"),
                        "needs sd > 0 and min < max".into(),
                    ));
                }
                distribution = Some(Distribution::Normal {
                    mean: n.mean,
                    sd: n.sd,
                    min: n.min,
                    max: n.max,
                });
            }
            if given.len() > 1 {
                return Err(err(
                    &key,
                    format!(
                        "give one of values, uniform, log_uniform, normal, not {}",
                        given.join(" and ")
                    ),
                ));
            }
            let distribution = distribution.ok_or_else(|| {
                err(
                    &key,
                    "needs one of values, uniform, log_uniform, normal".into(),
                )
            })?;
            let name = factor.name.unwrap_or_else(|| targets[0].to_string());
            if !names.insert(name.clone()) {
                return Err(err(
                    &format!("{key}.name"),
                    format!("`{name}` names two factors"),
                ));
            }
            factors.push(Factor {
                name,
                targets,
                distribution,
                levels: factor.levels,
                scale: factor.scale,
            });
        }
        let paired = match file.paired {
            None => None,
            Some(paired) => {
                let targets = targets(path, "paired.target", paired.target.into_vec())?;
                let values: Vec<f64> = paired
                    .values
                    .iter()
                    .enumerate()
                    .map(|(i, v)| {
                        number(v).ok_or_else(|| {
                            err(
                                &format!("paired.values[{i}]"),
                                format!("`{v}` is not a number"),
                            )
                        })
                    })
                    .collect::<Result<_, _>>()?;
                if values.len() < 2 {
                    return Err(err(
                        "paired.values",
                        "needs at least two values to compare".into(),
                    ));
                }
                finite(path, "paired.values", &values)?;
                let labels = match paired.labels {
                    Some(labels) if labels.len() != values.len() => {
                        return Err(err(
                            "paired.labels",
                            format!("{} labels for {} values", labels.len(), values.len()),
                        ))
                    }
                    Some(labels) => labels,
                    None => values.iter().map(|v| format!("{v}")).collect(),
                };
                if let Some(bad) = labels
                    .iter()
                    .find(|l| l.is_empty() || l.contains([',', '"', '\n']))
                {
                    return Err(err(
                        "paired.labels",
                        format!("`{bad}`: a label must be non-empty, without commas, quotes or newlines"),
                    ));
                }
                let name = paired.name.unwrap_or_else(|| targets[0].to_string());
                if names.contains(&name) {
                    return Err(err(
                        "paired.name",
                        format!("`{name}` is also a factor's name"),
                    ));
                }
                Some(Paired {
                    name,
                    targets,
                    values,
                    labels,
                })
            }
        };
        for name in names.iter().chain(paired.as_ref().map(|p| &p.name)) {
            if name.contains([',', '"', '\n']) {
                return Err(err(
                    "factors",
                    format!("`{name}`: a column name must not contain commas, quotes or newlines"),
                ));
            }
        }
        let plan = match file.plan.as_str() {
            "factorial" => {
                if file.samples.is_some() {
                    return Err(err(
                        "samples",
                        "a factorial plan runs every combination of levels; remove `samples`"
                            .into(),
                    ));
                }
                for (f, factor) in factors.iter().enumerate() {
                    match (&factor.distribution, factor.levels) {
                        (Distribution::Values(_), Some(_)) => {
                            return Err(err(
                                &format!("factors[{f}].levels"),
                                "a list of values is its own grid; remove `levels`".into(),
                            ))
                        }
                        (Distribution::Normal { .. }, _) => {
                            return Err(err(
                                &format!("factors[{f}].normal"),
                                "a factorial plan needs a grid: give values, or uniform/log_uniform with levels".into(),
                            ))
                        }
                        (Distribution::Uniform { .. } | Distribution::LogUniform { .. }, None) => {
                            return Err(err(
                                &format!("factors[{f}].levels"),
                                "missing: a factorial plan over a range needs the number of levels".into(),
                            ))
                        }
                        (_, Some(0)) => {
                            return Err(err(&format!("factors[{f}].levels"), "must be at least 1".into()))
                        }
                        _ => {}
                    }
                }
                Plan::Factorial
            }
            "lhs" | "sobol" => {
                let samples = file.samples.ok_or_else(|| {
                    err(
                        "samples",
                        format!("missing: a {} plan needs the number of samples", file.plan),
                    )
                })?;
                if samples == 0 {
                    return Err(err("samples", "must be at least 1".into()));
                }
                if let Some(f) = factors.iter().position(|f| f.levels.is_some()) {
                    return Err(err(
                        &format!("factors[{f}].levels"),
                        "levels are for factorial plans only".into(),
                    ));
                }
                if file.plan == "lhs" {
                    Plan::LatinHypercube { samples }
                } else {
                    if factors.len() > sobol_burley::NUM_DIMENSIONS as usize {
                        return Err(err(
                            "factors",
                            format!(
                                "a Sobol plan takes at most {} factors",
                                sobol_burley::NUM_DIMENSIONS
                            ),
                        ));
                    }
                    if samples > u32::MAX as usize {
                        return Err(err(
                            "samples",
                            "a Sobol plan takes at most 2^32 samples".into(),
                        ));
                    }
                    Plan::Sobol { samples }
                }
            }
            other => {
                return Err(err(
                    "plan",
                    format!("`{other}` is not a plan (factorial, lhs, sobol)"),
                ))
            }
        };
        if file.metrics.is_empty() {
            return Err(err("metrics", "names no metric provider".into()));
        }
        let instances = match file.instances.as_deref() {
            None | Some("reset") => Instances::Reset,
            Some("instantiate") => Instances::Instantiate,
            Some(other) => {
                return Err(err(
                    "instances",
                    format!("`{other}` is neither \"reset\" nor \"instantiate\""),
                ))
            }
        };
        if file.parameter_set.is_some() && !ssp::import::is_system(&base) {
            return Err(err(
                "parameter_set",
                format!(
                    "applies to an SSP base (.ssp or .ssd) only; `{}` is not one",
                    base.display()
                ),
            ));
        }
        Ok(Campaign {
            path: path.to_owned(),
            base,
            stop_time: file.stop_time,
            step: file.step,
            plan,
            seed: file.seed,
            metrics: file.metrics,
            signals: file.signals,
            parameter_set: file.parameter_set,
            instances,
            factors,
            paired,
        })
    }

    /// An error about this campaign file.
    pub fn error(&self, key: impl Into<String>, message: impl Into<String>) -> CampaignError {
        CampaignError::new(&self.path, key, message)
    }

    /// How many arms each sample runs under (the paired factor's values, or 1).
    pub fn arms(&self) -> usize {
        self.paired.as_ref().map_or(1, |p| p.values.len())
    }

    /// The arm labels (the paired factor's labels, or `["all"]`).
    pub fn arm_labels(&self) -> Vec<String> {
        self.paired
            .as_ref()
            .map_or_else(|| vec!["all".to_owned()], |p| p.labels.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Campaign, CampaignError> {
        Campaign::parse(Path::new("dir/c.toml"), text)
    }

    const HEAD: &str = "base = \"s.toml\"\nmetrics = \"signals\"\n";

    #[test]
    fn a_factorial_campaign_runs_every_combination_under_each_arm() {
        let c = parse(&format!(
            "{HEAD}plan = \"factorial\"\n[[factors]]\ntarget = \"a.k\"\nvalues = [1, 2, 3]\n\
             [[factors]]\ntarget = \"a.T\"\nlog_uniform = [0.1, 10]\nlevels = 3\n\
             [paired]\ntarget = \"a.m\"\nvalues = [0, 1]\n"
        ))
        .unwrap();
        assert_eq!(c.base, Path::new("dir/s.toml"));
        let samples = c.samples();
        assert_eq!(samples.len(), 9);
        // Last factor fastest; the geometric grid 0.1, 1, 10.
        assert_eq!(samples[4].values[0], 2.0);
        assert!((samples[4].values[1] - 1.0).abs() < 1e-15);
        assert_eq!((samples[3].values[1], samples[5].values[1]), (0.1, 10.0));
        let runs = c.runs();
        assert_eq!(runs.len(), 18);
        for (i, r) in runs.iter().enumerate() {
            assert_eq!(r.id, i);
            assert_eq!((r.sample, r.arm), (i / 2, i % 2));
            assert_eq!(r.paired, Some((i % 2) as f64));
            assert_eq!(r.values, samples[i / 2].values);
        }
        assert_eq!(c.arm_labels(), ["0", "1"]);
    }

    #[test]
    fn random_plans_are_functions_of_the_seed() {
        for plan in ["lhs", "sobol"] {
            let text = |seed: u64| {
                format!(
                    "{HEAD}plan = \"{plan}\"\nsamples = 16\nseed = {seed}\n[[factors]]\ntarget = \"a.k\"\n\
                     normal = {{ mean = 1.0, sd = 0.5, min = 0.5, max = 2.0 }}\n[[factors]]\n\
                     target = \"a.n\"\nvalues = [3, 4]\n"
                )
            };
            let (a, b, c) = (
                parse(&text(1)).unwrap(),
                parse(&text(1)).unwrap(),
                parse(&text(2)).unwrap(),
            );
            assert_eq!(a.samples(), b.samples(), "{plan}");
            assert_ne!(a.samples(), c.samples(), "{plan}");
            for s in a.samples() {
                assert!((0.5..=2.0).contains(&s.values[0]), "{plan}: {s:?}");
                assert!(s.values[1] == 3.0 || s.values[1] == 4.0, "{plan}: {s:?}");
            }
            // Equal weights: in 16 stratified points each of the two values comes 8 times.
            let threes = a.samples().iter().filter(|s| s.values[1] == 3.0).count();
            assert_eq!(threes, 8, "{plan}");
        }
    }

    #[test]
    fn errors_name_the_key() {
        for (body, key) in [
            ("plan = \"factorial\"\nsamples = 3\n", "samples"),
            ("plan = \"lhs\"\nsamples = 0\n", "samples"),
            ("plan = \"lhs\"\nsamples = 2\n[[factors]]\ntarget = \"k\"\nvalues = [1]\n", "factors[0].target"),
            ("plan = \"lhs\"\nsamples = 2\n[[factors]]\ntarget = \"a.k\"\nvalues = [1]\nuniform = [0, 1]\n", "factors[0]"),
            ("plan = \"lhs\"\nsamples = 2\n[[factors]]\ntarget = \"a.k\"\nuniform = [1, 0]\n", "factors[0].uniform"),
            ("plan = \"lhs\"\nsamples = 2\n[[factors]]\ntarget = \"a.k\"\nvalues = [\"x\"]\n", "factors[0].values[0]"),
            ("plan = \"lhs\"\nsamples = 2\n[[factors]]\ntarget = \"a.k\"\nvalues = [1]\n[[factors]]\ntarget = \"a.k\"\nvalues = [2]\n", "factors[1].name"),
            ("plan = \"lhs\"\nsamples = 2\n[paired]\ntarget = \"a.k\"\nvalues = [1]\n", "paired.values"),
            ("plan = \"lhs\"\nsamples = 2\nstop_time = -1\n", "stop_time"),
            ("plan = \"lhs\"\nsamples = 2\ninstances = \"recycle\"\n", "instances"),
            ("plan = \"lhs\"\nsamples = 2\nparameter_set = \"resources/a.ssv\"\n", "parameter_set"),
        ] {
            let e = parse(&format!("{HEAD}{body}")).unwrap_err();
            assert_eq!(e.key, key, "{body}: {e}");
            assert!(e.to_string().starts_with(&format!("dir/c.toml: {key}: ")), "{e}");
        }
        // Unknown keys are TOML-level errors that still name the file.
        let e = parse(&format!("{HEAD}plan = \"lhs\"\nsamples = 2\nsampels = 3\n")).unwrap_err();
        assert!(
            e.to_string().starts_with("dir/c.toml: ") && e.to_string().contains("sampels"),
            "{e}"
        );
    }
}
