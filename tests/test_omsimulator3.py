"""OMSimulator built from its main branch (tests/fixtures/omsimulator3/README.md: commit, build, commands) does
not run our FMI 3.0 archives: it reads FMI 3.0 ModelStructure dependencies as FMI 2.0 variable indices, and it
reads and writes every FMI 3.0 variable as one value, so our arrays are refused. CI cannot build OMSimulator, so
these tests hold its recorded output to the current FMUs: every refusal it printed is the answer our FMUs give
today to the call it made (if an FMU changes that answer, the recording is stale and needs redoing), the calls
done as FMI 3.0 says succeed, and fmu-master's FMI 3.0 run agrees with the loop OMSimulator did compute, through
the FMI 2.0 archives.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from fmpy.fmi1 import FMICallException
from lxml import etree

from fmi3_loop import Unit3, load_archive3
from test_ssp import OMS_FIXTURES, omsimulator_gaps, read_fixture, run_master

OMS3_FIXTURES = Path(__file__).parent / "fixtures" / "omsimulator3"
TRANSCRIPTS = ["elements.txt", "arrays.txt", "elements-nodeps.txt", "arrays-nodeps.txt", "python-arrays.txt",
               "python-plant.txt"]
# How OMSimulator prints a message of the FMU's logger: "[fmi3logger] [fmi3Error] <category>: <message>".
FMU_MESSAGE = re.compile(r"\[fmi3logger\] \[fmi3Error\] (\w+): (.*)$")
FMI3_ERROR = 3


def recorded_fmu_errors() -> set[tuple[str, str]]:
    """(category, message) of every fmi3Error our FMUs logged in OMSimulator's runs."""
    found = set()
    for name in TRANSCRIPTS:
        for line in (OMS3_FIXTURES / name).read_text().splitlines():
            if m := FMU_MESSAGE.search(line):
                found.add((m[1], m[2]))
    return found


@pytest.fixture(scope="module")
def archives3(fmu_paths, tmp_path_factory):
    return {name: load_archive3(p.with_name(f"{name}-fmi3.fmu"), tmp_path_factory.mktemp(f"{name}-oms3"))
            for name, p in fmu_paths.items()}


def last_error(unit: Unit3) -> tuple[str, str]:
    status, _, text = unit.messages[-1].partition("] ")
    assert status == f"[{FMI3_ERROR}", unit.messages[-1]
    category, _, message = text.partition(": ")
    return category, message


def test_recorded_refusals_are_what_the_fmus_answer(archives3):
    """OMSimulator (ComponentFMU3CS::getReal) calls fmi3GetFloat64(vr, 1, &value, 1) for every Float64 variable,
    so each array read asks for one value of an array of n; it then calls fmi3Terminate in Initialization Mode,
    which FMI 3.0 does not allow (the Reference FMUs' MASK_fmi3Terminate leaves it out too). Each message it
    printed must be the one an FMU logs for that call now; a one-value read of a scalar and the whole-array
    read of the same array succeed."""
    recorded = recorded_fmu_errors()
    reads = {m for c, m in recorded if m.startswith("fmi3GetFloat64")}
    assert {c for c, _ in recorded} == {"logStatusError"} and len(reads) == 3, recorded  # arrays of 3, 6 and 24
    answers = set()
    for name, archive in archives3.items():
        unit = Unit3(archive, f"{name}-oms3")
        try:
            unit.slave.enterInitializationMode(startTime=0.0, stopTime=180.0)
            for v in archive.md.modelVariables:
                if v.type != "Float64":
                    continue
                n = archive.size(v)
                if n == 1:
                    assert len(unit.slave.getFloat64([v.valueReference], nValues=1)) == 1
                    continue
                with pytest.raises(FMICallException):
                    unit.slave.getFloat64([v.valueReference], nValues=1)
                answers.add(last_error(unit))
                assert len(unit.slave.getFloat64([v.valueReference], nValues=n)) == n
            with pytest.raises(FMICallException):
                unit.slave.terminate()
            answers.add(last_error(unit))
            unit.slave.exitInitializationMode()
            unit.slave.terminate()
        finally:
            unit.slave.freeInstance()
    missing = recorded - answers
    assert not missing, f"OMSimulator printed refusals our FMUs no longer give: {sorted(missing)}"


def omsimulator_dependency_warning(md: etree._Element) -> str | None:
    """OMSimulator main's reading of an FMI 3.0 <ModelStructure>, written from its source (Values.cpp,
    ComponentFMU3CS::initializeDependencyGraph_outputs): the Outputs keyed by valueReference in a sorted map, the
    k-th paired with the k-th output variable in ModelVariables order, and each dependency taken as a 1-based
    index into ModelVariables; the first one outside 1..N stops the FMU with this warning."""
    variables = list(md.find("ModelVariables"))
    outputs = [v for v in variables if v.get("causality") == "output"]
    entries = sorted((int(o.get("valueReference")), o.get("dependencies")) for o in md.find("ModelStructure")
                     if o.tag == "Output")
    for output, (_, dependencies) in zip(outputs, entries):
        for index in map(int, (dependencies or "").split()):
            if index < 1 or index > len(variables):
                return (f"warning: Output {output.get('name')} has bad dependency on variable with index {index} "
                        f"which couldn't be resolved")
    return None


def test_recorded_dependency_refusal_is_a_value_reference_read_as_an_index(archives3):
    """FMI 3.0 lists value references in `dependencies` (FMI 2.0 listed indices). Every dependency of both
    FMUs is the value reference of one of their variables, an input for an Output; read as indices, the
    controller's `eta` (value reference 0) is the index OMSimulator could not resolve, and the plant (Outputs
    without dependencies) passes, as the recordings show."""
    warnings = {}
    for name, archive in archives3.items():
        md = etree.fromstring((archive.unzipdir / "modelDescription.xml").read_bytes())
        by_vr = {int(v.get("valueReference")): v for v in md.find("ModelVariables")}
        for entry in md.find("ModelStructure"):
            for vr in map(int, (entry.get("dependencies") or "").split()):
                assert vr in by_vr, (name, entry.attrib)
                if entry.tag == "Output":
                    assert by_vr[vr].get("causality") == "input", (name, entry.attrib, by_vr[vr].attrib)
        warnings[name] = omsimulator_dependency_warning(md)
    assert warnings["AuvPlant"] is None, warnings
    for transcript in ("elements.txt", "arrays.txt", "python-arrays.txt"):
        assert warnings["AuvController"] in (OMS3_FIXTURES / transcript).read_text().splitlines(), transcript
    assert "bad dependency" not in (OMS3_FIXTURES / "python-plant.txt").read_text()


@pytest.mark.parametrize("run", ["paper-bstsmc", "paper-abstsmc"])
def test_master_fmi3_agrees_with_the_loop_omsimulator_computed(run, repo_root, fmu_paths, master_bin, tmp_path):
    """The closest run OMSimulator main did compute: the packaged FMI 2.0 SSP, whose plant.eta and plant.nu
    equal tests/fixtures/omsimulator bit for bit (README.md of omsimulator3 says how that was checked).
    `fmu-master run` of the paper scenario with the -fmi3.fmu archives must agree with it within the
    rounding bound of that fixture (test_ssp.omsimulator_gaps says why those digits)."""
    header, recorded, _ = read_fixture(OMS_FIXTURES / f"{run}.csv")
    text = (repo_root / "scenarios" / f"{run}.toml").read_text()
    for name, path in fmu_paths.items():
        assert f'"../target/fmu/{name}.fmu"' in text, name
        text = text.replace(f'"../target/fmu/{name}.fmu"', f'"{path.with_name(f"{name}-fmi3.fmu")}"')
    scenario = tmp_path / f"{run}-fmi3.toml"
    scenario.write_text(text)
    proc = run_master(master_bin, ["run", str(scenario), "--out", str(tmp_path / "out")])
    assert proc.returncode == 0, proc.stderr
    worst = float(omsimulator_gaps(header, recorded, tmp_path / "out" / "results.csv").max())
    assert worst <= 1.0, f"FMI 3.0 run vs OMSimulator: worst |diff| is {worst:.3g} times the CSV rounding bound"
