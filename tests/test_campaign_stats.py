"""`fmu-master sweep` checked by a second implementation: a small paired campaign over the AUV FMUs is
run through the CLI, and its summary.json is recomputed from runs.csv with numpy/scipy — per arm the
median, quartiles (numpy's default linear quantiles), worst and mean; per comparison the paired mean,
median, median relative difference, win/loss/tie shares, and the 95 % bootstrap interval of the mean
against scipy.stats.bootstrap (percentile method, 200,000 resamples) within the Monte Carlo error of our
4000 resamples, nearer scipy's 95 % bounds than its 90 % ones. The Latin hypercube is checked on the rows too: one
sample in each of the n equal strata of every uniform factor.
"""

from __future__ import annotations

import csv
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

SAMPLES = 24
REFERENCE_RESAMPLES = 200_000


@pytest.fixture(scope="module")
def campaign_run(master_bin, fmu_paths, repo_root, tmp_path_factory):
    work = tmp_path_factory.mktemp("campaign")
    base = repo_root / "scenarios" / "paper-abstsmc.toml"
    campaign = work / "small.toml"
    campaign.write_text(
        f'''base = "{base}"
stop_time = 40.0
plan = "lhs"
samples = {SAMPLES}
seed = 11
metrics = "auv"
[[factors]]
target = "plant.current_speed"
uniform = [0.0, 0.3]
[[factors]]
target = "plant.fault_time"
uniform = [0.0, 30.0]
[[factors]]
target = "plant.fault_thruster"
values = [0, 1, 2, 3, 4, 5, 6, 7, 8]
[paired]
target = "controller.controller"
values = [1, 2]
labels = ["BSTSMC", "ABSTSMC"]
'''
    )
    out = work / "out"
    proc = subprocess.run(
        [str(master_bin), "sweep", str(campaign), "--out", str(out), "--jobs", "2"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    with open(out / "runs.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    summary = json.loads((out / "summary.json").read_text())
    return rows, summary


def test_latin_hypercube_strata(campaign_run):
    rows, _ = campaign_run
    for name, (lo, hi) in {"plant.current_speed": (0.0, 0.3), "plant.fault_time": (0.0, 30.0)}.items():
        values = np.array([float(r[name]) for r in rows if r["arm"] == "BSTSMC"])
        strata = np.floor((values - lo) / (hi - lo) * SAMPLES).astype(int)
        assert sorted(strata.tolist()) == list(range(SAMPLES)), name
    # Paired: both arms of a sample run with the same factor values.
    by_sample = {}
    for r in rows:
        by_sample.setdefault(r["sample"], set()).add((r["plant.current_speed"], r["plant.fault_time"]))
    assert all(len(v) == 1 for v in by_sample.values())


def test_summary_against_numpy_and_scipy(campaign_run):
    rows, summary = campaign_run
    assert all(r["status"] == "ok" for r in rows)
    assert summary["runs"] == 2 * SAMPLES
    arms = ["BSTSMC", "ABSTSMC"]
    checked = 0
    standardized = {"ci_low": [], "ci_high": []}
    for metric in summary["metrics"]:
        name = metric["metric"]
        values = {a: np.array([float(r[name]) for r in sorted(rows, key=lambda r: int(r["sample"])) if r["arm"] == a]) for a in arms}
        for arm_stats in metric["arms"]:
            v = values[arm_stats["arm"]]
            assert arm_stats["n"] == len(v)
            for key, expected in [
                ("median", np.median(v)),
                ("q25", np.quantile(v, 0.25)),
                ("q75", np.quantile(v, 0.75)),
                ("worst", np.max(v)),
                ("mean", np.mean(v)),
            ]:
                assert arm_stats[key] == pytest.approx(expected, rel=1e-12, abs=1e-300), (name, key)
        (paired,) = metric["paired"]
        d = values["ABSTSMC"] - values["BSTSMC"]
        assert paired["n"] == len(d)
        assert paired["mean"] == pytest.approx(np.mean(d), rel=1e-9, abs=1e-15), name
        assert paired["median"] == pytest.approx(np.median(d), rel=1e-9, abs=1e-15), name
        assert paired["wins"] == pytest.approx(np.mean(d < 0)), name
        assert paired["losses"] == pytest.approx(np.mean(d > 0)), name
        assert paired["ties"] == pytest.approx(np.mean(d == 0)), name
        nonzero = values["BSTSMC"] != 0
        if nonzero.any():
            rel = d[nonzero] / values["BSTSMC"][nonzero] * 100
            assert paired["median_relative_percent"] == pytest.approx(np.median(rel), rel=1e-9, abs=1e-12)
        if np.ptp(d) > 0:
            # scipy's percentile bootstrap with 50x the resamples: its own Monte Carlo error is a seventh of ours.
            reference = stats.bootstrap(
                (d,), np.mean, n_resamples=REFERENCE_RESAMPLES, method="percentile",
                confidence_level=0.95, rng=np.random.default_rng(1),
            )
            means = reference.bootstrap_distribution
            n = summary["bootstrap_resamples"]
            assert n == 4000
            for key, p, ours in [("ci_low", 0.025, paired["ci_low"]), ("ci_high", 0.975, paired["ci_high"])]:
                # The Monte Carlo standard error of the p quantile of n resampled means: sqrt(p (1 − p) / n)
                # times the slope of the quantile function (from the reference distribution).
                slope = (np.quantile(means, p + 0.01) - np.quantile(means, p - 0.01)) / 0.02
                se = np.sqrt(p * (1 - p) / n) * slope
                exact = np.quantile(means, p)
                assert abs(ours - exact) < 4 * se, (name, key, ours, exact, se)
                standardized[key].append((ours - exact) / se)
                # And nearer the 95 % bound than the 90 % one.
                ninety = np.quantile(means, 0.05 if p < 0.5 else 0.95)
                assert abs(ours - exact) < abs(ours - ninety), (name, key, ours, exact, ninety)
            assert paired["ci_low"] <= paired["mean"] <= paired["ci_high"]
            checked += 1
        else:
            assert paired["ci_low"] == paired["ci_high"] == pytest.approx(d[0])
    assert checked >= 20
    # Over all metrics the errors are Monte Carlo noise, centred on 0 (independent streams per metric):
    # their mean is within 4 standard errors of the mean (4 / sqrt(checked)) of zero. A percentile off by
    # 0.005 (0.03 for 0.025) shifts every lower bound by about 2 se.
    for key, z in standardized.items():
        assert abs(np.mean(z)) < 4 / np.sqrt(len(z)), (key, np.mean(z), z)
