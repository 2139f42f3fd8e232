//! A ROS 2 node as a unit of a scenario: `[units.NAME.ros2]`. The unit is the node's peer on DDS: it
//! publishes the node's subscribed topics from the unit's inputs and reads the node's published
//! topics into the unit's outputs, in lockstep (`docs/src/ros2-protocol.md`) or, with `mode = "realtime"`, taking
//! the newest samples at each (paced) communication point.
//!
//! ```toml
//! [units.controller.ros2]
//! bridge = "../ros2/bridges/controller-state.toml"  # the node's bridge file (or inline, below)
//! feedthrough = true        # the node's outputs answer its inputs of the same instant (a controller)
//! mode = "lockstep"         # or "realtime" (with `fmu-master run --realtime`)
//! timeout = 1000            # ms to wait for a step's samples (real time: for any new sample)
//! first_timeout = 10000     # ms for the node to match (DDS discovery) and, lockstep, its first samples
//! node = "fmu_master_controller"  # this side's ROS 2 node name (default fmu_master_<unit>)
//! durability = "volatile"   # our readers' durability: "transient_local" (default) or "volatile"
//! clock = true              # publish /clock: the master is the node's sim-time source (default false)
//! # node_name = "auv_controller", [[units.controller.ros2.publish]], [[…subscribe]]: a bridge inline
//! ```

use std::path::PathBuf;
use std::time::Duration;

use cosim::interface::interface_model;
use cosim::kind::{DeclaredUnit, RunTimes, UnitKind};
use cosim::scenario::{Scenario, ScenarioError, UnitFile};
use cosim::unit::{ExternalUnit, UnitError};
use model_description::ModelDescription;
use serde::Deserialize;

use crate::bridge::{Bridge, BridgeFile, TopicFile};
use crate::link::{Link, LinkError, ReaderDurability, Side};

/// `mode = …`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Ros2Mode {
    #[default]
    Lockstep,
    Realtime,
}

/// `[units.NAME.ros2]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ros2File {
    /// The node's bridge file, relative to the scenario.
    #[serde(default)]
    pub bridge: Option<PathBuf>,
    /// Inline bridge: the node's name and topics.
    #[serde(default)]
    pub node_name: Option<String>,
    #[serde(default)]
    pub namespace: Option<String>,
    #[serde(default)]
    pub publish: Vec<TopicFile>,
    #[serde(default)]
    pub subscribe: Vec<TopicFile>,
    #[serde(default)]
    pub feedthrough: bool,
    #[serde(default)]
    pub mode: Ros2Mode,
    /// ms.
    #[serde(default)]
    pub timeout: Option<u64>,
    /// ms.
    #[serde(default)]
    pub first_timeout: Option<u64>,
    /// This side's node name.
    #[serde(default)]
    pub node: Option<String>,
    /// What this side's readers ask for: "transient_local" (default) or "volatile" (against ROS 2's
    /// default, volatile, publishers).
    #[serde(default)]
    pub durability: ReaderDurability,
    /// Publish `/clock` at every communication point: the master is the node's sim-time source.
    #[serde(default)]
    pub clock: bool,
}

pub const DEFAULT_TIMEOUT_MS: u64 = 1000;
pub const DEFAULT_FIRST_TIMEOUT_MS: u64 = 10_000;

/// A ROS 2 unit, validated.
#[derive(Debug, Clone)]
pub struct Ros2Spec {
    pub unit: String,
    /// The remote node's bridge.
    pub bridge: Bridge,
    /// This side's node name.
    pub node: String,
    pub feedthrough: bool,
    pub mode: Ros2Mode,
    pub timeout: Duration,
    pub first_timeout: Duration,
    pub durability: ReaderDurability,
    pub clock: bool,
    model: ModelDescription,
}

impl Ros2Spec {
    /// Validates unit `name` of `scenario`, which has a `ros2` table.
    pub fn from_scenario(
        scenario: &Scenario,
        name: &str,
        unit: &UnitFile,
    ) -> Result<Ros2Spec, ScenarioError> {
        let file: Ros2File = scenario.unit_table(name, unit, "ros2")?;
        let key = |k: &str| format!("units.{name}.ros2.{k}");
        let inline =
            file.node_name.is_some() || !file.publish.is_empty() || !file.subscribe.is_empty();
        let bridge = match (&file.bridge, inline) {
            (Some(_), true) => {
                return Err(scenario.error(
                    key("bridge"),
                    "give the node's bridge as a file or inline (node_name, publish, subscribe), not both",
                ))
            }
            (Some(path), false) => {
                let path = if path.is_absolute() {
                    path.clone()
                } else {
                    scenario.path.parent().unwrap_or(std::path::Path::new(".")).join(path)
                };
                Bridge::load(&path).map_err(|m| scenario.error(key("bridge"), m))?
            }
            (None, true) => {
                let bridge = BridgeFile {
                    node: file.node_name.clone().ok_or_else(|| {
                        scenario.error(key("node_name"), "missing: the name of the ROS 2 node this unit reaches")
                    })?,
                    namespace: file.namespace.clone(),
                    clock: false,
                    parameters: Default::default(),
                    publish: file.publish.clone(),
                    subscribe: file.subscribe.clone(),
                };
                Bridge::from_file(&bridge)
                    .map_err(|e| scenario.error(format!("units.{name}.ros2.{}", e.key), e.message))?
            }
            (None, false) => {
                return Err(scenario.error(
                    key("bridge"),
                    "missing: the node's bridge file (e.g. \"../ros2/bridges/controller-state.toml\") or an inline bridge",
                ))
            }
        };
        if !unit.parameters.is_empty() {
            return Err(scenario.error(
                format!("units.{name}.parameters"),
                "a ROS 2 node takes its parameters from its own configuration (for `fmu-master serve --ros2`: \
                 the bridge's [parameters] or --scenario), not from the master",
            ));
        }
        if !bridge.parameters.is_empty() {
            return Err(scenario.error(
                key("bridge"),
                "the bridge's [parameters] are the served node's; a unit cannot set them",
            ));
        }
        let node = file
            .node
            .clone()
            .unwrap_or_else(|| format!("fmu_master_{name}"));
        if node.is_empty()
            || node.starts_with(|c: char| c.is_ascii_digit())
            || !node.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            return Err(scenario.error(
                key("node"),
                format!("`{node}` is not a ROS 2 node name (letters, digits, `_`)"),
            ));
        }
        let ms = |value: Option<u64>, default: u64, k: &str| {
            scenario.milliseconds(key(k), value, default)
        };
        let timeout = ms(file.timeout, DEFAULT_TIMEOUT_MS, "timeout")?;
        let first_timeout = ms(
            file.first_timeout,
            DEFAULT_FIRST_TIMEOUT_MS,
            "first_timeout",
        )?;
        // The node's inputs are what it subscribes, its outputs what it publishes.
        let inputs: Vec<String> = bridge
            .subscribe
            .iter()
            .flat_map(|m| m.variables())
            .cloned()
            .collect();
        let outputs: Vec<String> = bridge
            .publish
            .iter()
            .flat_map(|m| m.variables())
            .cloned()
            .collect();
        let mut seen = std::collections::HashSet::new();
        if let Some(twice) = outputs.iter().find(|v| !seen.insert(*v)) {
            return Err(scenario.error(
                key("bridge"),
                format!(
                    "the node publishes `{twice}` on two topics; give the unit a bridge that reads each \
                     variable from one (e.g. ros2/bridges/plant-state.toml for the plant)"
                ),
            ));
        }
        let model = interface_model(name, &[], &inputs, &outputs, file.feedthrough);
        Ok(Ros2Spec {
            unit: name.to_owned(),
            bridge,
            node,
            feedthrough: file.feedthrough,
            mode: file.mode,
            timeout,
            first_timeout,
            durability: file.durability,
            clock: file.clock,
            model,
        })
    }

    pub fn model_description(&self) -> &ModelDescription {
        &self.model
    }
}

/// The unit kind `[units.NAME.ros2]`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ros2;

impl UnitKind for Ros2 {
    fn table(&self) -> &'static str {
        "ros2"
    }

    fn what(&self) -> &'static str {
        "a ROS 2 node"
    }

    fn declare(
        &self,
        scenario: &Scenario,
        name: &str,
        unit: &UnitFile,
    ) -> Result<Box<dyn DeclaredUnit>, ScenarioError> {
        Ok(Box::new(Ros2Spec::from_scenario(scenario, name, unit)?))
    }
}

impl DeclaredUnit for Ros2Spec {
    fn model_description(&self) -> &ModelDescription {
        &self.model
    }

    fn connect(&self, _times: RunTimes) -> Result<Box<dyn ExternalUnit>, UnitError> {
        Ok(Box::new(
            Ros2Unit::connect(self.clone()).map_err(UnitError::external)?,
        ))
    }
}

/// An error of a ROS 2 unit: the unit, and what its link said.
#[derive(Debug, Clone, thiserror::Error)]
#[error("ROS 2 unit `{unit}` (node `{node}`): {error}")]
pub struct Ros2Error {
    pub unit: String,
    pub node: String,
    pub error: UnitProblem,
}

#[derive(Debug, Clone, thiserror::Error)]
pub enum UnitProblem {
    #[error(transparent)]
    Link(#[from] LinkError),
    #[error("{0}")]
    Usage(String),
}

/// Where the unit is in the current communication point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Nothing exchanged for this point yet.
    Open,
    /// Feedthrough: inputs published, outputs received. No feedthrough: outputs received.
    Outputs,
    /// No feedthrough: inputs published too.
    Done,
}

/// A connected ROS 2 unit.
pub struct Ros2Unit {
    spec: Ros2Spec,
    link: Link,
    /// By value reference: inputs 0..I, outputs I..I+O (the interface model's order).
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    time: f64,
    first: bool,
    /// The run's first communication point has come: before it (initialisation) nothing crosses, as
    /// every value the master reads then is read again at t₀ before any step.
    started: bool,
    phase: Phase,
}

impl Ros2Unit {
    pub fn connect(spec: Ros2Spec) -> Result<Ros2Unit, Ros2Error> {
        let link = Link::open(
            &spec.bridge,
            Side::Peer,
            &spec.node,
            spec.durability,
            spec.clock,
        )
        .map_err(|e| Ros2Error {
            unit: spec.unit.clone(),
            node: spec.bridge.node.clone(),
            error: e.into(),
        })?;
        let mut link = link;
        link.wait_for_peers(spec.first_timeout)
            .map_err(|e| Ros2Error {
                unit: spec.unit.clone(),
                node: spec.bridge.node.clone(),
                error: e.into(),
            })?;
        let (n_in, n_out) = link.widths();
        Ok(Ros2Unit {
            spec,
            link,
            inputs: vec![0.0; n_in],
            outputs: vec![0.0; n_out],
            time: 0.0,
            first: true,
            started: false,
            phase: Phase::Open,
        })
    }

    fn error(&self, error: impl Into<UnitProblem>) -> UnitError {
        UnitError::external(Ros2Error {
            unit: self.spec.unit.clone(),
            node: self.spec.bridge.node.clone(),
            error: error.into(),
        })
    }

    fn wait(&self) -> Duration {
        if self.first {
            self.spec.first_timeout
        } else {
            self.spec.timeout
        }
    }

    fn publish_inputs(&mut self) -> Result<(), UnitError> {
        self.link
            .publish(self.time, &self.inputs)
            .map_err(|e| self.error(e))
    }

    fn receive_outputs(&mut self) -> Result<(), UnitError> {
        let result = match self.spec.mode {
            Ros2Mode::Lockstep => {
                let wait = self.wait();
                self.link.receive_step(self.time, &mut self.outputs, wait)
            }
            Ros2Mode::Realtime => self
                .link
                .receive_latest(self.time, &mut self.outputs, self.spec.timeout)
                .map(|_| ()),
        };
        self.first = false;
        result.map_err(|e| self.error(e))
    }

    /// Brings the point's exchange up to the outputs: with feedthrough, the inputs go out first.
    fn outputs_ready(&mut self) -> Result<(), UnitError> {
        if self.phase == Phase::Open {
            if self.spec.feedthrough {
                self.publish_inputs()?;
            }
            self.receive_outputs()?;
            self.phase = Phase::Outputs;
        }
        Ok(())
    }

    /// Without feedthrough, the point's inputs go out once the outputs were read.
    fn finish_point(&mut self) -> Result<(), UnitError> {
        self.outputs_ready()?;
        if !self.spec.feedthrough && self.phase == Phase::Outputs {
            self.publish_inputs()?;
        }
        self.phase = Phase::Done;
        Ok(())
    }
}

impl ExternalUnit for Ros2Unit {
    fn name(&self) -> &str {
        &self.spec.unit
    }

    fn link_report(&self) -> Option<String> {
        let unmatched = match self.link.unmatched() {
            [] => String::new(),
            topics => format!("; no reader matched {}", topics.join(", ")),
        };
        Some(format!(
            "link `{}` (ROS 2 node `{}`, {:?}): {}{unmatched}",
            self.spec.unit, self.spec.bridge.node, self.spec.mode, self.link.stats
        ))
    }

    fn unpaced_warning(&self) -> Option<String> {
        (self.spec.mode == Ros2Mode::Realtime).then(|| {
            format!(
                "ROS 2 unit `{}` is in real-time mode but the run is not paced (add --realtime)",
                self.spec.unit
            )
        })
    }

    fn real_only(&self, what: &str) -> UnitError {
        self.error(UnitProblem::Usage(format!(
            "{what}: a ROS 2 unit carries Real values only"
        )))
    }

    fn setup_experiment(
        &mut self,
        _tolerance: Option<f64>,
        start: f64,
        _stop: Option<f64>,
    ) -> Result<(), UnitError> {
        self.time = start;
        Ok(())
    }

    fn enter_initialization_mode(&mut self) -> Result<(), UnitError> {
        Ok(())
    }

    fn exit_initialization_mode(&mut self) -> Result<(), UnitError> {
        Ok(())
    }

    fn communication_point(&mut self, time: f64, _step: f64) {
        self.started = true;
        self.phase = Phase::Open;
        self.time = time;
    }

    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), UnitError> {
        let n_in = self.inputs.len();
        if self.started && vrs.iter().any(|&vr| (vr as usize) >= n_in) {
            self.outputs_ready()?;
        }
        for (value, &vr) in values.iter_mut().zip(vrs) {
            let vr = vr as usize;
            *value = match vr.checked_sub(n_in) {
                None => self.inputs[vr],
                Some(o) => *self.outputs.get(o).ok_or_else(|| {
                    self.error(UnitProblem::Usage(format!(
                        "no variable with value reference {vr}"
                    )))
                })?,
            };
        }
        Ok(())
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), UnitError> {
        for (&value, &vr) in values.iter().zip(vrs) {
            let slot = self.inputs.get_mut(vr as usize);
            match slot {
                Some(slot) => *slot = value,
                None => {
                    return Err(self.error(UnitProblem::Usage(format!(
                        "value reference {vr} is not an input"
                    ))))
                }
            }
        }
        Ok(())
    }

    fn do_step(&mut self, _time: f64, _step: f64) -> Result<(), UnitError> {
        self.finish_point()
    }

    fn terminate(&mut self) -> Result<(), UnitError> {
        // The last point has no step: its exchange ends here.
        if self.started && self.phase != Phase::Done {
            self.finish_point()?;
        }
        Ok(())
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bridges() -> String {
        format!("{}/bridges", env!("CARGO_MANIFEST_DIR"))
    }

    /// Declares unit `controller` of a scenario whose `[units.controller]` is `unit`.
    fn declare(unit: &str) -> Result<Ros2Spec, ScenarioError> {
        let text =
            format!("start_time = 0.0\nstop_time = 1.0\nstep = 0.01\n[units.controller]\n{unit}\n");
        let scenario = Scenario::parse(std::path::Path::new("/nowhere/s.toml"), &text)?;
        let file = &scenario.file.units["controller"];
        Ros2Spec::from_scenario(&scenario, "controller", file)
    }

    #[test]
    fn a_bridge_file_declares_the_nodes_interface() {
        let spec = declare(&format!(
            "[units.controller.ros2]\nbridge = \"{}/controller-state.toml\"\nfeedthrough = true",
            bridges()
        ))
        .unwrap();
        let model = spec.model_description();
        let names: Vec<&str> = model
            .model_variables
            .iter()
            .map(|v| v.name.as_str())
            .collect();
        // Its inputs are what the node subscribes (η, ν), its outputs what it publishes.
        assert_eq!(names.len(), 20);
        assert_eq!(names[0], "eta[1]");
        assert_eq!(names[11], "nu[6]");
        assert_eq!(names[12], "thruster_cmd[1]");
        assert_eq!(spec.node, "fmu_master_controller");
        assert_eq!(spec.timeout, Duration::from_millis(DEFAULT_TIMEOUT_MS));
        assert_eq!(spec.mode, Ros2Mode::Lockstep);
    }

    #[test]
    fn an_inline_bridge_declares_it_too() {
        let spec = declare(
            "[units.controller.ros2]\nnode_name = \"their_controller\"\nmode = \"realtime\"\n\
             subscribe = [{ topic = \"/odom\", type = \"nav_msgs/msg/Odometry\", pose = \"eta\", twist = \"nu\" }]\n\
             publish = [{ topic = \"/t{i}\", type = \"std_msgs/msg/Float64\", variable = \"u[1..2]\" }]",
        )
        .unwrap();
        assert_eq!(spec.bridge.node, "their_controller");
        assert_eq!(spec.model_description().model_variables.len(), 14);
        assert_eq!(spec.mode, Ros2Mode::Realtime);
    }

    #[test]
    fn bad_tables_name_the_key() {
        let state = format!("{}/controller-state.toml", bridges());
        let cases = [
            ("[units.controller.ros2]\nfeedthrough = true".to_owned(), "units.controller.ros2.bridge"),
            (format!("[units.controller.ros2]\nbridge = \"{state}\"\nnode_name = \"x\""), "units.controller.ros2.bridge"),
            ("[units.controller.ros2]\nbridge = \"missing.toml\"".to_owned(), "units.controller.ros2.bridge"),
            (format!("[units.controller.ros2]\nbridge = \"{state}\"\ntimeout = 0"), "units.controller.ros2.timeout"),
            (format!("[units.controller.ros2]\nbridge = \"{state}\"\nnode = \"9lives\""), "units.controller.ros2.node"),
            (format!("[units.controller.ros2]\nbridge = \"{state}\"\nmode = \"fast\""), "units.controller.ros2"),
            (format!("[units.controller.parameters]\nk = 1\n[units.controller.ros2]\nbridge = \"{state}\""), "units.controller.parameters"),
            // The plant's full bridge publishes η twice (odometry and Float64): ambiguous to read.
            (format!("[units.controller.ros2]\nbridge = \"{}/plant.toml\"", bridges()), "units.controller.ros2.bridge"),
            ("[units.controller.ros2]\nnode_name = \"n\"\npublish = [{ topic = \"a//b\", type = \"std_msgs/msg/Float64\", variable = \"y\" }]".to_owned(), "units.controller.ros2.publish[0].topic"),
        ];
        for (table, key) in cases {
            let error = declare(&table).unwrap_err();
            assert_eq!(error.key, key, "{table}: {error}");
        }
        let error = declare("[units.controller.ros2]\nbridge = \"missing.toml\"").unwrap_err();
        assert!(
            error.message.contains("/nowhere/missing.toml: cannot read"),
            "{error}"
        );
    }
}
