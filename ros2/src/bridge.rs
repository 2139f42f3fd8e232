//! Bridge files: which FMU variables travel on which ROS 2 topics, as which message types.
//!
//! ```toml
//! node = "auv_plant"            # the ROS 2 node name
//! namespace = "/"               # default "/"
//! clock = true                  # publish /clock (the sim-time source); default false
//!
//! [parameters]                 # set on the FMU before initialisation, as a scenario's
//! fault_thruster = 3            # [units.NAME.parameters] (numbers; arrays for families)
//!
//! [[publish]]                   # FMU outputs → a topic
//! topic = "/auv/odom"
//! type = "nav_msgs/msg/Odometry"
//! pose = "eta"                  # a family of 6 Real: x, y, z (NED), φ, θ, ψ (ZYX) → pose in ENU/FLU
//! twist = "nu"                  # a family of 6 Real: u, v, w, p, q, r (FRD) → twist in FLU
//! frame_id = "odom"             # default "odom"
//! child_frame_id = "base_link"  # default "base_link"
//!
//! [[subscribe]]                 # a topic → FMU inputs
//! topic = "/model/bluerov2_heavy/joint/thruster{i}_joint/cmd_thrust"
//! type = "std_msgs/msg/Float64"
//! variable = "thruster_cmd[1..8]"   # one topic per element; {i} is the element's index
//! ```
//!
//! A `[[publish]]` entry maps outputs, a `[[subscribe]]` entry inputs (of the FMU made a node). Every name is checked: a
//! family must have its six elements, a `{i}` topic needs a range, no topic twice, no input from two
//! topics (an output may go out on several: odometry and Float64).

use std::path::Path;

use cosim::interface::expand_signal;
use serde::Deserialize;

/// `type = "…"`: the message types a mapping can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum MessageType {
    #[serde(rename = "nav_msgs/msg/Odometry")]
    Odometry,
    #[serde(rename = "std_msgs/msg/Float64")]
    Float64,
}

/// One `[[publish]]` or `[[subscribe]]` entry as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TopicFile {
    pub topic: String,
    #[serde(rename = "type")]
    pub message: MessageType,
    /// Float64: the variable (or `name[a..b]`, one topic per element).
    #[serde(default)]
    pub variable: Option<String>,
    /// Odometry: the η family.
    #[serde(default)]
    pub pose: Option<String>,
    /// Odometry: the ν family.
    #[serde(default)]
    pub twist: Option<String>,
    #[serde(default)]
    pub frame_id: Option<String>,
    #[serde(default)]
    pub child_frame_id: Option<String>,
}

/// A bridge file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BridgeFile {
    pub node: String,
    #[serde(default)]
    pub namespace: Option<String>,
    /// Publish `/clock` (rosgraph_msgs/Clock) at every communication point: the node is the sim-time
    /// source, as Gazebo is.
    #[serde(default)]
    pub clock: bool,
    #[serde(default)]
    pub parameters: std::collections::BTreeMap<String, toml::Value>,
    #[serde(default)]
    pub publish: Vec<TopicFile>,
    #[serde(default)]
    pub subscribe: Vec<TopicFile>,
}

/// One topic and the variables it carries, validated.
#[derive(Debug, Clone, PartialEq)]
pub enum Mapping {
    /// `nav_msgs/msg/Odometry`: η (6) and ν (6), in that order.
    Odometry {
        topic: String,
        variables: Box<[String; 12]>,
        frame_id: String,
        child_frame_id: String,
    },
    /// `std_msgs/msg/Float64`: one variable.
    Float64 { topic: String, variable: String },
}

impl Mapping {
    pub fn topic(&self) -> &str {
        match self {
            Mapping::Odometry { topic, .. } | Mapping::Float64 { topic, .. } => topic,
        }
    }

    /// The variables in the order of the message's values.
    pub fn variables(&self) -> &[String] {
        match self {
            Mapping::Odometry { variables, .. } => &variables[..],
            Mapping::Float64 { variable, .. } => std::slice::from_ref(variable),
        }
    }
}

/// A bridge, validated: the node and its topics.
#[derive(Debug, Clone, PartialEq)]
pub struct Bridge {
    pub node: String,
    pub namespace: String,
    /// The node publishes `/clock`.
    pub clock: bool,
    /// Parameter values by element name (`disturbance_bias[2]`), numbers as written.
    pub parameters: Vec<(String, toml::Value)>,
    pub publish: Vec<Mapping>,
    pub subscribe: Vec<Mapping>,
}

/// The elements of one `[parameters]` entry with their values: a number is one parameter, an array a
/// family (nested arrays: row-major), named as [`cosim::interface::parameter_names`] names them.
fn parameter_values(
    name: &str,
    value: &toml::Value,
) -> Result<Vec<(String, toml::Value)>, BridgeError> {
    fn flatten(value: &toml::Value, out: &mut Vec<toml::Value>) {
        match value.as_array() {
            Some(items) => items.iter().for_each(|v| flatten(v, out)),
            None => out.push(value.clone()),
        }
    }
    let mut values = Vec::new();
    flatten(value, &mut values);
    let names = cosim::interface::parameter_names(name, value);
    let key = format!("parameters.{name}");
    if names.len() != values.len() {
        return Err(error(key, "a family's rows must all have the same length"));
    }
    if let Some(bad) = values.iter().find(|v| !(v.is_integer() || v.is_float())) {
        return Err(error(key, format!("`{bad}` is not a number")));
    }
    Ok(names.into_iter().zip(values).collect())
}

/// What is wrong with a bridge: the key and the problem (the caller adds the file).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct BridgeError {
    pub key: String,
    pub message: String,
}

fn error(key: impl Into<String>, message: impl Into<String>) -> BridgeError {
    BridgeError {
        key: key.into(),
        message: message.into(),
    }
}

/// The six elements `name[1]` … `name[6]` of a family.
fn six(base: &str, key: &str) -> Result<Vec<String>, BridgeError> {
    if base.is_empty() || base.contains(['[', ']', ' ']) {
        return Err(error(
            key,
            format!("`{base}` is not a family name (e.g. \"eta\")"),
        ));
    }
    Ok((1..=6).map(|i| format!("{base}[{i}]")).collect())
}

/// A ROS 2 topic name: absolute or relative, of letters, digits, `_` and `/` (no `//`, no trailing
/// `/`, no leading digit in a token, no `__`), as rcl's validation asks.
fn check_topic(topic: &str, key: &str) -> Result<(), BridgeError> {
    let body = topic.strip_prefix('/').unwrap_or(topic);
    let valid = !body.is_empty()
        && body.split('/').all(|token| {
            !token.is_empty()
                && !token.starts_with(|c: char| c.is_ascii_digit())
                && !token.contains("__")
                && token.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        });
    if valid {
        Ok(())
    } else {
        Err(error(
            key,
            format!("`{topic}` is not a ROS 2 topic name (letters, digits, `_`, tokens separated by `/`)"),
        ))
    }
}

fn mappings(list: &[TopicFile], what: &str) -> Result<Vec<Mapping>, BridgeError> {
    let mut out = Vec::new();
    for (n, entry) in list.iter().enumerate() {
        let key = |k: &str| format!("{what}[{n}].{k}");
        match entry.message {
            MessageType::Odometry => {
                if entry.variable.is_some() {
                    return Err(error(
                        key("variable"),
                        "an Odometry maps `pose` and `twist`",
                    ));
                }
                let pose = entry
                    .pose
                    .as_deref()
                    .ok_or_else(|| error(key("pose"), "missing (the η family, e.g. \"eta\")"))?;
                let twist = entry
                    .twist
                    .as_deref()
                    .ok_or_else(|| error(key("twist"), "missing (the ν family, e.g. \"nu\")"))?;
                let mut variables = six(pose, &key("pose"))?;
                variables.extend(six(twist, &key("twist"))?);
                check_topic(&entry.topic, &key("topic"))?;
                out.push(Mapping::Odometry {
                    topic: entry.topic.clone(),
                    variables: Box::new(variables.try_into().expect("six and six")),
                    frame_id: entry.frame_id.clone().unwrap_or_else(|| "odom".into()),
                    child_frame_id: entry
                        .child_frame_id
                        .clone()
                        .unwrap_or_else(|| "base_link".into()),
                });
            }
            MessageType::Float64 => {
                for (k, given) in [
                    ("pose", &entry.pose),
                    ("twist", &entry.twist),
                    ("frame_id", &entry.frame_id),
                    ("child_frame_id", &entry.child_frame_id),
                ] {
                    if given.is_some() {
                        return Err(error(key(k), "a Float64 has no header or pose"));
                    }
                }
                let variable = entry.variable.as_deref().ok_or_else(|| {
                    error(key("variable"), "missing (e.g. \"thruster_cmd[1..8]\")")
                })?;
                let names = expand_signal(variable).map_err(|m| error(key("variable"), m))?;
                let templated = entry.topic.contains("{i}");
                if names.len() > 1 && !templated {
                    return Err(error(
                        key("topic"),
                        "a range of variables needs one topic each: put `{i}` (the element's index) in the topic",
                    ));
                }
                for name in names {
                    let topic = match name.rsplit_once('[') {
                        Some((_, index)) if templated => {
                            entry.topic.replace("{i}", index.trim_end_matches(']'))
                        }
                        _ if templated => {
                            return Err(error(key("topic"), "`{i}` needs an indexed variable"))
                        }
                        _ => entry.topic.clone(),
                    };
                    check_topic(&topic, &key("topic"))?;
                    out.push(Mapping::Float64 {
                        topic,
                        variable: name,
                    });
                }
            }
        }
    }
    Ok(out)
}

impl Bridge {
    /// Validates a bridge file's contents.
    pub fn from_file(file: &BridgeFile) -> Result<Bridge, BridgeError> {
        let node_ok = !file.node.is_empty()
            && !file.node.starts_with(|c: char| c.is_ascii_digit())
            && file
                .node
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !node_ok {
            return Err(error(
                "node",
                format!(
                    "`{}` is not a ROS 2 node name (letters, digits, `_`)",
                    file.node
                ),
            ));
        }
        let namespace = file.namespace.clone().unwrap_or_else(|| "/".into());
        if namespace != "/" {
            check_topic(&namespace, "namespace")?;
            if !namespace.starts_with('/') {
                return Err(error(
                    "namespace",
                    "a namespace is absolute (starts with `/`)",
                ));
            }
        }
        let mut parameters = Vec::new();
        for (name, value) in &file.parameters {
            parameters.extend(parameter_values(name, value)?);
        }
        let bridge = Bridge {
            node: file.node.clone(),
            namespace,
            clock: file.clock,
            parameters,
            publish: mappings(&file.publish, "publish")?,
            subscribe: mappings(&file.subscribe, "subscribe")?,
        };
        let mut topics = std::collections::HashSet::new();
        let published: std::collections::HashSet<&String> =
            bridge.publish.iter().flat_map(|m| m.variables()).collect();
        let mut subscribed = std::collections::HashMap::new();
        for (what, list) in [
            ("publish", &bridge.publish),
            ("subscribe", &bridge.subscribe),
        ] {
            for mapping in list {
                if !topics.insert(mapping.topic().to_owned()) {
                    return Err(error(
                        what,
                        format!("topic `{}` is mapped twice", mapping.topic()),
                    ));
                }
            }
        }
        // An output may go out on several topics (odometry and Float64); an input comes from one.
        for mapping in &bridge.subscribe {
            for v in mapping.variables() {
                if let Some(first) = subscribed.insert(v, mapping.topic()) {
                    let topic = mapping.topic();
                    return Err(error(
                        "subscribe",
                        if first == topic {
                            // An odometry whose pose and twist name the same family.
                            format!("variable `{v}` is mapped twice on topic `{topic}`")
                        } else {
                            format!("variable `{v}` is subscribed from two topics, `{first}` and `{topic}` (an input comes from one)")
                        },
                    ));
                }
                if published.contains(v) {
                    return Err(error(
                        "subscribe",
                        format!("variable `{v}` is both published and subscribed"),
                    ));
                }
            }
        }
        if bridge.publish.is_empty() && bridge.subscribe.is_empty() {
            return Err(error("publish", "a bridge maps at least one topic"));
        }
        Ok(bridge)
    }

    /// Parses and validates bridge text; errors start with `origin` (the file name).
    pub fn parse(origin: &str, text: &str) -> Result<Bridge, String> {
        let file: BridgeFile = toml::from_str(text).map_err(|e| format!("{origin}: {e}"))?;
        Bridge::from_file(&file).map_err(|e| format!("{origin}: {e}"))
    }

    /// Reads a bridge file.
    pub fn load(path: &Path) -> Result<Bridge, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        Bridge::parse(&path.display().to_string(), &text)
    }

    /// The default bridge of one of our FMUs, by model name (`AuvPlant`, `AuvController`).
    pub fn default_for(model_name: &str) -> Option<Bridge> {
        let text = match model_name {
            "AuvPlant" => PLANT,
            "AuvController" => CONTROLLER,
            _ => return None,
        };
        Some(Bridge::parse(model_name, text).expect("the shipped bridges are valid"))
    }

    /// One of the shipped bridges by file stem (`plant`, `plant-state`, `controller`,
    /// `controller-state`).
    pub fn shipped(stem: &str) -> Option<Bridge> {
        let text = match stem {
            "plant" => PLANT,
            "plant-state" => PLANT_STATE,
            "controller" => CONTROLLER,
            "controller-state" => CONTROLLER_STATE,
            _ => return None,
        };
        Some(Bridge::parse(stem, text).expect("the shipped bridges are valid"))
    }

    /// How many values the publish (`true`) or subscribe mappings carry, in mapping order.
    pub fn width(&self, publish: bool) -> usize {
        let list = if publish {
            &self.publish
        } else {
            &self.subscribe
        };
        list.iter().map(|m| m.variables().len()).sum()
    }
}

/// The plant as a ROS 2 vehicle: its odometry (and its η, ν as Float64, lossless) out, one Float64
/// per thruster in (the topics of Gazebo's Thruster system for a BlueROV2 Heavy model, bridged by
/// ros_gz_bridge), `/clock` out.
pub const PLANT: &str = include_str!("../bridges/plant.toml");
/// The plant's lossless topics alone (η, ν as Float64, the thrusters): what a unit reaching the plant
/// node reads, each variable from one topic.
pub const PLANT_STATE: &str = include_str!("../bridges/plant-state.toml");
/// The controller, the mirror: odometry in, thruster commands out.
pub const CONTROLLER: &str = include_str!("../bridges/controller.toml");
/// The controller on the plant's lossless η, ν topics: a lockstep loop over these gives the in-process
/// bits (the odometry's quaternion rounds).
pub const CONTROLLER_STATE: &str = include_str!("../bridges/controller-state.toml");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_bridges_mirror_each_other() {
        let plant = Bridge::default_for("AuvPlant").unwrap();
        let controller = Bridge::default_for("AuvController").unwrap();
        let state = Bridge::shipped("controller-state").unwrap();
        // Each controller reads a part of what the plant publishes and writes what the plant reads.
        for reader in [&controller, &state] {
            for mapping in &reader.subscribe {
                assert!(plant.publish.contains(mapping), "{mapping:?}");
            }
            assert_eq!(plant.subscribe, reader.publish);
        }
        assert_eq!(controller.subscribe.len(), 1);
        assert_eq!(state.subscribe.len(), 12);
        assert_eq!(plant.width(true), 24);
        assert!(plant.clock && !controller.clock && !state.clock);
        assert_eq!(plant.subscribe.len(), 8);
        assert_eq!(
            plant.subscribe[2],
            Mapping::Float64 {
                topic: "/model/bluerov2_heavy/joint/thruster3_joint/cmd_thrust".into(),
                variable: "thruster_cmd[3]".into()
            }
        );
        let Mapping::Odometry { variables, .. } = &plant.publish[0] else {
            panic!("{:?}", plant.publish)
        };
        assert_eq!(variables[0], "eta[1]");
        assert_eq!(variables[11], "nu[6]");
    }

    /// The module doc's rule "no input from two topics": one input subscribed from two topics, the
    /// bridge otherwise valid (each topic once, nothing published twice), is refused with the key and
    /// the variable; from one topic it validates.
    #[test]
    fn an_input_from_two_topics_is_refused() {
        let subscribe = |topic: &str| {
            format!("[[subscribe]]\ntopic = \"{topic}\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"u\"\n")
        };
        let one = format!("node = \"n\"\n{}", subscribe("/a"));
        let bridge = Bridge::parse("one.toml", &one).unwrap();
        assert_eq!(bridge.width(false), 1);
        let two = format!("{one}{}", subscribe("/b"));
        assert_eq!(
            Bridge::parse("two.toml", &two).unwrap_err(),
            "two.toml: subscribe: variable `u` is subscribed from two topics, `/a` and `/b` (an input comes from one)"
        );
        // The same through a range: `{i}` gives u[1] and u[2] their own topics, and a second entry
        // maps u[2] again.
        let range = "node = \"n\"\n[[subscribe]]\ntopic = \"/u{i}\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"u[1..2]\"\n\
                     [[subscribe]]\ntopic = \"/again\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"u[2]\"\n";
        let file: BridgeFile = toml::from_str(range).unwrap();
        assert_eq!(
            Bridge::from_file(&file),
            Err(BridgeError {
                key: "subscribe".into(),
                message: "variable `u[2]` is subscribed from two topics, `/u2` and `/again` (an input comes from one)"
                    .into()
            })
        );
        // One topic mapping an input twice: an odometry with the same family as pose and twist.
        let same = "node = \"n\"\n[[subscribe]]\ntopic = \"/odom\"\ntype = \"nav_msgs/msg/Odometry\"\npose = \"x\"\ntwist = \"x\"\n";
        assert_eq!(
            Bridge::parse("same.toml", same).unwrap_err(),
            "same.toml: subscribe: variable `x[1]` is mapped twice on topic `/odom`"
        );
    }

    #[test]
    fn bad_bridges_name_the_key() {
        let cases = [
            ("node = \"9x\"\n[[publish]]\ntopic = \"a\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"y\"", "node"),
            ("node = \"n\"\n[[publish]]\ntopic = \"a//b\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"y\"", "publish[0].topic"),
            ("node = \"n\"\n[[publish]]\ntopic = \"a\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"y[1..2]\"", "publish[0].topic"),
            ("node = \"n\"\n[[publish]]\ntopic = \"o\"\ntype = \"nav_msgs/msg/Odometry\"\npose = \"eta\"", "publish[0].twist"),
            ("node = \"n\"\n[[publish]]\ntopic = \"a\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"y\"\n[[subscribe]]\ntopic = \"a\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"u\"", "subscribe"),
            ("node = \"n\"\n[[publish]]\ntopic = \"a\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"y\"\n[[subscribe]]\ntopic = \"b\"\ntype = \"std_msgs/msg/Float64\"\nvariable = \"y\"", "subscribe"),
        ];
        for (text, key) in cases {
            let file: BridgeFile = toml::from_str(text).unwrap();
            let error = Bridge::from_file(&file).unwrap_err();
            assert_eq!(error.key, key, "{text}: {error}");
        }
        assert!(Bridge::parse("b.toml", "node = \"n\"\n[[publish]]\ntopic = \"a\"\ntype = \"std_msgs/msg/Int8\"\nvariable = \"y\"")
            .unwrap_err()
            .starts_with("b.toml: "));
    }
}
