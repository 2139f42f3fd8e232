"""Helpers shared by the closed-loop, FMU-state, instance tests and the benchmark: scenarios, the Rust master."""

from __future__ import annotations

import re
import subprocess
import time
from pathlib import Path

from cosim import Result, Scenario, load_scenario, read_csv
from fmu_harness import FmuArchive

SHORT_STOP = 20.0  # s of the paper scenarios run by the FMU-state and instance tests


def scenario_for(path: Path, archives: dict[str, FmuArchive], repo_root: Path) -> tuple[Scenario, dict]:
    """The scenario and, per unit name, the session's extracted archive of the FMU that unit names."""
    scenario = load_scenario(path)
    by_unit = {}
    for spec in scenario.units:
        model = spec.fmu.stem
        assert model in archives, f"{path.name}: unit {spec.name} uses {spec.fmu}, not one of {sorted(archives)}"
        assert spec.fmu.resolve() == archives[model].path.resolve(), f"{spec.fmu} is not the packaged {model}.fmu"
        by_unit[spec.name] = archives[model]
    return scenario, by_unit


def run_rust_master(master_bin: Path, scenario: Path, out_dir: Path, stop_time: float | None,
                    ) -> tuple[Result, float, float | None]:
    """`fmu-master run SCENARIO --out DIR [--stop-time T]`; returns DIR/results.csv, the process's wall time and
    the time of the stepping loop alone as the master reports it on stderr ("N steps to t = T s in X ms")."""
    out_dir.mkdir(parents=True, exist_ok=True)
    cmd = [str(master_bin), "run", str(scenario), "--out", str(out_dir)]
    if stop_time is not None:
        cmd += ["--stop-time", repr(stop_time)]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=master_bin.parent.parent.parent)
    seconds = time.perf_counter() - t0
    assert proc.returncode == 0, f"{' '.join(cmd)} exited {proc.returncode}\n{proc.stdout}\n{proc.stderr}"
    csv = out_dir / "results.csv"
    assert csv.is_file(), f"{' '.join(cmd)} wrote no {csv}"
    m = re.search(r"steps to t = \S+ s in ([0-9.]+) ms", proc.stderr)
    return read_csv(csv), seconds, float(m.group(1)) * 1e-3 if m else None


def compare(a: Result, b: Result) -> tuple[float, str, int]:
    """Largest |a - b| over all rows and common columns (scaled by max(1, |b|)); where; bit-identical columns.

    The two must have the same columns, in the same order, and the same number of rows.
    """
    assert a.columns == b.columns, f"columns differ:\n{a.columns}\n{b.columns}"
    assert len(a.rows) == len(b.rows), f"{len(a.rows)} rows vs {len(b.rows)}"
    worst, where = 0.0, "-"
    identical = [True] * len(a.columns)
    for ra, rb in zip(a.rows, b.rows):
        for j, (x, y) in enumerate(zip(ra, rb)):
            if x != y:
                identical[j] = False
                d = abs(x - y) / max(1.0, abs(y))
                if not d <= worst:  # also catches NaN
                    worst, where = d, f"{a.columns[j]} at t={rb[0]}"
    return worst, where, sum(identical)


def report_line(work_dir: Path, line: str) -> None:
    """Append to target/fmpy-tests/report.txt; conftest prints the file in the terminal summary."""
    with open(work_dir / "report.txt", "a") as f:
        f.write(line + "\n")
