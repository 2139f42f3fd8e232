//! The ROS 2 messages the bridge speaks, field for field as their `.msg` definitions in
//! ros2/common_interfaces (std_msgs, geometry_msgs, nav_msgs), rcl_interfaces (builtin_interfaces,
//! rosgraph_msgs): serde's field order is the CDR order, so these serialize to the bytes an rclcpp
//! node sends. Each has its ROS 2 type name (`nav_msgs/msg/Odometry`, which DDS sees as
//! `nav_msgs::msg::dds_::Odometry_`).

use serde::de::{Error as _, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A ROS 2 message type: its package and name (`nav_msgs`, `Odometry`).
pub trait RosMessage {
    const PACKAGE: &'static str;
    const NAME: &'static str;
}

/// builtin_interfaces/msg/Time: seconds and nanoseconds (of sim time, here).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// The stamp of simulation time `t` s, rounded to the nanosecond; `None` outside ROS's range
    /// (negative, or past 2^31 s).
    pub fn from_seconds(t: f64) -> Option<Time> {
        let nanos = (t * 1e9).round();
        if !(0.0..(i32::MAX as f64 + 1.0) * 1e9).contains(&nanos) {
            return None;
        }
        let nanos = nanos as u64;
        Some(Time {
            sec: (nanos / 1_000_000_000) as i32,
            nanosec: (nanos % 1_000_000_000) as u32,
        })
    }

    /// Nanoseconds since time 0.
    pub fn nanos(self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }
}

/// std_msgs/msg/Header.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

/// geometry_msgs/msg/Point.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// geometry_msgs/msg/Vector3.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// geometry_msgs/msg/Quaternion (x, y, z, w: the CDR order).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Default for Quaternion {
    /// The identity, as the .msg's defaults say.
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

/// geometry_msgs/msg/Pose.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    pub position: Point,
    pub orientation: Quaternion,
}

/// geometry_msgs/msg/Twist.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Twist {
    pub linear: Vector3,
    pub angular: Vector3,
}

/// `float64[36]`: a 6×6 row-major covariance, a fixed-size CDR array (no length). Serde's own
/// arrays stop at 32 elements, so this one is written out as a tuple.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Covariance(pub [f64; 36]);

impl Default for Covariance {
    fn default() -> Self {
        Covariance([0.0; 36])
    }
}

impl Serialize for Covariance {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        let mut tuple = serializer.serialize_tuple(36)?;
        for value in &self.0 {
            tuple.serialize_element(value)?;
        }
        tuple.end()
    }
}

impl<'de> Deserialize<'de> for Covariance {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Elements;
        impl<'de> Visitor<'de> for Elements {
            type Value = Covariance;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("36 float64 values")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Covariance, A::Error> {
                let mut values = [0.0; 36];
                for (i, value) in values.iter_mut().enumerate() {
                    *value = seq
                        .next_element()?
                        .ok_or_else(|| A::Error::invalid_length(i, &self))?;
                }
                Ok(Covariance(values))
            }
        }
        deserializer.deserialize_tuple(36, Elements)
    }
}

/// geometry_msgs/msg/PoseWithCovariance.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    pub pose: Pose,
    pub covariance: Covariance,
}

/// geometry_msgs/msg/TwistWithCovariance.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    pub twist: Twist,
    pub covariance: Covariance,
}

/// nav_msgs/msg/Odometry: the pose in `header.frame_id`, the twist in `child_frame_id`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Odometry {
    pub header: Header,
    pub child_frame_id: String,
    pub pose: PoseWithCovariance,
    pub twist: TwistWithCovariance,
}

/// std_msgs/msg/Float64.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Float64 {
    pub data: f64,
}

/// rosgraph_msgs/msg/Clock: the sim time, on `/clock`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Clock {
    pub clock: Time,
}

impl RosMessage for Odometry {
    const PACKAGE: &'static str = "nav_msgs";
    const NAME: &'static str = "Odometry";
}

impl RosMessage for Float64 {
    const PACKAGE: &'static str = "std_msgs";
    const NAME: &'static str = "Float64";
}

impl RosMessage for Clock {
    const PACKAGE: &'static str = "rosgraph_msgs";
    const NAME: &'static str = "Clock";
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_round_to_the_nanosecond() {
        assert_eq!(Time::from_seconds(0.0), Some(Time { sec: 0, nanosec: 0 }));
        // 0.01 s steps: 123.45 s = 123 s + 450 000 000 ns (0.01 is not exact in binary; the
        // rounding gives the decimal value).
        assert_eq!(
            Time::from_seconds(12345.0 * 0.01),
            Some(Time {
                sec: 123,
                nanosec: 450_000_000
            })
        );
        assert_eq!(Time::from_seconds(-1.0), None);
        assert_eq!(Time::from_seconds(3e9), None);
        assert_eq!(Time { sec: 2, nanosec: 5 }.nanos(), 2_000_000_005);
    }
}
