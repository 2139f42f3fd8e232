//! ROS 2 for the cosim master, on DDS through the pure-Rust `ros2-client` (RustDDS): no ROS
//! installation needed.
//!
//! - [`msg`]: nav_msgs/Odometry, std_msgs/Float64, rosgraph_msgs/Clock, field for field (CDR order);
//! - [`frames`]: NED/FRD (our FMUs) ↔ ENU/FLU (ROS, REP 103/105);
//! - [`bridge`]: bridge files mapping FMU variables to topics, with the defaults for our FMUs;
//! - [`link`]: one side of a bridge on DDS (QoS, stamps, lockstep and real-time receipt);
//! - [`serve`]: an FMU as a ROS 2 node (`fmu-master serve FMU --ros2`);
//! - [`unit`](mod@unit): a ROS 2 node as a unit of a scenario (`[units.NAME.ros2]`).
//!
//! The protocol (names on the wire, QoS, time, lockstep) is `docs/src/ros2-protocol.md`.

pub mod bridge;
pub mod frames;
pub mod link;
pub mod msg;
pub mod serve;
pub mod unit;

pub use unit::{Ros2, Ros2Spec, Ros2Unit};
