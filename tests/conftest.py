"""Session fixtures of the fmpy suite: the packaged FMUs, the Rust master, the scenarios.

Prerequisites are built, never skipped:
- the FMUs (target/fmu/AuvPlant.fmu, AuvController.fmu) by `cargo run --release -p packaging`, once per session,
  when an archive is missing or older than any source that goes into it (./run-tests packages them before pytest,
  so there they are only located);
- the master by `cargo build --release -p fmu-master` (cargo itself decides whether anything is out of date).
A failing build, or an artefact still missing afterwards, fails every test that needs it. Any test that would
be reported as skipped is reported as failed instead: a skipped check is not a passed one.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from fmu_harness import FmuArchive, load_archive  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
FMU_DIR = REPO / "target" / "fmu"
MASTER_BIN = REPO / "target" / "release" / "fmu-master"
SCENARIOS = REPO / "scenarios"
# everything that goes into an .fmu archive
FMU_SOURCES = ["fmi2", "fmi3", "auv", "fmu-plant", "fmu-controller", "modelDescription", "packaging", "Cargo.toml", "Cargo.lock"]
FMU_NAMES = ("AuvPlant", "AuvController")

_build_notes: list[str] = []


def _newest_source_mtime() -> float:
    newest = 0.0
    for entry in FMU_SOURCES:
        p = REPO / entry
        files = [p] if p.is_file() else [f for f in p.rglob("*") if f.is_file()]
        for f in files:
            newest = max(newest, f.stat().st_mtime)
    return newest


def _run(cmd: list[str], what: str) -> None:
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
    if proc.returncode != 0:
        pytest.fail(f"{what} failed: `{' '.join(cmd)}` exited {proc.returncode}\n{proc.stderr[-4000:]}", pytrace=False)


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO


@pytest.fixture(scope="session")
def fmu_paths() -> dict[str, Path]:
    paths = {name: FMU_DIR / f"{name}.fmu" for name in FMU_NAMES}
    missing = [p for p in paths.values() if not p.is_file()]
    newest = _newest_source_mtime()
    stale = [p for p in paths.values() if p.is_file() and p.stat().st_mtime < newest]
    if missing or stale:
        reason = "missing: " + ", ".join(p.name for p in missing) if missing else "older than sources: " + ", ".join(
            p.name for p in stale)
        _build_notes.append(f"packaged the FMUs with `cargo run --release -p packaging` ({reason})")
        _run(["cargo", "run", "--release", "--quiet", "-p", "packaging"], "packaging the FMUs")
    else:
        _build_notes.append("FMUs in target/fmu/ are up to date (not rebuilt)")
    for p in paths.values():
        assert p.is_file(), f"{p} does not exist after `cargo run --release -p packaging`"
    return paths


@pytest.fixture(scope="session")
def archives(fmu_paths, tmp_path_factory) -> dict[str, FmuArchive]:
    """Both FMUs, extracted once per session, keyed "AuvPlant" / "AuvController"."""
    return {name: load_archive(path, tmp_path_factory.mktemp(name)) for name, path in fmu_paths.items()}


@pytest.fixture(scope="session")
def plant(archives) -> FmuArchive:
    return archives["AuvPlant"]


@pytest.fixture(scope="session")
def controller(archives) -> FmuArchive:
    return archives["AuvController"]


@pytest.fixture(scope="session")
def master_bin() -> Path:
    _run(["cargo", "build", "--release", "--quiet", "-p", "fmu-master"], "building fmu-master")
    assert MASTER_BIN.is_file() and os.access(MASTER_BIN, os.X_OK), f"{MASTER_BIN} missing after cargo build"
    return MASTER_BIN


@pytest.fixture(scope="session")
def scenario_paths() -> dict[str, Path]:
    paths = {"bstsmc": SCENARIOS / "paper-bstsmc.toml", "abstsmc": SCENARIOS / "paper-abstsmc.toml"}
    for p in paths.values():
        assert p.is_file(), f"scenario {p} is missing"
    return paths


@pytest.fixture(scope="session")
def work_dir() -> Path:
    """target/fmpy-tests/: outputs of the Rust master and the benchmark report (kept for inspection)."""
    d = REPO / "target" / "fmpy-tests"
    d.mkdir(parents=True, exist_ok=True)
    return d


def pytest_sessionstart(session):
    (REPO / "target" / "fmpy-tests" / "report.txt").unlink(missing_ok=True)


def pytest_report_header(config):
    return [f"auv-fmu fmpy suite: FMUs from {FMU_DIR}, master {MASTER_BIN}"]


def pytest_terminal_summary(terminalreporter):
    for note in _build_notes:
        terminalreporter.write_line(f"prerequisites: {note}")
    report = REPO / "target" / "fmpy-tests" / "report.txt"
    if report.is_file():
        terminalreporter.write_sep("-", "fmpy vs rust master (target/fmpy-tests/report.txt)")
        for line in report.read_text().splitlines():
            terminalreporter.write_line(line)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        report.outcome = "failed"
        report.longrepr = f"skipped tests count as failures in this suite: {reason}"


@pytest.fixture(scope="session")
def scenarios(scenario_paths, archives, repo_root) -> dict:
    """law -> (Scenario, {unit name: FmuArchive})."""
    from scenario_support import scenario_for

    return {law: scenario_for(path, archives, repo_root) for law, path in scenario_paths.items()}


@pytest.fixture(scope="session")
def short_runs(scenarios) -> dict:
    """law -> the single-instance fmpy closed-loop Result over [0, SHORT_STOP]: the reference the FMU-state and
    instance tests must reproduce bit for bit."""
    from cosim import run_scenario
    from scenario_support import SHORT_STOP

    return {law: run_scenario(sc, arch, stop_time=SHORT_STOP) for law, (sc, arch) in scenarios.items()}


@pytest.fixture(scope="session")
def first_order_fmu(work_dir) -> Path:
    """The FirstOrder C test FMU of cli/tests/fixtures (T dy/dt = k u - y, y(0) = y0; doStep fails from
    t = fail_at on), compiled against the official headers of the fmpy in use and zipped: a generic FMU, no AUV."""
    import zipfile

    import fmpy

    build = work_dir / "first_order"
    build.mkdir(parents=True, exist_ok=True)
    library = build / "first_order.so"
    fixtures = REPO / "cli" / "tests" / "fixtures"
    headers = os.environ.get("FMI2_HEADERS") or str(Path(fmpy.__file__).parent / "c-code")
    proc = subprocess.run(["cc", "-shared", "-fPIC", "-O2", "-I", headers, "-o", str(library),
                           str(fixtures / "first_order.c"), "-lm"], capture_output=True, text=True)
    assert proc.returncode == 0, f"compiling first_order.c failed:\n{proc.stderr}"
    fmu = build / "first_order.fmu"
    with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(fixtures / "first_order.xml", "modelDescription.xml")
        z.write(library, "binaries/linux64/first_order.so")
    return fmu


def _install_package() -> None:
    """maturin build + pip install, as ./run-tests does (manylinux2014: glibc >= 2.17, linked by zig)."""
    wheels = REPO / "target" / "wheels"
    _run([sys.executable, "-m", "maturin", "build", "--release", "--quiet", "--zig", "--compatibility",
          "manylinux2014", "-m", "python/Cargo.toml",
          "--interpreter", sys.executable, "--out", str(wheels)], "building the fmu_master package")
    wheel = max(wheels.glob("fmu_master-*.whl"), key=lambda p: p.stat().st_mtime)
    proc = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--force-reinstall", "--no-deps",
                           str(wheel)], capture_output=True, text=True)
    if proc.returncode != 0:
        pytest.fail(f"installing {wheel.name} failed:\n{proc.stderr[-4000:]}", pytrace=False)


@pytest.fixture(scope="session")
def fm():
    """The fmu_master Python package (python/), built and installed when missing."""
    try:
        import fmu_master
    except ImportError:
        _install_package()
        import fmu_master
    return fmu_master
