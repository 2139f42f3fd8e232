"""The FMI 3.0 archives (AuvPlant-fmi3.fmu, AuvController-fmi3.fmu) in fmpy: `fmpy validate` finds nothing,
fmpy.simulate_fmu runs each alone and agrees with the FMI 2.0 archive of the same FMU, and the paper's closed
loop through the two FMI 3.0 FMUs gives the FMI 2.0 loop's values bit for bit (the same binary computes both:
any difference would come from the FMI 3.0 layer). fmpy's FMI 3.0 support is independent of ours (its XSDs,
its validation rules, its ctypes calls), which is what makes it a check.
"""

from __future__ import annotations

import csv
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from fmi3_loop import load_archive3, run_fmi3
from scenario_support import SHORT_STOP, scenario_for


@pytest.fixture(scope="session")
def fmi3_paths(fmu_paths) -> dict[str, object]:
    """The FMI 3.0 archives, written by the same packaging run as the FMI 2.0 ones (fmu_paths)."""
    paths = {name: p.with_name(f"{name}-fmi3.fmu") for name, p in fmu_paths.items()}
    for p in paths.values():
        assert p.is_file(), f"{p} does not exist after `cargo run --release -p packaging`"
    return paths


@pytest.fixture(scope="session")
def archives3(fmi3_paths, tmp_path_factory):
    return {name: load_archive3(p, tmp_path_factory.mktemp(f"{name}-fmi3")) for name, p in fmi3_paths.items()}


@pytest.mark.parametrize("name", ["AuvPlant", "AuvController"])
def test_fmpy_validate_finds_nothing(name, fmi3_paths):
    problems = validate_fmu(str(fmi3_paths[name]))
    assert problems == [], "\n".join(problems)


def test_the_interface_is_arrays(archives3):
    plant = archives3["AuvPlant"].md
    by_name = {v.name: v for v in plant.modelVariables}
    assert [int(d.start) for d in by_name["eta"].dimensions] == [6]
    assert [int(d.start) for d in by_name["thruster_position"].dimensions] == [8, 3]
    assert by_name["fault_thruster"].type == "Int32"
    assert by_name["time"].causality == "independent"
    assert by_name["thrust"].unit == "N"
    cs = plant.coSimulation  # fmpy spells the attributes canGetAndSetFMUstate, canSerializeFMUstate
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate and cs.canHandleVariableCommunicationStepSize
    assert not cs.hasEventMode and not cs.providesIntermediateUpdate
    controller = {v.name: v for v in archives3["AuvController"].md.modelVariables}
    assert controller["controller"].type == "Enumeration"
    assert controller["eta"].causality == "input" and len(controller["eta"].dimensions) == 1


@pytest.mark.parametrize("name, outputs", [
    ("AuvPlant", ["eta", "nu", "thrust", "tau"]),
    ("AuvController", ["thruster_cmd", "tau_cmd", "eta_d", "sigma"]),
])
def test_simulate_fmu_alone_agrees_with_the_fmi2_archive(name, outputs, fmi3_paths, fmu_paths):
    """Each FMU alone from its start values for 2 s (inputs at their starts): FMI 3.0 arrays element by
    element equal the FMI 2.0 scalars, bit for bit."""
    kw = dict(stop_time=2.0, output_interval=0.01, fmi_type="CoSimulation")
    r3 = fmpy.simulate_fmu(str(fmi3_paths[name]), output=outputs, **kw)
    md2 = fmpy.read_model_description(str(fmu_paths[name]))
    names2 = [v.name for v in md2.modelVariables if v.name.split("[")[0] in outputs]
    r2 = fmpy.simulate_fmu(str(fmu_paths[name]), output=names2, **kw)
    assert len(r3) == len(r2) == 201
    np.testing.assert_array_equal(r3["time"], r2["time"])
    moved = False
    for out in outputs:
        values3 = np.asarray(r3[out])
        values3 = values3.reshape(len(r3), -1)
        elements = [n for n in names2 if n.split("[")[0] == out]
        assert values3.shape[1] == len(elements), out
        for i, element in enumerate(elements):
            np.testing.assert_array_equal(values3[:, i], r2[element], err_msg=element)
            moved |= bool(np.any(values3[:, i] != values3[0, i]))
    assert moved, "nothing changed over 2 s: the comparison would prove little"


@pytest.mark.parametrize("law", ["bstsmc", "abstsmc"])
def test_closed_loop_through_fmi3_equals_fmi2(law, scenario_paths, archives, archives3, short_runs, repo_root):
    scenario, _ = scenario_for(scenario_paths[law], archives, repo_root)
    by_unit = {spec.name: archives3[spec.fmu.stem] for spec in scenario.units}
    r3 = run_fmi3(scenario, by_unit, stop_time=SHORT_STOP)
    r2 = short_runs[law]
    assert r3.columns == r2.columns
    assert len(r3.rows) == len(r2.rows) == int(SHORT_STOP / scenario.step) + 1
    for k, (a, b) in enumerate(zip(r3.rows, r2.rows)):
        assert a == b, f"row {k} (t = {b[0]}): FMI 3.0 and FMI 2.0 loops differ"


FMUSIM = Path(__file__).parent / "fixtures" / "fmusim3"


def _fmusim_rows(path: Path) -> tuple[list[str], list[list[float]]]:
    """fmusim's CSV: a header of variable names, one cell per variable, an array's elements space-separated."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for cell in row for x in cell.split()] for row in rows[1:]]


@pytest.mark.parametrize("name", ["AuvPlant", "AuvController"])
def test_fmusim_fixtures_agree_with_fmpy(name, fmi3_paths):
    """What fmusim printed (tests/fixtures/fmusim3) against fmpy.simulate_fmu of today's FMU on the same grid:
    within 1e-12 relative (the two simulators compute t and h differently, in the last bits; measured when the
    fixtures were made: 5e-16)."""
    columns, rows = _fmusim_rows(FMUSIM / f"{name}.csv")
    r = fmpy.simulate_fmu(str(fmi3_paths[name]), stop_time=2.0, output_interval=0.01, fmi_type="CoSimulation",
                          output=columns[1:])
    assert len(r) == len(rows) == 201
    for k, row in enumerate(rows):
        ours = np.concatenate([[r["time"][k]]] + [np.asarray(r[c][k]).ravel() for c in columns[1:]])
        np.testing.assert_allclose(ours, row, rtol=1e-12, atol=1e-12, err_msg=f"{name} row {k}")


@pytest.mark.parametrize("name", ["AuvPlant", "AuvController"])
def test_fmu_state_restored_as_fmusim_did(name, archives3):
    """fmusim's save/restore run (fixture): 0 -> 1 s, serialize, a new instance deserializes and runs 1 -> 2 s on
    fmusim's grid (t = 1 + k·0.01). The same through fmpy's FMU3Slave gives fmusim's rows (1e-12)."""
    from fmi3_loop import Unit3

    a = archives3[name]
    outputs = [v for v in a.md.modelVariables if v.causality == "output"]

    def sample(slave):
        return [x for v in outputs for x in slave.getFloat64([v.valueReference], a.size(v))]

    first = Unit3(a, "first")
    first.slave.enterInitializationMode(startTime=0.0)
    first.slave.exitInitializationMode()
    for k in range(100):
        first.slave.doStep(k * 0.01, (k + 1) * 0.01 - k * 0.01)
    blob = first.slave.serializeFMUState(first.slave.getFMUState())
    first.free()
    second = Unit3(a, "second")
    state = second.slave.deserializeFMUState(blob)
    second.slave.setFMUState(state)
    rows = [[1.0] + sample(second.slave)]
    for k in range(100):
        t, t1 = 1.0 + k * 0.01, 1.0 + (k + 1) * 0.01
        second.slave.doStep(t, t1 - t)
        rows.append([t1] + sample(second.slave))
    second.free()
    columns, expected = _fmusim_rows(FMUSIM / f"{name}-restored.csv")
    assert columns[1:] == [v.name for v in outputs]
    assert len(rows) == len(expected) == 101
    np.testing.assert_allclose(np.array(rows), np.array(expected), rtol=1e-12, atol=1e-12)


def _scenario_with(source: Path, target: Path, archives: dict[str, Path]) -> Path:
    """`source` (a scenario of scenarios/) with its plant's and controller's archives replaced by `archives`."""
    text = source.read_text()
    for name, path in archives.items():
        old = f'fmu = "../target/fmu/{name}.fmu"'
        assert text.count(old) == 1, f"{source.name} has no single line {old}"
        text = text.replace(old, f'fmu = "{Path(path).resolve().as_posix()}"')
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(text)
    return target


def test_python_simulate_through_fmi3_equals_fmi2(fm, scenario_paths, fmu_paths, fmi3_paths, tmp_path):
    """fmu_master.simulate() of the paper scenario whose units are the FMI 3.0 archives: the FMI 2.0 run's columns, bit
    for bit, with overrides of an FMI 3.0 array parameter (numpy array), one of its elements and an Int32."""
    fmi2 = _scenario_with(scenario_paths["abstsmc"], tmp_path / "fmi2.toml", fmu_paths)
    fmi3 = _scenario_with(scenario_paths["abstsmc"], tmp_path / "fmi3.toml", fmi3_paths)
    overrides = {"controller.omega1": np.full(6, 0.5), "controller.gamma1[2]": 0.3, "plant.fault_thruster": 5}
    r2 = fm.simulate(fmi2, overrides, stop_time=SHORT_STOP)
    r3 = fm.simulate(fmi3, overrides, stop_time=SHORT_STOP)
    assert list(r3) == list(r2)
    for name, values in r2.items():
        assert np.array_equal(r3[name].view(np.uint64), values.view(np.uint64)), name
    plain = fm.simulate(fmi3, stop_time=SHORT_STOP)
    assert not np.array_equal(plain["controller.alpha[2]"], r3["controller.alpha[2]"]), "the overrides changed nothing"


def test_python_campaign_over_fmi3_units_equals_fmi2(fm, scenario_paths, fmu_paths, fmi3_paths, tmp_path):
    """fmu_master.run_campaign() with an FMI 3.0 base scenario writes the FMI 2.0 campaign's runs.csv bytes."""
    rows = {}
    for version, archives in [("fmi2", fmu_paths), ("fmi3", fmi3_paths)]:
        base = _scenario_with(scenario_paths["abstsmc"], tmp_path / f"{version}.toml", archives)
        campaign = tmp_path / f"{version}-campaign.toml"
        campaign.write_text(
            f'base = "{base.as_posix()}"\nstop_time = 30.0\nplan = "lhs"\nsamples = 4\nseed = 3\nmetrics = "auv"\n'
            '[[factors]]\ntarget = "plant.current_speed"\nuniform = [0.0, 0.3]\n'
            '[[factors]]\ntarget = "controller.omega1"\nlog_uniform = [0.01, 1.0]\n'
            '[paired]\ntarget = "controller.controller"\nvalues = [1, 2]\nlabels = ["BSTSMC", "ABSTSMC"]\n')
        report = fm.run_campaign(campaign, tmp_path / version, jobs=2, summary=False)
        assert (report.runs, report.ok) == (8, 8), version
        rows[version] = (tmp_path / version / "runs.csv").read_bytes()
    assert rows["fmi3"] == rows["fmi2"]
