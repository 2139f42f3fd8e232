"""One misuse of an FMU through fmpy's raw calls, in a process of its own (run by test_misuse.py).

usage: python misuse_probe.py FMU_PATH CASE

Prints one JSON object: the status the misused call returned (fmpy raises FMICallException for >= fmi2Error),
the messages the instance logged, and the outputs of a fresh instance run for a few steps afterwards. A crash of
the FMU kills this process, which the test reports as a failure instead of losing the pytest session.
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
from pathlib import Path

from fmpy.fmi1 import FMICallException

sys.path.insert(0, str(Path(__file__).parent))
from fmu_harness import Unit, load_archive  # noqa: E402

STEP = 0.01
FRESH_STEPS = 20


def first_input(archive) -> str:
    return archive.names("input")[0]


def first_output(archive) -> str:
    return archive.names("output")[0]


def first_fixed_parameter(archive) -> str:
    for v in archive.md.modelVariables:
        if v.causality == "parameter" and v.variability == "fixed" and v.type == "Real":
            return v.name
    raise SystemExit("no fixed Real parameter to misuse")


def unknown_vr(archive) -> int:
    return max(v.valueReference for v in archive.md.modelVariables) + 1000


def misuse(unit: Unit, archive, case: str) -> dict:
    """Run the case; return what the misused call did. Setup calls before the misuse must succeed."""
    s = unit.slave

    def init():
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()

    detail = {}
    if case == "dostep_before_initialization":
        call = lambda: s.doStep(currentCommunicationPoint=0.0, communicationStepSize=STEP)  # noqa: E731
    elif case == "set_output":
        init()
        detail["variable"] = first_output(archive)
        call = lambda: s.setReal([archive.vr(detail["variable"])], [1.0])  # noqa: E731
    elif case == "set_fixed_parameter_after_initialization":
        init()
        detail["variable"] = first_fixed_parameter(archive)
        call = lambda: s.setReal([archive.vr(detail["variable"])], [1.0])  # noqa: E731
    elif case == "unknown_value_reference":
        init()
        detail["vr"] = unknown_vr(archive)
        call = lambda: s.getReal([detail["vr"]])  # noqa: E731
    elif case == "nan_input":
        init()
        detail["variable"] = first_input(archive)
        call = lambda: s.setReal([archive.vr(detail["variable"])], [math.nan])  # noqa: E731
    elif case == "negative_step":
        init()
        call = lambda: s.doStep(currentCommunicationPoint=0.0, communicationStepSize=-STEP)  # noqa: E731
    elif case == "none":
        return {"status": None, "detail": detail}
    else:
        raise SystemExit(f"unknown case {case}")
    unit.log.clear()  # only what the misused call logs
    try:
        call()
        status = 0
    except FMICallException as e:
        status = e.status
        detail["function"] = e.function
    detail["after"] = None
    if case in ("set_output", "unknown_value_reference", "nan_input", "negative_step"):
        # the instance survives a refused call: it still steps (FMI 2.0 leaves error-state instances to the
        # importer, so this is informational, not asserted)
        try:
            s.doStep(currentCommunicationPoint=0.0, communicationStepSize=STEP)
            detail["after"] = "doStep ok"
        except FMICallException as e:
            detail["after"] = f"doStep status {e.status}"
    return {"status": status, "detail": detail}


def fresh_run(archive) -> list[float]:
    unit = Unit(archive, "fresh")
    try:
        unit.initialize()
        for k in range(FRESH_STEPS):
            unit.slave.doStep(currentCommunicationPoint=k * STEP, communicationStepSize=STEP)
        return unit.get_real([v.name for v in archive.md.modelVariables
                              if v.causality == "output" and v.type == "Real"])
    finally:
        unit.free()


def main() -> None:
    fmu, case = Path(sys.argv[1]), sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        archive = load_archive(fmu, Path(tmp))
        unit = Unit(archive, f"misuse_{case}", logging_on=True)
        try:
            outcome = misuse(unit, archive, case)
            outcome["log"] = [{"status": r.status, "category": r.category, "message": r.message}
                              for r in unit.log.records]
        finally:
            unit.slave.freeInstance()
        outcome["fresh_outputs"] = fresh_run(archive)
    print(json.dumps(outcome))


if __name__ == "__main__":
    main()
