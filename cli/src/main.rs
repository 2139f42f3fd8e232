//! `fmu-master`: run FMI 2.0 co-simulation scenarios, reproduce the paper's Section IV, describe FMUs.
//!
//! ```text
//! fmu-master run SCENARIO.toml [--out DIR] [--stop-time T] [--step H] [--realtime]   # DIR/results.csv
//! fmu-master run SYSTEM.ssp|SystemStructure.ssd [--parameter-set resources/X.ssv] [--exchange jacobi]
//! fmu-master export-ssp SCENARIO.toml OUT.ssp [--also OTHER.toml]      # the scenario as SSP 1.0
//! fmu-master serve FMU --bind 127.0.0.1:PORT [--once]                  # an FMU as a remote (HIL) unit
//! fmu-master serve FMU --dcp --bind 127.0.0.1:PORT [--description F]  # an FMU as a DCP 1.0 slave
//! fmu-master serve FMU --ros2 [--bridge F] [--scenario S --unit N]      # an FMU as a ROS 2 node
//! fmu-master dcp-description FMU [--bind ADDR] [--out F]                # its DCP slave description
//! fmu-master paper [--out results/paper]                                # Tables I–VI, Figures 3–7
//! fmu-master info FMU                                                   # variables and capabilities
//! fmu-master simulate FMU [--stop-time T] [--step H] [--input in.csv] [--set NAME=VALUE] [--output out.csv]
//! fmu-master check FILE...                                              # scenarios, systems, campaigns: valid?
//! fmu-master bench [--runs N]                                           # FMI path vs direct auv calls
//! fmu-master sweep CAMPAIGN.toml [--out DIR] [--jobs N] [--resume]      # DIR/runs.csv, summary.md, PNGs
//! fmu-master bench-sweep [--campaign FILE] [--runs N]                   # per-run overhead, 2 vs 1 workers
//! ```
//!
//! `paper`, `bench`, `sweep` and `bench-sweep` are the AUV study's (feature `study`, on by default);
//! built without it (`--no-default-features`) this is the generic FMI 2.0 master alone.

// clap prints these doc comments as --help text, where <placeholder> is the convention; rustdoc reads
// them as HTML tags.
#![allow(rustdoc::invalid_html_tags)]

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand};

use cosim::fmu::instance::display_time;
use cosim::recorder::{BackgroundRecorder, CsvRecorder};
use cosim::scenario::Overrides;
use cosim::simulation::{self, Simulation};

#[cfg(feature = "ros2")]
mod ros2_node;

#[derive(Parser)]
#[command(
    name = "fmu-master",
    version,
    about = "FMI 2.0 co-simulation master (auv-fmu)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scenario and write DIR/results.csv (time, then one column per recorded unit.variable).
    Run {
        /// The scenario file (TOML), an SSP archive (.ssp) or an unpacked SystemStructure.ssd.
        scenario: PathBuf,
        /// How values cross connections: ordered (dependency order, the default) or jacobi (all
        /// outputs read before any input is set: a one-step delay, as fmpy.ssp).
        #[arg(long)]
        exchange: Option<cosim::scenario::Exchange>,
        /// With an .ssp/.ssd: bind this parameter set (a path inside the archive, e.g.
        /// resources/paper-abstsmc.ssv) at the system level instead of the system's own bindings.
        #[arg(long)]
        parameter_set: Option<String>,
        /// Output directory [default: results/<scenario file stem>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Stop time in s (overrides the scenario's stop_time).
        #[arg(long)]
        stop_time: Option<f64>,
        /// Communication step in s (overrides the scenario's step).
        #[arg(long)]
        step: Option<f64>,
        /// Pace communication points to the wall clock; report the lateness (mean, p99, max) and deadline
        /// misses, and add the column `wallclock_lateness` (s) to results.csv.
        #[arg(long)]
        realtime: bool,
        /// With --realtime: busy-wait this many µs before each communication point instead of sleeping.
        #[arg(long, default_value_t = 100, requires = "realtime")]
        spin_us: u64,
        /// Print every FMI call to the FMU units, with its arguments and returned status, on standard
        /// error (as fmusim's --log-fmi-calls and fmpy's fmiCallLogger do).
        #[arg(long)]
        log_fmi_calls: bool,
        /// Drive unit NAME's inputs from a CSV (`time`, then one column per input name), as the
        /// scenario key `[units.NAME] input = "FILE"` does. Repeatable.
        #[arg(long, value_name = "NAME=FILE")]
        input: Vec<String>,
        /// Refuse an FMU for every FMI 2.0 rule its description breaks, not only for those a
        /// co-simulation cannot run with (as the scenario key `strict = true`).
        #[arg(long)]
        strict: bool,
    },
    /// Run one FMU without a scenario file, as `fmpy simulate` and fmusim do: every output recorded
    /// (bare variable names as columns), times from the command line or the FMU's DefaultExperiment.
    Simulate {
        /// The .fmu file.
        fmu: PathBuf,
        /// Start time in s [default: DefaultExperiment startTime, else 0].
        #[arg(long)]
        start_time: Option<f64>,
        /// Stop time in s [default: DefaultExperiment stopTime, else start + 1].
        #[arg(long)]
        stop_time: Option<f64>,
        /// Communication step in s [default: DefaultExperiment stepSize, else (stop − start) / 500].
        #[arg(long)]
        step: Option<f64>,
        /// A CSV driving the FMU's inputs (`time`, then one column per input name).
        #[arg(long)]
        input: Option<PathBuf>,
        /// The CSV to write [default: <FMU stem>_out.csv].
        #[arg(long)]
        output: Option<PathBuf>,
        /// A parameter or an input's start value, VALUE as in a scenario file (`2.5`, `3`, `true`,
        /// an enumeration item or a String). Repeatable.
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Refuse the FMU for every FMI 2.0 rule its description breaks.
        #[arg(long)]
        strict: bool,
        /// Print every FMI call on standard error.
        #[arg(long)]
        log_fmi_calls: bool,
    },
    /// Convert a scenario (TOML) into an SSP 1.0 archive: SystemStructure.ssd, the FMUs and the
    /// scenario's values as resources/<scenario stem>.ssv (bound by default).
    ExportSsp {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// The .ssp to write.
        out: PathBuf,
        /// Further scenarios of the same system (same units, FMUs, connections), each added as
        /// another parameter set resources/<stem>.ssv.
        #[arg(long)]
        also: Vec<PathBuf>,
    },
    /// Expose an FMU as a remote unit on UDP (the peer side of docs/src/hil-protocol.md): answers INIT,
    /// STEP_REQUEST and TERMINATE from a master whose scenario declares the unit with [units.NAME.udp].
    Serve {
        /// The .fmu file.
        fmu: PathBuf,
        /// The local address to listen on (port 0: the OS picks one; the address is printed).
        #[arg(long, required_unless_present = "ros2")]
        bind: Option<std::net::SocketAddr>,
        /// Exit after the first session terminates.
        #[arg(long)]
        once: bool,
        /// Serve DCP 1.0 (the Modelica Association's Distributed Co-Simulation Protocol) instead of
        /// HILP: a DCP slave for a master whose scenario declares the unit with [units.NAME.dcp].
        #[arg(long)]
        dcp: bool,
        /// With --dcp: write the DCP slave description (with the bound address) to this file.
        #[arg(long, requires = "dcp")]
        description: Option<PathBuf>,
        /// With --dcp: the outputs a slave with direct feedthrough sends after STC_do_step from t_k:
        /// after-step (the spec's reading: those at t_k + h) or before-step (those at t_k for the
        /// inputs of t_k, for lockstep with a scenario's `outputs = "before-step"`).
        #[arg(long, requires = "dcp", value_enum, default_value = "after-step")]
        dcp_outputs: DcpOutputs,
        /// Turn on the FMU's logging (loggingOn) and print its OK messages too.
        #[arg(long)]
        logging: bool,
        /// Serve the FMU as a ROS 2 node (docs/src/ros2-protocol.md) for one run: its bridge maps variables to
        /// topics (--bridge, or the shipped default for AuvPlant/AuvController).
        #[cfg(feature = "ros2")]
        #[arg(long, conflicts_with_all = ["dcp", "bind", "once"])]
        ros2: bool,
        #[cfg(feature = "ros2")]
        #[command(flatten)]
        ros2_options: ros2_node::Ros2Args,
    },
    /// Write the DCP slave description of an FMU (what `serve --dcp` exposes): its uuid, operating
    /// modes, variables with value references, types, start values and dependencies.
    DcpDescription {
        /// The .fmu file.
        fmu: PathBuf,
        /// The address the slave will be served on (written into the description).
        #[arg(long)]
        bind: Option<std::net::SocketAddr>,
        /// Write to this file instead of stdout.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    #[cfg(feature = "study")]
    /// Run the paper's two scenarios, print Tables I–VI, write tables.md, the CSVs and Figures 3–7.
    Paper {
        /// Output directory.
        #[arg(long, default_value = "results/paper")]
        out: PathBuf,
        /// The directory holding paper-bstsmc.toml and paper-abstsmc.toml.
        #[arg(long, default_value = "scenarios")]
        scenarios: PathBuf,
    },
    /// Check scenario files (TOML), SSP systems and campaign files without running them: each is read
    /// and validated as `run` (or `sweep`) would, its FMUs loaded and their model descriptions
    /// checked against it; prints one line per file, and every error with its file and key.
    Check {
        /// Scenario files, .ssp/.ssd systems or campaign files (a TOML file with a top-level `base`
        /// key is a campaign).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Print an FMU's model description: variables (vr, causality, variability, type, unit, start,
    /// description) and capabilities, then every FMI 2.0 rule it breaks (whether or not `run` would
    /// refuse the FMU for it).
    Info {
        /// The .fmu file.
        fmu: PathBuf,
    },
    #[cfg(feature = "study")]
    /// Run a campaign: every sample of its plan under each arm of its paired factor, in parallel, the
    /// FMUs loaded once per worker; writes DIR/runs.csv (one row per run), timing.csv, summary.md,
    /// summary.json and PNG figures.
    Sweep {
        /// The campaign file (TOML; see scenarios/campaigns/).
        campaign: PathBuf,
        /// Output directory [default: results/<campaign file stem>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads [default: all cores].
        #[arg(long)]
        jobs: Option<usize>,
        /// Continue an interrupted campaign from the rows of DIR/runs.csv.
        #[arg(long)]
        resume: bool,
        /// Stop after this many new runs (the rows so far are kept; continue with --resume).
        #[arg(long)]
        limit: Option<usize>,
    },
    #[cfg(feature = "study")]
    /// Time a campaign's runs: the per-run overhead (everything but stepping) against the stepping
    /// time, and the throughput of 2 workers against 1 on the same runs.
    BenchSweep {
        /// The campaign file.
        #[arg(long, default_value = "scenarios/campaigns/robustness.toml")]
        campaign: PathBuf,
        /// Runs per measurement.
        #[arg(long, default_value_t = 40)]
        runs: usize,
    },
    #[cfg(feature = "study")]
    /// Time the paper's closed loop through the FMUs against the same loop calling `auv` directly.
    Bench {
        /// Runs of each variant (the fastest is reported).
        #[arg(long, default_value_t = 5)]
        runs: usize,
        /// The directory holding paper-bstsmc.toml and paper-abstsmc.toml.
        #[arg(long, default_value = "scenarios")]
        scenarios: PathBuf,
    },
}

/// The unit kinds a scenario may use besides FMUs: HILP (`[units.NAME.udp]`), DCP
/// (`[units.NAME.dcp]`) and HILP over a serial line or TCP (`[units.NAME.serial]`, processor in the loop).
fn unit_kinds() -> cosim::kind::UnitKinds {
    let kinds = cosim::kind::UnitKinds::new()
        .with(hilp::Hilp)
        .with(dcp_fmi::Dcp)
        .with(pil::Serial);
    #[cfg(feature = "ros2")]
    let kinds = kinds.with(ros2_bridge::Ros2);
    kinds
}

/// What `run` takes from the command line besides the scenario.
struct RunOptions {
    out: Option<PathBuf>,
    overrides: Overrides,
    realtime: Option<std::time::Duration>,
    parameter_set: Option<String>,
    log_fmi_calls: bool,
    inputs: Vec<String>,
    strict: bool,
}

/// `--input NAME=FILE` and `--strict` applied to a parsed scenario.
fn apply_command_line(
    scenario: &mut cosim::scenario::Scenario,
    inputs: &[String],
    strict: bool,
) -> anyhow::Result<()> {
    scenario.file.strict |= strict;
    for argument in inputs {
        let (name, file) = argument
            .split_once('=')
            .ok_or_else(|| anyhow::anyhow!("--input {argument}: expected NAME=FILE"))?;
        let names: Vec<&str> = scenario.file.units.keys().map(String::as_str).collect();
        let names = names.join(", ");
        let unit = scenario.file.units.get_mut(name).ok_or_else(|| {
            anyhow::anyhow!(
                "--input {argument}: the scenario has no unit `{name}` (units: {names})"
            )
        })?;
        // Relative to the working directory, as every command-line path.
        unit.input = Some(std::path::absolute(file)?);
    }
    Ok(())
}

fn run(scenario: &Path, options: RunOptions) -> anyhow::Result<()> {
    // An imported SSP's unpacked archive must outlive the run (the scenario points into it).
    let mut _imported = None;
    let parsed = if ssp::import::is_system(scenario) {
        let ssp_options = ssp::import::Options {
            parameter_set: options.parameter_set,
        };
        let imported = ssp::import::import(scenario, &ssp_options)?;
        for warning in &imported.warnings {
            eprintln!("warning: {warning}");
        }
        let parsed = imported.scenario.clone();
        _imported = Some(imported);
        parsed
    } else {
        if options.parameter_set.is_some() {
            anyhow::bail!("--parameter-set applies to an .ssp or .ssd system only");
        }
        cosim::scenario::Scenario::load(scenario)?
    };
    let mut parsed = parsed;
    apply_command_line(&mut parsed, &options.inputs, options.strict)?;
    let loaded = simulation::load_scenario_with(parsed, options.overrides, &unit_kinds())?;
    let out = options.out.unwrap_or_else(|| {
        PathBuf::from("results").join(scenario.file_stem().unwrap_or_else(|| "run".as_ref()))
    });
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    execute(
        loaded,
        &out.join("results.csv"),
        options.realtime,
        options.log_fmi_calls,
        false,
    )
}

/// Runs a loaded scenario into `csv_path`: the warnings first, progress on a terminal, the summary
/// (or the failure, with the rows so far kept) at the end. `bare_names`: columns without the
/// `unit.` prefix (one-FMU `simulate`, as fmpy and fmusim name them).
fn execute(
    loaded: simulation::Loaded,
    csv_path: &Path,
    realtime: Option<std::time::Duration>,
    log_fmi_calls: bool,
    bare_names: bool,
) -> anyhow::Result<()> {
    for warning in &loaded.resolved.warnings {
        eprintln!("warning: {warning}");
    }
    let has_text = !loaded.resolved.record_text.is_empty();
    let file = std::fs::File::create(csv_path)
        .with_context(|| format!("creating {}", csv_path.display()))?;
    // Formatting the CSV on a second thread overlaps it with the run (and keeps it off a paced run's
    // deadline path); it writes the same bytes (recorder::background). It carries numbers only, so
    // a run that records Strings writes on this thread.
    let csv: Box<dyn cosim::recorder::Recorder> = if has_text {
        Box::new(CsvRecorder::new(file))
    } else {
        Box::new(
            BackgroundRecorder::new(CsvRecorder::new(file))
                .context("starting the CSV writer thread")?,
        )
    };
    let mut recorder = BareNames {
        inner: csv,
        strip: bare_names,
    };
    let call_log = log_fmi_calls.then(cosim::fmu::CallLog::stderr);
    let mut simulation = Simulation::with_call_log(loaded, call_log)?;
    if let Some(spin) = realtime {
        simulation.set_realtime(spin);
    } else {
        for unit in simulation.units() {
            if let cosim::unit::Unit::External(external) = unit {
                if let Some(warning) = external.unpaced_warning() {
                    eprintln!("warning: {warning}");
                }
            }
        }
    }
    let (count, _, _) = simulation.step_plan();
    let bar = progress_bar(count as u64);
    let mut report = |k: usize, _n: usize| {
        if let Some(bar) = &bar {
            bar.set_position(k as u64);
        }
    };
    let started = std::time::Instant::now();
    let outcome = simulation.run(&mut recorder, Some(&mut report));
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    for unit in simulation.units() {
        if let Some(report) = unit.link_report() {
            eprintln!("{report}");
        }
    }
    if let Some(pacing) = simulation.pacing() {
        eprintln!("{pacing}");
    }
    match outcome {
        Ok(summary) => {
            if let Some((u, t)) = summary.ended_by {
                eprintln!(
                    "unit `{}` ended the simulation itself at t = {} s (its fmi2DoStep from t = {} s \
                     returned fmi2Discard with fmi2Terminated, FMI 2.0 §4.2.3); every unit terminated",
                    simulation.units()[u].name(),
                    display_time(summary.stop_time),
                    display_time(t)
                );
            }
            eprintln!(
                "{} steps to t = {} s in {:.1} ms; wrote {} ({} rows)",
                summary.steps,
                display_time(summary.stop_time),
                started.elapsed().as_secs_f64() * 1e3,
                csv_path.display(),
                summary.rows
            );
            Ok(())
        }
        Err(error) => {
            eprintln!(
                "note: the rows up to the failure are kept in {}",
                csv_path.display()
            );
            Err(error.into())
        }
    }
}

/// Forwards to a recorder, with each column's `unit.` prefix dropped when `strip` is set.
struct BareNames {
    inner: Box<dyn cosim::recorder::Recorder>,
    strip: bool,
}

impl cosim::recorder::Recorder for BareNames {
    fn begin(&mut self, columns: &[String]) -> std::io::Result<()> {
        if !self.strip {
            return self.inner.begin(columns);
        }
        let bare: Vec<String> = columns
            .iter()
            .map(|c| c.split_once('.').map_or(c.as_str(), |(_, v)| v).to_owned())
            .collect();
        self.inner.begin(&bare)
    }
    fn sample(&mut self, time: f64, values: &[f64]) -> std::io::Result<()> {
        self.inner.sample(time, values)
    }
    fn finish(&mut self) -> std::io::Result<()> {
        self.inner.finish()
    }
    fn text_columns(&mut self, positions: &[usize]) -> std::io::Result<()> {
        self.inner.text_columns(positions)
    }
    fn sample_with_text(
        &mut self,
        time: f64,
        values: &[f64],
        texts: &[String],
    ) -> std::io::Result<()> {
        self.inner.sample_with_text(time, values, texts)
    }
}

/// What `simulate` takes from the command line.
struct SimulateOptions {
    start_time: Option<f64>,
    stop_time: Option<f64>,
    step: Option<f64>,
    input: Option<PathBuf>,
    output: Option<PathBuf>,
    set: Vec<String>,
    strict: bool,
    log_fmi_calls: bool,
}

/// `simulate`: the FMU as the one unit of a scenario made here (named by its model identifier),
/// every output recorded under its bare name.
fn simulate(fmu: &Path, options: SimulateOptions) -> anyhow::Result<()> {
    let any = cosim::fmu3::read_any_description(fmu)?;
    let description = any.scenario_description();
    let experiment = description.default_experiment.clone().unwrap_or_default();
    let start_time = options.start_time.or(experiment.start_time).unwrap_or(0.0);
    let stop_time = options
        .stop_time
        .or(experiment.stop_time)
        .unwrap_or(start_time + 1.0);
    let step = options
        .step
        .or(experiment.step_size)
        .unwrap_or((stop_time - start_time) / 500.0);
    let name = description
        .co_simulation
        .as_ref()
        .map(|cs| cs.model_identifier.clone())
        .filter(|n| !n.is_empty() && !n.contains('.'))
        .unwrap_or_else(|| "fmu".to_owned());
    let mut unit = cosim::scenario::UnitFile {
        fmu: std::path::absolute(fmu)?,
        instance: None,
        logging: false,
        log_categories: Vec::new(),
        parameters: Default::default(),
        start: Default::default(),
        input: options
            .input
            .as_deref()
            .map(std::path::absolute)
            .transpose()?,
        kinds: Default::default(),
    };
    for argument in &options.set {
        let (variable, text) = argument
            .split_once('=')
            .ok_or_else(|| anyhow::anyhow!("--set {argument}: expected NAME=VALUE"))?;
        let value = toml::from_str::<toml::Table>(&format!("v = {text}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(text.to_owned()));
        let causality = description
            .variable_by_name(variable)
            .map(|(_, v)| v.causality);
        match causality {
            Some(model_description::Causality::Input) => {
                unit.start.insert(variable.to_owned(), value);
            }
            // Anything else goes where the scenario check names what it is.
            _ => {
                unit.parameters.insert(variable.to_owned(), value);
            }
        }
    }
    let file = cosim::scenario::ScenarioFile {
        start_time: Some(start_time),
        stop_time: Some(stop_time),
        step: Some(step),
        tolerance: experiment.tolerance,
        exchange: None,
        strict: options.strict,
        connections: Vec::new(),
        record: Vec::new(),
        units: [(name, unit)].into_iter().collect(),
    };
    let scenario = cosim::scenario::Scenario {
        path: PathBuf::from("fmu-master simulate"),
        file,
    };
    let loaded = simulation::load_scenario_with(scenario, Overrides::default(), &unit_kinds())?;
    let output = options.output.unwrap_or_else(|| {
        PathBuf::from(format!(
            "{}_out.csv",
            fmu.file_stem()
                .unwrap_or_else(|| "fmu".as_ref())
                .to_string_lossy()
        ))
    });
    if let Some(parent) = output.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("creating {}", parent.display()))?;
    }
    execute(loaded, &output, None, options.log_fmi_calls, true)
}

/// `info`: the description whatever it holds, then the rules it breaks and what `run` does about
/// each.
fn info(fmu: &Path) -> anyhow::Result<()> {
    let description = match cosim::fmu3::read_any_description(fmu)? {
        cosim::fmu3::AnyDescription::Fmi2(description) => description,
        cosim::fmu3::AnyDescription::Fmi3 {
            model_description,
            view,
            violations,
        } => {
            info_fmi3(&model_description, &view, &violations);
            return Ok(());
        }
    };
    let model = &description.model_description;
    print!("{}", cosim::info::describe(model));
    if model.co_simulation.is_none() {
        println!(
            "\nno co-simulation interface (no <CoSimulation> element): fmu-master, a co-simulation \
             master, cannot run this FMU"
        );
    }
    if !description.violations.is_empty() {
        println!(
            "\nFMI 2.0 rules this model description breaks ({}):",
            description.violations.len()
        );
        for violation in &description.violations {
            let what = match violation.rule.severity() {
                model_description::Severity::Refuse => {
                    "refused: a co-simulation cannot run with it"
                }
                model_description::Severity::Warn => "warning: run loads it, --strict refuses it",
            };
            println!(
                "  - rule {} ({what}): {}",
                violation.rule.name(),
                violation.message
            );
        }
    }
    Ok(())
}

/// `info` of an FMI 3.0 FMU: the description as a scenario sees it (one row per array element),
/// then each array variable's dimensions, then the FMI 3.0 rules it breaks.
fn info_fmi3(
    model: &model_description::fmi3::ModelDescription,
    view: &cosim::fmu3::View,
    violations: &[model_description::fmi3::Violation],
) {
    print!("{}", cosim::info::describe(&view.model_description));
    let arrays: Vec<_> = model
        .model_variables
        .iter()
        .filter(|v| !v.dimensions.is_empty())
        .collect();
    if !arrays.is_empty() {
        println!("\narray variables ({}):", arrays.len());
        for v in arrays {
            let dimensions: Vec<String> = v
                .dimensions
                .iter()
                .map(|d| match (d.start, d.value_reference) {
                    (Some(n), _) => n.to_string(),
                    (None, Some(vr)) => model
                        .model_variables
                        .iter()
                        .find(|s| s.value_reference == vr)
                        .map(|s| s.name.clone())
                        .unwrap_or_else(|| format!("vr {vr}")),
                    (None, None) => "?".to_owned(),
                })
                .collect();
            let shape = match model.shape(v) {
                Ok(shape) => shape
                    .iter()
                    .map(u64::to_string)
                    .collect::<Vec<_>>()
                    .join("×"),
                Err(e) => e.to_string(),
            };
            println!(
                "  {} {} [{}]: shape {shape}",
                v.variable_type(),
                v.name,
                dimensions.join(", ")
            );
        }
    }
    if model.co_simulation.is_none() {
        println!(
            "\nno co-simulation interface (no <CoSimulation> element): fmu-master, a co-simulation \
             master, cannot run this FMU"
        );
    }
    if !violations.is_empty() {
        println!(
            "\nFMI 3.0 rules this model description breaks ({}):",
            violations.len()
        );
        for violation in violations {
            let what = match violation.severity {
                model_description::fmi3::Severity::Error => {
                    "refused: a co-simulation cannot run with it"
                }
                model_description::fmi3::Severity::Warning => {
                    "warning: run loads it, --strict refuses it"
                }
            };
            println!("  - {what}: {}", violation.message);
        }
    }
}

/// `check`: validates each file as `run` (or `sweep`) would read it, without instantiating anything.
fn check(files: &[PathBuf]) -> anyhow::Result<()> {
    let mut failed = 0;
    for file in files {
        match check_one(file) {
            Ok(what) => println!("{what} {}: ok", file.display()),
            Err(error) => {
                eprintln!("error: {error:#}");
                failed += 1;
            }
        }
    }
    if failed > 0 {
        anyhow::bail!("{failed} of {} files failed the check", files.len());
    }
    Ok(())
}

/// What `file` is ("scenario", "system", "campaign") once it passed the checks of its kind.
fn check_one(file: &Path) -> anyhow::Result<String> {
    if ssp::import::is_system(file) {
        let imported = ssp::import::import(file, &ssp::import::Options::default())?;
        let loaded = simulation::load_scenario_with(
            imported.scenario.clone(),
            Overrides::default(),
            &unit_kinds(),
        )?;
        report_warnings(imported.warnings.iter().chain(&loaded.resolved.warnings));
        return Ok(format!("system ({} units)", loaded.units.len()));
    }
    let text =
        std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
    let is_campaign = text
        .parse::<toml::Table>()
        .is_ok_and(|table| table.contains_key("base"));
    if is_campaign {
        return check_campaign(file);
    }
    let loaded = simulation::load_with(file, Overrides::default(), &unit_kinds())?;
    report_warnings(&loaded.resolved.warnings);
    Ok(format!("scenario ({} units)", loaded.units.len()))
}

fn report_warnings<'a>(warnings: impl IntoIterator<Item = &'a String>) {
    for warning in warnings {
        eprintln!("warning: {warning}");
    }
}

#[cfg(feature = "study")]
/// A campaign: the file, its metrics provider, its plan, and its base scenario loaded by a worker.
fn check_campaign(file: &Path) -> anyhow::Result<String> {
    let campaign = std::sync::Arc::new(campaign::Campaign::load(file)?);
    let metrics = auv_study::campaign::metrics_for(&campaign)?;
    let runs = campaign.runs().len();
    campaign::Worker::new(campaign, metrics)?;
    Ok(format!("campaign ({runs} runs)"))
}

#[cfg(not(feature = "study"))]
fn check_campaign(file: &Path) -> anyhow::Result<String> {
    anyhow::bail!(
        "{}: campaigns are the feature `study`'s, which this build of fmu-master leaves out",
        file.display()
    )
}

/// `export-ssp`: the scenario (and the `--also` ones) as one .ssp.
fn export_ssp(scenario: &Path, also: &[PathBuf], out: &Path) -> anyhow::Result<()> {
    let mut runs = vec![ssp::export::Run::load(scenario)?];
    for other in also {
        runs.push(ssp::export::Run::load(other)?);
    }
    ssp::export::export(runs, out)?;
    eprintln!("wrote {}", out.display());
    Ok(())
}

/// `serve`: prints `listening on ADDRESS` (stdout, flushed: scripts read the OS-assigned port from it),
/// then answers until killed (or, with --once, until the first session terminates).
fn serve(fmu: &Path, bind: std::net::SocketAddr, once: bool, logging: bool) -> anyhow::Result<()> {
    use std::io::Write;
    let loaded = cosim::fmu::Fmu::load(fmu)?;
    let name = loaded.model_description().model_name.clone();
    let mut server = hilp::serve::Server::bind(loaded, bind, logging)
        .with_context(|| format!("binding {bind}"))?;
    let address = server.local_addr()?;
    println!("listening on {address}");
    std::io::stdout().flush()?;
    eprintln!("serve: {} ({name}) on udp {address}", fmu.display());
    let stop = stop_on_signals()?;
    let outcome = server.run(&stop, once);
    eprintln!("serve: {}", server.stats());
    Ok(outcome?)
}

/// A flag SIGINT and SIGTERM set, so that a server stops its loop (within its poll interval) and
/// still prints its counters.
fn stop_on_signals() -> anyhow::Result<std::sync::Arc<std::sync::atomic::AtomicBool>> {
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, std::sync::Arc::clone(&stop))
            .with_context(|| format!("installing the handler of signal {signal}"))?;
    }
    Ok(stop)
}

/// `serve --dcp --dcp-outputs`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum DcpOutputs {
    AfterStep,
    BeforeStep,
}

impl From<DcpOutputs> for dcp::slave::Outputs {
    fn from(o: DcpOutputs) -> Self {
        match o {
            DcpOutputs::AfterStep => dcp::slave::Outputs::AfterStep,
            DcpOutputs::BeforeStep => dcp::slave::Outputs::BeforeStep,
        }
    }
}

/// `serve --dcp`: like `serve`, for DCP; writes the slave description first if asked.
fn serve_dcp(
    fmu: &Path,
    bind: std::net::SocketAddr,
    once: bool,
    logging: bool,
    description: Option<&Path>,
    outputs: dcp::slave::Outputs,
) -> anyhow::Result<()> {
    use std::io::Write;
    let loaded = cosim::fmu::Fmu::load(fmu)?;
    let name = loaded.model_description().model_name.clone();
    let mut server = dcp_fmi::dcp_slave::DcpServer::bind(loaded, bind, logging, outputs)
        .with_context(|| format!("binding {bind}"))?;
    let address = server.local_addr()?;
    if let Some(path) = description {
        std::fs::write(path, server.description().to_xml())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    println!("listening on {address}");
    std::io::stdout().flush()?;
    eprintln!(
        "serve --dcp: {} ({name}) as DCP slave {} on udp {address}",
        fmu.display(),
        dcp::description::uuid_text(&server.description().uuid)
    );
    let stop = stop_on_signals()?;
    let outcome = server.run(&stop, once);
    eprintln!("serve --dcp: {}", server.counters());
    Ok(outcome?)
}

/// `dcp-description`: the DCP slave description of an FMU.
fn dcp_description(
    fmu: &Path,
    bind: Option<std::net::SocketAddr>,
    out: Option<&Path>,
) -> anyhow::Result<()> {
    let loaded = cosim::fmu::Fmu::load(fmu)?;
    let xml = dcp_fmi::dcp_slave::describe(loaded.model_description(), bind).to_xml();
    match out {
        Some(path) => {
            std::fs::write(path, xml).with_context(|| format!("writing {}", path.display()))?
        }
        None => {
            use std::io::Write;
            std::io::stdout().write_all(xml.as_bytes())?
        }
    }
    Ok(())
}

/// A progress bar on a terminal; nothing when stderr is not one (CI, pipes).
fn progress_bar(length: u64) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(length);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} steps {elapsed}")
    {
        bar.set_style(style);
    }
    Some(bar)
}

#[cfg(feature = "study")]
/// `sweep`: runs (or resumes) the campaign, then writes the summary and figures.
fn sweep(
    file: &Path,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    resume: bool,
    limit: Option<usize>,
) -> anyhow::Result<()> {
    let campaign = std::sync::Arc::new(campaign::Campaign::load(file)?);
    let metrics = auv_study::campaign::metrics_for(&campaign)?;
    let out = out.unwrap_or_else(|| {
        PathBuf::from("results").join(file.file_stem().unwrap_or_else(|| "campaign".as_ref()))
    });
    let jobs = jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let options = campaign::SweepOptions {
        out: out.clone(),
        jobs,
        resume,
        progress: std::io::stderr().is_terminal(),
        limit,
    };
    let total = campaign.runs().len();
    let report = campaign::sweep(std::sync::Arc::clone(&campaign), metrics.clone(), &options)?;
    eprintln!(
        "{} runs in {:.1} s with {} worker{}: {:.1} runs/s ({:.1} ms per run per worker){}",
        report.ran,
        report.wall.as_secs_f64(),
        report.jobs,
        if report.jobs == 1 { "" } else { "s" },
        report.throughput(),
        if report.ran > 0 {
            report.run_time.as_secs_f64() * 1e3 / report.ran as f64
        } else {
            0.0
        },
        if report.resumed > 0 {
            format!("; {} rows resumed from runs.csv", report.resumed)
        } else {
            String::new()
        }
    );
    eprintln!(
        "{} of {total} runs recorded: {} ok, {} error, {} diverged",
        report.rows.len(),
        report.count("ok"),
        report.count("error"),
        report.count("diverged")
    );
    // The axes' units: the provider's for the metrics, the FMUs' model descriptions for the factors.
    let units = campaign::Units::load(std::sync::Arc::clone(&campaign), metrics.clone())?;
    campaign::report::write(
        &out,
        &campaign,
        &report.metric_names,
        &report.rows,
        &metrics.headline(),
        &units,
    )?;
    eprintln!(
        "wrote {} (runs.csv, runs.parquet, timing.csv, summary.md, summary.json, figures)",
        out.display()
    );
    if report.rows.len() < total {
        eprintln!(
            "note: {} runs to go: continue with --resume",
            total - report.rows.len()
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            scenario,
            exchange,
            parameter_set,
            out,
            stop_time,
            step,
            realtime,
            spin_us,
            log_fmi_calls,
            input,
            strict,
        } => run(
            &scenario,
            RunOptions {
                out,
                overrides: Overrides {
                    stop_time,
                    step,
                    exchange,
                },
                realtime: realtime.then(|| std::time::Duration::from_micros(spin_us)),
                parameter_set,
                log_fmi_calls,
                inputs: input,
                strict,
            },
        ),
        Command::Simulate {
            fmu,
            start_time,
            stop_time,
            step,
            input,
            output,
            set,
            strict,
            log_fmi_calls,
        } => simulate(
            &fmu,
            SimulateOptions {
                start_time,
                stop_time,
                step,
                input,
                output,
                set,
                strict,
                log_fmi_calls,
            },
        ),
        Command::ExportSsp {
            scenario,
            out,
            also,
        } => export_ssp(&scenario, &also, &out),
        Command::Check { files } => check(&files),
        #[cfg(feature = "ros2")]
        Command::Serve {
            fmu,
            logging,
            ros2: true,
            ros2_options,
            ..
        } => ros2_node::serve(&fmu, logging, &ros2_options),
        Command::Serve {
            fmu,
            bind: Some(bind),
            once,
            logging,
            dcp: true,
            description,
            dcp_outputs,
            ..
        } => serve_dcp(
            &fmu,
            bind,
            once,
            logging,
            description.as_deref(),
            dcp_outputs.into(),
        ),
        Command::Serve {
            fmu,
            bind: Some(bind),
            once,
            logging,
            ..
        } => serve(&fmu, bind, once, logging),
        Command::Serve { bind: None, .. } => {
            Err(anyhow::anyhow!("serve needs --bind ADDRESS (or --ros2)"))
        }
        Command::DcpDescription { fmu, bind, out } => dcp_description(&fmu, bind, out.as_deref()),
        Command::Info { fmu } => info(&fmu),
        #[cfg(feature = "study")]
        Command::Paper { out, scenarios } => auv_study::paper::run(&scenarios, &out),
        #[cfg(feature = "study")]
        Command::Bench { runs, scenarios } => auv_study::bench::run(&scenarios, runs),
        #[cfg(feature = "study")]
        Command::Sweep {
            campaign,
            out,
            jobs,
            resume,
            limit,
        } => sweep(&campaign, out, jobs, resume, limit),
        #[cfg(feature = "study")]
        Command::BenchSweep { campaign, runs } => auv_study::bench::sweep(&campaign, runs),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}
