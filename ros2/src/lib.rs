//! ROS 2 for the cosim master, the parts that need no DDS: the standard messages a bridge speaks,
//! the frame conventions, and bridge files.
//!
//! - [`msg`]: nav_msgs/Odometry, std_msgs/Float64, rosgraph_msgs/Clock, field for field (CDR order);
//! - [`frames`]: NED/FRD (our FMUs) ↔ ENU/FLU (ROS, REP 103/105);
//! - [`bridge`]: bridge files mapping FMU variables to topics, with the defaults for our FMUs.
//!
//! The node (`fmu-master serve FMU --ros2`) and the unit kind `[units.NAME.ros2]` over ros2-client
//! are not here yet (issue 22).

pub mod bridge;
pub mod frames;
pub mod msg;
