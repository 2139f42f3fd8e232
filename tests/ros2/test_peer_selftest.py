"""The Cyclone DDS peer (peer.py) against itself and against the in-process master.

The message layout is checked byte for byte against CDR written out by hand; then, inside a private network
namespace (netns.sh), a plant node and a controller node run the paper loop in lockstep over Cyclone DDS, and
every value they exchanged must equal, bit for bit, the in-process `fmu-master run` of the same scenario.

Artefacts: $AUV_FMU_DIR (AuvPlant.fmu, AuvController.fmu; default target/fmu) and $FMU_MASTER (default
target/release/fmu-master). Missing artefacts skip the loop test; a missing cyclonedds, unshare or ip fails it.
$ROS2_SELFTEST_STOP sets the loop's stop time (default 20 s; 180 runs the whole paper loop).
"""

import math
import os
import shlex
import shutil
import struct
import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
NETNS = HERE / "netns.sh"
BRIDGES = REPO / "ros2" / "bridges"
STOP = float(os.environ.get("ROS2_SELFTEST_STOP", "20.0"))


@pytest.fixture(scope="module")
def peer():
    try:
        import cyclonedds  # noqa: F401
    except ImportError as e:
        pytest.fail(f"cyclonedds is not installed ({e}): pip install -r tests/requirements.txt", pytrace=False)
    sys.path.insert(0, str(HERE))
    import peer

    return peer


# --- CDR (XCDR1, little endian), written out by hand ----------------------------------------------------------------

def _align(buf: bytes, n: int) -> bytes:
    return buf + b"\0" * (-len(buf) % n)


def _string(buf: bytes, text: str) -> bytes:
    raw = text.encode() + b"\0"
    return _align(buf, 4) + struct.pack("<I", len(raw)) + raw


def test_messages_are_ros2_cdr(peer):
    names = {peer.Odometry: "nav_msgs::msg::dds_::Odometry_", peer.Float64: "std_msgs::msg::dds_::Float64_",
             peer.Clock: "rosgraph_msgs::msg::dds_::Clock_", peer.Time: "builtin_interfaces::msg::dds_::Time_"}
    for cls, name in names.items():
        assert cls.__idl__.idl_transformed_typename == name

    header = b"\x00\x01\x00\x00"  # CDR_LE
    assert peer.Float64(-1.5).serialize() == header + struct.pack("<d", -1.5)
    assert peer.Clock(peer.stamp(12345 * 0.01)).serialize() == header + struct.pack("<iI", 123, 450_000_000)

    pose = peer.Pose(peer.Point(1.0, 2.0, 3.0), peer.Quaternion(0.1, 0.2, 0.3, 0.4))
    twist = peer.Twist(peer.Vector3(4.0, 5.0, 6.0), peer.Vector3(7.0, 8.0, 9.0))
    cov = [float(i) for i in range(36)]
    msg = peer.Odometry(peer.Header(peer.Time(7, 8), "odom"), "base_link",
                        peer.PoseWithCovariance(pose, cov), peer.TwistWithCovariance(twist, cov[::-1]))
    body = _string(_string(struct.pack("<iI", 7, 8), "odom"), "base_link")
    body = _align(body, 8) + struct.pack("<7d", 1, 2, 3, 0.1, 0.2, 0.3, 0.4) + struct.pack("<36d", *cov)
    body += struct.pack("<6d", 4, 5, 6, 7, 8, 9) + struct.pack("<36d", *cov[::-1])
    assert msg.serialize() == header + body
    assert peer.Odometry.deserialize(header + body) == msg


def test_stamps_round_to_the_nanosecond(peer):
    assert peer.stamp(0.0) == peer.Time(0, 0)
    assert peer.stamp(12345 * 0.01) == peer.Time(123, 450_000_000)
    assert peer.stamp(2.5e-9) == peer.Time(0, 3)  # halves away from zero, as Rust's f64::round
    for bad in (-1.0, 3e9):
        with pytest.raises(peer.PeerError):
            peer.stamp(bad)


def test_frames(peer):
    # Heading north, level, at 1 m depth: ENU yaw +90° (a quarter turn about z), 1 m below the odom origin.
    pose = peer.pose_from_eta([10.0, 20.0, 1.0, 0.0, 0.0, 0.0])
    assert (pose.position.x, pose.position.y, pose.position.z) == (20.0, 10.0, -1.0)
    q = pose.orientation
    sign = math.copysign(1.0, q.w)
    assert [sign * c for c in (q.x, q.y, q.z, q.w)] == pytest.approx([0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)])
    # Surge forward, sway to starboard, heave down, roll/pitch/yaw rates: FLU flips y and z.
    twist = peer.twist_from_nu([1.0, 2.0, 3.0, 0.1, 0.2, 0.3])
    assert (twist.linear.x, twist.linear.y, twist.linear.z) == (1.0, -2.0, -3.0)
    assert (twist.angular.x, twist.angular.y, twist.angular.z) == (0.1, -0.2, -0.3)
    for eta in ([1.0, -2.0, 3.0, 0.3, -0.4, 2.5], [0.0, 0.0, 0.0, -3.0, 1.2, -0.1]):
        assert peer.eta_from_pose(peer.pose_from_eta(eta)) == pytest.approx(eta, abs=1e-12)
        nu = [e * 0.5 for e in eta]
        assert peer.nu_from_twist(peer.twist_from_nu(nu)) == nu


# --- The paper loop over Cyclone DDS --------------------------------------------------------------------------------

def _artefacts() -> tuple[Path, Path, Path]:
    fmu_dir = Path(os.environ.get("AUV_FMU_DIR", REPO / "target" / "fmu"))
    master = Path(os.environ.get("FMU_MASTER", REPO / "target" / "release" / "fmu-master"))
    plant, controller = fmu_dir / "AuvPlant.fmu", fmu_dir / "AuvController.fmu"
    missing = [str(p) for p in (plant, controller, master) if not p.is_file()]
    if missing:
        pytest.skip("artefacts missing (set AUV_FMU_DIR / FMU_MASTER, or build them: "
                    "cargo run --release -p packaging; cargo build --release -p fmu-master): " + ", ".join(missing))
    return plant, controller, master


def _read_csv(path: Path) -> dict[str, list[float]]:
    lines = path.read_text().splitlines()
    columns = lines[0].split(",")
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    return {c: [r[j] for r in rows] for j, c in enumerate(columns)}


def test_paper_loop_over_cyclone_is_bit_identical(peer, tmp_path):
    for tool in ("unshare", "ip"):
        if shutil.which(tool) is None:
            pytest.fail(f"`{tool}` not found: netns.sh needs util-linux unshare and iproute2 ip", pytrace=False)
    plant_fmu, controller_fmu, master = _artefacts()

    # The paper scenario with its FMUs at the artefacts' paths, shared by the master and both nodes.
    text = (REPO / "scenarios" / "paper-abstsmc.toml").read_text()
    for fmu in (plant_fmu, controller_fmu):
        assert f'"../target/fmu/{fmu.name}"' in text, f"paper-abstsmc.toml no longer names ../target/fmu/{fmu.name}"
        text = text.replace(f'"../target/fmu/{fmu.name}"', f'"{fmu}"')
    scenario = tmp_path / "paper-abstsmc.toml"
    scenario.write_text(text)

    proc = subprocess.run([str(master), "run", str(scenario), "--out", str(tmp_path / "master"),
                           "--stop-time", repr(STOP)], capture_output=True, text=True)
    assert proc.returncode == 0, f"fmu-master run failed:\n{proc.stderr}"
    reference = _read_csv(tmp_path / "master" / "results.csv")

    def node(unit: str, fmu: Path, bridge: str) -> str:
        cmd = [sys.executable, str(HERE / "peer.py"), "node", "--fmu", str(fmu), "--scenario", str(scenario),
               "--unit", unit, "--bridge", str(BRIDGES / bridge), "--out", str(tmp_path / f"{unit}.csv"),
               "--stop-time", repr(STOP)]
        return f"{shlex.join(cmd)} 2> {tmp_path / unit}.log"

    # Both nodes in one fresh namespace; each one's exit status is kept.
    script = (f"{node('plant', plant_fmu, 'plant.toml')} & p=$!; "
              f"{node('controller', controller_fmu, 'controller-state.toml')} & c=$!; "
              "wait $p; rp=$?; wait $c; rc=$?; echo plant=$rp controller=$rc")
    env = {k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"}  # peer.py's own configuration
    t0 = time.perf_counter()
    proc = subprocess.run([str(NETNS), "sh", "-c", script], capture_output=True, text=True, env=env,
                          timeout=120 + 10 * STOP)
    wall = time.perf_counter() - t0
    logs = "\n".join(f"--- {u}.log\n" + (tmp_path / f"{u}.log").read_text() for u in ("plant", "controller")
                     if (tmp_path / f"{u}.log").is_file())
    assert proc.returncode == 0 and proc.stdout.strip() == "plant=0 controller=0", \
        f"netns.sh exited {proc.returncode}: {proc.stdout}{proc.stderr}\n{logs}"

    plant, controller = _read_csv(tmp_path / "plant.csv"), _read_csv(tmp_path / "controller.csv")
    points = len(reference["time"])
    checks = {"time": (reference["time"], [plant["time"], controller["time"]])}
    for family, n, source in (("eta", 6, "plant"), ("nu", 6, "plant"), ("thruster_cmd", 8, "controller")):
        for i in range(1, n + 1):
            name = f"{family}[{i}]"
            checks[f"{source}.{name}"] = (reference[f"{source}.{name}"],
                                         [plant[f"plant.{name}"], controller[f"controller.{name}"]])
    for column, (want, gots) in checks.items():
        for got in gots:
            assert len(got) == points, f"{column}: {len(got)} rows, the master recorded {points}"
            bad = next((k for k, (a, b) in enumerate(zip(got, want)) if a != b), None)
            assert bad is None, f"{column} at t = {reference['time'][bad]!r}: {got[bad]!r} != {want[bad]!r}"

    bridges = [peer.load_bridge(BRIDGES / name) for name in ("plant.toml", "controller-state.toml")]
    samples = points * sum(len(b.publish) + b.clock for b in bridges)  # published, /clock included
    line = (f"ros2 peer (Cyclone DDS, netns): paper loop to {STOP:g} s, {points} points, {samples} samples, "
            f"bit-identical to fmu-master run; wall {wall:.1f} s")
    print(line)
    report = REPO / "target" / "fmpy-tests" / "report.txt"
    if report.parent.is_dir():
        with open(report, "a") as f:
            f.write(line + "\n")
