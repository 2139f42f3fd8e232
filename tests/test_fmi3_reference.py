"""What fmu-master, fmusim and fmpy computed on the FMI 3.0 Reference FMUs (co-simulation, the same
communication grid), as recorded in tests/fixtures/fmi3_reference (see its README: CI cannot build the
Reference FMUs, so the recordings are the evidence). Each tool's CSV is held to fmu-master's: the same
rows at the same times, every value equal to the rounding of the other tool's CSV writer (fmusim
prints 16 significant digits, fmpy's arrays too; fmu-master the shortest round-trip form), i.e.
|diff| <= 1e-15 * max(1, |value|). Also fmusim's own FMU-state option: the second half of a
BouncingBall run restored from the state saved at t = 1.5 s equals the uninterrupted run."""
import csv
from pathlib import Path

import pytest

FIXTURES = Path(__file__).parent / "fixtures" / "fmi3_reference"
MODELS = ["BouncingBall", "Dahlquist", "Feedthrough", "Resource", "Stair", "StateSpace", "VanDerPol"]
TOLERANCE = 1e-15


def number(cell):
    """A CSV cell as a float; fmpy writes Booleans as True/False."""
    return {"True": 1.0, "False": 0.0}[cell] if cell in ("True", "False") else float(cell)


def columns(path, prefix=""):
    """name -> list of floats; an array cell "1 2 3" becomes name[1..3]; String/Binary are left out."""
    rows = list(csv.reader(path.open()))
    header = [h.strip('"') for h in rows[0]]
    out = {}
    for j, name in enumerate(header):
        name = name[len(prefix):] if name.startswith(prefix) else name
        cells = [r[j] for r in rows[1:]]
        if " " in cells[0]:
            for k in range(len(cells[0].split())):
                out[f"{name}[{k + 1}]"] = [float(c.split()[k]) for c in cells]
            continue
        try:
            out[name] = [number(c) for c in cells]
        except ValueError:
            pass
    return out


@pytest.mark.parametrize("tool", ["fmusim", "fmpy"])
@pytest.mark.parametrize("model", MODELS)
def test_reference_fmu_agrees(model, tool):
    ours = columns(FIXTURES / f"fmu-master_{model}.csv", "r.")
    theirs = columns(FIXTURES / f"{tool}_{model}.csv")
    assert len(ours) > 1
    assert len(theirs["time"]) == len(ours["time"]), "the same rows (Stair stops itself at t = 9 s)"
    for name, values in ours.items():
        assert name in theirs, f"{tool} did not record {name}"
        for t, a, b in zip(ours["time"], values, theirs[name]):
            assert abs(a - b) <= TOLERANCE * max(1.0, abs(b)), f"{model} {name} at t={t}: {a} vs {tool} {b}"


def test_stair_terminates_itself():
    ours = columns(FIXTURES / "fmu-master_Stair.csv", "r.")
    assert ours["time"][-1] == 9.0 and ours["counter"][-1] == 10.0


def test_fmusim_state_restore_continues_the_run():
    full = {r[0]: r[1:] for r in csv.reader((FIXTURES / "fmusim_BouncingBall.csv").open())}
    second = list(csv.reader((FIXTURES / "fmusim_BouncingBall_second_half.csv").open()))[1:]
    assert len(second) == 151
    assert all(full[r[0]] == r[1:] for r in second)
