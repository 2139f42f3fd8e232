//! One side of a bridge on DDS (ros2-client over RustDDS): a ROS 2 node with a writer per topic it
//! publishes and a reader per topic it reads, QoS, stamps and frames as `docs/src/ros2-protocol.md` says. Values
//! cross as one flat `f64` slice per direction, in the order of the mappings' variables; the node that
//! serves an FMU ([`crate::serve`]) and the unit that reaches a node ([`crate::unit`]) both sit on it.

use std::time::{Duration, Instant};

use ros2_client::dds::rustdds::mio1::{Events, Interest, Poll, Token};
use ros2_client::dds::{Context, ContextOptions, Node, Publisher, Subscription};
use ros2_client::qos::{Durability, History, Reliability, WhenFull};
use ros2_client::{MessageTypeName, Name, NodeName, NodeOptions, QosProfile};

use crate::bridge::{Bridge, Mapping};
use crate::frames;
use crate::msg::{
    Clock, Float64, Header, Odometry, PoseWithCovariance, RosMessage, Time, TwistWithCovariance,
};

/// Why a link failed: the topic (or the node) and what happened.
#[derive(Debug, Clone, thiserror::Error)]
pub enum LinkError {
    #[error("ROS 2 node `{node}`: {message}")]
    Setup { node: String, message: String },
    #[error("topic `{topic}`: no sample for t = {time} s within {waited:?}{hint}")]
    Timeout {
        topic: String,
        time: f64,
        waited: Duration,
        hint: &'static str,
    },
    #[error("topic `{topic}`: a sample stamped {stamp} s where t = {time} s was due (lockstep)")]
    OutOfStep {
        topic: String,
        stamp: f64,
        time: f64,
    },
    #[error("topic `{topic}`: a second sample for t = {time} s before the step was taken (lockstep: one sample per topic per step)")]
    Extra { topic: String, time: f64 },
    #[error("topic `{topic}`: a malformed sample ({message})")]
    Malformed { topic: String, message: String },
    #[error("topic `{topic}`: no {what} matched within {waited:?} (is the node running, on this ROS_DOMAIN_ID, with compatible QoS?)")]
    Unmatched {
        topic: String,
        what: &'static str,
        waited: Duration,
    },
    #[error("topic `{topic}`: cannot publish for t = {time} s: {message}")]
    Publish {
        topic: String,
        time: f64,
        message: String,
    },
}

/// Which way the bridge's mappings point for this side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The node the bridge describes: it publishes `[[publish]]` and reads `[[subscribe]]`.
    Node,
    /// Its peer (a unit reaching that node): it publishes `[[subscribe]]` and reads `[[publish]]`.
    Peer,
}

/// The QoS of every writer (`docs/src/ros2-protocol.md`): reliable, keep-last 10, transient-local (which a
/// volatile reader, ROS 2's default, matches too).
pub fn qos() -> QosProfile {
    QosProfile {
        reliability: Reliability::Reliable {
            when_full: WhenFull::DEFAULT,
        },
        durability: Durability::TransientLocal,
        history: History::KeepLast { depth: 10 },
        ..QosProfile::publisher_default()
    }
}

/// The durability this side's readers ask for. Transient-local (the default) gets a peer's first
/// sample even when it was written before the reader matched, so lockstep has no discovery race; but
/// it matches only transient-local writers, and ROS 2's default publishers (rclcpp, rclpy,
/// ros_gz_bridge) are volatile: against those, read `volatile`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReaderDurability {
    #[default]
    TransientLocal,
    Volatile,
}

impl ReaderDurability {
    fn qos(self) -> QosProfile {
        QosProfile {
            durability: match self {
                ReaderDurability::TransientLocal => Durability::TransientLocal,
                ReaderDurability::Volatile => Durability::Volatile,
            },
            ..qos()
        }
    }
}

enum Writer {
    Odometry {
        publisher: Publisher<Odometry>,
        frame_id: String,
        child_frame_id: String,
    },
    Float64(Publisher<Float64>),
}

enum Reader {
    Odometry(Subscription<Odometry>),
    Float64(Subscription<Float64>),
}

/// A reader with the topic it reads, where its values go, and whether this step's sample came.
struct Input {
    topic: String,
    reader: Reader,
    offset: usize,
    fresh: bool,
    /// Real time: when its last sample came.
    last: Option<Instant>,
}

/// Counts for the end-of-run line.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LinkStats {
    pub published: u64,
    pub received: u64,
    /// Real time: topics with no new sample by a communication point (their last value held).
    pub held: u64,
}

impl std::fmt::Display for LinkStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} samples published, {} received, {} held (no new sample by the deadline)",
            self.published, self.received, self.held
        )
    }
}

/// One side of a bridge on DDS.
pub struct Link {
    // The node and its context must outlive the readers and writers.
    node: Node,
    _context: Context,
    /// ros2-client's spinner, which keeps the node's view of matched remote readers and writers
    /// (DDS discovery events), on a thread of its own; it ends when the node stops it.
    spinner: Option<std::thread::JoinHandle<()>>,
    outputs: Vec<(Writer, String, usize)>,
    inputs: Vec<Input>,
    clock: Option<Publisher<Clock>>,
    poll: Poll,
    events: Events,
    out_width: usize,
    in_width: usize,
    opened: Instant,
    unmatched: Vec<String>,
    pub stats: LinkStats,
}

fn stamp(topic: &str, time: f64) -> Result<Time, LinkError> {
    Time::from_seconds(time).ok_or_else(|| LinkError::Publish {
        topic: topic.to_owned(),
        time,
        message: "the time has no ROS stamp (negative, or past 2^31 s)".into(),
    })
}

/// Lockstep: a stamped sample read for communication point `due` must carry exactly `due`'s stamp;
/// one stamped before it (a stale sample, e.g. the previous point's) or after it is out of step.
fn check_stamp(topic: &str, received: Time, due: f64) -> Result<(), LinkError> {
    if received == stamp(topic, due)? {
        return Ok(());
    }
    Err(LinkError::OutOfStep {
        topic: topic.to_owned(),
        // Integer nanoseconds divided (not multiplied by 1e-9): the nearest f64 to the decimal
        // stamp, so 0.03 s prints as 0.03.
        stamp: received.nanos() as f64 / 1e9,
        time: due,
    })
}

impl Link {
    /// Creates the node (`name`: the bridge's node, or the peer's own name) and its topics, its readers
    /// with `readers` durability, and a `/clock` writer if `clock`. The DDS domain is `ROS_DOMAIN_ID`
    /// (default 0), as for every ROS 2 node.
    pub fn open(
        bridge: &Bridge,
        side: Side,
        name: &str,
        readers: ReaderDurability,
        clock: bool,
    ) -> Result<Link, LinkError> {
        let setup = |message: String| LinkError::Setup {
            node: name.to_owned(),
            message,
        };
        let domain = match std::env::var("ROS_DOMAIN_ID") {
            Ok(text) => text
                .trim()
                .parse::<u16>()
                .ok()
                .filter(|d| *d <= 232)
                .ok_or_else(|| setup(format!("ROS_DOMAIN_ID=`{text}` is not a domain (0–232)")))?,
            Err(_) => 0,
        };
        let context = Context::with_options(ContextOptions::new().domain_id(domain))
            .map_err(|e| setup(format!("cannot join DDS domain {domain}: {e:?}")))?;
        let node_name = NodeName::new(&bridge.namespace, name)
            .map_err(|e| setup(format!("not a node name: {e:?}")))?;
        let mut node = context
            .new_node(node_name, NodeOptions::new().enable_rosout(false))
            .map_err(|e| setup(format!("cannot create the node: {e:?}")))?;
        let (publish, subscribe) = match side {
            Side::Node => (&bridge.publish, &bridge.subscribe),
            Side::Peer => (&bridge.subscribe, &bridge.publish),
        };
        let topic = |node: &mut Node, name: &str, package: &str, ty: &str| {
            let parsed = Name::parse(name).map_err(|e| setup(format!("topic `{name}`: {e:?}")))?;
            node.create_topic(&parsed, MessageTypeName::new(package, ty), &qos())
                .map_err(|e| setup(format!("topic `{name}`: {e:?}")))
        };
        let mut outputs = Vec::new();
        let mut offset = 0;
        for mapping in publish {
            let writer = match mapping {
                Mapping::Odometry {
                    topic: name,
                    frame_id,
                    child_frame_id,
                    ..
                } => {
                    let t = topic(&mut node, name, Odometry::PACKAGE, Odometry::NAME)?;
                    Writer::Odometry {
                        publisher: node
                            .create_publisher(&t, None)
                            .map_err(|e| setup(format!("writer `{name}`: {e:?}")))?,
                        frame_id: frame_id.clone(),
                        child_frame_id: child_frame_id.clone(),
                    }
                }
                Mapping::Float64 { topic: name, .. } => {
                    let t = topic(&mut node, name, Float64::PACKAGE, Float64::NAME)?;
                    Writer::Float64(
                        node.create_publisher(&t, None)
                            .map_err(|e| setup(format!("writer `{name}`: {e:?}")))?,
                    )
                }
            };
            outputs.push((writer, mapping.topic().to_owned(), offset));
            offset += mapping.variables().len();
        }
        let out_width = offset;
        let poll = Poll::new().map_err(|e| setup(format!("cannot poll: {e}")))?;
        let mut inputs = Vec::new();
        let mut offset = 0;
        for (n, mapping) in subscribe.iter().enumerate() {
            let name = mapping.topic();
            // A reader of `M` on topic `name`, registered with the poll under token n.
            fn reader<M: serde::de::DeserializeOwned + 'static>(
                node: &mut Node,
                topic: &ros2_client::dds::rustdds::Topic,
                poll: &Poll,
                n: usize,
                qos: QosProfile,
            ) -> Result<Subscription<M>, String> {
                let mut s = node
                    .create_subscription(topic, Some(qos))
                    .map_err(|e| format!("{e:?}"))?;
                poll.registry()
                    .register(&mut s, Token(n), Interest::READABLE)
                    .map_err(|e| e.to_string())?;
                Ok(s)
            }
            let failed = |e: String| setup(format!("reader `{name}`: {e}"));
            let reader = match mapping {
                Mapping::Odometry { .. } => {
                    let t = topic(&mut node, name, Odometry::PACKAGE, Odometry::NAME)?;
                    Reader::Odometry(
                        reader(&mut node, &t, &poll, n, readers.qos()).map_err(failed)?,
                    )
                }
                Mapping::Float64 { .. } => {
                    let t = topic(&mut node, name, Float64::PACKAGE, Float64::NAME)?;
                    Reader::Float64(reader(&mut node, &t, &poll, n, readers.qos()).map_err(failed)?)
                }
            };
            inputs.push(Input {
                topic: name.to_owned(),
                reader,
                offset,
                fresh: false,
                last: None,
            });
            offset += mapping.variables().len();
        }
        let clock = if clock {
            let t = topic(&mut node, "/clock", Clock::PACKAGE, Clock::NAME)?;
            Some(
                node.create_publisher(&t, None)
                    .map_err(|e| setup(format!("writer `/clock`: {e:?}")))?,
            )
        } else {
            None
        };
        let spinner = node
            .spinner()
            .map_err(|e| setup(format!("cannot start the spinner: {e:?}")))?;
        let spinner = std::thread::Builder::new()
            .name(format!("ros2-spinner-{name}"))
            .spawn(move || {
                // Discovery bookkeeping only: an error here leaves the counts at zero, which
                // wait_for_peers reports.
                let _ = futures::executor::block_on(spinner.spin());
            })
            .map_err(|e| setup(format!("cannot start the spinner thread: {e}")))?;
        Ok(Link {
            node,
            _context: context,
            spinner: Some(spinner),
            outputs,
            inputs,
            clock,
            poll,
            events: Events::with_capacity(64),
            out_width,
            in_width: offset,
            opened: Instant::now(),
            unmatched: Vec::new(),
            stats: LinkStats::default(),
        })
    }

    /// How many values this side publishes and reads.
    pub fn widths(&self) -> (usize, usize) {
        (self.out_width, self.in_width)
    }

    /// Publishes the values for communication point `time` (and `/clock`, if this side is the clock).
    pub fn publish(&mut self, time: f64, values: &[f64]) -> Result<(), LinkError> {
        debug_assert_eq!(values.len(), self.out_width);
        if let Some(clock) = &self.clock {
            let message = Clock {
                clock: stamp("/clock", time)?,
            };
            clock.publish(message).map_err(|e| LinkError::Publish {
                topic: "/clock".into(),
                time,
                message: format!("{e:?}"),
            })?;
            self.stats.published += 1;
        }
        for (writer, topic, offset) in &self.outputs {
            let failed = |e: String| LinkError::Publish {
                topic: topic.clone(),
                time,
                message: e,
            };
            match writer {
                Writer::Odometry {
                    publisher,
                    frame_id,
                    child_frame_id,
                } => {
                    let v = &values[*offset..*offset + 12];
                    let eta: [f64; 6] = v[..6].try_into().expect("six");
                    let nu: [f64; 6] = v[6..].try_into().expect("six");
                    let message = Odometry {
                        header: Header {
                            stamp: stamp(topic, time)?,
                            frame_id: frame_id.clone(),
                        },
                        child_frame_id: child_frame_id.clone(),
                        pose: PoseWithCovariance {
                            pose: frames::pose_from_eta(&eta),
                            ..Default::default()
                        },
                        twist: TwistWithCovariance {
                            twist: frames::twist_from_nu(&nu),
                            ..Default::default()
                        },
                    };
                    publisher
                        .publish(message)
                        .map_err(|e| failed(format!("{e:?}")))?;
                }
                Writer::Float64(publisher) => publisher
                    .publish(Float64 {
                        data: values[*offset],
                    })
                    .map_err(|e| failed(format!("{e:?}")))?,
            }
            self.stats.published += 1;
        }
        Ok(())
    }

    /// Takes the next sample of input `i` into `values` (at the input's offset): `Ok(false)` when none
    /// is there. A stamped sample must be for `due` (lockstep), when given.
    fn take(&mut self, i: usize, due: Option<f64>, values: &mut [f64]) -> Result<bool, LinkError> {
        let input = &self.inputs[i];
        let malformed = |e: String| LinkError::Malformed {
            topic: input.topic.clone(),
            message: e,
        };
        let at = input.offset;
        match &input.reader {
            Reader::Float64(reader) => {
                match reader.take().map_err(|e| malformed(format!("{e:?}")))? {
                    Some((message, _)) => values[at] = message.data,
                    None => return Ok(false),
                }
            }
            Reader::Odometry(reader) => {
                let Some((message, _)) = reader.take().map_err(|e| malformed(format!("{e:?}")))?
                else {
                    return Ok(false);
                };
                if let Some(time) = due {
                    check_stamp(&input.topic, message.header.stamp, time)?;
                }
                values[at..at + 6].copy_from_slice(&frames::eta_from_pose(&message.pose.pose));
                values[at + 6..at + 12]
                    .copy_from_slice(&frames::nu_from_twist(&message.twist.twist));
            }
        }
        self.stats.received += 1;
        Ok(true)
    }

    /// Lockstep: waits until every input has its one sample for `time` (at most `timeout` in all),
    /// writing the values into `values`.
    pub fn receive_step(
        &mut self,
        time: f64,
        values: &mut [f64],
        timeout: Duration,
    ) -> Result<(), LinkError> {
        debug_assert_eq!(values.len(), self.in_width);
        let deadline = Instant::now() + timeout;
        for input in &mut self.inputs {
            input.fresh = false;
        }
        loop {
            for i in 0..self.inputs.len() {
                if !self.inputs[i].fresh && self.take(i, Some(time), values)? {
                    self.inputs[i].fresh = true;
                    // One sample per topic per step: the peer waits for us before its next one
                    // (a second one is an error, so overwriting the values does no harm).
                    if self.take(i, None, values)? {
                        return Err(LinkError::Extra {
                            topic: self.inputs[i].topic.clone(),
                            time,
                        });
                    }
                }
            }
            let Some(missing) = self.inputs.iter().find(|i| !i.fresh) else {
                return Ok(());
            };
            let now = Instant::now();
            if now >= deadline {
                return Err(LinkError::Timeout {
                    topic: missing.topic.clone(),
                    time,
                    waited: timeout,
                    hint: "",
                });
            }
            // Edge-triggered readiness: a sample that came between take() and poll() still wakes us,
            // and a spurious wake-up only costs one more round of take().
            let wait = (deadline - now).min(Duration::from_millis(20));
            let _ = self.poll.poll(&mut self.events, Some(wait));
        }
    }

    /// Waits (at most `timeout`) until every reader of this side has a matched remote writer (DDS
    /// discovery, as the spinner sees it), then up to a second more for every writer to have a remote
    /// reader; writers still without one are noted in [`Link::unmatched`] (a node may publish what
    /// nobody reads, like the odometry in a loop on the state topics). A side without readers waits
    /// the whole `timeout` for its writers. Then a real-time run starts with its peer there, and a
    /// peer's volatile reader misses no first sample.
    pub fn wait_for_peers(&mut self, timeout: Duration) -> Result<(), LinkError> {
        let start = Instant::now();
        let unread = |link: &Link| -> Vec<String> {
            link.outputs
                .iter()
                .filter(|(writer, ..)| {
                    let count = match writer {
                        Writer::Odometry { publisher, .. } => {
                            publisher.get_subscription_count(&link.node)
                        }
                        Writer::Float64(publisher) => publisher.get_subscription_count(&link.node),
                    };
                    count == 0
                })
                .map(|(_, topic, _)| topic.clone())
                .collect()
        };
        let unwritten = |link: &Link| -> Option<String> {
            link.inputs
                .iter()
                .find(|input| {
                    let count = match &input.reader {
                        Reader::Odometry(s) => s.get_publisher_count(&link.node),
                        Reader::Float64(s) => s.get_publisher_count(&link.node),
                    };
                    count == 0
                })
                .map(|input| input.topic.clone())
        };
        let poll = Duration::from_millis(5);
        while let Some(topic) = unwritten(self) {
            if start.elapsed() >= timeout {
                return Err(LinkError::Unmatched {
                    topic,
                    what: "writer",
                    waited: timeout,
                });
            }
            std::thread::sleep(poll);
        }
        let grace = if self.inputs.is_empty() {
            timeout
        } else {
            start.elapsed() + Duration::from_secs(1)
        };
        loop {
            let topics = unread(self);
            if topics.is_empty() || start.elapsed() >= grace {
                if self.inputs.is_empty() && !topics.is_empty() {
                    return Err(LinkError::Unmatched {
                        topic: topics[0].clone(),
                        what: "reader",
                        waited: timeout,
                    });
                }
                self.unmatched = topics;
                self.opened = Instant::now();
                return Ok(());
            }
            std::thread::sleep(poll);
        }
    }

    /// The topics this side writes that had no remote reader when the run began.
    pub fn unmatched(&self) -> &[String] {
        &self.unmatched
    }

    /// Real time: takes every sample that has come, keeping the newest of each topic; returns how
    /// many topics had none (their values are held, counted in the statistics). A topic silent for
    /// longer than `timeout` (before its first sample: since the peers matched, or the link opened)
    /// ends the run: its node is taken as gone.
    pub fn receive_latest(
        &mut self,
        time: f64,
        values: &mut [f64],
        timeout: Duration,
    ) -> Result<usize, LinkError> {
        let now = Instant::now();
        let mut held = 0;
        for i in 0..self.inputs.len() {
            let mut any = false;
            while self.take(i, None, values)? {
                any = true;
            }
            let input = &mut self.inputs[i];
            if any {
                input.last = Some(now);
                continue;
            }
            held += 1;
            let since = input.last.unwrap_or(self.opened);
            if now.duration_since(since) > timeout {
                return Err(LinkError::Timeout {
                    topic: input.topic.clone(),
                    time,
                    waited: timeout,
                    hint: " (real time: no new sample for that long; the node seems gone)",
                });
            }
        }
        self.stats.held += held as u64;
        Ok(held)
    }

    /// Gives the reliable samples published last time to the peer before the node goes: ros2-client
    /// offers no wait for acknowledgements, so the node stays up for `linger`.
    pub fn linger(&self, linger: Duration) {
        std::thread::sleep(linger);
    }
}

impl Drop for Link {
    fn drop(&mut self) {
        self.node.stop_spinner();
        if let Some(spinner) = self.spinner.take() {
            let _ = spinner.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check `take` applies to every stamped sample in lockstep, on the grid t_k = t0 + k·h (the
    /// master's f64 arithmetic) with the stamps worked out in integer nanoseconds here: t_k's own
    /// stamp passes; t_{k−1}'s (stale) and t_{k+1}'s (early) are refused naming the topic, the stamp
    /// and t_k, as is a stamp one nanosecond off.
    #[test]
    fn a_stamp_other_than_the_due_points_is_out_of_step() {
        let topic = "/auv/odom";
        // (t0, h, k) and t0, h in ns: 0.5 s + 3·0.01 s, and 100 s + 12345·0.01 s (a second's carry).
        for (t0, h, k, t0_ns, h_ns) in [
            (0.5, 0.01, 3u32, 500_000_000u64, 10_000_000u64),
            (100.0, 0.01, 12345, 100_000_000_000, 10_000_000),
        ] {
            let due = t0 + f64::from(k) * h;
            let at = |ns: u64| Time {
                sec: (ns / 1_000_000_000) as i32,
                nanosec: (ns % 1_000_000_000) as u32,
            };
            let due_ns = t0_ns + u64::from(k) * h_ns;
            assert!(check_stamp(topic, at(due_ns), due).is_ok(), "t_k = {due}");
            for (what, ns) in [
                ("stale", due_ns - h_ns),
                ("early", due_ns + h_ns),
                ("1 ns before", due_ns - 1),
                ("1 ns after", due_ns + 1),
            ] {
                let error = check_stamp(topic, at(ns), due).expect_err(what);
                let LinkError::OutOfStep {
                    topic: named,
                    stamp,
                    time,
                } = &error
                else {
                    panic!("{what}: {error}")
                };
                assert_eq!((named.as_str(), *time), (topic, due), "{what}");
                assert_eq!(*stamp, ns as f64 / 1e9, "{what}");
            }
        }
        // The message as the user reads it: the stale stamp of t_2 = 0.52 s where t_3 = 0.53 s was due.
        let stale = check_stamp(
            topic,
            Time {
                sec: 0,
                nanosec: 520_000_000,
            },
            0.5 + 3.0 * 0.01,
        );
        assert_eq!(
            stale.unwrap_err().to_string(),
            "topic `/auv/odom`: a sample stamped 0.52 s where t = 0.53 s was due (lockstep)"
        );
        // 100 + 12344·0.01 = 223.44 s stale against 223.45 s (printed as the grid's f64 prints).
        let due = 100.0 + 12345.0 * 0.01;
        let stale = check_stamp(
            topic,
            Time {
                sec: 223,
                nanosec: 440_000_000,
            },
            due,
        );
        assert_eq!(
            stale.unwrap_err().to_string(),
            format!(
                "topic `/auv/odom`: a sample stamped 223.44 s where t = {due} s was due (lockstep)"
            )
        );
    }
}
