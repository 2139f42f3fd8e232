"""A co-simulation master in Python on fmpy: reads a scenario TOML, wires the FMUs and steps them.

The second master the FMUs are checked against (the first is the Rust `fmu-master`). It follows design.md §4:
at each communication point it propagates values in dependency order (plant outputs -> controller inputs ->
controller outputs -> plant inputs), derived from each FMU's ModelStructure, records, then calls doStep on every
unit. Nothing here is copied from the Rust master; only the scenario file and the CSV layout are shared.
"""

from __future__ import annotations

import csv
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from fmu_harness import FmuArchive, Unit


@dataclass
class UnitSpec:
    name: str
    fmu: Path
    instance: str
    parameters: dict = field(default_factory=dict)  # as written in the TOML (families as arrays)
    start: dict = field(default_factory=dict)


@dataclass
class Connection:
    src_unit: str
    src_var: str
    dst_unit: str
    dst_var: str


@dataclass
class Scenario:
    path: Path
    start_time: float
    stop_time: float
    step: float
    tolerance: float | None
    units: list[UnitSpec]
    connections: list[str]  # "unit.variable -> unit.variable" (families allowed), as written
    record: list[str]  # "unit.variable" (families allowed), as written


def _split(qualified: str) -> tuple[str, str]:
    unit, sep, var = qualified.strip().partition(".")
    if not sep:
        raise ValueError(f"expected 'unit.variable', got {qualified!r}")
    return unit, var


def load_scenario(path: Path) -> Scenario:
    """Parse a scenario file (the format the Rust master documents in master/src/scenario/mod.rs):
    top-level start_time/stop_time/step/tolerance, `connections = ["a.x -> b.y", ...]`, `record = [...]`,
    and `[units.NAME]` tables with `fmu` (relative to the file), `instance`, `parameters`, `start`."""
    path = Path(path)
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    units = []
    for name, u in doc["units"].items():
        fmu = Path(u["fmu"])
        if not fmu.is_absolute():
            fmu = (path.parent / fmu).resolve()
        units.append(UnitSpec(name, fmu, u.get("instance", name), dict(u.get("parameters", {})),
                              dict(u.get("start", {}))))
    return Scenario(
        path=path,
        start_time=float(doc.get("start_time", 0.0)),
        stop_time=float(doc["stop_time"]),
        step=float(doc["step"]),
        tolerance=doc.get("tolerance"),
        units=units,
        connections=list(doc.get("connections", [])),
        record=list(doc.get("record", [])),
    )


def family(archive: FmuArchive, name: str) -> list[str]:
    """``name`` itself if it is a variable, else the elements ``name[i]`` / ``name[i,j]`` in index order."""
    names = [v.name for v in archive.md.modelVariables]
    if name in names:
        return [name]
    members = []
    for n in names:
        if n.startswith(name + "[") and n.endswith("]"):
            members.append((tuple(int(i) for i in n[len(name) + 1:-1].split(",")), n))
    if not members:
        raise KeyError(f"{archive.md.modelName} has no variable or family {name!r}")
    return [n for _, n in sorted(members)]


def _flatten(value) -> list:
    if isinstance(value, list):
        return [x for item in value for x in _flatten(item)]
    return [value]


def settings(archive: FmuArchive, table: dict) -> dict:
    """A `parameters`/`start` table as {variable name: value}, families expanded, item names resolved."""
    out = {}
    for key, value in table.items():
        members = family(archive, key)
        values = _flatten(value)
        if len(values) != len(members):
            raise ValueError(f"{key}: {len(values)} values for {len(members)} variables")
        for n, x in zip(members, values):
            var = archive.variable(n)
            if isinstance(x, str) and var.type == "Enumeration":
                x = next(int(i.value) for i in var.declaredType.items if i.name == x)
            out[n] = x
    return out


def expand_connections(scenario: Scenario, archives: dict[str, FmuArchive]) -> list[Connection]:
    out = []
    for text in scenario.connections:
        src, _, dst = text.partition("->")
        su, sv = _split(src)
        du, dv = _split(dst)
        s_members, d_members = family(archives[su], sv), family(archives[du], dv)
        if len(s_members) != len(d_members):
            raise ValueError(f"{text}: {len(s_members)} sources for {len(d_members)} targets")
        out += [Connection(su, a, du, b) for a, b in zip(s_members, d_members)]
    return out


def expand_record(scenario: Scenario, archives: dict[str, FmuArchive]) -> list[str]:
    out = []
    for text in scenario.record:
        u, v = _split(text)
        out += [f"{u}.{n}" for n in family(archives[u], v)]
    return out


def communication_points(start: float, stop: float, step: float) -> list[float]:
    """t_k = start + k*step (computed, not accumulated), k = 0..N; when stop is not a whole number of steps
    from start (beyond 1e-9 relative), the last step is shortened to end exactly at stop."""
    exact = (stop - start) / step
    n = round(exact)
    if abs(exact - n) <= 1e-9 * max(exact, 1.0):
        return [start + k * step for k in range(n + 1)]
    full = math.floor(exact)
    return [start + k * step for k in range(full + 1)] + [stop]


def propagation_order(connections: list[Connection], archives: dict[str, FmuArchive]) -> list[Connection]:
    """Order connections so a source output is read only after every input it depends on has been set.

    The dependencies come from each FMU's ModelStructure <Outputs> (fmpy: ``Unknown.dependencies``; None means
    "depends on all inputs" in FMI 2.0). Raises on an algebraic loop.
    """

    def deps(unit: str, var: str) -> set[tuple[str, str]]:
        md = archives[unit].md
        for out in md.outputs:
            if out.variable.name == var:
                if out.dependencies is None:
                    return {(unit, v.name) for v in md.modelVariables if v.causality == "input"}
                return {(unit, d.name) for d in out.dependencies if d.causality == "input"}
        raise KeyError(f"{unit}.{var} is not an output in ModelStructure")

    connected_inputs = {(c.dst_unit, c.dst_var) for c in connections}
    pending = list(connections)
    done: set[tuple[str, str]] = set()
    order: list[Connection] = []
    while pending:
        ready = [c for c in pending if (deps(c.src_unit, c.src_var) & connected_inputs) <= done]
        if not ready:
            raise ValueError("algebraic loop between " + ", ".join(f"{c.src_unit}.{c.src_var}" for c in pending))
        for c in ready:
            order.append(c)
            done.add((c.dst_unit, c.dst_var))
            pending.remove(c)
    return order


@dataclass
class Result:
    columns: list[str]  # first "time"
    rows: list[list[float]]

    def column(self, name: str) -> list[float]:
        i = self.columns.index(name)
        return [r[i] for r in self.rows]


class ClosedLoop:
    """The scenario's units, instantiated and initialised, ready to step.

    ``times`` are the communication points; ``run(k0, k1)`` goes from point k0 to point k1 and returns the rows
    recorded at k0..k1, so a run can be split (for FMU-state tests) without changing what is computed.
    """

    def __init__(self, scenario: Scenario, archives: dict[str, FmuArchive], instance_suffix: str = "",
                 stop_time: float | None = None, initialize: bool = True):
        self.scenario = scenario
        self.archives = archives
        self.stop_time = scenario.stop_time if stop_time is None else stop_time
        self.times = communication_points(scenario.start_time, self.stop_time, scenario.step)
        self._whole = self.times[-1] == scenario.start_time + (len(self.times) - 1) * scenario.step
        self.units: dict[str, Unit] = {}
        for spec in scenario.units:
            unit = Unit(archives[spec.name], spec.instance + instance_suffix)
            unit.set(settings(archives[spec.name], spec.parameters))  # parameters and input start values
            unit.set(settings(archives[spec.name], spec.start))
            self.units[spec.name] = unit
        self.order = propagation_order(expand_connections(scenario, archives), archives)
        # consecutive connections between the same two units move in one getReal/setReal pair
        self._wires: list[tuple] = []
        for c in self.order:
            src, dst = self.units[c.src_unit].slave, self.units[c.dst_unit].slave
            svr, dvr = archives[c.src_unit].vr(c.src_var), archives[c.dst_unit].vr(c.dst_var)
            if self._wires and self._wires[-1][0] is src and self._wires[-1][2] is dst:
                self._wires[-1][1].append(svr)
                self._wires[-1][3].append(dvr)
            else:
                self._wires.append((src, [svr], dst, [dvr]))
        self.record_names = expand_record(scenario, archives)
        by_unit: dict[str, list[int]] = {}
        self._record_index = []
        for q in self.record_names:
            u, v = _split(q)
            by_unit.setdefault(u, []).append(archives[u].vr(v))
            self._record_index.append((u, len(by_unit[u]) - 1))
        self._record = [(self.units[u].slave, vrs) for u, vrs in by_unit.items()]
        self._record_units = list(by_unit)
        if initialize:
            self.initialize()

    def initialize(self) -> None:
        """setupExperiment, then initialization mode with the inputs propagated (settings were made at instantiation)."""
        sc = self.scenario
        for unit in self.units.values():
            unit.slave.setupExperiment(tolerance=sc.tolerance, startTime=sc.start_time, stopTime=self.stop_time)
        for unit in self.units.values():
            unit.slave.enterInitializationMode()
        self.propagate()
        for unit in self.units.values():
            unit.slave.exitInitializationMode()

    def propagate(self) -> None:
        for src, svrs, dst, dvrs in self._wires:
            dst.setReal(dvrs, src.getReal(svrs))

    def sample(self) -> list[float]:
        values = {u: slave.getReal(vrs) for u, (slave, vrs) in zip(self._record_units, self._record)}
        return [values[u][i] for u, i in self._record_index]

    def do_step(self, k: int) -> None:
        t = self.times[k]
        # the scenario's step itself (t_{k+1} - t_k in floating point is not always it); only a shortened
        # last step is stop - t_k
        h = self.scenario.step if k + 2 < len(self.times) or self._whole else self.times[k + 1] - t
        for unit in self.units.values():
            unit.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def point(self, k: int) -> list[float]:
        """Communication point k: propagate, record the row, then (unless k is the last point) step to k+1."""
        self.propagate()
        row = [self.times[k]] + self.sample()
        if k + 1 < len(self.times):
            self.do_step(k)
        return row

    def run(self, k0: int = 0, k1: int | None = None) -> list[list[float]]:
        """Points k0..k1 (the FMUs must be at point k0: freshly initialised for k0 = 0); their rows.

        The last point is recorded but not stepped from, unless it is k1 < the scenario's last point.
        """
        k1 = len(self.times) - 1 if k1 is None else k1
        rows = []
        for k in range(k0, k1 + 1):
            if k < k1 or k == len(self.times) - 1:
                rows.append(self.point(k))
            else:
                self.propagate()
                rows.append([self.times[k]] + self.sample())
        return rows

    def result(self, rows) -> Result:
        return Result(["time"] + self.record_names, rows)

    def free(self) -> None:
        for unit in self.units.values():
            unit.free()


def run_scenario(scenario: Scenario, archives: dict[str, FmuArchive], stop_time: float | None = None,
                 instance_suffix: str = "") -> Result:
    loop = ClosedLoop(scenario, archives, instance_suffix=instance_suffix, stop_time=stop_time)
    try:
        return loop.result(loop.run())
    finally:
        loop.free()


def read_csv(path: Path) -> Result:
    """The Rust master's results.csv: header row, then decimal floats (parsed exactly by float())."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        columns = next(reader)
        rows = [[float(x) for x in row] for row in reader]
    return Result(columns, rows)


def write_csv(path: Path, result: Result) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(result.columns)
        for row in result.rows:
            w.writerow([repr(x) for x in row])
