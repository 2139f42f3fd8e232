//! `fmu-master paper`: the paper's Section IV with our two FMUs. Runs `paper-bstsmc.toml` and
//! `paper-abstsmc.toml` (the same plant settings; controller = 1 and 2), computes Tables I–VI with
//! `auv::metrics`, prints them beside the paper's published numbers, and writes into the output
//! directory: `tables.md`, `bstsmc.csv`, `abstsmc.csv` (the recorded columns of each run, same format as
//! `run`'s results.csv) and Figures 3–7 (`fig3_trajectory.png` … `fig7_thrusters_5_8.png`).

pub mod figures;
pub mod published;
pub mod tables;

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};

use cosim::recorder::MemoryRecorder;
use cosim::scenario::{Overrides, Scenario};
use cosim::simulation::{self, Simulation};

/// The signals the tables and figures need, from one run.
pub struct Trajectories {
    pub time: Vec<f64>,
    pub eta: [Vec<f64>; 6],
    pub eta_d: [Vec<f64>; 6],
    pub thrust: [Vec<f64>; auv::THRUSTERS],
    /// The controller's thruster commands (before the plant's fault).
    pub command: [Vec<f64>; auv::THRUSTERS],
}

impl Trajectories {
    /// Takes `plant.eta[i]`, `controller.eta_d[i]`, `plant.thrust[i]` and `controller.thruster_cmd[i]` from a
    /// recording.
    pub fn from_recording(recording: &MemoryRecorder, scenario: &Path) -> anyhow::Result<Self> {
        let column = |name: String| {
            recording.column(&name).map(<[f64]>::to_vec).with_context(|| {
                format!("{}: `{name}` is not recorded (the paper needs plant.eta, controller.eta_d, plant.thrust, controller.thruster_cmd)", scenario.display())
            })
        };
        let eta = try_array(|i| column(format!("plant.eta[{}]", i + 1)))?;
        let eta_d = try_array(|i| column(format!("controller.eta_d[{}]", i + 1)))?;
        let thrust = try_array(|i| column(format!("plant.thrust[{}]", i + 1)))?;
        let command = try_array(|i| column(format!("controller.thruster_cmd[{}]", i + 1)))?;
        Ok(Trajectories {
            time: recording.time.clone(),
            eta,
            eta_d,
            thrust,
            command,
        })
    }
}

fn try_array<const N: usize>(
    mut f: impl FnMut(usize) -> anyhow::Result<Vec<f64>>,
) -> anyhow::Result<[Vec<f64>; N]> {
    let mut items = Vec::with_capacity(N);
    for i in 0..N {
        items.push(f(i)?);
    }
    Ok(items.try_into().unwrap_or_else(|_| unreachable!("N items")))
}

/// Runs a scenario into memory; also returns how long the run took (without loading the FMUs).
pub fn simulate(scenario: &Path) -> anyhow::Result<(MemoryRecorder, std::time::Duration)> {
    let loaded = simulation::load(scenario, Overrides::default())?;
    for warning in &loaded.resolved.warnings {
        eprintln!("warning: {warning}");
    }
    let mut simulation = Simulation::new(loaded)?;
    let (count, _, _) = simulation.step_plan();
    let mut recording = MemoryRecorder::with_capacity(count + 1);
    let started = std::time::Instant::now();
    simulation.run(&mut recording, None)?;
    Ok((recording, started.elapsed()))
}

/// The two scenarios must share the plant: the comparison is about the controller.
fn check_same_plant(bstsmc: &Scenario, abstsmc: &Scenario) -> anyhow::Result<u32> {
    let plant = |s: &Scenario| {
        s.file
            .units
            .get("plant")
            .cloned()
            .with_context(|| format!("{}: no unit called `plant`", s.path.display()))
    };
    let (b, a) = (plant(bstsmc)?, plant(abstsmc)?);
    if b.fmu != a.fmu || b.parameters != a.parameters || b.start != a.start {
        bail!(
            "{} and {} must give the plant the same settings (the comparison is between controllers)",
            bstsmc.path.display(),
            abstsmc.path.display()
        );
    }
    if bstsmc.file.start_time != abstsmc.file.start_time
        || bstsmc.file.stop_time != abstsmc.file.stop_time
        || bstsmc.file.step != abstsmc.file.step
    {
        bail!(
            "{} and {} must use the same times and step",
            bstsmc.path.display(),
            abstsmc.path.display()
        );
    }
    let fault = match b.parameters.get("fault_thruster") {
        Some(toml::Value::Integer(i)) => u32::try_from(*i).unwrap_or(0),
        _ => 0,
    };
    Ok(fault)
}

/// What ran, one line each: the law of both controllers (the paper's eq. 17 or the boundary-layer option),
/// the spiral's mapping to NED, and every gain below eq. (24)'s finite-time bound. Read from the scenarios
/// with the direct loop's parameter mapping (the FMUs' defaults are `auv`'s, checked by their tests).
fn describe_controllers(scenarios: &[Scenario; 2]) -> anyhow::Result<Vec<String>> {
    let mut lines = Vec::new();
    let mut mappings = Vec::new();
    for scenario in scenarios {
        let config = crate::direct::controller_config(scenario)?;
        lines.push(format!("law: {}", config.law_description()));
        for below in config.below_finite_time_bound() {
            lines.push(format!("warning: {}: {below}", scenario.path.display()));
        }
        if let auv::reference::Trajectory::Spiral(spiral) = config.trajectory {
            mappings.push(spiral.mapping);
        }
    }
    mappings.dedup();
    for mapping in mappings {
        lines.push(format!(
            "spiral: {}",
            match mapping {
                auv::reference::SpiralMapping::ReflectZ =>
                    "spiral_mapping = reflect_z (default): the paper's z-up spiral with z flipped only \
                     (x_d, y_d, psi_d as printed; a mirror image of its motion)",
                auv::reference::SpiralMapping::RotateX =>
                    "spiral_mapping = rotate_x: the paper's z-up spiral rotated 180° about x into NED \
                     (y_d, z_d, psi_d negated; its motion itself)",
            }
        ));
    }
    Ok(lines)
}

/// `fmu-master paper`.
pub fn run(scenarios: &Path, out: &Path) -> anyhow::Result<()> {
    let paths: [PathBuf; 2] = [
        scenarios.join("paper-bstsmc.toml"),
        scenarios.join("paper-abstsmc.toml"),
    ];
    let parsed = [Scenario::load(&paths[0])?, Scenario::load(&paths[1])?];
    let fault = check_same_plant(&parsed[0], &parsed[1])?;
    let laws = describe_controllers(&parsed)?;
    for line in &laws {
        println!("{line}");
    }
    println!();
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;

    let mut runs = Vec::new();
    for (path, csv_name) in paths.iter().zip(["bstsmc.csv", "abstsmc.csv"]) {
        let (recording, elapsed) = simulate(path)?;
        let csv = out.join(csv_name);
        let file =
            std::fs::File::create(&csv).with_context(|| format!("creating {}", csv.display()))?;
        recording
            .write_csv(file)
            .with_context(|| format!("writing {}", csv.display()))?;
        eprintln!(
            "{}: {} samples, run in {:.1} ms -> {}",
            path.display(),
            recording.time.len(),
            elapsed.as_secs_f64() * 1e3,
            csv.display()
        );
        let trajectories = Trajectories::from_recording(&recording, path)?;
        if trajectories.time.last().copied().unwrap_or(0.0) < 180.0 - 1e-9 {
            bail!("{}: the paper's tables need a run to 180 s", path.display());
        }
        runs.push(trajectories);
    }

    let tables =
        tables::compute(&runs[0], &runs[1], fault as usize).context("computing the tables")?;
    let preamble = format!(
        "# Section IV of the paper, reproduced with the AuvPlant and AuvController FMUs\n\n\
         Runs: `{}` (BSTSMC) and `{}` (ABSTSMC), by `fmu-master paper`. Errors are eta − eta_d with \
         angles wrapped to (−180°, 180°]; MIAE is trapezoidal (auv::metrics). \"% rel. BSTSMC\" is \
         (ABSTSMC − BSTSMC) / BSTSMC × 100. Columns \"paper …\" are the numbers the paper prints (Tables II, \
         III, V); our copy of the paper has no numbers for Tables I, IV and VI. The vehicle is a \
         BlueROV2 Heavy stand-in for the Xplorer-mini (design.md §7), so the values are compared in \
         trend and magnitude, not digit by digit.\n\n{}\n",
        paths[0].display(),
        paths[1].display(),
        laws.iter()
            .map(|l| format!("- {l}"))
            .collect::<Vec<_>>()
            .join("\n")
    );
    print!("{}", tables::to_text(&tables));
    let markdown = out.join("tables.md");
    std::fs::write(&markdown, tables::to_markdown(&tables, &preamble))
        .with_context(|| format!("writing {}", markdown.display()))?;
    let vehicle = crate::direct::plant_config(&parsed[0])?.vehicle;
    let figures = figures::write_all(
        out,
        &runs[0],
        &runs[1],
        fault as usize,
        (vehicle.thrust_min, vehicle.thrust_max),
    )?;
    eprintln!("wrote {}", markdown.display());
    for figure in figures {
        eprintln!("wrote {}", figure.display());
    }
    Ok(())
}
