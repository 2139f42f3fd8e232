//! `fmu-master serve FMU --ros2`: an FMU as a ROS 2 node, stepped in lockstep with its peers or paced
//! to the wall clock (`docs/src/ros2-protocol.md`). The FMU's side of the protocol follows from its model
//! structure: outputs that depend on the subscribed inputs (direct feedthrough, a controller) are
//! published after the inputs of the same instant came; otherwise (a plant) before.

use std::time::{Duration, Instant};

use cosim::fmu::Fmu;
use cosim::pacing::Pacer;
use cosim::recorder::Recorder;
use cosim::scenario::Setting;
use cosim::schedule::{reads, Reads};
use cosim::unit::Unit;
use cosim::variables::VariableTable;
use model_description::{Causality, VariableKind};

use crate::bridge::Bridge;
use crate::link::{Link, LinkError, Side};

/// How a served node keeps time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Each communication point waits for the peers' samples: deterministic.
    Lockstep,
    /// Communication points are due on the wall clock; the newest samples are used (`spin`: busy-wait
    /// this long before each point instead of sleeping).
    Realtime { spin: Duration },
}

/// The run a node serves.
#[derive(Debug, Clone)]
pub struct Options {
    pub start_time: f64,
    pub stop_time: f64,
    pub step: f64,
    pub tolerance: Option<f64>,
    pub mode: Mode,
    /// Lockstep: the wait for each step's samples.
    pub timeout: Duration,
    /// The wait for the peers to match (DDS discovery), and in lockstep for the first samples.
    pub first_timeout: Duration,
    /// After the last publish, how long the node stays up to deliver it.
    pub linger: Duration,
    /// What the node's readers ask for.
    pub durability: crate::link::ReaderDurability,
    pub logging: bool,
}

/// Why serving failed.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error("the bridge does not fit the FMU `{model}`: {message}")]
    Bridge { model: String, message: String },
    #[error("the FMU at t = {time} s: {message}")]
    Fmu { time: f64, message: String },
    #[error(transparent)]
    Link(#[from] LinkError),
    #[error("writing the recorded values: {0}")]
    Record(#[from] std::io::Error),
}

/// What a finished (or failed) run did.
#[derive(Debug, Clone)]
pub struct Report {
    pub node: String,
    /// Communication points served.
    pub points: usize,
    pub feedthrough: bool,
    pub stats: crate::link::LinkStats,
    /// Real time: the pacing summary.
    pub pacing: Option<String>,
    /// Topics the node publishes that no reader had matched when the run began.
    pub unmatched: Vec<String>,
    pub wall: Duration,
}

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "ROS 2 node `{}` ({}): {} communication points in {:.3} s; {}",
            self.node,
            if self.feedthrough {
                "outputs after the inputs of the same instant"
            } else {
                "outputs before the inputs"
            },
            self.points,
            self.wall.as_secs_f64(),
            self.stats
        )?;
        if !self.unmatched.is_empty() {
            write!(f, "; no reader matched {}", self.unmatched.join(", "))?;
        }
        if let Some(pacing) = &self.pacing {
            write!(f, "\n{pacing}")?;
        }
        Ok(())
    }
}

/// The FMU's value references for the bridge's variables (outputs it publishes, inputs it reads),
/// checked for existence, causality and type; and whether any published output reads a subscribed
/// input.
fn ports(fmu: &Fmu, bridge: &Bridge) -> Result<(Vec<u32>, Vec<u32>, bool), ServeError> {
    let model = fmu.model_description();
    let table = VariableTable::new(model);
    let bad = |message: String| ServeError::Bridge {
        model: model.model_name.clone(),
        message,
    };
    let lookup = |name: &str, wanted: Causality| -> Result<(usize, u32), ServeError> {
        let index = table
            .index_of(name)
            .ok_or_else(|| bad(format!("no variable `{name}`")))?;
        let variable = table.variable(index);
        if variable.causality != wanted {
            return Err(bad(format!(
                "`{name}` is {:?}, the bridge maps it as {wanted:?}",
                variable.causality
            )));
        }
        if !matches!(variable.kind, VariableKind::Real(_)) {
            return Err(bad(format!(
                "`{name}` is not Real (messages carry float64)"
            )));
        }
        Ok((index, variable.value_reference))
    };
    let mut input_indices = Vec::new();
    let mut input_vrs = Vec::new();
    for name in bridge.subscribe.iter().flat_map(|m| m.variables()) {
        let (index, vr) = lookup(name, Causality::Input)?;
        input_indices.push(index);
        input_vrs.push(vr);
    }
    let mut output_vrs = Vec::new();
    let mut feedthrough = false;
    for name in bridge.publish.iter().flat_map(|m| m.variables()) {
        let (index, vr) = lookup(name, Causality::Output)?;
        output_vrs.push(vr);
        feedthrough |= match reads(model, index) {
            Reads::Nothing => false,
            Reads::Inputs(list) => list.iter().any(|i| input_indices.contains(i)),
            Reads::AllInputs => !input_indices.is_empty(),
        };
    }
    Ok((output_vrs, input_vrs, feedthrough))
}

/// Serves one run of `fmu` as the node `bridge` describes, with `settings` (parameters, start values)
/// applied before initialisation. Records every communication point (time, the inputs, the outputs)
/// into `recorder`, whose rows so far stay written when the run fails.
pub fn serve(
    fmu: &Fmu,
    bridge: &Bridge,
    settings: &[Setting],
    options: &Options,
    recorder: &mut dyn Recorder,
) -> (Report, Result<(), ServeError>) {
    let started = Instant::now();
    let mut report = Report {
        node: bridge.node.clone(),
        points: 0,
        feedthrough: false,
        stats: Default::default(),
        pacing: None,
        unmatched: Vec::new(),
        wall: Duration::ZERO,
    };
    let result = run(fmu, bridge, settings, options, recorder, &mut report);
    report.wall = started.elapsed();
    (report, result)
}

fn run(
    fmu: &Fmu,
    bridge: &Bridge,
    settings: &[Setting],
    options: &Options,
    recorder: &mut dyn Recorder,
    report: &mut Report,
) -> Result<(), ServeError> {
    let (output_vrs, input_vrs, feedthrough) = ports(fmu, bridge)?;
    report.feedthrough = feedthrough;
    // The recorded columns: the inputs, then each output once (an output may go out on two topics).
    let mut columns: Vec<String> = Vec::new();
    let mut row_slots = Vec::new();
    for (slot, name) in bridge
        .publish
        .iter()
        .flat_map(|m| m.variables())
        .enumerate()
    {
        if !columns.contains(name) {
            columns.push(name.clone());
            row_slots.push(slot);
        }
    }
    let inputs_then: Vec<String> = bridge
        .subscribe
        .iter()
        .flat_map(|m| m.variables())
        .cloned()
        .collect();
    columns.splice(0..0, inputs_then);
    recorder.begin(&columns)?;
    let mut link = Link::open(
        bridge,
        Side::Node,
        &bridge.node,
        options.durability,
        bridge.clock,
    )?;
    // The peers first: a real-time run starts with them there, a volatile reader misses nothing.
    link.wait_for_peers(options.first_timeout)?;
    report.unmatched = link.unmatched().to_vec();
    let fmu_error = |time: f64| {
        move |e: cosim::unit::UnitError| ServeError::Fmu {
            time,
            message: e.to_string(),
        }
    };
    let start = options.start_time;
    let mut unit = Unit::Fmu(
        fmu.instantiate(&bridge.node, options.logging)
            .map_err(|e| ServeError::Fmu {
                time: start,
                message: e.to_string(),
            })?,
    );
    cosim::simulation::apply_settings(&mut unit, settings).map_err(fmu_error(start))?;
    unit.setup_experiment(options.tolerance, start, Some(options.stop_time))
        .map_err(fmu_error(start))?;
    unit.enter_initialization_mode().map_err(fmu_error(start))?;
    unit.exit_initialization_mode().map_err(fmu_error(start))?;

    let plan = cosim::simulation::StepPlan::new(start, options.stop_time, options.step);
    let count = plan.count;
    let mut inputs = vec![0.0; input_vrs.len()];
    let mut outputs = vec![0.0; output_vrs.len()];
    let mut row = vec![0.0; columns.len()];
    let mut pacer = match options.mode {
        Mode::Realtime { spin } => Some(Pacer::new(count + 1, spin)),
        Mode::Lockstep => None,
    };
    if !input_vrs.is_empty() {
        unit.get_real(&input_vrs, &mut inputs)
            .map_err(fmu_error(start))?;
    }
    for k in 0..=count {
        let (time, step) = if k == count {
            (plan.end_time(), 0.0)
        } else {
            plan.point(k)
        };
        let wait = if k == 0 {
            options.first_timeout
        } else {
            options.timeout
        };
        if let Some(pacer) = &mut pacer {
            pacer.wait(time);
        }
        let receive = |link: &mut Link, inputs: &mut [f64]| -> Result<(), ServeError> {
            match options.mode {
                Mode::Lockstep => link.receive_step(time, inputs, wait)?,
                Mode::Realtime { .. } => {
                    link.receive_latest(time, inputs, options.timeout)?;
                }
            }
            Ok(())
        };
        if feedthrough {
            receive(&mut link, &mut inputs)?;
            if !input_vrs.is_empty() {
                unit.set_real(&input_vrs, &inputs)
                    .map_err(fmu_error(time))?;
            }
            unit.get_real(&output_vrs, &mut outputs)
                .map_err(fmu_error(time))?;
            link.publish(time, &outputs)?;
        } else {
            unit.get_real(&output_vrs, &mut outputs)
                .map_err(fmu_error(time))?;
            link.publish(time, &outputs)?;
            receive(&mut link, &mut inputs)?;
            if !input_vrs.is_empty() {
                unit.set_real(&input_vrs, &inputs)
                    .map_err(fmu_error(time))?;
            }
        }
        row[..inputs.len()].copy_from_slice(&inputs);
        for (cell, &slot) in row[inputs.len()..].iter_mut().zip(&row_slots) {
            *cell = outputs[slot];
        }
        recorder.sample(time, &row)?;
        report.points = k + 1;
        report.stats = link.stats;
        if step > 0.0 {
            unit.do_step(time, step).map_err(fmu_error(time))?;
        }
    }
    recorder.finish()?;
    if let Some(pacer) = &pacer {
        report.pacing = Some(pacer.report().to_string());
    }
    let _ = unit.terminate();
    link.linger(options.linger);
    report.stats = link.stats;
    Ok(())
}
