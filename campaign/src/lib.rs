//! `campaign`: thousands of co-simulation runs of one base scenario, with factors varied by a sampling
//! plan, run in parallel with the FMUs loaded once per worker, recorded one row per run, and summarised
//! with paired statistics. It knows nothing of the models it runs: what is measured on each run comes
//! from a [`Metrics`] provider (the AUV study's lives in `auv-study`).
//!
//! The pieces, in the order a sweep uses them:
//! - [`Campaign`] ([`file`]): the campaign file (TOML) — base scenario, factors, plan, seed, paired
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
