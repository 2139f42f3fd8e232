"""The paper's closed loop through the FMI 3.0 archives, on fmpy's FMU3Slave: the same scenario files as the
FMI 2.0 suite, with FMI 3.0's own terms — `plant.eta -> controller.eta` moves the array `eta` whole (one
fmi3GetFloat64 / fmi3SetFloat64 of 6 values), parameters are set per variable by its type (Float64 arrays
whole, Int32, Enumeration through Int64). Written from the FMI 3.0 standard and fmpy's API, not from the FMI
2.0 master (cosim.py), so that agreeing with it means something. Recorded columns are named as the FMI 2.0
results are (`plant.eta[1]` …: FMI 3.0's element names), so the two Results compare column by column.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import fmpy
from fmpy.fmi3 import FMU3Slave

from cosim import Result, Scenario, _split, communication_points


@dataclass
class Archive3:
    path: Path
    unzipdir: Path
    md: object

    def variable(self, name: str):
        for v in self.md.modelVariables:
            if v.name == name:
                return v
        raise KeyError(f"{self.path.name} has no variable {name!r}")

    def size(self, v) -> int:
        return math.prod(int(d.start) for d in v.dimensions) if v.dimensions else 1

    def element_names(self, name: str) -> list[str]:
        v = self.variable(name)
        if not v.dimensions:
            return [name]
        dims = [int(d.start) for d in v.dimensions]
        if len(dims) == 1:
            return [f"{name}[{i}]" for i in range(1, dims[0] + 1)]
        return [f"{name}[{i},{j}]" for i in range(1, dims[0] + 1) for j in range(1, dims[1] + 1)]


def load_archive3(path: Path, unzipdir: Path) -> Archive3:
    md = fmpy.read_model_description(str(path), validate=True)
    assert md.fmiVersion.startswith("3."), f"{path} is FMI {md.fmiVersion}"
    fmpy.extract(str(path), unzipdir=str(unzipdir))
    return Archive3(Path(path), Path(unzipdir), md)


class Unit3:
    def __init__(self, archive: Archive3, instance_name: str):
        self.archive = archive
        self.slave = FMU3Slave(guid=archive.md.guid, unzipDirectory=str(archive.unzipdir),
                               modelIdentifier=archive.md.coSimulation.modelIdentifier, instanceName=instance_name)
        self.messages: list[str] = []

        def log(env, status, category, message):
            self.messages.append(f"[{status}] {category.decode()}: {message.decode()}")

        self.slave.instantiate(logMessage=log)

    def set(self, values: dict) -> None:
        """Each variable with the setter of its FMI 3.0 type, arrays whole (row-major, as TOML writes them)."""
        for name, value in values.items():
            v = self.archive.variable(name)
            flat = _flatten(value)
            assert len(flat) == self.archive.size(v), f"{name}: {len(flat)} values for {self.archive.size(v)}"
            if v.type == "Float64":
                self.slave.setFloat64([v.valueReference], [float(x) for x in flat])
            elif v.type == "Int32":
                self.slave.setInt32([v.valueReference], [int(x) for x in flat])
            elif v.type == "Enumeration":
                self.slave.setInt64([v.valueReference], [int(x) for x in flat])
            else:
                raise AssertionError(f"{name}: no setter for type {v.type}")

    def free(self) -> None:
        self.slave.terminate()
        self.slave.freeInstance()


def _flatten(value) -> list:
    if isinstance(value, list):
        return [x for item in value for x in _flatten(item)]
    return [value]


def run_fmi3(scenario: Scenario, archives: dict[str, Archive3], stop_time: float) -> Result:
    """The scenario's loop: at each communication point plant outputs -> controller inputs, controller outputs
    -> plant inputs (the plant's outputs do not feed through, the controller's do: ModelStructure), record,
    then fmi3DoStep on every unit."""
    units = {spec.name: Unit3(archives[spec.name], spec.instance) for spec in scenario.units}
    try:
        for spec in scenario.units:
            units[spec.name].set(spec.parameters)
            units[spec.name].set(spec.start)
        wires = []
        for text in scenario.connections:
            src, dst = (s.strip() for s in text.split("->"))
            (su, sv), (du, dv) = _split(src), _split(dst)
            s_var, d_var = archives[su].variable(sv), archives[du].variable(dv)
            assert archives[su].size(s_var) == archives[du].size(d_var), text
            wires.append((units[su].slave, s_var.valueReference, units[du].slave, d_var.valueReference,
                          archives[su].size(s_var), su))
        # Outputs without feedthrough first (the plant's), then those that depend on inputs (the controller's).
        feedthrough = {
            name: any(o.dependencies for o in a.md.outputs) for name, a in archives.items()
        }
        wires.sort(key=lambda w: feedthrough[w[5]])

        def propagate():
            for src, svr, dst, dvr, n, _ in wires:
                dst.setFloat64([dvr], src.getFloat64([svr], n))

        record = []
        for q in scenario.record:
            u, v = _split(q)
            var = archives[u].variable(v)
            record.append((units[u].slave, var.valueReference, archives[u].size(var),
                           [f"{u}.{e}" for e in archives[u].element_names(v)]))
        times = communication_points(scenario.start_time, stop_time, scenario.step)
        for unit in units.values():
            unit.slave.enterInitializationMode(tolerance=scenario.tolerance, startTime=scenario.start_time,
                                               stopTime=stop_time)
        propagate()
        for unit in units.values():
            unit.slave.exitInitializationMode()
        rows = []
        whole = times[-1] == scenario.start_time + (len(times) - 1) * scenario.step
        for k, t in enumerate(times):
            propagate()
            row = [t]
            for slave, vr, n, _ in record:
                row += slave.getFloat64([vr], n)
            rows.append(row)
            if k + 1 < len(times):
                h = scenario.step if k + 2 < len(times) or whole else times[k + 1] - t
                for unit in units.values():
                    event, terminate, early, last = unit.slave.doStep(t, h)
                    assert not (event or terminate or early) and last == t + h, (event, terminate, early, last)
        columns = ["time"] + [name for *_, names in record for name in names]
        return Result(columns, rows)
    finally:
        for unit in units.values():
            unit.free()
