"""Runs a directory of FMI 2.0 co-simulation FMUs through fmpy and through `fmu-master simulate` on the
same grid and compares the results (docs/src/importing.md, "Tested with").

    python tests/importer_corpus.py --fmus DIR [--inputs DIR] [--master target/release/fmu-master] [--out DIR]

For each FMU: what fmpy's validation says, whether each tool runs it, and per output column the largest
difference. fmpy samples outputs after each step, before the inputs of the new point are set, so a
direct-feedthrough output in fmpy's row k + 1 equals fmu-master's row k (which sets the inputs of t_k
before it reads the outputs of t_k); such a column is reported as "equal, one step later in fmpy".
With --out, both results are written there as <Model>.fmpy.csv and <Model>.fmu-master.csv and the table
as summary.md. A one-off measurement (the FMUs are not ours to commit); CI holds the same behaviour with
FMUs it builds (tests/test_importer.py).
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
from pathlib import Path

import fmpy
import numpy as np
from fmpy.util import read_csv, write_csv
from fmpy.validation import validate_fmu


def read_table(path: Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return [h.strip('"') for h in rows[0]], rows[1:]


def number(cell: str) -> float | None:
    lowered = cell.strip().lower()
    if lowered in ("true", "false"):
        return 1.0 if lowered == "true" else 0.0
    try:
        return float(cell)
    except ValueError:
        return None


def compare(ours: Path, theirs: Path) -> list[tuple[str, str]]:
    """Per column of fmpy's result: 'equal', 'equal, one step later in fmpy', or the largest difference."""
    our_header, our_rows = read_table(ours)
    their_header, their_rows = read_table(theirs)
    verdicts = []
    for column in their_header[1:]:
        if column not in our_header:
            verdicts.append((column, "not recorded by fmu-master"))
            continue
        a = [number(r[our_header.index(column)]) for r in our_rows]
        b = [number(r[their_header.index(column)]) for r in their_rows]
        n = min(len(a), len(b))
        same = max((abs(x - y) for x, y in zip(a[:n], b[:n])), default=0.0)
        shifted = max((abs(x - y) for x, y in zip(a[: n - 1], b[1:n])), default=0.0)
        if same == 0.0:
            verdicts.append((column, "equal"))
        elif shifted == 0.0:
            verdicts.append((column, "equal, one step later in fmpy"))
        else:
            verdicts.append((column, f"max |difference| {same:.3g}"))
    if len(our_rows) != len(their_rows):
        verdicts.append(("(rows)", f"fmu-master {len(our_rows)}, fmpy {len(their_rows)}"))
    return verdicts


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fmus", type=Path, required=True)
    parser.add_argument("--inputs", type=Path, help="directory of <Model>_in.csv input files")
    parser.add_argument("--master", type=Path, default=Path("target/release/fmu-master"))
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    out = args.out or Path("results/importer-corpus")
    out.mkdir(parents=True, exist_ok=True)
    lines = ["| FMU | fmpy validate | fmpy | fmu-master | result |", "|---|---|---|---|---|"]
    for fmu in sorted(args.fmus.glob("*.fmu")):
        name = fmu.stem
        md = fmpy.read_model_description(str(fmu), validate=False)
        problems = validate_fmu(str(fmu))
        validation = "ok" if not problems else f"{len(problems)} problem(s): " + "; ".join(problems)[:200]
        if md.coSimulation is None:
            lines.append(f"| {name} | {validation} | (ME only) | refused (no co-simulation interface) | |")
            continue
        experiment = md.defaultExperiment
        start = float(experiment.startTime) if experiment and experiment.startTime is not None else 0.0
        stop = float(experiment.stopTime) if experiment and experiment.stopTime is not None else start + 1.0
        step = (float(experiment.stepSize) if experiment and experiment.stepSize is not None else (stop - start) / 500)
        inputs = args.inputs / f"{name}_in.csv" if args.inputs else None
        inputs = inputs if inputs and inputs.is_file() else None
        theirs, ours = out / f"{name}.fmpy.csv", out / f"{name}.fmu-master.csv"
        try:
            signals = read_csv(inputs) if inputs else None
            result = fmpy.simulate_fmu(str(fmu), start_time=start, stop_time=stop, output_interval=step, input=signals,
                                       validate=False)
            write_csv(theirs, result)
            fmpy_status = "runs"
        except Exception as e:  # noqa: BLE001 - what fmpy says is the finding
            fmpy_status = f"fails: {str(e)[:120]}"
        command = [str(args.master), "simulate", str(fmu), "--start-time", repr(start), "--stop-time", repr(stop),
                   "--step", repr(step), "--output", str(ours)]
        if inputs:
            command += ["--input", str(inputs)]
        proc = subprocess.run(command, capture_output=True, text=True)
        warnings = [l for l in proc.stderr.splitlines() if "FMI 2.0 rule" in l]
        ended = [l for l in proc.stderr.splitlines() if "ended the simulation itself" in l]
        if proc.returncode == 0:
            ours_status = "runs" + (f", {len(warnings)} rule warning(s)" if warnings else "") + (
                "; " + ended[0].split(" (")[0] if ended else "")
        else:
            ours_status = "fails: " + proc.stderr.strip().splitlines()[-1][:160]
        verdict = ""
        if fmpy_status == "runs" and proc.returncode == 0:
            verdict = "; ".join(f"{c}: {v}" for c, v in compare(ours, theirs))
        lines.append(f"| {name} | {validation} | {fmpy_status} | {ours_status} | {verdict} |")
        for w in warnings:
            print(f"{name}: {w}", file=sys.stderr)
    text = "\n".join(lines) + "\n"
    (out / "summary.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
