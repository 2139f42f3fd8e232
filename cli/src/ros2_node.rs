//! `fmu-master serve FMU --ros2`: the FMU as a ROS 2 node for one run (`ros2_bridge::serve`), its
//! settings and times from a scenario's unit or from the bridge and the command line.

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::Context;
use cosim::recorder::{BackgroundRecorder, CsvRecorder};
use ros2_bridge::bridge::Bridge;
use ros2_bridge::serve::{Mode, Options};

/// The options of `serve --ros2`.
#[derive(clap::Args, Debug, Clone)]
pub struct Ros2Args {
    /// With --ros2: the bridge file (TOML; see ros2/bridges/) [default: the shipped one for the
    /// FMU's model (AuvPlant, AuvController)].
    #[arg(long, requires = "ros2")]
    bridge: Option<PathBuf>,
    /// With --ros2: take the run's times and this unit's parameters and start values from a
    /// scenario (with --unit).
    #[arg(long, requires_all = ["ros2", "unit"])]
    scenario: Option<PathBuf>,
    /// With --scenario: the unit of the scenario this FMU plays.
    #[arg(long, requires = "scenario")]
    unit: Option<String>,
    /// With --ros2: the start time, s [default: the scenario's, else 0].
    #[arg(long, requires = "ros2")]
    start_time: Option<f64>,
    /// With --ros2: the stop time, s [default: the scenario's].
    #[arg(long, requires = "ros2")]
    stop_time: Option<f64>,
    /// With --ros2: the communication step, s [default: the scenario's].
    #[arg(long, requires = "ros2")]
    step: Option<f64>,
    /// With --ros2: pace to the wall clock and use the newest samples, instead of lockstep.
    #[arg(long, requires = "ros2")]
    realtime: bool,
    /// With --ros2 --realtime: busy-wait this many µs before each communication point.
    #[arg(long, default_value_t = 100, requires = "realtime")]
    spin_us: u64,
    /// With --ros2: ms to wait for a step's samples (real time: for any new sample).
    #[arg(long, default_value_t = 1000, requires = "ros2")]
    timeout: u64,
    /// With --ros2: ms to wait for the first samples (DDS discovery included).
    #[arg(long, default_value_t = 10_000, requires = "ros2")]
    first_timeout: u64,
    /// With --ros2: the durability the node's readers ask for: transient-local (gets a peer's first
    /// sample whenever it matched) or volatile (matches ROS 2's default, volatile, publishers).
    #[arg(long, value_enum, default_value = "transient-local", requires = "ros2")]
    durability: Durability,
    /// With --ros2: write the node's inputs and outputs at every communication point to
    /// DIR/results.csv.
    #[arg(long, requires = "ros2")]
    out: Option<PathBuf>,
}

pub fn serve(fmu_path: &Path, logging: bool, args: &Ros2Args) -> anyhow::Result<()> {
    let fmu = cosim::fmu::Fmu::load(fmu_path)?;
    let model = fmu.model_description().model_name.clone();
    let bridge = match &args.bridge {
        Some(path) => Bridge::load(path).map_err(anyhow::Error::msg)?,
        None => Bridge::default_for(&model).with_context(|| {
            format!("the FMU `{model}` has no shipped bridge: give one with --bridge FILE (see ros2/bridges/)")
        })?,
    };
    let (mut settings, times) = match (&args.scenario, &args.unit) {
        (Some(scenario), Some(unit)) => from_scenario(scenario, unit, &fmu)?,
        _ => (Vec::new(), None),
    };
    // The bridge's [parameters] apply after the scenario's (a bridge made for this node wins).
    settings.extend(bridge_settings(&bridge, &fmu)?);
    let (start, stop, step, tolerance) = times.unwrap_or((0.0, f64::NAN, f64::NAN, None));
    let start = args.start_time.unwrap_or(start);
    let stop = args.stop_time.unwrap_or(stop);
    let step = args.step.unwrap_or(step);
    anyhow::ensure!(
        stop.is_finite() && step.is_finite(),
        "serve --ros2 needs the run's times: --scenario FILE --unit NAME, or --stop-time and --step"
    );
    anyhow::ensure!(
        step > 0.0 && stop > start && start >= 0.0,
        "the times must be 0 <= start < stop and step > 0 (got start {start}, stop {stop}, step {step})"
    );
    let options = Options {
        start_time: start,
        stop_time: stop,
        step,
        tolerance,
        mode: if args.realtime {
            Mode::Realtime {
                spin: Duration::from_micros(args.spin_us),
            }
        } else {
            Mode::Lockstep
        },
        timeout: Duration::from_millis(args.timeout.max(1)),
        first_timeout: Duration::from_millis(args.first_timeout.max(1)),
        linger: Duration::from_millis(500),
        durability: match args.durability {
            Durability::TransientLocal => ros2_bridge::link::ReaderDurability::TransientLocal,
            Durability::Volatile => ros2_bridge::link::ReaderDurability::Volatile,
        },
        logging,
    };
    let (csv_path, file) = match &args.out {
        Some(dir) => {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
            let path = dir.join("results.csv");
            let file = std::fs::File::create(&path)
                .with_context(|| format!("creating {}", path.display()))?;
            (Some(path), Some(file))
        }
        None => (None, None),
    };
    let mut recorder: Box<dyn cosim::recorder::Recorder> = match file {
        Some(file) => Box::new(
            BackgroundRecorder::new(CsvRecorder::new(file))
                .context("starting the CSV writer thread")?,
        ),
        None => Box::new(Discard),
    };
    eprintln!(
        "serve: {} ({model}) as ROS 2 node `{}/{}` ({}), t = {start} … {stop} s, step {step} s",
        fmu_path.display(),
        bridge.namespace.trim_end_matches('/'),
        bridge.node,
        if args.realtime {
            "real time"
        } else {
            "lockstep"
        }
    );
    let (report, outcome) =
        ros2_bridge::serve::serve(&fmu, &bridge, &settings, &options, recorder.as_mut());
    drop(recorder);
    if report.points > 0 {
        eprintln!("serve: {report}");
    }
    if let (Err(_), Some(path)) = (&outcome, &csv_path) {
        eprintln!(
            "note: the rows up to the failure are kept in {}",
            path.display()
        );
    }
    outcome.with_context(|| format!("ROS 2 node `{}`", bridge.node))
}

/// `--durability`.
#[derive(clap::ValueEnum, Debug, Clone, Copy)]
enum Durability {
    TransientLocal,
    Volatile,
}

/// A recorder that keeps nothing (no --out).
struct Discard;

impl cosim::recorder::Recorder for Discard {
    fn begin(&mut self, _columns: &[String]) -> std::io::Result<()> {
        Ok(())
    }
    fn sample(&mut self, _time: f64, _values: &[f64]) -> std::io::Result<()> {
        Ok(())
    }
    fn finish(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

type Times = (f64, f64, f64, Option<f64>);

/// The settings of `unit` and the times of `scenario`, resolved as a run of it would resolve them;
/// the unit must be an FMU unit of the same model as `fmu`.
fn from_scenario(
    path: &Path,
    unit: &str,
    fmu: &cosim::fmu::Fmu,
) -> anyhow::Result<(Vec<cosim::scenario::Setting>, Option<Times>)> {
    let loaded = cosim::simulation::load_with(path, Default::default(), &crate::unit_kinds())?;
    let resolved = &loaded.resolved;
    let index = resolved
        .units
        .iter()
        .position(|u| u.name == unit)
        .with_context(|| format!("{}: no unit `{unit}`", path.display()))?;
    let ours = &fmu.model_description().guid;
    let theirs = match &loaded.units[index] {
        cosim::simulation::LoadedUnit::Fmu(theirs) => &theirs.model_description().guid,
        cosim::simulation::LoadedUnit::Declared(_) => {
            anyhow::bail!("{}: unit `{unit}` is not an FMU unit", path.display())
        }
        cosim::simulation::LoadedUnit::Fmi3(_) => {
            anyhow::bail!(
                "{}: unit `{unit}` is an FMI 3.0 FMU; a ROS 2 node serves FMI 2.0 FMUs",
                path.display()
            )
        }
    };
    anyhow::ensure!(
        theirs == ours,
        "{}: unit `{unit}` is another FMU (GUID {theirs}; this one's: {ours})",
        path.display()
    );
    Ok((
        resolved.units[index].settings.clone(),
        Some((
            resolved.start_time,
            resolved.stop_time,
            resolved.step,
            resolved.tolerance,
        )),
    ))
}

/// The bridge's `[parameters]` as settings of `fmu`, converted and range-checked as a scenario's are.
fn bridge_settings(
    bridge: &Bridge,
    fmu: &cosim::fmu::Fmu,
) -> anyhow::Result<Vec<cosim::scenario::Setting>> {
    let model = fmu.model_description();
    let table = cosim::variables::VariableTable::new(model);
    let mut settings = Vec::new();
    for (name, value) in &bridge.parameters {
        let index = table
            .index_of(name)
            .with_context(|| format!("bridge [parameters]: the FMU has no variable `{name}`"))?;
        let variable = table.variable(index);
        let value = cosim::scenario::setting_value(model, variable, value)
            .map_err(|m| anyhow::anyhow!("bridge [parameters].{name}: {m}"))?;
        settings.push(cosim::scenario::Setting {
            value_reference: variable.value_reference,
            label: name.clone(),
            value,
        });
    }
    Ok(settings)
}
