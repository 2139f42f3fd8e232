//! `campaign`: thousands of co-simulation runs of one base scenario, with factors varied by a sampling
//! plan, run in parallel with the FMUs loaded once per worker, recorded one row per run, and summarised
//! with paired statistics. It knows nothing of the models it runs: what is measured on each run comes
//! from a [`Metrics`] provider (the AUV study's lives in `auv-study`).
//!
//! The pieces, in the order a sweep uses them:
//! - [`Campaign`] ([`mod@file`]): the campaign file (TOML) — base scenario, factors, plan, seed, paired
//!   factor, metrics provider — validated, each error naming the file and the key.
//! - [`plan`]: the sampling plans (full factorial, Latin hypercube, Sobol) and the factors'
//!   distributions; [`Campaign::samples`] and [`Campaign::runs`] are pure functions of the file.
//! - [`Worker`] ([`worker`]): loads the base scenario's FMUs once and runs one [`RunSpec`] after the
//!   other (the same instances, `fmi2Reset` between runs), giving a [`RunRow`]; a [`Metrics`]
//!   provider's [`Accumulator`] sees each run's signals as they are computed (nothing is recorded).
//! - [`results`]: the `runs.csv` format (header, one row per run, parsing back for `--resume`);
//!   [`parquet`]: the same rows, typed, as `runs.parquet`.
//! - [`sweep()`] ([`runner`]): the parallel runner (threads, a progress bar, resume, nothing lost).
//! - [`stats`] and [`report`]: distributions, paired differences with bootstrap confidence intervals,
//!   win shares; `summary.md`, `summary.json` and PNG figures, their axes in the [`units`] the metric
//!   provider and the FMUs' model descriptions give.
//!
//! # Example: a campaign file and its runs
//!
//! A plan is a pure function of the file: the same file and seed give the same runs. (Running them
//! needs the base scenario's FMUs: [`Worker::new`] loads them, [`sweep()`] runs all in parallel.)
//! ```
//! use std::path::Path;
//! use campaign::Campaign;
//!
//! let text = r#"
//! base = "paper-abstsmc.toml"
//! plan = "factorial"
//! metrics = "signals"
//! signals = ["plant.eta[1]"]
//! [[factors]]
//! target = "plant.current_speed"
//! values = [0.0, 0.1, 0.2]
//! [paired]
//! target = "controller.controller"
//! values = [1, 2]
//! labels = ["BSTSMC", "ABSTSMC"]
//! "#;
//! let campaign = Campaign::parse(Path::new("scenarios/campaigns/current.toml"), text).unwrap();
//! assert_eq!(campaign.base, Path::new("scenarios/campaigns/paper-abstsmc.toml"));
//! // Three levels, each under both controllers.
//! assert_eq!(campaign.runs().len(), 6);
//!
//! let error = Campaign::parse(Path::new("c.toml"), "base = 1\n").unwrap_err();
//! assert!(error.to_string().starts_with("c.toml"), "{error}");
//! ```

// Every public item says what it is: these crates are built on by others (cargo doc --workspace).
#![warn(missing_docs)]

pub mod file;
pub mod metrics;
pub mod parquet;
pub mod plan;
pub mod report;
pub mod results;
pub mod runner;
pub mod stats;
pub mod units;
pub mod worker;

pub use file::{Campaign, CampaignError, Factor, Instances, Paired, Target};
pub use metrics::{Accumulator, MetricError, Metrics, SegmentedStatistics, Signals, BLOCK};
pub use plan::{Distribution, Plan, RunSpec, Sample};
pub use results::{RunRow, Status};
pub use runner::{sweep, SweepOptions, SweepReport};
pub use stats::{summarize, Summary};
pub use units::Units;
pub use worker::Worker;
