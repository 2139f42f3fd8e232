"""Driving our FMUs through fmpy: instances with a captured logger, variables by name.

Everything here talks to the FMUs only through fmpy (``fmpy.fmi2.FMU2Slave``), as a third-party master would.
The logger is the one piece of process-wide state: fmpy's native logger proxy (which formats the FMU's printf-style
messages) keeps a single Python target per process, so every instance made here routes its messages through one
dispatcher, keyed by the ``componentEnvironment`` pointer the FMU hands back to the logger.
"""

from __future__ import annotations

import itertools
import threading
from ctypes import byref, c_void_p
from dataclasses import dataclass, field
from pathlib import Path

import fmpy
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2StepFinishedTYPE,
)
from fmpy.model_description import ModelDescription

STATUS_LABELS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]
FMI2_ERROR = 3


@dataclass
class LogRecord:
    instance: str
    status: int
    category: str
    message: str

    def __str__(self) -> str:
        label = STATUS_LABELS[self.status] if 0 <= self.status < len(STATUS_LABELS) else str(self.status)
        return f"[{self.instance}] {label} ({self.category}): {self.message}"


@dataclass
class LogSink:
    """The messages one instance sent to its logger callback."""

    records: list[LogRecord] = field(default_factory=list)

    def errors(self) -> list[LogRecord]:
        return [r for r in self.records if r.status >= FMI2_ERROR]

    def text(self) -> str:
        return "\n".join(str(r) for r in self.records)

    def clear(self) -> None:
        self.records.clear()


_sinks: dict[int, LogSink] = {}
_sinks_lock = threading.Lock()
_next_environment = itertools.count(1)


def _decode(raw: bytes | None) -> str:
    return "" if raw is None else raw.decode("utf-8", errors="replace")


@fmi2CallbackLoggerTYPE
def _dispatch_log(environment, instance_name, status, category, message):
    with _sinks_lock:
        sink = _sinks.get(environment or 0)
    record = LogRecord(_decode(instance_name), status, _decode(category), _decode(message))
    if sink is None:
        print(record)  # an instance not created here (e.g. by fmpy.simulate_fmu)
    else:
        sink.records.append(record)


_allocate = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
_free = fmi2CallbackFreeMemoryTYPE(fmpy.free)


def make_callbacks(sink: LogSink) -> fmi2CallbackFunctions:
    """Callbacks whose logger appends to ``sink`` (through fmpy's native printf-formatting proxy)."""
    environment = next(_next_environment)
    with _sinks_lock:
        _sinks[environment] = sink
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _dispatch_log
    callbacks.allocateMemory = _allocate
    callbacks.freeMemory = _free
    callbacks.stepFinished = fmi2StepFinishedTYPE()  # NULL: we never ask for asynchronous doStep
    callbacks.componentEnvironment = c_void_p(environment)
    from fmpy.logging import addLoggerProxy

    addLoggerProxy(byref(callbacks))
    return callbacks


@dataclass(frozen=True)
class FmuArchive:
    """A packaged FMU: its path, the directory it was extracted to, and its model description."""

    path: Path
    unzipdir: Path
    md: ModelDescription

    @property
    def model_identifier(self) -> str:
        return self.md.coSimulation.modelIdentifier

    def variable(self, name: str):
        for v in self.md.modelVariables:
            if v.name == name:
                return v
        raise KeyError(f"{self.md.modelName} has no variable {name!r}")

    def vr(self, name: str) -> int:
        return self.variable(name).valueReference

    def names(self, causality: str | None = None) -> list[str]:
        return [v.name for v in self.md.modelVariables if causality is None or v.causality == causality]


def load_archive(path: Path, unzipdir: Path) -> FmuArchive:
    md = fmpy.read_model_description(str(path), validate=True)
    fmpy.extract(str(path), unzipdir=str(unzipdir))
    return FmuArchive(Path(path), Path(unzipdir), md)


class Unit:
    """One FMU instance in co-simulation, addressed by variable name; its log messages land in ``self.log``."""

    def __init__(self, archive: FmuArchive, instance_name: str, logging_on: bool = False):
        self.archive = archive
        self.name = instance_name
        self.log = LogSink()
        self.slave = FMU2Slave(
            guid=archive.md.guid,
            unzipDirectory=str(archive.unzipdir),
            modelIdentifier=archive.model_identifier,
            instanceName=instance_name,
        )
        self.slave.instantiate(callbacks=make_callbacks(self.log), loggingOn=logging_on)
        self._types = {v.name: v.type for v in archive.md.modelVariables}
        self._vr = {v.name: v.valueReference for v in archive.md.modelVariables}

    def vrs(self, names) -> list[int]:
        return [self._vr[n] for n in names]

    def set(self, values: dict) -> None:
        """Set variables by name, each with the fmi2Set* of its type (enumerations are Integer in FMI 2.0)."""
        by_type: dict[str, tuple[list[int], list]] = {}
        for name, value in values.items():
            kind = self._types[name]
            refs, vals = by_type.setdefault(kind, ([], []))
            refs.append(self._vr[name])
            vals.append(value)
        for kind, (refs, vals) in by_type.items():
            if kind == "Real":
                self.slave.setReal(refs, [float(v) for v in vals])
            elif kind in ("Integer", "Enumeration"):
                self.slave.setInteger(refs, [int(v) for v in vals])
            elif kind == "Boolean":
                self.slave.setBoolean(refs, [bool(v) for v in vals])
            elif kind == "String":
                self.slave.setString(refs, [str(v) for v in vals])
            else:
                raise TypeError(f"{name}: unsupported type {kind}")

    def get_real(self, names) -> list[float]:
        return self.slave.getReal(self.vrs(names))

    def initialize(self, start_values: dict | None = None, start_time: float = 0.0, stop_time=None) -> None:
        self.slave.setupExperiment(startTime=start_time, stopTime=stop_time)
        if start_values:
            self.set(start_values)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def free(self) -> None:
        if self.slave is not None:
            try:
                self.slave.terminate()
            except Exception:
                pass  # terminate is illegal in some states; freeing is what matters here
            self.slave.freeInstance()
            self.slave = None


def indexed(name: str, n: int) -> list[str]:
    """``indexed("eta", 6)`` -> ``["eta[1]", ..., "eta[6]"]`` (design.md §4 structured naming, 1-based)."""
    return [f"{name}[{i}]" for i in range(1, n + 1)]
