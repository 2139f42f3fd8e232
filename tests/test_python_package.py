"""The `fmu_master` Python package (python/: PyO3 bindings of the Rust master): simulate() against the
`fmu-master run` CSV of the same scenario, bit for bit; overrides against a scenario file edited by hand;
bad inputs raise the package's exceptions with messages that name the file and key.

The package is installed into .venv by ./run-tests (maturin build + pip install); the session fixture `fm`
(conftest.py) builds and installs it itself when it is missing.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parent.parent
STOP = 20.0  # s: long enough for the spiral, the fault and the adaptation to act; short for the suite


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    """Header and values of a results.csv, parsed by Python's float() (correctly rounded: the shortest
    round-trip text the master writes reads back to the same f64)."""
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    values = np.array([[float(x) for x in line.split(",")] for line in lines[1:]], dtype=np.float64)
    return header, values


def run_cli(master_bin: Path, scenario: Path, out: Path, stop_time: float) -> tuple[list[str], np.ndarray]:
    proc = subprocess.run([str(master_bin), "run", str(scenario), "--out", str(out), "--stop-time", str(stop_time)],
                          cwd=REPO, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return read_csv(out / "results.csv")


def assert_bit_identical(result: dict, header: list[str], values: np.ndarray) -> None:
    assert list(result) == header, "simulate() must give results.csv's columns, in its order"
    for c, name in enumerate(header):
        got = result[name]
        assert got.dtype == np.float64 and got.shape == (values.shape[0],), name
        differ = np.flatnonzero(got.view(np.uint64) != values[:, c].view(np.uint64))
        assert differ.size == 0, f"{name}: {differ.size} samples differ, first at row {differ[0]}: " \
                                 f"{got[differ[0]]!r} vs {values[differ[0], c]!r}"


def edited_scenario(source: Path, target: Path, replacements: dict[str, str]) -> Path:
    """`source` with the lines `name = ...` of `replacements` rewritten (and the FMU paths made absolute), by
    text: an independent route to the parameters that simulate() sets through overrides."""
    text = source.read_text()
    text = re.sub(r'^fmu = "\.\./', f'fmu = "{REPO.as_posix()}/', text, flags=re.M)
    for name, value in replacements.items():
        text, count = re.subn(rf"^{re.escape(name)} = .*$", f"{name} = {value}", text, flags=re.M)
        assert count == 1, f"{source.name} has no single line `{name} = ...`"
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(text)
    return target


@pytest.fixture(scope="module")
def out_dir(work_dir) -> Path:
    d = work_dir / "python-package"
    d.mkdir(parents=True, exist_ok=True)
    return d


def test_simulate_matches_fmu_master_run_bit_for_bit(fm, master_bin, fmu_paths, scenario_paths, out_dir):
    for law, scenario in scenario_paths.items():
        header, values = run_cli(master_bin, scenario, out_dir / f"cli-{law}", STOP)
        assert values.shape == (int(round(STOP / 0.01)) + 1, len(header))
        result = fm.simulate(scenario, stop_time=STOP)
        assert_bit_identical(result, header, values)
        assert result["time"][-1] == STOP


def test_overrides_equal_the_edited_scenario_file(fm, master_bin, fmu_paths, scenario_paths, out_dir):
    scenario = scenario_paths["abstsmc"]
    overrides = {
        "plant.current_speed": 0.25,                      # Real
        "plant.fault_thruster": np.int64(5),               # Integer (a numpy scalar)
        "controller.omega1": np.full(6, 0.5),              # a family (a numpy array)
        "controller.gamma1[2]": 0.3,                       # one element of a family given whole in the file
    }
    edited = edited_scenario(scenario, out_dir / "edited" / "paper-abstsmc.toml", {
        "current_speed": "0.25",
        "fault_thruster": "5",
        "omega1": "[0.5, 0.5, 0.5, 0.5, 0.5, 0.5]",
        "gamma1": "[0.1, 0.3, 0.1, 0.1, 0.1, 0.1]",
    })
    header, values = run_cli(master_bin, edited, out_dir / "cli-edited", STOP)
    result = fm.simulate(scenario, overrides, stop_time=STOP)
    assert_bit_identical(result, header, values)
    # and the overrides did change the run (else the comparison above proves nothing about them)
    plain = fm.simulate(scenario, stop_time=STOP)
    assert not np.array_equal(plain["plant.eta[1]"], result["plant.eta[1]"])
    assert not np.array_equal(plain["controller.alpha[2]"], result["controller.alpha[2]"])


def test_stop_time_and_step(fm, fmu_paths, scenario_paths):
    result = fm.simulate(str(scenario_paths["bstsmc"]), stop_time=1.0, step=0.05)
    assert np.array_equal(result["time"], np.arange(21) * 0.05)


def first_order_scenario(directory: Path, fmu: Path, parameters: str = "") -> Path:
    path = directory / "first_order.toml"
    path.write_text(f'stop_time = 1.0\nstep = 0.1\nrecord = ["p.y"]\n[units.p]\nfmu = "{fmu.as_posix()}"\n'
                    f"[units.p.parameters]\n{parameters}\n")
    return path


def test_a_failing_unit_raises_simulation_error_with_the_rows_so_far(fm, first_order_fmu, tmp_path):
    scenario = first_order_scenario(tmp_path, first_order_fmu, "y0 = 1.0")
    with pytest.warns(UserWarning, match="u"):  # the unconnected input keeps its start value
        full = fm.simulate(scenario)
    assert full["time"].size == 11 and full["p.y"][0] == 1.0
    with pytest.raises(fm.SimulationError) as caught, pytest.warns(UserWarning):
        fm.simulate(scenario, {"p.fail_at": 0.45})
    error = caught.value
    assert isinstance(error, RuntimeError)
    assert "unit `p` at t = 0.5 s: fmi2DoStep returned fmi2Error" in str(error)
    # nothing recorded is lost: the rows up to t = 0.5 are those of the full run
    assert np.array_equal(error.results["time"], full["time"][:6])
    assert np.array_equal(error.results["p.y"], full["p.y"][:6])


@pytest.mark.parametrize("overrides, exception, message", [
    ({"plant.no_such_parameter": 1.0}, "ScenarioError",
     r'overrides\["plant.no_such_parameter"\]: unit `plant` has no variable `no_such_parameter`'),
    ({"sub.current_speed": 1.0}, "ScenarioError", r'overrides\["sub.current_speed"\]: unknown unit `sub`'),
    ({"current_speed": 1.0}, "ScenarioError", r'overrides\["current_speed"\]: not of the form unit.variable'),
    ({"plant.fault_effectiveness": 1.5}, "ScenarioError",
     r'overrides\["plant.fault_effectiveness"\]: 1.5 is outside the range of `fault_effectiveness`: \[0, 1\]'),
    ({"controller.omega1": [0.1, 0.2]}, "ScenarioError",
     r'overrides\["controller.omega1"\]: `omega1` is a family of 6 elements'),
    ({"plant.fault_thruster": 2.5}, "ScenarioError", r"wrong type for `fault_thruster` \(Integer\)"),
    ({"plant.eta[1]": 1.0}, "ScenarioError", r'overrides\["plant.eta\[1\]"\]: `eta\[1\]` is an output'),
    ({"plant.current_speed": object()}, TypeError, r'overrides\["plant.current_speed"\]: expected a number'),
    ({3: 1.0}, TypeError, r"keys are `unit.variable` strings, got int"),
])
def test_bad_overrides_raise_clear_errors(fm, fmu_paths, scenario_paths, overrides, exception, message):
    exception = getattr(fm, exception) if isinstance(exception, str) else exception
    with pytest.raises(exception, match=message) as caught:
        fm.simulate(scenario_paths["abstsmc"], overrides, stop_time=0.1)
    if exception is fm.ScenarioError:
        assert isinstance(caught.value, ValueError)
        assert str(caught.value).startswith(str(scenario_paths["abstsmc"]))


def test_bad_files_raise_clear_errors(fm, tmp_path):
    with pytest.raises(fm.ScenarioError, match="cannot read"):
        fm.simulate(tmp_path / "missing.toml")
    broken = tmp_path / "broken.toml"
    broken.write_text("stop_time = = 1\n")
    with pytest.raises(fm.ScenarioError, match="broken.toml"):
        fm.simulate(broken)
    no_fmu = first_order_scenario(tmp_path, tmp_path / "absent.fmu")
    with pytest.raises(fm.SimulationError, match=r"unit `p`.*absent.fmu") as caught:
        fm.simulate(no_fmu)
    assert caught.value.results is None
    with pytest.raises(TypeError):
        fm.simulate(12)


def test_the_extension_module_loads_on_glibc_2_17(fm):
    """Issue 20, item 4: the wheel is built for manylinux2014 (maturin --zig), so `pip install` works on
    every Linux the FMUs load on. Read independently of maturin's own audit: the dynamic symbol table of
    the installed extension (binutils' objdump) names no glibc symbol version above 2.17, and the wheel
    carries the manylinux_2_17 tag."""
    import importlib.util
    native = Path(importlib.util.find_spec("fmu_master._native").origin)
    dump = subprocess.run(["objdump", "-T", str(native)], capture_output=True, text=True, check=True).stdout
    versions = {tuple(int(p) for p in m.split(".")) for m in re.findall(r"GLIBC_([0-9]+(?:\.[0-9]+)+)", dump)}
    assert versions, f"objdump found no GLIBC symbol versions in {native}"
    assert max(versions) <= (2, 17), f"{native.name} needs GLIBC_{'.'.join(map(str, max(versions)))}"
    wheels = sorted((REPO / "target" / "wheels").glob("fmu_master-*.whl"))
    assert wheels and all("manylinux_2_17_x86_64" in w.name for w in wheels), [w.name for w in wheels]
