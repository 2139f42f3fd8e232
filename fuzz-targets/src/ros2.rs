//! ROS 2: bridge files, `[units.NAME.ros2]` tables, and the samples a subscription receives.
//!
//! - `ros2_bridge`: bridge-file text through `Bridge::parse`;
//! - `ros2_unit`: a scenario through `Scenario::parse`, then `Ros2Spec::from_scenario` for each unit
//!   with a `ros2` table;
//! - `ros2_sample`: a DDS sample's serialized payload (the 4-byte encapsulation header, then CDR)
//!   decoded as `Odometry`, `Float64` and `Clock` by RustDDS's own CDR adapter, the one the
//!   subscriptions of ros2-client use, then through the receive side's frame conversions.

use std::collections::HashSet;
use std::path::{Component, Path, PathBuf};

use cosim::scenario::Scenario;
use model_description::Causality;
use ros2_bridge::bridge::{Bridge, BridgeFile, Mapping};
use ros2_bridge::frames;
use ros2_bridge::msg::{Clock, Float64, Odometry, Pose, Quaternion};
use ros2_bridge::unit::Ros2Spec;
use ros2_client::dds::rustdds;
use rustdds::no_key::DeserializerAdapter;
use rustdds::serialization::CDRDeserializerAdapter;
use rustdds::{RepresentationIdentifier, SerializedPayload};

/// A ROS 2 topic name as rcl validates it (the rule `bridge.rs` promises, written out again here).
fn valid_topic(topic: &str) -> bool {
    let body = topic.strip_prefix('/').unwrap_or(topic);
    !body.is_empty()
        && body.split('/').all(|token| {
            !token.is_empty()
                && !token.starts_with(|c: char| c.is_ascii_digit())
                && !token.contains("__")
                && token.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        })
}

fn valid_node(node: &str) -> bool {
    !node.is_empty()
        && !node.starts_with(|c: char| c.is_ascii_digit())
        && node.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The invariants of a validated bridge: no topic twice, no input from two topics nor both published
/// and subscribed, every mapping's variables non-empty (an odometry: the six elements of η then of
/// ν), every `{i}` expanded, every topic name valid, at least one topic.
fn check_bridge(bridge: &Bridge) {
    assert!(valid_node(&bridge.node), "{bridge:?}");
    assert!(
        bridge.namespace == "/"
            || (bridge.namespace.starts_with('/') && valid_topic(&bridge.namespace)),
        "{bridge:?}"
    );
    assert!(!bridge.publish.is_empty() || !bridge.subscribe.is_empty());
    let mut topics = HashSet::new();
    for mapping in bridge.publish.iter().chain(&bridge.subscribe) {
        let topic = mapping.topic();
        assert!(topics.insert(topic), "topic `{topic}` twice: {bridge:?}");
        assert!(
            !topic.contains("{i}") && valid_topic(topic),
            "topic `{topic}`"
        );
        assert!(!mapping.variables().is_empty());
        assert!(
            mapping.variables().iter().all(|v| !v.is_empty()),
            "{mapping:?}"
        );
        if let Mapping::Odometry { variables, .. } = mapping {
            for (family, names) in variables.chunks(6).enumerate() {
                let base = names[0]
                    .strip_suffix("[1]")
                    .expect("an element of a family");
                for (i, name) in names.iter().enumerate() {
                    assert_eq!(*name, format!("{base}[{}]", i + 1), "family {family}");
                }
            }
        }
    }
    let published: HashSet<&String> = bridge.publish.iter().flat_map(|m| m.variables()).collect();
    let mut subscribed = HashSet::new();
    for v in bridge.subscribe.iter().flat_map(|m| m.variables()) {
        assert!(subscribed.insert(v), "input `{v}` from two topics");
        assert!(
            !published.contains(v),
            "`{v}` both published and subscribed"
        );
    }
    for publish in [true, false] {
        let list = if publish {
            &bridge.publish
        } else {
            &bridge.subscribe
        };
        let n: usize = list.iter().map(|m| m.variables().len()).sum();
        assert_eq!(bridge.width(publish), n);
    }
}

/// Whether `key` is one a bridge's error can name: `node`, `namespace`, `parameters.NAME`,
/// `publish`, `subscribe`, `publish[n].FIELD`, `subscribe[n].FIELD`.
fn bridge_key(key: &str) -> bool {
    const FIELDS: [&str; 7] = [
        "topic",
        "type",
        "variable",
        "pose",
        "twist",
        "frame_id",
        "child_frame_id",
    ];
    if ["node", "namespace", "publish", "subscribe"].contains(&key) {
        return true;
    }
    if key.starts_with("parameters.") {
        return true;
    }
    let entry = key
        .strip_prefix("publish[")
        .or_else(|| key.strip_prefix("subscribe["));
    entry
        .and_then(|rest| rest.split_once("]."))
        .is_some_and(|(n, field)| n.parse::<usize>().is_ok() && FIELDS.contains(&field))
}

const BRIDGE_ORIGIN: &str = "fuzz/bridge.toml";

/// A bridge file's text: parsed and validated. An error starts with the origin; one of validation
/// names the key. What validates keeps the invariants of `check_bridge` (above).
pub fn ros2_bridge(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let parsed = Bridge::parse(BRIDGE_ORIGIN, text);
    // What Bridge::parse read, validated again without it: the same outcome, with the key.
    let file: Option<BridgeFile> = toml::from_str(text).ok();
    match (parsed, file) {
        (Ok(bridge), Some(file)) => {
            check_bridge(&bridge);
            assert_eq!(Bridge::from_file(&file), Ok(bridge));
        }
        (Ok(bridge), None) => panic!("parsed what TOML refuses: {bridge:?}"),
        (Err(message), file) => {
            let rest = message
                .strip_prefix(BRIDGE_ORIGIN)
                .and_then(|m| m.strip_prefix(": "))
                .unwrap_or_else(|| panic!("the error does not name the origin: {message}"));
            assert!(!rest.trim().is_empty(), "{message}");
            if let Some(file) = file {
                let e = Bridge::from_file(&file).expect_err("parse refused what validates");
                assert!(bridge_key(&e.key), "key `{}`: {e}", e.key);
                assert!(!e.message.is_empty(), "{e}");
                assert_eq!(rest, e.to_string());
            }
        }
    }
}

/// The folder `ros2_unit`'s scenarios are at: the shipped bridges' (`ros2/bridges/`), so that a unit's
/// `bridge = "plant.toml"` reads a shipped bridge; a bridge path of more than a file name (absolute,
/// `..`, a folder) is not followed (the unit is skipped), so nothing else is read from disk.
fn bridges_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../ros2/bridges")
}

/// A scenario's text: parsed, then each unit with a `ros2` table validated as a ROS 2 unit. An error
/// names the scenario file and a key of that unit (`units.NAME…`); a unit that validates has the
/// model description of its bridge: the node's subscribed variables its inputs, the published its
/// outputs, in mapping order.
pub fn ros2_unit(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = bridges_dir().join("fuzz-scenario.toml");
    let scenario = match Scenario::parse(&path, text) {
        Ok(scenario) => scenario,
        Err(e) => {
            assert_eq!(e.file, path, "{e}");
            assert!(!e.message.is_empty(), "{e}");
            return;
        }
    };
    for (name, unit) in &scenario.file.units {
        let Some(table) = unit.kinds.get("ros2") else {
            continue;
        };
        if let Some(bridge) = table.get("bridge").and_then(|b| b.as_str()) {
            let mut parts = Path::new(bridge).components();
            let file_name =
                matches!(parts.next(), Some(Component::Normal(_))) && parts.next().is_none();
            if !file_name {
                continue;
            }
        }
        match Ros2Spec::from_scenario(&scenario, name, unit) {
            Ok(spec) => {
                assert_eq!(spec.unit, *name);
                check_bridge(&spec.bridge);
                assert!(valid_node(&spec.node), "node `{}`", spec.node);
                for t in [spec.timeout, spec.first_timeout] {
                    assert!(t.as_millis() >= 1 && t.as_secs() <= 3600, "{t:?}");
                }
                let md = spec.model_description();
                let of = |causality: Causality| -> Vec<&str> {
                    md.model_variables
                        .iter()
                        .filter(|v| v.causality == causality)
                        .map(|v| v.name.as_str())
                        .collect()
                };
                fn variables(list: &[Mapping]) -> Vec<&str> {
                    list.iter()
                        .flat_map(|m| m.variables())
                        .map(String::as_str)
                        .collect()
                }
                assert_eq!(of(Causality::Input), variables(&spec.bridge.subscribe));
                assert_eq!(of(Causality::Output), variables(&spec.bridge.publish));
            }
            Err(e) => {
                assert_eq!(e.file, path, "{e}");
                let unit_key = format!("units.{name}");
                assert!(
                    e.key == unit_key || e.key.starts_with(&format!("{unit_key}.")),
                    "key `{}` of unit `{name}`: {e}",
                    e.key
                );
                assert!(!e.message.is_empty(), "{e}");
            }
        }
    }
}

/// Decodes a serialized payload as a subscription of ros2-client does: RustDDS's no_key reader
/// takes the encapsulation header (representation identifier, options), refuses what its adapter
/// does not support, and hands the rest to the adapter.
fn decode<M>(payload: &SerializedPayload) -> Option<M>
where
    M: serde::de::DeserializeOwned,
    CDRDeserializerAdapter<M>: DeserializerAdapter<M> + rustdds::no_key::DefaultDecoder<M>,
{
    let encoding = *<CDRDeserializerAdapter<M> as DeserializerAdapter<M>>::supported_encodings()
        .iter()
        .find(|r| **r == payload.representation_identifier)?;
    <CDRDeserializerAdapter<M> as DeserializerAdapter<M>>::from_bytes(&payload.value, encoding).ok()
}

/// The first 8 bytes of the CDR body in the payload's byte order, when there are 8.
fn body_u64(payload: &SerializedPayload) -> Option<u64> {
    let bytes: [u8; 8] = payload.value.get(..8)?.try_into().ok()?;
    Some(match payload.representation_identifier {
        RepresentationIdentifier::CDR_BE => u64::from_be_bytes(bytes),
        _ => u64::from_le_bytes(bytes),
    })
}

/// The quaternion scaled to unit length, when it is finite and not zero.
fn normalised(q: Quaternion) -> Option<Quaternion> {
    let c = [q.x, q.y, q.z, q.w];
    if !c.iter().all(|v| v.is_finite()) {
        return None;
    }
    let scale = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 {
        return None;
    }
    let s: [f64; 4] = c.map(|v| v / scale);
    let norm = s.iter().map(|v| v * v).sum::<f64>().sqrt();
    Some(Quaternion {
        x: s[0] / norm,
        y: s[1] / norm,
        z: s[2] / norm,
        w: s[3] / norm,
    })
}

/// How far the attitude may move in the round trip pose → η → pose of a unit quaternion, per
/// component (up to the quaternion's sign): the ZYX Euler angles are ill-conditioned at θ = ±π/2,
/// where asin loses half the digits (about 1e-8).
pub const QUATERNION_ROUND_TRIP: f64 = 1e-6;

/// The receive side of an odometry: η and ν from the pose and twist (no panic, whatever the values);
/// a finite position and twist come back bit for bit, and a finite attitude, normalised, comes back
/// within [`QUATERNION_ROUND_TRIP`].
fn check_odometry(odometry: &Odometry) {
    let pose = &odometry.pose.pose;
    let twist = &odometry.twist.twist;
    let eta = frames::eta_from_pose(pose);
    let nu = frames::nu_from_twist(twist);
    let _ = odometry.header.stamp.nanos();
    let back = frames::twist_from_nu(&nu);
    let bits = |v: [f64; 6]| v.map(f64::to_bits);
    let t = |w: &ros2_bridge::msg::Twist| {
        [
            w.linear.x,
            w.linear.y,
            w.linear.z,
            w.angular.x,
            w.angular.y,
            w.angular.z,
        ]
    };
    assert_eq!(bits(t(&back)), bits(t(twist)), "ν round trip");
    let p = pose.position;
    assert_eq!(
        [eta[0], eta[1], eta[2]].map(f64::to_bits),
        [p.y, p.x, -p.z].map(f64::to_bits)
    );
    let Some(q) = normalised(pose.orientation) else {
        return;
    };
    let unit = Pose {
        position: p,
        orientation: q,
    };
    let eta = frames::eta_from_pose(&unit);
    assert!(eta[3..].iter().all(|a| a.is_finite()), "{eta:?} of {q:?}");
    assert!(
        eta[4].abs() <= std::f64::consts::FRAC_PI_2 + 1e-15,
        "θ {}",
        eta[4]
    );
    let again = frames::pose_from_eta(&eta);
    let xyz = |p: ros2_bridge::msg::Point| [p.x, p.y, p.z].map(f64::to_bits);
    assert_eq!(xyz(again.position), xyz(p));
    let r = again.orientation;
    let a = [q.x, q.y, q.z, q.w];
    let b = [r.x, r.y, r.z, r.w];
    let sign = if a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>() < 0.0 {
        -1.0
    } else {
        1.0
    };
    let off = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - sign * y).abs())
        .fold(0.0, f64::max);
    assert!(
        off <= QUATERNION_ROUND_TRIP,
        "{q:?} → η {eta:?} → {r:?}: off by {off:e}"
    );
}

/// A DDS sample's payload: decoded as each message type the bridge subscribes to or reads; what
/// decodes goes through the receive side (an odometry) or must be the bytes it came from (a Float64's
/// value, a Clock's stamp).
pub fn ros2_sample(data: &[u8]) {
    let Ok(payload) = SerializedPayload::from_bytes(&rustdds::bytes::Bytes::copy_from_slice(data))
    else {
        assert!(data.len() < 4);
        return;
    };
    if let Some(odometry) = decode::<Odometry>(&payload) {
        check_odometry(&odometry);
    }
    if let Some(Float64 { data: value }) = decode::<Float64>(&payload) {
        assert_eq!(Some(value.to_bits()), body_u64(&payload));
    }
    if let Some(Clock { clock }) = decode::<Clock>(&payload) {
        let _ = clock.nanos();
        let raw = body_u64(&payload).expect("a Clock is 8 bytes");
        let (sec, nanosec) = match payload.representation_identifier {
            RepresentationIdentifier::CDR_BE => ((raw >> 32) as u32, raw as u32),
            _ => (raw as u32, (raw >> 32) as u32),
        };
        assert_eq!((clock.sec as u32, clock.nanosec), (sec, nanosec));
    }
}
