"""Benchmark: the fmpy closed loop vs the Rust master on the same scenario (printed, never asserted).

usage: python tests/bench_fmpy.py [--scenario scenarios/paper-abstsmc.toml] [--stop-time 180] [--repeat 3]

Needs the packaged FMUs (cargo run --release -p packaging) and target/release/fmu-master (cargo build --release
-p fmu-master). Reports microseconds per communication step, best of --repeat runs, for
  - fmpy:  the Python master of tests/cosim.py (fmpy.fmi2.FMU2Slave, ctypes), in-process, instantiate to free;
  - fmpy FMI 3.0: the loop of tests/fmi3_loop.py over the FMI 3.0 archives (fmpy.fmi3.FMU3Slave; arrays moved
    whole), the same binaries through their fmi3* functions; its values must equal the FMI 2.0 loop's;
  - rust:  `fmu-master run SCENARIO --out DIR --stop-time T`, the whole process (load, run, write results.csv);
and their ratio. Also appends the lines to target/fmpy-tests/bench.txt.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE))

from cosim import run_scenario  # noqa: E402
from fmi3_loop import load_archive3, run_fmi3  # noqa: E402
from fmu_harness import load_archive  # noqa: E402
from scenario_support import compare, run_rust_master, scenario_for  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", type=Path, default=REPO / "scenarios" / "paper-abstsmc.toml")
    ap.add_argument("--stop-time", type=float, default=180.0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    master = REPO / "target" / "release" / "fmu-master"
    for p in (master, REPO / "target" / "fmu" / "AuvPlant.fmu", REPO / "target" / "fmu" / "AuvController.fmu"):
        if not p.is_file():
            print(f"error: {p} is missing (cargo run --release -p packaging; cargo build --release -p fmu-master)",
                  file=sys.stderr)
            return 2
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        archives = {n: load_archive(REPO / "target" / "fmu" / f"{n}.fmu", tmp / n) for n in ("AuvPlant",
                                                                                            "AuvController")}
        scenario, unit_archives = scenario_for(args.scenario.resolve(), archives, REPO)
        archives3 = {n: load_archive3(REPO / "target" / "fmu" / f"{n}-fmi3.fmu", tmp / f"{n}-fmi3")
                     for n in ("AuvPlant", "AuvController")}
        unit_archives3 = {spec.name: archives3[spec.fmu.stem] for spec in scenario.units}
        py_times, py3_times, rust_times, loop_times = [], [], [], []
        for i in range(args.repeat):
            t0 = time.perf_counter()
            py = run_scenario(scenario, unit_archives, stop_time=args.stop_time)
            py_times.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            py3 = run_fmi3(scenario, unit_archives3, stop_time=args.stop_time)
            py3_times.append(time.perf_counter() - t0)
            if py3.rows != py.rows:
                print("error: the FMI 3.0 loop's values differ from the FMI 2.0 loop's", file=sys.stderr)
                return 1
            rust, seconds, loop = run_rust_master(master, args.scenario.resolve(), tmp / f"rust{i}", args.stop_time)
            rust_times.append(seconds)
            loop_times.append(loop if loop is not None else float("nan"))
        steps = len(py.rows) - 1
        worst, where, _ = compare(py, rust)
    py_us = min(py_times) * 1e6 / steps
    py3_us = min(py3_times) * 1e6 / steps
    rust_us = min(rust_times) * 1e6 / steps
    loop_us = min(loop_times) * 1e6 / steps
    lines = [
        f"scenario {args.scenario.name}, {steps} communication steps of {scenario.step} s (stop {args.stop_time} s),"
        f" best of {args.repeat}",
        f"  fmpy master (Python, FMU2Slave):        {py_us:10.1f} us/step",
        f"  fmpy FMI 3.0 loop (FMU3Slave, arrays):  {py3_us:10.1f} us/step (x{py3_us / py_us:.2f} of FMI 2.0;"
        f" values identical)",
        f"  rust fmu-master (whole process):        {rust_us:10.1f} us/step",
        f"  rust fmu-master (stepping loop only):   {loop_us:10.2f} us/step",
        f"  ratio fmpy / rust whole process:        {py_us / rust_us:10.1f}",
        f"  ratio fmpy / rust loop:                 {py_us / loop_us:10.1f}",
        f"  max |fmpy - rust| over the CSV:         {worst:10.3e} ({where})",
    ]
    print("\n".join(lines))
    out = REPO / "target" / "fmpy-tests"
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "bench.txt", "a") as f:
        f.write(time.strftime("%Y-%m-%dT%H:%M:%S ") + "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
