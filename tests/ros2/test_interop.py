"""fmu-master's ROS 2 side (Rust: ros2-client on RustDDS) against a DDS we did not write: the Cyclone DDS peer
(peer.py, an FMU through fmpy as a ROS 2 node), every run inside a private network namespace (netns.sh).

(a) `fmu-master serve AuvPlant.fmu --ros2` (the plant a ROS 2 node, shipped bridge ros2/bridges/plant.toml) with
    the peer playing the controller; (b) `fmu-master run` of scenarios/ros2/paper-abstsmc-controller-node.toml,
    whose `[units.controller.ros2]` reaches the peer. Over the lossless Float64 state topics both give the bits of
    the in-process `fmu-master run scenarios/paper-abstsmc.toml` on every row of the full paper loop (180 s); over
    the odometry (nav_msgs/Odometry, ENU/FLU, a quaternion) the loop is not bit-identical but tracks the same.
    A real-time master (`run --realtime`, `mode = "realtime"`) runs against the peer; a node that goes away and
    an odometry stamped off the grid end the run with errors that name topic and times.

Tracking (every loop here, from its own data): the served or in-process plant's position against the paper's
spiral, re-derived below from design.md §4 / auv/src/reference.rs with the parameters the AuvController FMU
declares (modelDescription.xml start values, overridden by the scenario's controller parameters, if any):
x_d = x_d0 + U_d (1 - cos psi_d), y_d = y_d0 + U_d sin psi_d, z_d = z_d0 + w_d t, psi_d = psi_d0 + s r_d t
(s = +1 for spiral_mapping = reflect_z, -1 for rotate_x). The bound is BOUND_M = 0.15 m on |p - p_d| for
t >= TRANSIENT_S = 2 s:
- the transient: eta_d(0) = (0, 0, 0.2) m against the plant starting at rest at 0 is a 0.20 m error at t = 0;
  in-process it is 0.048 m at 1 s and 0.020 m at 2 s;
- after it, the in-process ABSTSMC loop's worst is 0.090 m over [2, 165] s (per axis 0.088, 0.083 and under
  0.002 m) and 0.050 m over [165, 180] s. The paper's ABSTSMC figures are of that order: MIAE over [0, 165] s
  0.012 / 0.015 / 0.056 m (Table II), steady-state MaxAE over [165, 180] s 0.012 / 0.005 / 0.028 m
  (Table III, norm 0.031 m); its Table I (MaxAE over [0, 165] s) is not legible in our copy;
- 0.15 m is 1.7x our in-process worst, below the initial offset, and small against the 4 m radius; a
  reference 0.2 s (20 points) off is itself 0.16 m away along the path (U_d r_d = 0.8 m/s).

Artefacts come from the suite's fixtures (conftest.py): the FMUs (`fmu_paths`) and the release master
(`master_bin`, target/release/fmu-master). Needs root (or CAP_SYS_ADMIN) for the namespace, util-linux
unshare, iproute2 ip, coreutils timeout, and cyclonedds in the Python running pytest (tests/requirements.txt).
Every process runs under `timeout`, and every netns.sh invocation has its own deadline: a hang fails.
"""

from __future__ import annotations

import bisect
import math
import os
import re
import shlex
import shutil
import signal
import struct
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
NETNS = HERE / "netns.sh"
BRIDGES = REPO / "ros2" / "bridges"
SCENARIOS = REPO / "scenarios"

STOP = 180.0  # the paper loop, s
REALTIME_STOP = 10.0  # wall-clock speed
BOUND_M = 0.15  # |p - p_d| after the transient (module docstring)
TRANSIENT_S = 2.0
THRUSTERS = [f"/model/bluerov2_heavy/joint/thruster{i}_joint/cmd_thrust" for i in range(1, 9)]
ETA = [f"eta[{i}]" for i in range(1, 7)]
NU = [f"nu[{i}]" for i in range(1, 7)]
CMD = [f"thruster_cmd[{i}]" for i in range(1, 9)]


# --- fixtures --------------------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def peer():
    """peer.py as a module (its grid, its bridge reader), once cyclonedds and the namespace tools are there."""
    try:
        import cyclonedds  # noqa: F401
    except ImportError as e:
        pytest.fail(f"cyclonedds is not installed in {sys.executable} ({e}): pip install -r tests/requirements.txt",
                    pytrace=False)
    for tool in ("unshare", "ip", "timeout"):
        if shutil.which(tool) is None:
            pytest.fail(f"`{tool}` not found: netns.sh and the drivers need util-linux unshare, iproute2 ip and "
                        "coreutils timeout", pytrace=False)
    sys.path.insert(0, str(HERE))
    import peer as module

    return module


@pytest.fixture(scope="module")
def master(master_bin) -> Path:
    return master_bin


@pytest.fixture(scope="module")
def fmus(fmu_paths) -> dict[str, Path]:
    return {"plant": fmu_paths["AuvPlant"], "controller": fmu_paths["AuvController"]}


def _with_absolute_paths(source: Path, replacements: dict[str, Path], target: Path, extra=None) -> Path:
    """A copy of a scenario with its relative paths made absolute (it is read from tmp, not from scenarios/)."""
    text = source.read_text()
    for relative, absolute in replacements.items():
        quoted = f'"{relative}"'
        assert quoted in text, f"{source.name} no longer names {quoted}"
        text = text.replace(quoted, f'"{absolute}"')
    if extra is not None:
        text = extra(text)
    target.write_text(text)
    return target


@pytest.fixture(scope="module")
def paper_scenario(fmus, tmp_path_factory) -> Path:
    """scenarios/paper-abstsmc.toml with the fixtures' FMUs: the in-process loop, the served plant's and the
    peer's settings and times."""
    return _with_absolute_paths(SCENARIOS / "paper-abstsmc.toml",
                                {"../target/fmu/AuvPlant.fmu": fmus["plant"],
                                 "../target/fmu/AuvController.fmu": fmus["controller"]},
                                tmp_path_factory.mktemp("scenario") / "paper-abstsmc.toml")


@pytest.fixture(scope="module")
def node_scenario(fmus, tmp_path_factory) -> Path:
    """scenarios/ros2/paper-abstsmc-controller-node.toml with absolute paths (the controller a ROS 2 node)."""
    return _with_absolute_paths(SCENARIOS / "ros2" / "paper-abstsmc-controller-node.toml",
                                {"../../target/fmu/AuvPlant.fmu": fmus["plant"],
                                 "../../ros2/bridges/controller-state.toml": BRIDGES / "controller-state.toml"},
                                tmp_path_factory.mktemp("node-scenario") / "paper-abstsmc-controller-node.toml")


@pytest.fixture(scope="module")
def reference(master, paper_scenario, tmp_path_factory) -> dict[str, list[float]]:
    """The in-process run of the paper loop to STOP: the bits every lockstep run must give."""
    out = tmp_path_factory.mktemp("in-process")
    proc = subprocess.run([str(master), "run", str(paper_scenario), "--stop-time", repr(STOP), "--out", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, f"fmu-master run {paper_scenario} failed:\n{proc.stderr}"
    return _read_csv(out / "results.csv")


@pytest.fixture(scope="module")
def eta_d(fmus, paper_scenario):
    """The reference position p_d(t) of the controller in paper_scenario (module docstring), in Python."""
    import fmpy

    md = fmpy.read_model_description(str(fmus["controller"]))
    variables = {v.name: v for v in md.modelVariables}
    with open(paper_scenario, "rb") as f:
        settings = tomllib.load(f)["units"]["controller"].get("parameters", {})

    def setting(name: str):
        if name in settings:
            return settings[name]
        v = variables[name]
        assert v.causality == "parameter", f"{name} is {v.causality}"
        if v.type == "Enumeration":  # by item value (the scenario may name the item instead)
            return int(v.start)
        return float(v.start)

    def item(name: str) -> str:
        value = setting(name)
        items = {int(i.value): i.name for i in variables[name].declaredType.items}
        return value if isinstance(value, str) else items[int(value)]

    assert item("trajectory") == "spiral", "the paper loop's controller must fly the spiral"
    sign = {"reflect_z": 1.0, "rotate_x": -1.0}[item("spiral_mapping")]
    u_d, w_d, r_d = (float(setting(n)) for n in ("U_d", "w_d", "r_d"))
    eta0 = settings.get("eta_d0") or [float(setting(f"eta_d0[{i}]")) for i in range(1, 7)]
    x0, y0, z0, psi0 = float(eta0[0]), float(eta0[1]), float(eta0[2]), float(eta0[5])

    def at(t: float) -> tuple[float, float, float]:
        psi = psi0 + sign * r_d * t
        return x0 + u_d * (1.0 - math.cos(psi)), y0 + u_d * math.sin(psi), z0 + w_d * t

    at.parameters = dict(U_d=u_d, w_d=w_d, r_d=r_d, eta_d0=list(eta0), spiral_mapping=item("spiral_mapping"))
    return at


# --- helpers ---------------------------------------------------------------------------------------------------------

def _read_csv(path: Path) -> dict[str, list[float]]:
    lines = path.read_text().splitlines()
    assert lines, f"{path} is empty"
    columns = lines[0].split(",")
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    for n, row in enumerate(rows):
        assert len(row) == len(columns), f"{path} row {n + 1}: {len(row)} cells for {len(columns)} columns"
    return {c: [r[j] for r in rows] for j, c in enumerate(columns)}


def _bits(x: float) -> int:
    return struct.unpack("<q", struct.pack("<d", x))[0]


def _assert_same_bits(got: dict, want: dict, columns: dict[str, str], what: str, rows: int | None = None) -> None:
    """got[g] == want[w] bit for bit, every row (the first `rows` of want when given), for every g -> w."""
    n = len(want["time"]) if rows is None else rows
    for g, w in columns.items():
        assert g in got, f"{what}: no column {g!r} (has {sorted(got)})"
        assert len(got[g]) == n, f"{what}: {g} has {len(got[g])} rows, expected {n}"
        bad = next((k for k in range(n) if _bits(got[g][k]) != _bits(want[w][k])), None)
        assert bad is None, (f"{what}: {g} at t = {want['time'][bad]!r}: {got[g][bad]!r} != in-process {w} "
                             f"{want[w][bad]!r} (row {bad})")


def _tracking(times: list[float], eta: dict[str, list[float]], eta_d, prefix: str = "") -> tuple[float, float]:
    """max |p - p_d| over t >= TRANSIENT_S, and the time it occurs."""
    worst, when = -1.0, None
    for k, t in enumerate(times):
        if t < TRANSIENT_S:
            continue
        p = (eta[f"{prefix}eta[1]"][k], eta[f"{prefix}eta[2]"][k], eta[f"{prefix}eta[3]"][k])
        e = math.dist(p, eta_d(t))
        if e > worst:
            worst, when = e, t
    assert when is not None, "no rows after the transient"
    return worst, when


def _assert_tracks(times, eta, eta_d, what: str, prefix: str = "") -> float:
    worst, when = _tracking(times, eta, eta_d, prefix)
    assert worst < BOUND_M, (f"{what}: |p - p_d| = {worst:.4f} m at t = {when} s, over the bound {BOUND_M} m "
                             f"(t >= {TRANSIENT_S} s; spiral {eta_d.parameters})")
    return worst


class Driver:
    """One shell script run by one netns.sh invocation: processes started in the background, each under
    `timeout`, stdout and stderr to files (no pipe to block on), exit statuses echoed as NAME=STATUS."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        self.lines = ["set -u", f"cd {shlex.quote(str(REPO))}"]
        self.names: list[str] = []

    def start(self, name: str, argv: list, seconds: float) -> None:
        cmd = shlex.join(str(a) for a in argv)
        self.lines.append(f"timeout -k 5 {seconds:.0f} {cmd} > {self.tmp}/{name}.out 2> {self.tmp}/{name}.log & "
                          f"pid_{name}=$!")
        self.names.append(name)

    def wait_for_file(self, path: Path, seconds: float) -> None:
        self.lines.append(f"i=0; while [ ! -e {shlex.quote(str(path))} ] && [ $i -lt {int(seconds * 10)} ]; "
                          "do sleep 0.1; i=$((i+1)); done")

    def run(self, seconds: float) -> tuple[dict[str, int], float]:
        for name in self.names:
            self.lines.append(f"wait $pid_{name}; echo {name}=$?")
        script = self.tmp / "driver.sh"
        script.write_text("\n".join(self.lines) + "\n")
        env = {k: v for k, v in os.environ.items() if k != "CYCLONEDDS_URI"}  # peer.py's own configuration
        out = self.tmp / "driver.out"
        t0 = time.perf_counter()
        with open(out, "w") as f:
            proc = subprocess.Popen([str(NETNS), "sh", str(script)], stdout=f, stderr=subprocess.STDOUT, env=env,
                                    start_new_session=True)
            try:
                proc.wait(timeout=seconds)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
                pytest.fail(f"netns.sh did not finish within {seconds:.0f} s:\n{self.logs()}", pytrace=False)
        wall = time.perf_counter() - t0
        text = out.read_text()
        assert proc.returncode == 0, f"netns.sh exited {proc.returncode}:\n{text}\n{self.logs()}"
        status = {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)=(\d+)$", text, re.M)}
        assert sorted(status) == sorted(self.names), f"driver output:\n{text}\n{self.logs()}"
        return status, wall

    def log(self, name: str) -> str:
        path = self.tmp / f"{name}.log"
        return path.read_text() if path.is_file() else ""

    def logs(self) -> str:
        return "\n".join(f"--- {n}.log\n{self.log(n)}" for n in self.names)


def _peer_argv(fmu: Path, scenario: Path, bridge: str, out: Path, stop: float, *extra) -> list:
    return [sys.executable, HERE / "peer.py", "node", "--fmu", fmu, "--scenario", scenario, "--unit", "controller",
            "--bridge", BRIDGES / bridge, "--stop-time", repr(stop), "--timeout", "2000", "--out", out, *extra]


def _report(work_dir: Path, line: str) -> None:
    print(line)
    with open(work_dir / "report.txt", "a") as f:
        f.write(line + "\n")


def _peer_columns() -> dict[str, str]:
    """The peer's CSV (controller.eta…, controller.nu…, controller.thruster_cmd…) against the in-process run."""
    columns = {"time": "time"}
    columns.update({f"controller.{v}": f"plant.{v}" for v in ETA + NU})
    columns.update({f"controller.{v}": f"controller.{v}" for v in CMD})
    return columns


def _served_plant_columns() -> dict[str, str]:
    """The served plant's results.csv (time, its inputs, its outputs, unprefixed) against the in-process run."""
    columns = {"time": "time"}
    columns.update({v: f"controller.{v}" for v in CMD})
    columns.update({v: f"plant.{v}" for v in ETA + NU})
    return columns


# --- 1. (a) the served plant and the Cyclone controller ------------------------------------------------------------

def test_served_plant_and_cyclone_controller_give_the_in_process_bits(peer, master, fmus, paper_scenario, reference,
                                                                     eta_d, work_dir, tmp_path):
    """(a) `serve AuvPlant.fmu --ros2` (ros2/bridges/plant.toml) with the peer on controller-state.toml, 180 s:
    what both sides recorded equals the in-process run bit for bit, every row, and the plant tracks the spiral."""
    d = Driver(tmp_path)
    d.start("plant", [master, "serve", fmus["plant"], "--ros2", "--scenario", paper_scenario, "--unit", "plant",
                      "--stop-time", repr(STOP), "--out", tmp_path / "plant"], 900)
    d.start("peer", _peer_argv(fmus["controller"], paper_scenario, "controller-state.toml", tmp_path / "peer.csv",
                               STOP), 900)
    status, wall = d.run(960)
    assert status == {"plant": 0, "peer": 0}, f"exit statuses {status}\n{d.logs()}"

    plant = _read_csv(tmp_path / "plant" / "results.csv")
    assert set(plant) == set(_served_plant_columns()), f"served plant's columns: {sorted(plant)}"
    _assert_same_bits(plant, reference, _served_plant_columns(), "served plant (results.csv)")
    controller = _read_csv(tmp_path / "peer.csv")
    _assert_same_bits(controller, reference, _peer_columns(), "Cyclone controller (peer.csv)")
    worst = _assert_tracks(plant["time"], plant, eta_d, "served plant")
    _report(work_dir, f"ros2 interop (a) serve --ros2 plant + Cyclone controller, {STOP:g} s: "
                      f"{len(plant['time'])} rows bit-identical to in-process; max |p - p_d| (t >= {TRANSIENT_S:g} s) "
                      f"{worst:.4f} m; wall {wall:.1f} s")


# --- 2. (b) fmu-master drives the Cyclone controller through [units.controller.ros2] --------------------------------

def test_master_with_a_cyclone_controller_unit_gives_the_in_process_bits(peer, master, fmus, paper_scenario,
                                                                        node_scenario, reference, eta_d, work_dir,
                                                                        tmp_path):
    """(b) `run paper-abstsmc-controller-node.toml` (the controller a `[units.controller.ros2]`) with the peer,
    180 s: every recorded column (controller.* from the node's side too) and the peer's CSV equal the in-process
    run bit for bit, and the loop tracks the spiral."""
    d = Driver(tmp_path)
    d.start("master", [master, "run", node_scenario, "--stop-time", repr(STOP), "--out", tmp_path / "master"], 900)
    d.start("peer", _peer_argv(fmus["controller"], paper_scenario, "controller-state.toml", tmp_path / "peer.csv",
                               STOP), 900)
    status, wall = d.run(960)
    assert status == {"master": 0, "peer": 0}, f"exit statuses {status}\n{d.logs()}"

    results = _read_csv(tmp_path / "master" / "results.csv")
    missing = [c for c in results if c not in reference]
    assert not missing, f"results.csv columns the in-process run does not have: {missing}"
    assert any(c.startswith("controller.") for c in results), "no controller.* column recorded"
    _assert_same_bits(results, reference, {c: c for c in results}, "fmu-master run with a ROS 2 unit (results.csv)")
    _assert_same_bits(_read_csv(tmp_path / "peer.csv"), reference, _peer_columns(), "Cyclone controller (peer.csv)")
    link = re.search(r"^link `controller` \(ROS 2 node `auv_controller`, Lockstep\): (\d+) samples published, "
                     r"(\d+) received, (\d+) held", d.log("master"), re.M)
    points = len(results["time"])
    assert link, f"no link line in the master's stderr:\n{d.log('master')}"
    assert tuple(map(int, link.groups())) == (12 * points, 8 * points, 0), link[0]
    worst = _assert_tracks(results["time"], results, eta_d, "run with a ROS 2 controller", prefix="plant.")
    _report(work_dir, f"ros2 interop (b) run + [units.controller.ros2] Cyclone node, {STOP:g} s: "
                      f"{points} rows x {len(results) - 1} columns bit-identical to in-process; "
                      f"max |p - p_d| (t >= {TRANSIENT_S:g} s) {worst:.4f} m; wall {wall:.1f} s")


# --- 3. (b) in real time ---------------------------------------------------------------------------------------------

def test_realtime_master_with_a_cyclone_controller_unit(peer, master, fmus, paper_scenario, node_scenario, eta_d,
                                                        work_dir, tmp_path):
    """(b) paced: `run --realtime` with `mode = "realtime"` in [units.controller.ros2], REALTIME_STOP s of wall
    clock, against the peer answering every sample (--follow). The run completes; stderr has the lateness report
    (for every communication point) and the link line; the loop tracks the spiral. No timing is asserted.

    The master does not wait for the node to match before its clock starts, and RustDDS matched Cyclone
    ~100 ms after the start here (10 points at h = 10 ms: the KEEP_LAST 10 history of the first samples is
    already full, t_0 and later ones dropped). So the peer starts first (--ready), takes its samples as they
    come (--follow), and stops half a second before the master, which holds its last commands (under the 1 s
    timeout) to the end. Every sample the peer took must be the master's recorded state at t_(k+s) for one
    slip s across all 12 topics (none lost or reordered after the join), and every thruster command the master
    recorded is zero (before the first answer) or one the peer published on that topic, in order."""
    scenario = _with_absolute_paths(
        SCENARIOS / "ros2" / "paper-abstsmc-controller-node.toml",
        {"../../target/fmu/AuvPlant.fmu": fmus["plant"],
         "../../ros2/bridges/controller-state.toml": BRIDGES / "controller-state.toml"},
        tmp_path / "realtime.toml",
        extra=lambda text: _add_to_table(text, "[units.controller.ros2]", 'mode = "realtime"'))
    margin = 0.5  # s: the peer's run is shorter by this; the largest slip it can take is margin / h points
    ready = tmp_path / "peer.ready"
    d = Driver(tmp_path)
    d.start("peer", _peer_argv(fmus["controller"], paper_scenario, "controller-state.toml", tmp_path / "peer.csv",
                               REALTIME_STOP - margin, "--follow", "--ready", ready), 120)
    d.wait_for_file(ready, 60)
    d.start("master", [master, "run", scenario, "--realtime", "--stop-time", repr(REALTIME_STOP),
                       "--out", tmp_path / "master"], 120)
    status, wall = d.run(180)
    assert status == {"peer": 0, "master": 0}, f"exit statuses {status}\n{d.logs()}"

    log = d.log("master")
    results = _read_csv(tmp_path / "master" / "results.csv")
    times, _ = peer.communication_points(0.0, REALTIME_STOP, 0.01)
    points = len(times)
    assert results["time"] == times, "the real-time run's rows are not the grid's points"
    pacing = re.search(r"^real time: (\d+) communication points, lateness mean (\S+) µs, p99 (\S+) µs, "
                       r"max (\S+) µs; (\d+) deadline miss(?:es)?$", log, re.M)
    assert pacing, f"no lateness report in the master's stderr:\n{log}"
    assert int(pacing[1]) == points, f"{pacing[0]!r}: {points} points were run"
    link = re.search(r"^link `controller` \(ROS 2 node `auv_controller`, Realtime\): (\d+) samples published, "
                     r"(\d+) received, (\d+) held \(no new sample by the deadline\)$", log, re.M)
    assert link, f"no link line for the real-time unit in the master's stderr:\n{log}"
    published, received, held = map(int, link.groups())

    taken = _read_csv(tmp_path / "peer.csv")
    answered = len(taken["time"])
    assert published == 12 * points, f"{link[0]!r}: the unit publishes 12 values at each of {points} points"
    assert 0 < received <= 8 * answered, f"{link[0]!r}: the peer published {8 * answered} samples"

    # Which master point each sample the peer took is for: one slip for every topic and row.
    slips = set(range(points - answered + 1))
    for v in ETA + NU:
        got, want = [_bits(x) for x in taken[f"controller.{v}"]], [_bits(x) for x in results[f"plant.{v}"]]
        fits = {s for s in slips if want[s:s + answered] == got}
        assert fits, f"{v}: the peer's samples are not a run of the master's recorded values (slips {sorted(slips)})"
        slips = fits
    slip = min(slips)
    # The commands the plant got, topic by topic (the newest sample of each: one thruster's may be an answer
    # newer than another's when a point falls between the peer's publishes): zero until the topic's first
    # answer, then the peer's answers on it in the order it sent them.
    for c in CMD:
        sent: dict[int, list[int]] = {}
        for k, x in enumerate(taken[f"controller.{c}"]):
            sent.setdefault(_bits(x), []).append(k)
        last = -1
        for k, x in enumerate(results[f"controller.{c}"]):
            if last < 0 and _bits(x) == 0:
                continue
            assert _bits(x) in sent, f"{c} at t = {times[k]}: {x!r}, a value the peer never sent"
            i = bisect.bisect_left(sent[_bits(x)], last)
            assert i < len(sent[_bits(x)]), f"{c} at t = {times[k]}: an older answer after a newer one"
            last = sent[_bits(x)][i]
    worst = _assert_tracks(results["time"], results, eta_d, "real-time run", prefix="plant.")
    _report(work_dir, f"ros2 interop (b, real time) {REALTIME_STOP:g} s: {pacing[0]}; {link[0]}; peer joined "
                      f"{slip} points late, answered {answered}; max |p - p_d| (t >= {TRANSIENT_S:g} s) "
                      f"{worst:.4f} m; wall {wall:.1f} s")


def _add_to_table(text: str, header: str, line: str) -> str:
    assert text.count(header + "\n") == 1, f"the scenario has no single {header}"
    return text.replace(header + "\n", f"{header}\n{line}\n")


# --- 4. the odometry path --------------------------------------------------------------------------------------------

def test_odometry_path_tracks_the_spiral(peer, master, fmus, paper_scenario, reference, eta_d, work_dir, tmp_path):
    """(a) with the peer on ros2/bridges/controller.toml: the state crosses as nav_msgs/Odometry (ENU/FLU, the
    attitude as a quaternion), 180 s. Position and velocities cross exactly (swaps and sign flips); the Euler
    angles come back rounded and psi wrapped to (-pi, pi], so the loop is not bit-identical to in-process but
    tracks the spiral within the bound.

    Measured (release master, 180 s; lockstep, so the same on every run): max |delta| against the in-process
    run of the thruster commands 6.65e-9 N and of eta 1.87e-14 (m, rad); the Euler angles the peer got are
    within 3.6e-15 rad of the plant's (modulo 2 pi); max |p - p_d| for t >= 2 s 0.0902 m, as in-process."""
    d = Driver(tmp_path)
    d.start("plant", [master, "serve", fmus["plant"], "--ros2", "--scenario", paper_scenario, "--unit", "plant",
                      "--stop-time", repr(STOP), "--out", tmp_path / "plant"], 900)
    d.start("peer", _peer_argv(fmus["controller"], paper_scenario, "controller.toml", tmp_path / "peer.csv", STOP),
            900)
    status, wall = d.run(960)
    assert status == {"plant": 0, "peer": 0}, f"exit statuses {status}\n{d.logs()}"

    plant = _read_csv(tmp_path / "plant" / "results.csv")
    taken = _read_csv(tmp_path / "peer.csv")
    n = len(reference["time"])
    assert len(plant["time"]) == n and len(taken["time"]) == n, "rows"
    assert plant["time"] == reference["time"] and taken["time"] == reference["time"], "the grid"
    # What crossed: the peer's inputs against what the plant published at the same point.
    exact = ETA[:3] + NU
    _assert_same_bits({f"controller.{v}": taken[f"controller.{v}"] for v in exact}, plant,
                      {f"controller.{v}": v for v in exact}, "odometry position and twist (peer vs served plant)")
    angle_error = 0.0
    for v in ETA[3:]:
        for got, sent in zip(taken[f"controller.{v}"], plant[v]):
            assert -math.pi < got <= math.pi, f"{v} = {got} came back outside (-pi, pi]"
            angle_error = max(angle_error, abs(math.remainder(got - sent, 2 * math.pi)))
    assert angle_error < 1e-9, f"Euler angles through the quaternion: off by {angle_error}"
    assert max(plant["eta[6]"]) > math.pi, "psi never left (-pi, pi]: the wrap was not exercised"
    # The plant's commands are the peer's answers (Float64: exact).
    _assert_same_bits({v: plant[v] for v in CMD}, {"time": taken["time"], **{v: taken[f"controller.{v}"] for v in CMD}},
                      {v: v for v in CMD}, "thruster commands (served plant vs peer)")

    d_cmd = max(abs(a - b) for v in CMD for a, b in zip(plant[v], reference[f"controller.{v}"]))
    d_eta = max(abs(a - b) for v in ETA for a, b in zip(plant[v], reference[f"plant.{v}"]))
    assert d_cmd > 0.0 or d_eta > 0.0, "bit-identical through the quaternion: is the odometry path really used?"
    worst = _assert_tracks(plant["time"], plant, eta_d, "odometry loop")
    _report(work_dir, f"ros2 interop odometry path (controller.toml), {STOP:g} s: max |d thruster_cmd| {d_cmd:.3g} N, "
                      f"max |d eta| {d_eta:.3g} vs in-process; Euler angles through the quaternion within "
                      f"{angle_error:.2g} rad; max |p - p_d| (t >= {TRANSIENT_S:g} s) {worst:.4f} m; wall {wall:.1f} s")


# --- 5. errors -------------------------------------------------------------------------------------------------------

def test_a_node_that_disappears_ends_the_run_naming_topic_and_time(peer, master, fmus, paper_scenario, node_scenario,
                                                                   reference, work_dir, tmp_path):
    """(b) with the peer stopping at 2 s while the master runs 5 s: the master exits non-zero with an error that
    names the unit, a thruster topic and t_201 (the first point the node did not answer); results.csv keeps the
    rows t = 0 … 2.00, equal to the in-process run."""
    d = Driver(tmp_path)
    d.start("master", [master, "run", node_scenario, "--stop-time", "5", "--out", tmp_path / "master"], 120)
    d.start("peer", _peer_argv(fmus["controller"], paper_scenario, "controller-state.toml", tmp_path / "peer.csv",
                               2.0), 120)
    status, wall = d.run(180)
    log = d.log("master")
    assert status["peer"] == 0, f"the peer's 2 s run failed:\n{d.log('peer')}"
    assert status["master"] not in (0, 124, 137), f"the master exited {status['master']}:\n{log}"
    times, _ = peer.communication_points(0.0, 5.0, 0.01)
    error = re.search(r"ROS 2 unit `controller` \(node `auv_controller`\): topic `([^`]+)`: no sample for t = (\S+) s "
                      r"within \S+$", log, re.M)
    assert error, f"no error naming the unit, the topic and the time:\n{log}"
    assert error[1] in THRUSTERS, f"{error[0]!r}: not one of the node's topics"
    assert float(error[2]) == times[201], f"{error[0]!r}: expected t = {times[201]!r} (after the node's last, 2.00)"
    assert "rows up to the failure are kept" in log, log

    results = _read_csv(tmp_path / "master" / "results.csv")
    rows = len(results["time"])
    assert 201 <= rows <= 202, f"{rows} rows kept; expected those for t = 0 … 2.00 (201) and no later than 2.01"
    assert results["time"] == times[:rows]
    _assert_same_bits(results, reference, {c: c for c in results}, "rows kept", rows=rows)
    _report(work_dir, f"ros2 interop: a node gone at 2 s ends the run (exit {status['master']}): {error[0]}; "
                      f"{rows} rows kept; wall {wall:.1f} s")


def test_an_out_of_step_stamp_is_refused_by_the_peer(peer, master, fmus, paper_scenario, work_dir, tmp_path):
    """The served plant on a grid shifted by 5 ms (--start-time 0.005) against the peer on controller.toml
    (stamped odometry): the peer exits non-zero naming /auv/odom, the stamp 0.005 s and t_0 = 0 s; the plant,
    never answered, ends on its first timeout naming a thruster topic."""
    d = Driver(tmp_path)
    d.start("plant", [master, "serve", fmus["plant"], "--ros2", "--scenario", paper_scenario, "--unit", "plant",
                      "--start-time", "0.005", "--stop-time", "2", "--first-timeout", "3000",
                      "--out", tmp_path / "plant"], 60)
    d.start("peer", _peer_argv(fmus["controller"], paper_scenario, "controller.toml", tmp_path / "peer.csv", 2.0), 60)
    status, wall = d.run(120)
    log = d.log("peer")
    assert status["peer"] == 1, f"the peer exited {status['peer']}:\n{log}"
    error = re.search(r"error: (\S+): stamp (\d+\.\d{9}) s at t_0 = (\S+) s \(expected (\d+\.\d{9})\)", log)
    assert error, f"no stamp error in the peer's stderr:\n{log}"
    assert error[1] == "/auv/odom" and error[2] == "0.005000000", error[0]
    assert float(error[3]) == 0.0 and error[4] == "0.000000000", error[0]
    plant_log = d.log("plant")
    assert status["plant"] not in (0, 124, 137), f"the plant exited {status['plant']}:\n{plant_log}"
    plant_error = re.search(r"topic `([^`]+)`: no sample for t = (\S+) s within \S+$", plant_log, re.M)
    assert plant_error and plant_error[1] in THRUSTERS and float(plant_error[2]) == 0.005, plant_log
    _report(work_dir, f"ros2 interop: odometry stamped off the grid: peer {error[0]!r}; plant {plant_error[0]!r}; "
                      f"wall {wall:.1f} s")
