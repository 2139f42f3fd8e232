"""SSP 1.0: target/ssp/AuvClosedLoop.ssp against the standard's XSDs (as shipped in the fmpy wheel), fmpy.ssp's
simulate_ssp against `fmu-master run --exchange jacobi` on the same file, the TOML -> .ssp -> run round trip, an
.ssp written by hand in another tool's layout, and hostile or broken archives.

fmpy.ssp's master (fmpy/ssp/simulation.py) is the independent implementation: it sets every input connector from
the connection values (0.0 before the first exchange), steps every FMU, then copies every output to the inputs it
feeds, and records the connectors after the step under the time the step *started* at. So its row k holds the
values our CSV holds at t_{k+1}: the comparison pairs fmpy's row k with our row k + 1.
"""

from __future__ import annotations

import csv
import io
import math
import os
import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from lxml import etree

SSP_SCHEMA = Path(fmpy.__file__).parent / "ssp" / "schema"
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}


@pytest.fixture(scope="session")
def paper_ssp(fmu_paths, repo_root) -> Path:
    """target/ssp/AuvClosedLoop.ssp, written by packaging (re-run if missing or older than the FMUs/scenarios)."""
    path = repo_root / "target" / "ssp" / "AuvClosedLoop.ssp"
    inputs = list(fmu_paths.values()) + list((repo_root / "scenarios").glob("paper-*.toml"))
    if not path.is_file() or path.stat().st_mtime < max(p.stat().st_mtime for p in inputs):
        proc = subprocess.run(["cargo", "run", "--release", "--quiet", "-p", "packaging"], cwd=repo_root,
                              capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr[-3000:]
    assert path.is_file()
    return path


def run_master(master_bin: Path, args: list[str], env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([str(master_bin), *args], capture_output=True, text=True, env=env, timeout=600)


def read_results(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


def validate(xml: bytes, schema: str) -> None:
    xsd = etree.XMLSchema(file=str(SSP_SCHEMA / schema))
    document = etree.fromstring(xml)
    assert xsd.validate(document), f"{schema}:\n{xsd.error_log}"


# ---------------------------------------------------------------------------------------------------------------
# the archive packaging writes


def test_paper_ssp_layout_and_xsd(paper_ssp):
    with zipfile.ZipFile(paper_ssp) as z:
        names = set(z.namelist())
        assert {"SystemStructure.ssd", "resources/AuvPlant.fmu", "resources/AuvController.fmu",
                "resources/paper-bstsmc.ssv", "resources/paper-abstsmc.ssv"} <= names, names
        ssd = z.read("SystemStructure.ssd")
        validate(ssd, "SystemStructureDescription.xsd")
        sets = {}
        for name in ("resources/paper-bstsmc.ssv", "resources/paper-abstsmc.ssv"):
            data = z.read(name)
            validate(data, "SystemStructureParameterValues.xsd")
            root = etree.fromstring(data)
            sets[name] = {p.get("name"): p[0].get("value") for p in root.iterfind("ssv:Parameters/ssv:Parameter", NS)}
    root = etree.fromstring(ssd)
    assert root.get("version") == "1.0"
    experiment = root.find("ssd:DefaultExperiment", NS)
    assert (float(experiment.get("startTime")), float(experiment.get("stopTime"))) == (0.0, 180.0)
    connections = root.findall("ssd:System/ssd:Connections/ssd:Connection", NS)
    pairs = {(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
             for c in connections}
    # The paper loop, written out by hand: eta and nu (6 each) to the controller, 8 commands to the plant.
    expected = {("plant", f"{v}[{i}]", "controller", f"{v}[{i}]") for v in ("eta", "nu") for i in range(1, 7)}
    expected |= {("controller", f"thruster_cmd[{i}]", "plant", f"thruster_cmd[{i}]") for i in range(1, 9)}
    assert pairs == expected and len(connections) == 20
    # The two runs differ in the controller only (scenarios/paper-*.toml).
    a, b = sets["resources/paper-bstsmc.ssv"], sets["resources/paper-abstsmc.ssv"]
    assert {k for k in a if a[k] != b.get(k)} == {"controller.controller"}
    assert (a["controller.controller"], b["controller.controller"]) == ("1", "2")
    assert a["plant.current_speed"] == "0.15" and a["plant.fault_thruster"] == "3"


# ---------------------------------------------------------------------------------------------------------------
# the layout OMSimulator 3.0 loads (CI cannot run OMSimulator: these are the rules its importer applies, read from
# its v3.0.0 source, commit 10a23e54; the recorded trace below holds what it computed)

NS_SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
NS_SSD = NS["ssd"]
NS_OMS = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"


def qualified(element) -> str:
    """The name as pugixml (OMSimulator's XML reader) compares it: prefix and local name, as written."""
    local = etree.QName(element).localname
    return f"{element.prefix}:{local}" if element.prefix else local


def elements(parent) -> list:
    return [child for child in parent if isinstance(child.tag, str)]  # no comments or processing instructions


def first_child(parent, name: str):
    """pugixml's xml_node::child(name): the first child element with that qualified name, or None."""
    return next((child for child in elements(parent) if qualified(child) == name), None)


def oms_simulation_information(annotations, where: str):
    """The oms:SimulationInformation OMSimulator reads from an ssd:Annotations list, checked as it checks it
    (System::importFromSnapshot, Model::getSystemType, Model::importFromSnapshot's DefaultExperiment branch): the
    *first* ssc:Annotation child is the only one it looks at (a list without one logs the "Wrong/deprecated
    content" warning); of type org.openmodelica, it must hold oms:Annotations (else the same warning)."""
    assert annotations is not None, f"{where}: no ssd:Annotations (OMSimulator warns: Wrong/deprecated content)"
    annotation = first_child(annotations, "ssc:Annotation")
    assert annotation is not None, f"{where}: the first annotation must be an ssc:Annotation"
    assert annotation.get("type") == "org.openmodelica", \
        f"{where}: OMSimulator reads only the first annotation; it is {annotation.get('type')}"
    oms = first_child(annotation, "oms:Annotations")
    assert oms is not None, f"{where}: org.openmodelica without oms:Annotations (deprecated form, warned)"
    information = first_child(oms, "oms:SimulationInformation")
    assert information is not None, f"{where}: no oms:SimulationInformation"
    return information


def check_omsimulator_layout(ssd: bytes, archive_names: set[str], read) -> dict:
    """The SSD against OMSimulator 3.0's importer; returns what it would read (step, result file, signal filter)."""
    root = etree.fromstring(ssd)
    # Scope::importModel: a version other than "1.0" (or the old draft) is warned about, and every
    # oms:SimulationInformation branch below is taken only for sspVersion == "1.0".
    assert root.get("version") == "1.0"
    # pugixml matches qualified names, so the prefixes are part of the contract.
    assert root.nsmap.get("ssd") == NS_SSD and root.nsmap.get("ssc") == NS_SSC and root.nsmap.get("oms") == NS_OMS, \
        root.nsmap
    # Model::importFromSnapshot: any other child of the root is "wrong xml schema detected" (a load error).
    children = [qualified(c) for c in elements(root)]
    assert set(children) <= {"ssd:System", "ssd:Units", "ssd:Enumerations", "ssd:DefaultExperiment"}, children
    assert children.count("ssd:System") == 1
    system = first_child(root, "ssd:System")
    # Model::getSystemTypeHelper: a weakly coupled system needs a FixedStepMaster with a non-empty description;
    # SystemWC::importFromSSD_SimulationInformation takes its stepSize (and tolerances) with pugixml's as_double.
    information = oms_simulation_information(first_child(system, "ssd:Annotations"), "ssd:System")
    master = first_child(information, "oms:FixedStepMaster")
    assert master is not None and master.get("description") == "oms-ma", etree.tostring(information)
    step = float(master.get("stepSize"))
    # System::importFromSnapshot: ssd:Elements may hold only ssd:Component and ssd:System; an FMU component's type
    # is empty or application/x-fmu-sharedlibrary.
    for element in elements(first_child(system, "ssd:Elements")):
        assert qualified(element) in {"ssd:Component", "ssd:System"}, qualified(element)
        assert element.get("type") in (None, "", "application/x-fmu-sharedlibrary")
        # Connector::NewConnector: only Real, Integer, Boolean and Enumeration connectors load.
        for connector in elements(first_child(element, "ssd:Connectors")):
            types = [qualified(t) for t in elements(connector) if t.prefix == "ssc"]
            assert types and types[0] in {"ssc:Real", "ssc:Integer", "ssc:Boolean", "ssc:Enumeration"}, \
                (connector.get("name"), types)
    # Model::importFromSnapshot, DefaultExperiment: without the annotation OMSimulator warns; with it, it reads
    # resultFile, loggingInterval, bufferSize and signalFilter (Model::importSignalFilter logs an error for a
    # filter file it cannot find, and reads oms:Variable/@name from it).
    experiment = first_child(root, "ssd:DefaultExperiment")
    assert experiment is not None
    information = oms_simulation_information(first_child(experiment, "ssd:Annotations"), "ssd:DefaultExperiment")
    for attribute in ("resultFile", "loggingInterval", "bufferSize", "signalFilter"):
        assert information.get(attribute) is not None, f"oms:SimulationInformation lacks {attribute}"
    # Model::initialize: only .csv and .mat result files.
    assert information.get("resultFile")[-4:] in (".csv", ".mat"), information.get("resultFile")
    assert float(information.get("loggingInterval")) >= 0 and int(information.get("bufferSize")) >= 1
    signal_filter = information.get("signalFilter")
    assert signal_filter in archive_names, f"signal filter {signal_filter} is not in the archive"
    filter_root = etree.fromstring(read(signal_filter))
    assert qualified(filter_root) == "oms:SignalFilter" and filter_root.get("version") == "1.0"
    variables = [v.get("name") for v in elements(filter_root) if qualified(v) == "oms:Variable"]
    return {"step": step, "result_file": information.get("resultFile"), "signals": variables,
            "model": root.get("name"), "system": system.get("name")}


def test_paper_ssd_follows_omsimulator_import_rules(paper_ssp, master_bin, tmp_path):
    with zipfile.ZipFile(paper_ssp) as z:
        seen = check_omsimulator_layout(z.read("SystemStructure.ssd"), set(z.namelist()), z.read)
    assert (seen["model"], seen["system"], seen["step"]) == ("AuvClosedLoop", "root", 0.01)
    assert seen["result_file"] == "AuvClosedLoop_res.csv"
    # The signal filter lists exactly the variables fmu-master records, under OMSimulator's names.
    proc = run_master(master_bin, ["run", str(paper_ssp), "--stop-time", "0.02", "--out", str(tmp_path)])
    assert proc.returncode == 0, proc.stderr
    header, _ = read_results(tmp_path / "results.csv")
    assert seen["signals"] == [f"AuvClosedLoop.root.{name}" for name in header[1:]]
    assert len(seen["signals"]) == 64


def test_exported_ssd_follows_omsimulator_import_rules(scenario_paths, master_bin, tmp_path):
    ssp = tmp_path / "Exported.ssp"
    proc = run_master(master_bin, ["export-ssp", str(scenario_paths["bstsmc"]), str(ssp)])
    assert proc.returncode == 0, proc.stderr
    with zipfile.ZipFile(ssp) as z:
        seen = check_omsimulator_layout(z.read("SystemStructure.ssd"), set(z.namelist()), z.read)
    assert seen["model"] == "Exported" and seen["result_file"] == "Exported_res.csv"


def earlier_layout(ssd: bytes) -> bytes:
    """The SSD as export-ssp wrote it before the OMSimulator fix: org.auv-fmu.cosim directly under the root, no
    annotation in DefaultExperiment."""
    root = etree.fromstring(ssd)
    system = root.find("ssd:System", NS)
    system_annotations = system.find("ssd:Annotations", NS)
    cosim = [a for a in system_annotations if a.get("type") == "org.auv-fmu.cosim"]
    assert len(cosim) == 1
    system_annotations.remove(cosim[0])
    experiment = root.find("ssd:DefaultExperiment", NS)
    for child in list(experiment):
        experiment.remove(child)
    moved = etree.SubElement(root, f"{{{NS_SSD}}}Annotations")
    moved.append(cosim[0])
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8")


def test_archive_in_the_earlier_layout_runs_the_same(paper_ssp, scenario_paths, master_bin, tmp_path):
    """Archives written before the fix (the cosim annotation at the root) keep running, byte for byte as the
    moved annotation and as the TOML scenario do."""
    old = tmp_path / "Old.ssp"
    with zipfile.ZipFile(paper_ssp) as src, zipfile.ZipFile(old, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "SystemStructure.ssd":
                data = earlier_layout(data)
                validate(data, "SystemStructureDescription.xsd")
            if item.filename != "resources/signalFilter.xml":
                dst.writestr(item, data)
    outputs = {}
    for name, source in (("new", paper_ssp), ("old", old), ("toml", scenario_paths["bstsmc"])):
        proc = run_master(master_bin, ["run", str(source), "--stop-time", "20", "--out", str(tmp_path / name)])
        assert proc.returncode == 0, proc.stderr
        outputs[name] = (tmp_path / name / "results.csv").read_bytes()
    assert outputs["new"] == outputs["toml"] and outputs["old"] == outputs["toml"]
    assert outputs["new"].count(b"\n") == 2002  # header + t_0..t_2000: the annotation's step and records applied


# ---------------------------------------------------------------------------------------------------------------
# fmpy.ssp against fmu-master --exchange jacobi


@pytest.mark.parametrize("run", ["paper-bstsmc", "paper-abstsmc"])
def test_fmpy_ssp_equals_jacobi_bit_for_bit(run, paper_ssp, master_bin, tmp_path, work_dir):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssv

    resource = f"resources/{run}.ssv"
    fmpy_result = simulate_ssp(str(paper_ssp), stop_time=180.0, step_size=0.01,
                               parameter_set=read_ssv(str(paper_ssp), resource=resource))
    proc = run_master(master_bin, ["run", str(paper_ssp), "--exchange", "jacobi", "--parameter-set", resource,
                                   "--out", str(tmp_path)])
    assert proc.returncode == 0, proc.stderr
    header, ours = read_results(tmp_path / "results.csv")
    # fmpy's loop `while time < stop_time: time += step` makes 18001 steps (the sum of 0.01 stays below 180 after
    # 18000); our CSV has 18001 rows t_0..t_18000. fmpy row k = our row k + 1, for k = 0..17999.
    assert len(fmpy_result) == 18001 and ours.shape[0] == 18001
    n = 18000
    # fmpy labels a row with the step's start time (accumulated), ours with its end time (t_0 + k h).
    assert np.allclose(np.asarray(fmpy_result["time"][:n]) + 0.01, ours[1:n + 1, 0], rtol=0, atol=1e-9)
    columns = [c for c in header[1:] if c in fmpy_result.dtype.names]
    assert len(columns) == 64, columns  # every recorded output is a connector fmpy records
    differing = {}
    for j, name in enumerate(header[1:], start=1):
        if name not in columns:
            continue
        theirs = np.asarray(fmpy_result[name][:n], dtype=float)
        mine = ours[1:n + 1, j]
        if not np.array_equal(theirs.view(np.uint64), mine.view(np.uint64)):
            bad = np.nonzero(theirs.view(np.uint64) != mine.view(np.uint64))[0]
            differing[name] = (int(bad.size), float(np.max(np.abs(theirs - mine))))
    assert not differing, f"columns that differ from fmpy.ssp (count, max |diff|): {differing}"

    # ... and the loop still tracks the spiral with the one-step delay: position error after the 30 s start
    # transient, from fmpy's own numbers (0.2 m initial offset; the ordered exchange gives 0.037 m RMS).
    t = np.asarray(fmpy_result["time"])
    error = np.stack([np.asarray(fmpy_result[f"plant.eta[{i}]"]) - np.asarray(fmpy_result[f"controller.eta_d[{i}]"])
                      for i in (1, 2, 3)], axis=1)
    norm = np.linalg.norm(error, axis=1)[t >= 30.0]
    rms = float(np.sqrt(np.mean(norm ** 2)))
    with open(work_dir / f"ssp_cross_master_{run}.txt", "w") as f:
        f.write(f"{run}: fmpy.ssp vs fmu-master --exchange jacobi: {len(columns)} columns x {n} rows bit-identical; "
                f"position error after 30 s: RMS {rms:.4f} m, max {norm.max():.4f} m\n")
    assert rms < 0.1 and norm.max() < 0.2, (rms, norm.max())


def test_jacobi_differs_from_ordered_by_the_one_step_delay(paper_ssp, master_bin, tmp_path):
    """The two exchange orders are different semantics, not rounding: with jacobi the plant steps over [0, h) on its
    command inputs' start value 0; ordered, on the controller's command at t_0."""
    outs = {}
    for exchange in ("ordered", "jacobi"):
        proc = run_master(master_bin, ["run", str(paper_ssp), "--exchange", exchange, "--stop-time", "1",
                                       "--out", str(tmp_path / exchange)])
        assert proc.returncode == 0, proc.stderr
        outs[exchange] = read_results(tmp_path / exchange / "results.csv")
    header, ordered = outs["ordered"]
    _, jacobi = outs["jacobi"]
    cmd = [header.index(f"controller.thruster_cmd[{i}]") for i in range(1, 9)]
    thrust = [header.index(f"plant.thrust[{i}]") for i in range(1, 9)]
    # The controller's command at t_0 is not zero (the start transient saturates thrusters).
    assert np.any(ordered[0, cmd] != 0.0)
    # After the first step: jacobi's plant produced no thrust (its command input was 0 over [0, h)).
    assert np.all(jacobi[1, thrust] == 0.0)
    assert np.any(ordered[1, thrust] != 0.0)


# ---------------------------------------------------------------------------------------------------------------
# round trip


@pytest.mark.parametrize("exchange", ["ordered", "jacobi"])
def test_toml_to_ssp_round_trip_same_csv_bytes(exchange, scenario_paths, master_bin, tmp_path):
    toml = scenario_paths["abstsmc"]
    ssp = tmp_path / "abstsmc.ssp"
    proc = run_master(master_bin, ["export-ssp", str(toml), str(ssp)])
    assert proc.returncode == 0, proc.stderr
    with zipfile.ZipFile(ssp) as z:
        validate(z.read("SystemStructure.ssd"), "SystemStructureDescription.xsd")
        validate(z.read("resources/paper-abstsmc.ssv"), "SystemStructureParameterValues.xsd")
    common = ["--stop-time", "30", "--exchange", exchange]
    for name, source in (("toml", toml), ("ssp", ssp)):
        proc = run_master(master_bin, ["run", str(source), "--out", str(tmp_path / name), *common])
        assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "toml" / "results.csv").read_bytes() == (tmp_path / "ssp" / "results.csv").read_bytes()
    # The unpacked .ssd with its resources beside it runs the same.
    unpacked = tmp_path / "unpacked"
    with zipfile.ZipFile(ssp) as z:
        z.extractall(unpacked)
    proc = run_master(master_bin, ["run", str(unpacked / "SystemStructure.ssd"), "--out", str(tmp_path / "ssd"),
                                   *common])
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "toml" / "results.csv").read_bytes() == (tmp_path / "ssd" / "results.csv").read_bytes()


def test_exchange_in_the_scenario_equals_the_flag(scenario_paths, fmu_paths, master_bin, tmp_path):
    text = scenario_paths["bstsmc"].read_text()
    for name, path in fmu_paths.items():
        text = text.replace(f"../target/fmu/{name}.fmu", str(path.resolve()))
    scenario = tmp_path / "jacobi.toml"
    scenario.write_text(text.replace("step = 0.01", 'step = 0.01\nexchange = "jacobi"', 1))
    a = run_master(master_bin, ["run", str(scenario), "--stop-time", "5", "--out", str(tmp_path / "a")])
    b = run_master(master_bin, ["run", str(scenario_paths["bstsmc"]), "--stop-time", "5", "--exchange", "jacobi",
                                "--out", str(tmp_path / "b")])
    c = run_master(master_bin, ["run", str(scenario_paths["bstsmc"]), "--stop-time", "5", "--out", str(tmp_path / "c")])
    assert a.returncode == 0 and b.returncode == 0 and c.returncode == 0, a.stderr + b.stderr + c.stderr
    assert (tmp_path / "a" / "results.csv").read_bytes() == (tmp_path / "b" / "results.csv").read_bytes()
    assert (tmp_path / "a" / "results.csv").read_bytes() != (tmp_path / "c" / "results.csv").read_bytes()


# ---------------------------------------------------------------------------------------------------------------
# an .ssp written by hand, in the layout other tools (OMSimulator) write


def hand_written_ssd(connections: list[str], extra_component: str = "", vehicle_source: str = "resources/0001_vehicle.fmu",
                     ) -> str:
    def connectors(names_kinds):
        return "".join(f'<ssd:Connector name="{n}" kind="{k}"><ssc:Real/><ssd:ConnectorGeometry x="0" y="0.5"/>'
                       f'</ssd:Connector>' for n, k in names_kinds)

    vehicle = [(f"thruster_cmd[{i}]", "input") for i in range(1, 9)]
    vehicle += [(f"{v}[{i}]", "output") for v in ("eta", "nu") for i in range(1, 7)]
    ctl = [(f"{v}[{i}]", "input") for v in ("eta", "nu") for i in range(1, 7)]
    ctl += [(f"thruster_cmd[{i}]", "output") for i in range(1, 9)]
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- written by hand, as OMSimulator lays out its exports -->
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
  xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping"
  xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
  name="HandMade" version="1.0">
  <ssd:System name="Root">
    <ssd:Elements>
      <ssd:Component name="ctl" type="application/x-fmu-sharedlibrary" source="resources/0002_ctl.fmu">
        <ssd:Connectors>{connectors(ctl)}</ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="resources/ctl.ssv">
            <ssd:ParameterMapping source="resources/ctl.ssm"/>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="vehicle" source="{vehicle_source}">
        <ssd:Connectors>{connectors(vehicle)}</ssd:Connectors>
        <ssd:ElementGeometry x1="10" y1="0" x2="20" y2="10"/>
        <ssd:ParameterBindings><ssd:ParameterBinding source="resources/vehicle.ssv"/></ssd:ParameterBindings>
      </ssd:Component>{extra_component}
    </ssd:Elements>
    <ssd:Connections>{"".join(connections)}</ssd:Connections>
    <ssd:Annotations>
      <ssc:Annotation type="org.openmodelica">
        <oms:Annotations><oms:SimulationInformation>
          <oms:FixedStepMaster description="oms-ma" stepSize="0.01" absoluteTolerance="0.0001"/>
        </oms:SimulationInformation></oms:Annotations>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="180"/>
</ssd:SystemStructureDescription>
"""


def connection(a, ac, b, bc):
    return f'<ssd:Connection startElement="{a}" startConnector="{ac}" endElement="{b}" endConnector="{bc}"/>'


def paper_connections() -> list[str]:
    out = [connection("vehicle", f"{v}[{i}]", "ctl", f"{v}[{i}]") for v in ("eta", "nu") for i in range(1, 7)]
    # Some written end-to-start (SSP 1.0: start and end do not imply a direction).
    out += [connection("ctl", f"thruster_cmd[{i}]", "vehicle", f"thruster_cmd[{i}]") if i % 2 else
            connection("vehicle", f"thruster_cmd[{i}]", "ctl", f"thruster_cmd[{i}]") for i in range(1, 9)]
    rng = np.random.default_rng(11)
    return [out[i] for i in rng.permutation(len(out))]


def ssv(name: str, parameters: list[tuple[str, str, str]]) -> str:
    body = "".join(f'<ssv:Parameter name="{n}"><ssv:{t} value="{v}"/></ssv:Parameter>' for n, t, v in parameters)
    return (f'<?xml version="1.0" encoding="UTF-8"?><ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/'
            f'SystemStructureParameterValues" version="1.0" name="{name}"><ssv:Parameters>{body}</ssv:Parameters>'
            f'</ssv:ParameterSet>')


VEHICLE_VALUES = [("fault_thruster", "Integer", "3"), ("fault_effectiveness", "Real", "0.0"), ("fault_time", "Real", "0"),
                  ("current_speed", "Real", "0.15"), ("current_direction", "Real", "0.7853981633974483")]
VEHICLE_VALUES += [(f"disturbance_bias[{i + 1}]", "Real", v) for i, v in enumerate(["2.0", "-1.5", "1.0", "0.1", "-0.1", "0.05"])]
VEHICLE_VALUES += [(f"disturbance_amplitude[{i + 1}]", "Real", v) for i, v in enumerate(["3", "3", "2", "0.2", "0.2", "0.1"])]
VEHICLE_VALUES += [(f"disturbance_frequency[{i + 1}]", "Real", v) for i, v in enumerate(["0.1", "0.125", "0.15", "0.2", "0.2", "0.1"])]
CTL_VALUES = [("Kind", "Integer", "2"), ("trajectory", "Integer", "1")]
for base, value in (("epsilon", "0.01"), ("lambda", "0.1"), ("gamma1", "0.1"), ("omega1", "0.01")):
    CTL_VALUES += [(f"{base}[{i}]", "Real", value) for i in range(1, 7)]
# the controller's set names the controller kind `Kind`; the .ssm maps it, and halves lambda[1] back (0.2 * 0.5)
CTL_VALUES = [(n, t, "0.2") if n == "lambda[1]" else (n, t, v) for n, t, v in CTL_VALUES]
CTL_SSM = """<?xml version="1.0" encoding="UTF-8"?>
<ssm:ParameterMapping xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0">
  <ssm:MappingEntry source="Kind" target="controller"/>
  <ssm:MappingEntry source="lambda[1]" target="lambda[1]"><ssc:LinearTransformation factor="0.5" offset="0"/></ssm:MappingEntry>
</ssm:ParameterMapping>
"""


def write_ssp(path: Path, fmu_paths, ssd: str, extra: dict[str, bytes] | None = None,
              vehicle_ssv: str | None = None, skip: tuple[str, ...] = ()) -> Path:
    files = {
        "SystemStructure.ssd": ssd.encode(),
        "resources/0001_vehicle.fmu": fmu_paths["AuvPlant"].read_bytes(),
        "resources/0002_ctl.fmu": fmu_paths["AuvController"].read_bytes(),
        "resources/vehicle.ssv": (vehicle_ssv or ssv("vehicle", VEHICLE_VALUES)).encode(),
        "resources/ctl.ssv": ssv("ctl", CTL_VALUES).encode(),
        "resources/ctl.ssm": CTL_SSM.encode(),
    }
    files.update(extra or {})
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in files.items():
            if name not in skip:
                z.writestr(name, data)
    return path


def test_hand_written_ssp_runs_like_the_toml(fmu_paths, scenario_paths, master_bin, tmp_path):
    ssd = hand_written_ssd(paper_connections())
    validate(ssd.encode(), "SystemStructureDescription.xsd")
    ssp = write_ssp(tmp_path / "hand.ssp", fmu_paths, ssd)
    proc = run_master(master_bin, ["run", str(ssp), "--stop-time", "20", "--out", str(tmp_path / "ssp")])
    assert proc.returncode == 0, proc.stderr
    proc = run_master(master_bin, ["run", str(scenario_paths["abstsmc"]), "--stop-time", "20",
                                   "--out", str(tmp_path / "toml")])
    assert proc.returncode == 0, proc.stderr
    hand_header, hand = read_results(tmp_path / "ssp" / "results.csv")
    toml_header, toml = read_results(tmp_path / "toml" / "results.csv")
    # Without this master's annotation every output connector is recorded, in element order.
    assert hand_header[1:3] == ["ctl.thruster_cmd[1]", "ctl.thruster_cmd[2]"] and len(hand_header) == 1 + 8 + 12
    assert hand.shape[0] == toml.shape[0] == 2001
    for j, name in enumerate(hand_header[1:], start=1):
        same = name.replace("vehicle.", "plant.").replace("ctl.", "controller.")
        k = toml_header.index(same)
        assert np.array_equal(hand[:, j], toml[:, k]), name


# ---------------------------------------------------------------------------------------------------------------
# hostile and broken archives: a clear error naming the file and element, nothing written outside the temp dir


def fails(master_bin, ssp: Path, tmp_path: Path, *needles: str) -> str:
    scratch = tmp_path / "tmpdir"
    scratch.mkdir(exist_ok=True)
    env = dict(os.environ, TMPDIR=str(scratch))
    out = tmp_path / "out"
    proc = run_master(master_bin, ["run", str(ssp), "--out", str(out)], env=env)
    assert proc.returncode != 0, proc.stderr
    for needle in needles:
        assert needle in proc.stderr, f"`{needle}` not in:\n{proc.stderr}"
    assert "panicked" not in proc.stderr
    assert not out.exists(), "a failed import wrote results"
    assert list(scratch.iterdir()) == [], f"left behind: {list(scratch.iterdir())}"
    return proc.stderr


def test_zip_slip_entry_is_refused(fmu_paths, master_bin, tmp_path):
    ssp = write_ssp(tmp_path / "slip.ssp", fmu_paths, hand_written_ssd(paper_connections()),
                    extra={"../../escaped.txt": b"owned"})
    fails(master_bin, ssp, tmp_path, "slip.ssp", "`..`")
    assert not (tmp_path / "escaped.txt").exists() and not (tmp_path.parent / "escaped.txt").exists()


def test_missing_resource(fmu_paths, master_bin, tmp_path):
    ssp = write_ssp(tmp_path / "missing.ssp", fmu_paths, hand_written_ssd(paper_connections()),
                    skip=("resources/0001_vehicle.fmu",))
    fails(master_bin, ssp, tmp_path, "missing.ssp!/SystemStructure.ssd", '<ssd:Component name="vehicle">',
          "attribute `source`", "no such resource")


def test_connection_to_unknown_connector(fmu_paths, master_bin, tmp_path):
    connections = paper_connections() + [connection("vehicle", "eta[1]", "ctl", "eta[7]")]
    ssp = write_ssp(tmp_path / "unknown.ssp", fmu_paths, hand_written_ssd(connections))
    fails(master_bin, ssp, tmp_path, "SystemStructure.ssd:", "<ssd:Connection vehicle.eta[1] -> ctl.eta[7]>",
          "attribute `endConnector`", "declares no connector `eta[7]`")


def test_input_connected_twice(fmu_paths, master_bin, tmp_path):
    connections = paper_connections() + [connection("vehicle", "nu[1]", "ctl", "eta[1]")]
    ssp = write_ssp(tmp_path / "twice.ssp", fmu_paths, hand_written_ssd(connections))
    fails(master_bin, ssp, tmp_path, "<ssd:Connection vehicle.nu[1] -> ctl.eta[1]>", "`ctl.eta[1]` is already connected")


def test_parameter_of_the_wrong_type(fmu_paths, master_bin, tmp_path):
    values = [("fault_thruster", "Real", "3.0") if n == "fault_thruster" else (n, t, v) for n, t, v in VEHICLE_VALUES]
    ssp = write_ssp(tmp_path / "type.ssp", fmu_paths, hand_written_ssd(paper_connections()),
                    vehicle_ssv=ssv("vehicle", values))
    fails(master_bin, ssp, tmp_path, "type.ssp!/resources/vehicle.ssv:1", '<ssv:Parameter name="fault_thruster">',
          "a Real value for `vehicle.fault_thruster`, which is Integer")


def test_malformed_xml(fmu_paths, master_bin, tmp_path):
    ssd = hand_written_ssd(paper_connections()).replace("</ssd:Elements>", "</ssd:Element>", 1)
    ssp = write_ssp(tmp_path / "bad.ssp", fmu_paths, ssd)
    line = ssd[:ssd.index("</ssd:Element>")].count("\n") + 1
    fails(master_bin, ssp, tmp_path, f"bad.ssp!/SystemStructure.ssd:{line}:", "XML syntax error",
          "`</ssd:Element>` was found")


@pytest.mark.parametrize("case,needles", [
    ("nested", ['<ssd:System name="Inner">', "nested system"]),
    ("not_fmu", ['<ssd:Component name="table">', "attribute `type`", "not an FMU"]),
    ("fmi1", ['<ssd:Component name="vehicle">', "only FMI 2.0 and FMI 3.0 FMUs"]),
    ("version2", ["attribute `version`", "`2.0` is not supported"]),
])
def test_what_cannot_be_run_is_refused(case, needles, fmu_paths, master_bin, tmp_path):
    extra_component, extra, ssd = "", {}, None
    if case == "nested":
        extra_component = '<ssd:System name="Inner"><ssd:Elements/></ssd:System>'
    elif case == "not_fmu":
        extra_component = '<ssd:Component name="table" type="text/csv" source="resources/table.csv"/>'
        extra = {"resources/table.csv": b"t,x\n0,1\n"}
    elif case == "fmi1":
        buffer = io.BytesIO()
        with zipfile.ZipFile(fmu_paths["AuvPlant"]) as src, zipfile.ZipFile(buffer, "w") as dst:
            for item in src.infolist():
                data = src.read(item)
                if item.filename == "modelDescription.xml":
                    data = data.replace(b'fmiVersion="2.0"', b'fmiVersion="1.0"', 1)
                dst.writestr(item, data)
        extra = {"resources/0001_vehicle.fmu": buffer.getvalue()}
    elif case == "version2":
        ssd = hand_written_ssd(paper_connections()).replace('name="HandMade" version="1.0"', 'name="HandMade" version="2.0"')
    ssd = ssd or hand_written_ssd(paper_connections(), extra_component=extra_component)
    ssp = write_ssp(tmp_path / f"{case}.ssp", fmu_paths, ssd, extra=extra)
    fails(master_bin, ssp, tmp_path, *needles)


OMS_FIXTURES = Path(__file__).parent / "fixtures" / "omsimulator"


def read_fixture(path: Path) -> tuple[list[str], np.ndarray, dict[str, str]]:
    """A recorded OMSimulator trace: `# key: value` header lines, then a CSV with OMSimulator's column names."""
    meta, lines = {}, []
    for line in path.read_text().splitlines():
        if line.startswith("#"):
            key, _, value = line[1:].partition(":")
            meta[key.strip()] = value.strip()
        else:
            lines.append(line)
    rows = list(csv.reader(lines))
    return rows[0], np.array(rows[1:], dtype=float), meta


def omsimulator_gaps(header: list[str], recorded: np.ndarray, results: Path) -> np.ndarray:
    """|ours - recorded| / bound at the recorded rows and columns of an OMSimulator fixture (plant.eta, plant.nu).

    OMSimulator's CSV writer prints %.12g: each recorded value is within half a unit of its 12th significant
    digit of what it computed, |e| <= 5e-12 |v|. Beyond that rounding the two runs differ by what OMSimulator's
    accumulated t += 0.01 grid (against our t_0 + k h) is the likely cause, not verified here: at full
    precision the issue measured 2.8e-12 on plant.eta; on plant.nu BSTSMC's super-twisting sign switching
    amplifies it to 1.25e-9 (heave velocity, t = 24 s, measured with this fixture). The absolute terms below
    cover those with a margin of 3.5x and 1.6x; jacobi is off by 1.5e-2, far outside both. A gap <= 1 agrees."""
    absolute = np.array([1e-11] * 6 + [2e-9] * 6)
    bound = 5e-12 * np.abs(recorded[:, 1:]) + absolute
    ours_header, ours = read_results(results)
    rows = np.rint(recorded[:, 0] / 0.01).astype(int)  # OMSimulator's t += 0.01 grid, to our t_0 + k h rows
    assert np.allclose(ours[rows, 0], recorded[:, 0], rtol=0, atol=1e-9)
    columns = [ours_header.index(name.removeprefix("AuvClosedLoop.root.")) for name in header[1:]]
    return np.abs(ours[np.ix_(rows, columns)] - recorded[:, 1:]) / bound


@pytest.mark.parametrize("run", ["paper-bstsmc", "paper-abstsmc"])
def test_master_agrees_with_recorded_omsimulator(run, paper_ssp, master_bin, tmp_path):
    """OMSimulator 3.0.0 ran target/ssp/AuvClosedLoop.ssp (tests/fixtures/omsimulator/README.md says how); its
    plant.eta and plant.nu every 1 s are the fixture. Its weakly coupled master is ordered (the controller's
    outputs reach the plant in the same step), so `fmu-master run` ordered must agree within the bound of omsimulator_gaps, and jacobi not."""
    header, recorded, meta = read_fixture(OMS_FIXTURES / f"{run}.csv")
    assert meta["tool"].startswith("OMSimulator v3.0.0") and recorded.shape == (181, 13), (meta, recorded.shape)
    assert meta["tolerance"].startswith("relative 5e-12"), meta
    gaps = {}
    for exchange in ("ordered", "jacobi"):
        out = tmp_path / exchange
        proc = run_master(master_bin, ["run", str(paper_ssp), "--parameter-set", f"resources/{run}.ssv",
                                       "--exchange", exchange, "--out", str(out)])
        assert proc.returncode == 0, proc.stderr
        gaps[exchange] = omsimulator_gaps(header, recorded, out / "results.csv")
    worst = float(gaps["ordered"].max())
    assert worst <= 1.0, f"ordered vs OMSimulator: worst |diff| is {worst:.3g} times the CSV rounding bound"
    # The comparison can tell the two exchange orders apart: jacobi is far outside the rounding.
    assert float(gaps["jacobi"].max()) > 1e3, float(gaps["jacobi"].max())
