"""The closed loop in fmpy reproduces the Rust master's results.csv (both controllers).

Same scenario file, same FMUs, a different master: any difference comes from the FMUs depending on something a
master is free to choose (call order within a step, repeated Get/Set, instance naming, ...). The comparison runs
COMPARE_STOP seconds (the paper's full 180 s; the Rust master gets the same --stop-time, so a shorter
COMPARE_STOP stays a like-for-like comparison). Differences and timings are written to
target/fmpy-tests/closed_loop.txt and shown in the terminal summary; timings are never asserted.
"""

from __future__ import annotations

import time

import pytest

from cosim import run_scenario
from scenario_support import compare, report_line, run_rust_master, scenario_for

COMPARE_STOP = 180.0


@pytest.mark.parametrize("law", ["bstsmc", "abstsmc"])
def test_fmpy_master_reproduces_rust_master(law, scenario_paths, archives, master_bin, work_dir, repo_root):
    scenario, unit_archives = scenario_for(scenario_paths[law], archives, repo_root)
    rust, rust_seconds, rust_loop = run_rust_master(master_bin, scenario_paths[law], work_dir / f"rust-{law}", COMPARE_STOP)
    t0 = time.perf_counter()
    py = run_scenario(scenario, unit_archives, stop_time=COMPARE_STOP)
    py_seconds = time.perf_counter() - t0
    steps = len(py.rows) - 1
    worst, where, identical = compare(py, rust)
    report_line(work_dir, f"{law}: {steps} steps of {scenario.step} s to t={COMPARE_STOP}: max |fmpy - rust| = "
                          f"{worst:.3e} ({where}), bit-identical columns: {identical}/{len(rust.columns)}; "
                          f"fmpy master {py_seconds * 1e6 / steps:.1f} us/step, "
                          f"rust master {rust_seconds * 1e6 / steps:.1f} us/step whole process, "
                          f"{(rust_loop or float('nan')) * 1e6 / steps:.2f} us/step loop only")
    assert worst <= 1e-12, f"fmpy and rust masters differ by {worst} at {where}"
