"""Issue 33, item 7: the one `fmu_master` wheel ./run-tests builds (against CPython's stable ABI, abi3,
for CPython >= 3.9) installs and works in fresh venvs of other CPythons than the suite's own.

For each of CPython 3.9, 3.10, 3.12 and 3.13 (found as `python3.X` on PATH or under pyenv's
~/.pyenv/versions/3.X.*/): a new venv, `pip install` of the wheel from target/wheels (numpy comes from
PyPI as its dependency), then in that interpreter `fmu_master.simulate()` of the paper scenario for 2 s,
whose every column must equal, bit for bit, what `fmu-master run` wrote for the same scenario (parsed here
by this Python's float(), which reads the shortest round-trip text back to the same f64). The wheel's
name must carry the abi3 tag. A missing interpreter fails the test, naming where it was looked for.
"""

from __future__ import annotations

import glob
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
VERSIONS = ["3.9", "3.10", "3.12", "3.13"]
STOP = "2.0"

PROBE = r"""
import json, sys
import fmu_master
r = fmu_master.simulate(sys.argv[1], stop_time=float(sys.argv[2]))
print(json.dumps({"python": sys.version.split()[0], "columns": list(r),
                  "values": {k: [float(x).hex() for x in v] for k, v in r.items()}}))
"""


def interpreter(version: str) -> Path:
    # pyenv's own builds first: a `python3.X` on PATH may be pyenv's shim, which exits 127 unless that
    # version is selected (`pyenv global`); a PATH hit counts only if it runs.
    home = Path(os.environ.get("PYENV_ROOT", Path.home() / ".pyenv"))
    candidates = sorted(glob.glob(str(home / "versions" / f"{version}.*" / "bin" / f"python{version}")))
    if candidates:
        return Path(candidates[-1])
    found = shutil.which(f"python{version}")
    assert found and subprocess.run([found, "-c", "pass"]).returncode == 0, (
        f"no CPython {version}: neither {home}/versions/{version}.*/bin/python{version} nor a python{version} "
        f"on PATH that runs (install it, e.g. `pyenv install {version}`)")
    return Path(found)


def the_wheel() -> Path:
    wheels = sorted((REPO / "target" / "wheels").glob("fmu_master-*.whl"))
    assert len(wheels) == 1, f"expected the one wheel ./run-tests builds in target/wheels, found {wheels}"
    return wheels[0]


def test_the_wheel_is_abi3_for_cpython_3_9_and_later():
    name = the_wheel().name
    assert "-cp39-abi3-" in name, name


@pytest.mark.parametrize("version", VERSIONS)
def test_the_wheel_runs_in_a_fresh_venv(version, master_bin, tmp_path):
    python = interpreter(version)
    venv = tmp_path / "venv"
    subprocess.run([str(python), "-m", "venv", str(venv)], check=True)
    vpython = venv / "bin" / "python"
    install = subprocess.run([str(vpython), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
                              str(the_wheel())], capture_output=True, text=True)
    assert install.returncode == 0, f"pip install into CPython {version}:\n{install.stdout}{install.stderr}"

    scenario = REPO / "scenarios" / "paper-abstsmc.toml"
    probe = subprocess.run([str(vpython), "-c", PROBE, str(scenario), STOP], capture_output=True, text=True,
                           cwd=tmp_path)
    assert probe.returncode == 0, f"CPython {version}:\n{probe.stderr}"
    got = json.loads(probe.stdout)
    assert got["python"].startswith(version + "."), got["python"]

    out = tmp_path / "cli"
    run = subprocess.run([str(master_bin), "run", str(scenario), "--out", str(out), "--stop-time", STOP],
                         capture_output=True, text=True, cwd=REPO)
    assert run.returncode == 0, run.stderr
    lines = (out / "results.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert got["columns"] == header
    rows = [line.split(",") for line in lines[1:]]
    assert len(rows) == 201
    for c, name in enumerate(header):
        expected = [float(row[c]).hex() for row in rows]
        assert got["values"][name] == expected, f"CPython {version}: column {name} differs"


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-v"]))
