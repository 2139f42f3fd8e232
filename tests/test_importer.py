"""fmu-master as an importer of FMUs another tool exported (docs/src/importing.md), with fmpy as the second
implementation: FMUs exported here by pythonfmu (PyPI, pinned in requirements.txt) from the models in
tests/fixtures/importer/ — every input and output type, driven from a CSV; one that ends the simulation
itself; their descriptions bend FMI 2.0 (pythonfmu leaves ModelStructure/InitialUnknowns empty). And the
Reference FMUs as measured once (cli/tests/fixtures/reference-fmus/, see its README): fmpy's result and ours
as committed there still agree column by column.

How the two tools sample: fmu-master sets the inputs of t_k before it reads the outputs of t_k; fmpy reads the
outputs right after the step to t_k, before it sets the inputs of t_k. A pythonfmu model computes its outputs
in do_step, so both see the same values in the same row; the Reference FMUs' Feedthrough computes them when
asked, so fmpy's row k + 1 equals our row k (checked in test_reference_fmus_as_measured).
"""

from __future__ import annotations

import csv
import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

sys.path.insert(0, str(Path(__file__).parent))

from importer_corpus import compare  # noqa: E402

HERE = Path(__file__).parent
MODELS = HERE / "fixtures" / "importer"
REFERENCE = HERE.parent / "cli" / "tests" / "fixtures" / "reference-fmus"

STOP, STEP = 2.0, 0.1


def with_libpython() -> dict[str, str]:
    """The environment for fmu-master on a pythonfmu FMU: its binary leaves the Python C API unresolved (it
    expects to be loaded into a Python process, as fmpy is), so any other importer — fmu-master, the FMU
    Compliance Checker — must have libpython loaded first: LD_PRELOAD of this Python's shared library."""
    library = Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("INSTSONAME")
    assert library.is_file(), f"{library} missing: pythonfmu's FMUs need the shared libpython of {sys.executable}"
    return dict(os.environ, LD_PRELOAD=str(library))


@pytest.fixture(scope="session")
def exported(tmp_path_factory) -> dict[str, Path]:
    """AllTypes.fmu and SelfEnding.fmu, exported by pythonfmu from tests/fixtures/importer/*.py."""
    out = tmp_path_factory.mktemp("pythonfmu")
    fmus = {}
    for name in ("AllTypes", "SelfEnding"):
        proc = subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(MODELS / f"{name}.py"), "-d",
                               str(out)], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
        fmus[name] = out / f"{name}.fmu"
        assert fmus[name].is_file(), proc.stdout
    return fmus


def simulate(master: Path, fmu: Path, out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(master), "simulate", str(fmu), "--stop-time", str(STOP), "--step", str(STEP),
                           "--output", str(out), *extra], capture_output=True, text=True, env=with_libpython())


def read_rows(path: Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return [h.strip('"') for h in rows[0]], rows[1:]


# Inputs of every type; changes on grid points, a step (repeated time) at 1.0.
INPUT_ROWS = [
    # time, real_in, real_discrete_in, int_in, bool_in, string_in
    (0.0, 0.0, 0.0, 0, 0, "a"),
    (0.5, 1.0, 1.0, 1, 1, "b,c"),
    (1.0, 3.0, 1.0, 2, 1, "d"),
    (1.0, -1.0, 2.0, 3, 0, 'say "e"'),
    (2.0, 1.0, 2.0, 3, 0, "f"),
]


def write_inputs(path: Path, with_strings: bool) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        names = ["time", "real_in", "real_discrete_in", "int_in", "bool_in", "string_in"]
        writer.writerow(names if with_strings else names[:-1])
        for row in INPUT_ROWS:
            writer.writerow(row if with_strings else row[:-1])


def held(t: float, column: int):
    """The value of a held input at t: the last row at or before t."""
    value = INPUT_ROWS[0][column]
    for row in INPUT_ROWS:
        if row[0] <= t + 1e-12:
            value = row[column]
    return value


def test_a_description_pythonfmu_writes_is_loaded_with_a_warning_and_refused_when_strict(exported, master_bin,
                                                                                       tmp_path):
    problems = validate_fmu(str(exported["AllTypes"]))
    assert any("InitialUnknowns" in p for p in problems), problems  # fmpy sees the same rule broken
    proc = simulate(master_bin, exported["AllTypes"], tmp_path / "out.csv")
    assert proc.returncode == 0, proc.stderr
    warnings = [line for line in proc.stderr.splitlines() if "FMI 2.0 rule InitialUnknowns" in line]
    assert len(warnings) == 5, proc.stderr  # one per output missing from InitialUnknowns, each once
    assert "variable 'real_out'" in proc.stderr
    strict = simulate(master_bin, exported["AllTypes"], tmp_path / "strict.csv", "--strict")
    assert strict.returncode != 0
    assert "(refused: strict)" in strict.stderr and "rule InitialUnknowns" in strict.stderr


def test_inputs_of_every_type_from_a_file_match_fmpy(exported, master_bin, tmp_path):
    fmu = exported["AllTypes"]
    write_inputs(tmp_path / "in.csv", with_strings=True)
    proc = simulate(master_bin, fmu, tmp_path / "ours.csv", "--input", str(tmp_path / "in.csv"), "--set", "gain=3")
    assert proc.returncode == 0, proc.stderr
    header, rows = read_rows(tmp_path / "ours.csv")
    assert header == ["time", "real_out", "real_discrete_out", "int_out", "bool_out", "string_out"]

    # fmpy cannot drive String inputs: the same file without that column.
    write_inputs(tmp_path / "numbers.csv", with_strings=False)
    signals = fmpy.util.read_csv(tmp_path / "numbers.csv")
    result = fmpy.simulate_fmu(str(fmu), stop_time=STOP, output_interval=STEP, input=signals,
                               start_values={"gain": 3.0}, validate=False)
    assert len(result) == len(rows)
    for name in ["real_out", "real_discrete_out", "int_out", "bool_out"]:
        ours = np.array([float(r[header.index(name)]) for r in rows])
        theirs = result[name].astype(float)
        assert np.array_equal(ours, theirs), f"{name}: {ours} vs {theirs}"

    # The String output, worked from the table: do_step from t_(k-1) upper-cases the input held then
    # (row 0: exit_initialization_mode with the input of t_0). Quoted per RFC 4180 on the way.
    for k, row in enumerate(rows):
        t_before = max(0.0, round((k - 1) * STEP, 12))
        assert row[header.index("string_out")] == held(t_before, 5).upper(), (k, row)
    text = (tmp_path / "ours.csv").read_text()
    assert '"B,C"' in text and '"SAY ""E"""' in text


def test_an_fmu_that_ends_itself_ends_the_run_as_fmpy_does(exported, master_bin, tmp_path):
    fmu = exported["SelfEnding"]
    proc = simulate(master_bin, fmu, tmp_path / "ours.csv")
    assert proc.returncode == 0, proc.stderr
    assert "unit `SelfEnding` ended the simulation itself at t = 0.5 s" in proc.stderr, proc.stderr
    header, rows = read_rows(tmp_path / "ours.csv")
    result = fmpy.simulate_fmu(str(fmu), stop_time=STOP, output_interval=STEP, validate=False)
    # fmpy samples t = 0.5 twice: after the step to it and again, forced, at the last successful time.
    times = list(result["time"])
    assert times[-1] == times[-2] == 0.5
    assert [float(r[0]) for r in rows] == times[:-1]
    for name in ["count", "clock"]:
        assert [float(r[header.index(name)]) for r in rows] == list(result[name][:-1].astype(float)), name
    # count = steps taken: one per row after the first, the limit (5) at the end.
    assert [float(r[header.index("count")]) for r in rows] == [0, 1, 2, 3, 4, 5]


def test_two_exported_fmus_in_one_scenario_end_when_one_ends_itself(exported, master_bin, tmp_path):
    scenario = tmp_path / "two.toml"
    scenario.write_text(f"""stop_time = {STOP}
step = {STEP}
connections = ["counter.clock -> mirror.real_in"]
[units.counter]
fmu = "{exported['SelfEnding']}"
[units.mirror]
fmu = "{exported['AllTypes']}"
""")
    proc = subprocess.run([str(master_bin), "run", str(scenario), "--out", str(tmp_path / "o")], capture_output=True,
                          text=True, env=with_libpython())
    assert proc.returncode == 0, proc.stderr
    assert "no `record`: recording every output of every unit" in proc.stderr
    header, rows = read_rows(tmp_path / "o" / "results.csv")
    clock = [float(r[header.index("counter.clock")]) for r in rows]
    mirrored = [float(r[header.index("mirror.real_out")]) for r in rows]
    # real_out = gain (2) · real_in, computed in do_step from the input set at t_(k-1).
    assert mirrored == [2 * clock[0]] + [2 * c for c in clock[:-1]]
    assert float(rows[-1][0]) == 0.5


@pytest.mark.parametrize("model", ["BouncingBall", "Dahlquist", "Feedthrough", "Resource", "Stair", "VanDerPol"])
def test_reference_fmus_as_measured(model):
    verdicts = compare(REFERENCE / f"{model}.fmu-master.csv", REFERENCE / f"{model}.fmpy.csv")
    expected = "equal, one step later in fmpy" if model == "Feedthrough" else "equal"
    assert verdicts and all(v == expected for _, v in verdicts), verdicts
