"""Misuse through fmpy's raw calls: each refused with fmi2Error and a logged message naming the problem.

Each case runs in its own Python process (misuse_probe.py), so an FMU that crashes fails the test instead of
taking the session down; afterwards a fresh instance in that same process must run exactly like one in a
process that saw no misuse.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

PROBE = Path(__file__).with_name("misuse_probe.py")
FMI2_ERROR = 3

# what the logged message must mention (case-insensitive): all groups, any word of each group
CASES = {
    "dostep_before_initialization": [["fmi2DoStep"], ["instantiated", "state"]],
    "set_output": [["fmi2SetReal"], ["{variable}"], ["output", "causality"]],
    "set_fixed_parameter_after_initialization": [["fmi2SetReal"], ["{variable}"], ["fixed", "initiali"]],
    "unknown_value_reference": [["fmi2GetReal"], ["{vr}"], ["unknown", "no variable", "invalid", "value reference"]],
    "nan_input": [["fmi2SetReal"], ["{variable}"], ["nan", "not finite", "non-finite"]],
    "negative_step": [["fmi2DoStep"], ["step"], ["-0.01", "> 0", "positive", "negative", "<= 0", "≤ 0"]],
}


def probe(fmu: Path, case: str) -> dict:
    proc = subprocess.run([sys.executable, str(PROBE), str(fmu), case], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, (f"probe {case} on {fmu.name} died with exit code {proc.returncode} "
                                  f"(negative = signal)\nstdout:\n{proc.stdout[-3000:]}\nstderr:\n{proc.stderr[-3000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def clean_fresh_outputs(fmu_paths):
    return {name: probe(path, "none")["fresh_outputs"] for name, path in fmu_paths.items()}


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("name", ["AuvPlant", "AuvController"])
def test_misuse_is_refused_with_logged_error(fmu_paths, clean_fresh_outputs, name, case):
    out = probe(fmu_paths[name], case)
    assert out["status"] == FMI2_ERROR, f"{case}: status {out['status']}, expected fmi2Error; log: {out['log']}"
    errors = [r["message"] for r in out["log"] if r["status"] >= FMI2_ERROR]
    assert errors, f"{case}: no error was logged; log: {out['log']}"
    text = " | ".join(errors).lower()
    for group in CASES[case]:
        words = [w.format(**out["detail"]).lower() for w in group]
        assert any(w in text for w in words), f"{case}: logged error {errors!r} mentions none of {words}"
    assert out["fresh_outputs"] == clean_fresh_outputs[name], "a fresh instance after the misuse runs differently"
