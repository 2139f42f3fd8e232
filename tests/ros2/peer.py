#!/usr/bin/env python3
"""A ROS 2 peer on Eclipse Cyclone DDS (the `cyclonedds` wheel from PyPI): a DDS we did not write.

It speaks docs/src/ros2-protocol.md from the other side of the wire, independently of the Rust bridge: the ROS 2 message
types under their DDS names (`nav_msgs::msg::dds_::Odometry_`, …), topics `rt/<ROS topic>`, every topic RELIABLE,
KEEP_LAST 10, TRANSIENT_LOCAL, and the lockstep protocol, with one unit of a scenario run through fmpy:

    python tests/ros2/peer.py node --fmu AuvController.fmu --scenario SCEN.toml --unit controller \
        --bridge ros2/bridges/controller-state.toml --out peer.csv

Which side of the lockstep the node plays comes from the FMU's ModelStructure: if any published output depends
on a subscribed input (direct feedthrough: the controller) it waits for its inputs before publishing; otherwise
(the plant) it publishes first. Run it inside tests/ros2/netns.sh to keep the traffic on a private loopback.
"""

# No `from __future__ import annotations`: cyclonedds resolves the dataclasses' field types at run time.
import argparse
import csv
import math
import os
import re
import shutil
import sys
import tempfile
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import cyclonedds.idl.types as types
import fmpy
from cyclonedds.core import InstanceState, ReadCondition, SampleState, ViewState, WaitSet
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.internal import InvalidSample
from cyclonedds.pub import DataWriter
from cyclonedds.qos import Policy, Qos
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from fmpy.fmi2 import FMU2Slave


class PeerError(Exception):
    """The run cannot go on: a missing or extra sample, a wrong stamp, a bad bridge or variable."""


# --- The messages, field for field in .msg order (the CDR order), under ROS 2's DDS type names. ---------------------

@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: types.int32
    nanosec: types.uint32


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: types.float64
    y: types.float64
    z: types.float64


@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: types.float64
    y: types.float64
    z: types.float64
    w: types.float64


@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point
    orientation: Quaternion


@dataclass
class PoseWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovariance_"):
    pose: Pose
    covariance: types.array[types.float64, 36]


@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: types.float64
    y: types.float64
    z: types.float64


@dataclass
class Twist(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3
    angular: Vector3


@dataclass
class TwistWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::TwistWithCovariance_"):
    twist: Twist
    covariance: types.array[types.float64, 36]


@dataclass
class Odometry(IdlStruct, typename="nav_msgs::msg::dds_::Odometry_"):
    header: Header
    child_frame_id: str
    pose: PoseWithCovariance
    twist: TwistWithCovariance


@dataclass
class Float64(IdlStruct, typename="std_msgs::msg::dds_::Float64_"):
    data: types.float64


@dataclass
class Clock(IdlStruct, typename="rosgraph_msgs::msg::dds_::Clock_"):
    clock: Time


MESSAGE_TYPES = {"nav_msgs/msg/Odometry": Odometry, "std_msgs/msg/Float64": Float64}

# docs/src/ros2-protocol.md, QoS: the same for every reader and writer. XCDR1 is pinned as rmw_cyclonedds does: it is what
# ROS 2 puts on the wire, and an XCDR2-only endpoint would not match a ROS 2 one.
QOS = Qos(
    Policy.Reliability.Reliable(duration(milliseconds=100)),
    Policy.History.KeepLast(10),
    Policy.Durability.TransientLocal,
    Policy.DataRepresentation(use_cdrv0_representation=True),
)


def stamp(t: float) -> Time:
    """`Time::from_seconds(t)`: t s rounded to the nearest ns, halves away from zero (Rust's f64::round)."""
    x = t * 1e9
    whole = math.floor(x)
    nanos = whole + 1 if x - whole >= 0.5 else whole  # x - whole is exact below 2^52
    if not 0 <= nanos < (2**31) * 10**9:
        raise PeerError(f"t = {t!r} s has no ROS 2 stamp (negative, or past 2^31 s)")
    return Time(sec=nanos // 10**9, nanosec=nanos % 10**9)


def dds_topic(ros_topic: str) -> str:
    """ROS 2's DDS name of a (fully qualified) topic: `/auv/odom` is `rt/auv/odom`."""
    return "rt/" + ros_topic.lstrip("/")


# --- Frames (ros2/src/frames.rs): the FMUs' NED/FRD and ZYX Euler angles against ROS's ENU/FLU. ---------------------
# Quaternions are (x, y, z, w) tuples; the formulas follow the Rust ones term for term (the same bits, given the
# same libm).

ENU_FROM_NED = (math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0)  # half turn about (1, 1, 0)/√2
FRD_FROM_FLU = (1.0, 0.0, 0.0, 0.0)  # half turn about x


def hamilton(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def quaternion_from_euler(phi, theta, psi):
    """q_NED←FRD of the ZYX angles (R = Rz(ψ) Ry(θ) Rx(φ))."""
    sr, cr = math.sin(phi / 2.0), math.cos(phi / 2.0)
    sp, cp = math.sin(theta / 2.0), math.cos(theta / 2.0)
    sy, cy = math.sin(psi / 2.0), math.cos(psi / 2.0)
    return (sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def euler_from_quaternion(q):
    x, y, z, w = q
    phi = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    theta = math.asin(min(1.0, max(-1.0, 2.0 * (w * y - z * x))))
    psi = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return phi, theta, psi


def pose_from_eta(eta) -> Pose:
    """p_ENU = (y, x, −z); q_ENU←FLU = q_ENU←NED ⊗ q_NED←FRD ⊗ q_FRD←FLU."""
    q = hamilton(hamilton(ENU_FROM_NED, quaternion_from_euler(eta[3], eta[4], eta[5])), FRD_FROM_FLU)
    return Pose(Point(eta[1], eta[0], -eta[2]), Quaternion(*q))


def eta_from_pose(pose: Pose) -> list[float]:
    """The inverse: both fixed rotations are half turns, so the same product converts back."""
    o = pose.orientation
    q = hamilton(hamilton(ENU_FROM_NED, (o.x, o.y, o.z, o.w)), FRD_FROM_FLU)
    p = pose.position
    return [p.y, p.x, -p.z, *euler_from_quaternion(q)]


def twist_from_nu(nu) -> Twist:
    """v_FLU = (u, −v, −w), ω_FLU = (p, −q, −r)."""
    return Twist(Vector3(nu[0], -nu[1], -nu[2]), Vector3(nu[3], -nu[4], -nu[5]))


def nu_from_twist(twist: Twist) -> list[float]:
    lin, ang = twist.linear, twist.angular
    return [lin.x, -lin.y, -lin.z, ang.x, -ang.y, -ang.z]


# --- Bridge files (ros2/src/bridge.rs documents the format). --------------------------------------------------------

@dataclass
class Mapping:
    """One topic and the FMU variables it carries: 12 for an Odometry (η then ν), 1 for a Float64."""

    topic: str  # the ROS 2 name, fully qualified
    message: type
    variables: list[str]
    frame_id: str = "odom"
    child_frame_id: str = "base_link"


@dataclass
class Bridge:
    node: str
    publish: list[Mapping]
    subscribe: list[Mapping]
    parameters: dict = field(default_factory=dict)  # as written (families as arrays)
    clock: bool = False  # publish /clock = tₖ (the clock source of the run)


def _family(name: str) -> list[str]:
    return [f"{name}[{i}]" for i in range(1, 7)]


def _mappings(entries: list[dict], namespace: str) -> list[Mapping]:
    out = []
    for entry in entries:
        message = MESSAGE_TYPES.get(entry["type"])
        if message is None:
            raise PeerError(f"{entry['topic']}: unsupported type {entry['type']!r} (one of {sorted(MESSAGE_TYPES)})")
        topic = entry["topic"] if entry["topic"].startswith("/") else f"{namespace.rstrip('/')}/{entry['topic']}"
        if message is Odometry:
            out.append(Mapping(topic, Odometry, _family(entry["pose"]) + _family(entry["twist"]),
                               entry.get("frame_id", "odom"), entry.get("child_frame_id", "base_link")))
            continue
        m = re.fullmatch(r"(.+)\[(\d+)\.\.(\d+)\]", entry["variable"])
        if m is None:
            out.append(Mapping(topic, Float64, [entry["variable"]]))
            continue
        if "{i}" not in topic:
            raise PeerError(f"{topic}: a range of variables needs `{{i}}` in the topic")
        for i in range(int(m[2]), int(m[3]) + 1):
            out.append(Mapping(topic.replace("{i}", str(i)), Float64, [f"{m[1]}[{i}]"]))
    return out


def load_bridge(path: Path) -> Bridge:
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    namespace = doc.get("namespace", "/")
    return Bridge(doc["node"], _mappings(doc.get("publish", []), namespace),
                  _mappings(doc.get("subscribe", []), namespace), dict(doc.get("parameters", {})),
                  bool(doc.get("clock", False)))


# --- The FMU, through fmpy. -----------------------------------------------------------------------------------------

class Fmu:
    """One co-simulation instance addressed by variable name (Real variables for topics)."""

    def __init__(self, path: Path, instance: str):
        self.md = fmpy.read_model_description(str(path))
        self.unzipdir = tempfile.mkdtemp(prefix="ros2-peer-")
        fmpy.extract(str(path), unzipdir=self.unzipdir)
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzipdir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=instance)
        self.slave.instantiate()

    def variable(self, name: str):
        if name not in self.variables:
            raise PeerError(f"{self.md.modelName} has no variable {name!r}")
        return self.variables[name]

    def family(self, name: str) -> list[str]:
        """`name` itself, or its elements `name[i]` / `name[i,j]` in index (row-major) order."""
        if name in self.variables:
            return [name]
        members = sorted((tuple(int(i) for i in n[len(name) + 1:-1].split(",")), n)
                         for n in self.variables if n.startswith(name + "[") and n.endswith("]"))
        if not members:
            raise PeerError(f"{self.md.modelName} has no variable or family {name!r}")
        return [n for _, n in members]

    def set_settings(self, table: dict) -> None:
        """A scenario's `parameters` / `start` table: families as arrays, integers to Integer or Real variables
        as the model description declares them, enumeration items by name."""
        for key, value in table.items():
            values = list(_flatten(value))
            names = self.family(key)
            if len(values) != len(names):
                raise PeerError(f"{key}: {len(values)} values for {len(names)} variables")
            for name, x in zip(names, values):
                v = self.variables[name]
                if v.type == "Real":
                    self.slave.setReal([v.valueReference], [float(x)])
                elif v.type == "Enumeration" and isinstance(x, str):
                    item = next(int(i.value) for i in v.declaredType.items if i.name == x)
                    self.slave.setInteger([v.valueReference], [item])
                elif v.type in ("Integer", "Enumeration"):
                    self.slave.setInteger([v.valueReference], [int(x)])
                elif v.type == "Boolean":
                    self.slave.setBoolean([v.valueReference], [bool(x)])
                else:
                    raise PeerError(f"{name}: cannot set a {v.type} variable")

    def real_refs(self, names: list[str]) -> list[int]:
        for n in names:
            if self.variable(n).type != "Real":
                raise PeerError(f"{n} is {self.variable(n).type}: topics carry Real variables")
        return [self.variables[n].valueReference for n in names]

    def depends_on(self, outputs: list[str], inputs: list[str]) -> bool:
        """Whether any of `outputs` depends on any of `inputs` at the same instant (ModelStructure <Outputs>;
        no `dependencies` attribute means all inputs)."""
        wanted = set(inputs)
        for unknown in self.md.outputs:
            if unknown.variable.name in outputs:
                deps = unknown.dependencies
                if deps is None or any(d.name in wanted for d in deps):
                    return True
        return False

    def free(self) -> None:
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.unzipdir, ignore_errors=True)


def _flatten(value):
    if isinstance(value, list):
        for item in value:
            yield from _flatten(item)
    else:
        yield value


# --- DDS ------------------------------------------------------------------------------------------------------------

def cyclone_config(unicast: bool) -> str:
    """Cyclone's configuration: loopback only; SPDP over multicast (needs lo multicast-capable, as in netns.sh),
    or with --unicast no multicast at all and discovery by unicast to 127.0.0.1 (participant indices make the
    ports predictable, so a peer's SPDP finds them)."""
    if unicast:
        general = "<AllowMulticast>false</AllowMulticast>"
        discovery = ("<Discovery><ParticipantIndex>auto</ParticipantIndex>"
                     "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>")
    else:
        general = "<AllowMulticast>true</AllowMulticast>"
        discovery = ""
    return ("<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
            f"<NetworkInterface name=\"lo\" multicast=\"{'false' if unicast else 'true'}\"/>"
            f"</Interfaces>{general}</General>{discovery}</Domain></CycloneDDS>")


DEPTH = 10  # KEEP_LAST depth of every reader and writer (QOS)


class Inbox:
    """A reader of one subscribe topic, taking exactly one sample per communication point.

    In lockstep a second unread sample is an error. With `follow` (the other side is paced to the wall
    clock, `fmu-master run --realtime`, and does not wait for this node to match before it publishes),
    queued samples are taken one per point, in order: the writer's TRANSIENT_LOCAL history reaches us at
    once when we match. A full history (DEPTH samples) means older ones may have been dropped: in the
    middle of a run that is an error; at the first point it is a late join, and this topic's k-th sample is
    then for t_(k+s), s >= 0 unknown (a Float64 has no stamp): `late` records it."""

    def __init__(self, participant, mapping: Mapping, follow: bool = False):
        self.mapping = mapping
        self.follow = follow
        self.queue: list = []
        self.taken = 0
        self.late = False
        topic = Topic(participant, dds_topic(mapping.topic), mapping.message, qos=QOS)
        self.reader = DataReader(participant, topic, qos=QOS)
        self.waitset = WaitSet(participant)
        self.waitset.attach(ReadCondition(self.reader, SampleState.NotRead | ViewState.Any | InstanceState.Any))

    def take(self, k: int, t: float, deadline: float):
        """The one sample for tₖ; waits until `deadline` (time.monotonic()) at most."""
        topic = self.mapping.topic
        while not self.queue:
            # A second unread sample would mean the other side ran ahead of lockstep. Invalid samples
            # (a writer gone) carry no data and are dropped.
            samples = [s for s in self.reader.take(N=DEPTH) if not isinstance(s, InvalidSample)]
            if len(samples) > 1 and not self.follow:
                raise PeerError(f"{topic}: a second unread sample at t_{k} = {t!r} s (lockstep broken)")
            if len(samples) >= DEPTH:
                if self.taken:
                    raise PeerError(f"{topic}: {len(samples)} samples queued at t_{k} = {t!r} s: the KEEP_LAST "
                                    f"{DEPTH} history may have dropped older ones (the grid would slip)")
                self.late = True
            self.taken += len(samples)
            self.queue.extend(samples)
            if self.queue:
                break
            left = deadline - time.monotonic()
            if left <= 0:
                raise PeerError(f"no sample on {topic} for t_{k} = {t!r} s (timed out)")
            self.waitset.wait(duration(seconds=left))
        sample = self.queue.pop(0)
        if isinstance(sample, Odometry):
            want, got = stamp(t), sample.header.stamp
            if (got.sec, got.nanosec) != (want.sec, want.nanosec):
                raise PeerError(f"{topic}: stamp {got.sec}.{got.nanosec:09d} s at t_{k} = {t!r} s "
                                f"(expected {want.sec}.{want.nanosec:09d})")
            return eta_from_pose(sample.pose.pose) + nu_from_twist(sample.twist.twist)
        return [sample.data]


class Outbox:
    """A writer of one publish topic."""

    def __init__(self, participant, mapping: Mapping):
        self.mapping = mapping
        topic = Topic(participant, dds_topic(mapping.topic), mapping.message, qos=QOS)
        self.writer = DataWriter(participant, topic, qos=QOS)

    def publish(self, t: float, values: list[float]) -> None:
        m = self.mapping
        if m.message is Odometry:
            self.writer.write(Odometry(Header(stamp(t), m.frame_id), m.child_frame_id,
                                       PoseWithCovariance(pose_from_eta(values[:6]), [0.0] * 36),
                                       TwistWithCovariance(twist_from_nu(values[6:]), [0.0] * 36)))
        else:
            self.writer.write(Float64(values[0]))


# --- The node -------------------------------------------------------------------------------------------------------

def _round_half_away(x: float) -> float:
    """Rust's f64::round for x >= 0 (Python's round() rounds halves to even)."""
    whole = math.floor(x)
    return whole + 1.0 if x - whole >= 0.5 else whole


def communication_points(start: float, stop: float, h: float) -> tuple[list[float], list[float]]:
    """The master's grid, as cosim::simulation::StepPlan computes it (master/src/simulation.rs): `count` steps
    from tₖ = start + k·h (k < count), the last one shorter when h does not divide the interval (to within
    1e-9 of a step), then the end time: start + count·h when the steps divide it, else the stop time.
    Returns the count + 1 points and the count steps that follow all but the last."""
    if not (h > 0.0 and stop > start):
        raise PeerError(f"the times must be start < stop and step > 0 (got start {start}, stop {stop}, step {h})")
    exact = (stop - start) / h
    rounded = _round_half_away(exact)
    if abs(exact - rounded) <= 1e-9 * max(exact, 1.0):
        count, last = int(rounded), h
    else:
        full = math.floor(exact)
        count, last = full + 1, stop - (start + full * h)
    times = [start + k * h for k in range(count)]
    times.append(start + count * h if last == h else stop)
    return times, ([h] * (count - 1) + [last]) if count else []


def run_node(args) -> int:
    with open(args.scenario, "rb") as f:
        scenario = tomllib.load(f)
    unit = scenario.get("units", {}).get(args.unit)
    if unit is None:
        raise PeerError(f"{args.scenario} has no unit {args.unit!r}")
    bridge = load_bridge(args.bridge)
    start = float(scenario.get("start_time", 0.0))
    stop = float(args.stop_time if args.stop_time is not None else scenario["stop_time"])
    h = float(scenario["step"])
    times, steps = communication_points(start, stop, h)

    fmu = Fmu(args.fmu, unit.get("instance", args.unit))
    try:
        fmu.set_settings(bridge.parameters)
        fmu.set_settings(unit.get("parameters", {}))
        fmu.set_settings(unit.get("start", {}))
        fmu.slave.setupExperiment(tolerance=scenario.get("tolerance"), startTime=start, stopTime=stop)
        fmu.slave.enterInitializationMode()
        fmu.slave.exitInitializationMode()
        return lockstep(args, bridge, fmu, times, steps)
    finally:
        fmu.free()


def lockstep(args, bridge: Bridge, fmu: Fmu, times: list[float], steps: list[float]) -> int:
    outputs = list(dict.fromkeys(v for m in bridge.publish for v in m.variables))
    inputs = list(dict.fromkeys(v for m in bridge.subscribe for v in m.variables))
    out_refs, in_refs = fmu.real_refs(outputs), fmu.real_refs(inputs)
    feedthrough = fmu.depends_on(outputs, inputs)

    participant = DomainParticipant(int(os.environ.get("ROS_DOMAIN_ID", "0")))
    outboxes = [Outbox(participant, m) for m in bridge.publish]
    inboxes = [Inbox(participant, m, args.follow) for m in bridge.subscribe]
    clock = None
    if bridge.clock:  # the run's clock source: /clock = tₖ
        clock = DataWriter(participant, Topic(participant, "rt/clock", Clock, qos=QOS), qos=QOS)
    if args.ready is not None:  # every reader and writer exists: a driver may start the other side now
        args.ready.touch()

    def publish(t: float) -> list[float]:
        values = dict(zip(outputs, fmu.slave.getReal(out_refs)))
        for box in outboxes:
            box.publish(t, [values[v] for v in box.mapping.variables])
        if clock is not None:
            clock.write(Clock(stamp(t)))
        return [values[v] for v in outputs]

    def receive(k: int, t: float) -> list[float]:
        deadline = time.monotonic() + (10.0 if k == 0 else args.timeout / 1000.0)  # the first includes discovery
        values = {}
        for box in inboxes:
            values.update(zip(box.mapping.variables, box.take(k, t, deadline)))
        row = [values[v] for v in inputs]
        if in_refs:
            fmu.slave.setReal(in_refs, row)
        return row

    name = args.unit
    wall0 = time.perf_counter()
    n = len(times) - 1
    with open(args.out, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["time"] + [f"{name}.{v}" for v in inputs + outputs])
        for k, t in enumerate(times):
            if feedthrough:
                received = receive(k, t)
                sent = publish(t)
            else:
                sent = publish(t)
                received = receive(k, t)
            out.writerow([repr(x) for x in [t] + received + sent])
            f.flush()  # an error ends the run: the rows so far are kept
            if k < n:
                fmu.slave.doStep(currentCommunicationPoint=t, communicationStepSize=steps[k])
    # Leave only once the last reliable samples are acknowledged (at most 2 s), or the other side may miss them.
    ack_deadline = time.monotonic() + 2.0
    writers = [b.writer for b in outboxes] + ([clock] if clock is not None else [])
    acked = all(w.wait_for_acks(duration(seconds=max(0.0, ack_deadline - time.monotonic()))) for w in writers)
    wall = time.perf_counter() - wall0
    late = [b.mapping.topic for b in inboxes if b.late]
    if late:
        print(f"peer.py {name}: joined late on {len(late)} of {len(inboxes)} topics ({', '.join(late)}): their "
              f"first {DEPTH} samples filled the history, earlier ones were dropped (this node's t_k lag)",
              file=sys.stderr)
    print(f"peer.py {name}: {len(times)} points over Cyclone DDS ({'feedthrough' if feedthrough else 'no feedthrough'}"
          f"), published {len(times) * len(writers)} and took {len(times) * len(inboxes)} samples in {wall:.3f} s"
          + ("" if acked else "; not all acknowledged within 2 s"), file=sys.stderr)
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    node = commands.add_parser("node", help="play one unit of a scenario in lockstep (docs/src/ros2-protocol.md)")
    node.add_argument("--fmu", type=Path, required=True)
    node.add_argument("--scenario", type=Path, required=True)
    node.add_argument("--unit", required=True, help="the unit's name in the scenario ([units.NAME])")
    node.add_argument("--bridge", type=Path, required=True)
    node.add_argument("--out", type=Path, required=True, help="CSV: time, then the unit's mapped variables")
    node.add_argument("--stop-time", type=float, help="instead of the scenario's (as fmu-master run --stop-time)")
    node.add_argument("--timeout", type=float, default=1000.0, help="ms to wait for a sample (10 s for the first)")
    node.add_argument("--follow", action="store_true",
                      help="the other side is paced to the wall clock (fmu-master run --realtime) and does not "
                           "wait for this node: take queued samples one per point instead of failing on a second "
                           "unread one, and accept joining late (a full KEEP_LAST history at the first point: "
                           "earlier samples were dropped, and this node's t_k lag the other side's by as many "
                           "points, which Float64 topics cannot tell; stderr says so)")
    node.add_argument("--ready", type=Path, metavar="FILE",
                      help="create FILE once the node's readers and writers exist (for a driver that starts the "
                           "other side only then, e.g. a master paced to the wall clock)")
    node.add_argument("--unicast", action="store_true",
                      help="no multicast: discovery by unicast to 127.0.0.1 (ignored when CYCLONEDDS_URI is set)")
    args = parser.parse_args(argv)
    # Read when the first participant is created, so setting it here is early enough.
    os.environ.setdefault("CYCLONEDDS_URI", cyclone_config(args.unicast))
    try:
        return run_node(args)
    except PeerError as e:
        print(f"peer.py {args.unit}: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
