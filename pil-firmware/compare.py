#!/usr/bin/env python3
"""Compares a PIL run's results.csv with the in-process run's, bit for bit, and summarises what the
firmware measured (docs/src/pil.md, "Measured").

    compare.py IN_PROCESS/results.csv PIL/results.csv [--tick-instructions 40] [--period 0.01]

Every column of the in-process file must be in the PIL file with the same values: the same 64 bits
(compared as IEEE 754 patterns, so -0.0 != 0.0 and NaN payloads count). Exit status 1 on the first
difference, which is printed with both values in hex. The PIL file's own columns (step_ticks,
stack_high_water) are summarised: mean and worst ticks per controller period, in instructions
(ticks x --tick-instructions: 40 on mps2-an500 under QEMU -icount shift=0) and as a share of the
period at 216 MHz if each instruction took one cycle.
"""
import argparse
import csv
import struct
import sys


def bits(text):
    return struct.unpack("<Q", struct.pack("<d", float(text)))[0]


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("reference")
    ap.add_argument("pil")
    ap.add_argument("--tick-instructions", type=float, default=40.0)
    ap.add_argument("--period", type=float, default=0.01)
    ap.add_argument("--clock-hz", type=float, default=216e6)
    a = ap.parse_args()
    ref_head, ref_rows = load(a.reference)
    pil_head, pil_rows = load(a.pil)
    where = {name: i for i, name in enumerate(pil_head)}
    missing = [n for n in ref_head if n not in where]
    if missing:
        sys.exit(f"compare: {a.pil} lacks the columns {missing}")
    if len(ref_rows) != len(pil_rows):
        sys.exit(f"compare: {len(ref_rows)} rows in {a.reference}, {len(pil_rows)} in {a.pil}")
    for r, (ref, pil) in enumerate(zip(ref_rows, pil_rows)):
        for c, name in enumerate(ref_head):
            x, y = ref[c], pil[where[name]]
            if bits(x) != bits(y):
                print(f"compare: row {r + 1} (time {ref[0]}), column {name}: in-process {x} "
                      f"({bits(x):#018x}), PIL {y} ({bits(y):#018x})")
                return 1
    print(f"compare: {len(ref_rows)} rows x {len(ref_head)} columns of {a.reference}: "
          f"the same 64 bits in {a.pil}")
    ticks_at = [i for i, n in enumerate(pil_head) if n.endswith(".step_ticks")]
    stack_at = [i for i, n in enumerate(pil_head) if n.endswith(".stack_high_water")]
    if ticks_at:
        # Row 0 is the INIT exchange (no step timed); the last row evaluates only (no advance).
        ticks = [float(row[ticks_at[0]]) for row in pil_rows[1:]]
        mean, worst = sum(ticks) / len(ticks), max(ticks)
        k = a.tick_instructions
        budget = a.period * a.clock_hz
        print(f"step_ticks over {len(ticks)} controller periods: mean {mean:.1f}, worst {worst:.0f} ticks"
              f" = mean {mean * k:.0f}, worst {worst * k:.0f} instructions (+-{k:.0f});"
              f" at {a.clock_hz / 1e6:.0f} MHz and 1 instruction/cycle: worst {worst * k / a.clock_hz * 1e6:.1f} us,"
              f" {100 * worst * k / budget:.2f} % of the {a.period * 1e3:g} ms period")
    if stack_at:
        print(f"stack high water: {max(float(row[stack_at[0]]) for row in pil_rows):.0f} bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
