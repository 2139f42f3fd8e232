"""Campaigns on Dask (fmu_master.run_campaign with a dask.distributed client) against the local sweep: a LocalCluster
of 2 worker processes (1 thread each), on loopback, every wait bounded. The runs.csv of the Dask path must be the
local sweep's, byte for byte, whatever the chunking; each worker process loads the FMUs once, however many chunks it
runs; an interrupted campaign resumes to the same file; bad campaigns raise CampaignError naming file and key.

The campaign runs the FirstOrder C test FMU (T dy/dt = k u - y): generic (no AUV), fast, and with a `fail_at`
factor so that some runs fail and must come out as error rows, not exceptions.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

TIMEOUT = 120  # s: bound on every cluster wait (the whole campaign takes well under a second of work)


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                           scheduler_port=0, dashboard_address="127.0.0.1:0", worker_dashboard_address="127.0.0.1:0")
    client = Client(cluster, timeout=TIMEOUT)
    try:
        client.wait_for_workers(2, timeout=TIMEOUT)
        yield client
    finally:
        client.close(timeout=TIMEOUT)
        cluster.close(timeout=TIMEOUT)


@pytest.fixture(scope="module")
def campaign_dir(tmp_path_factory, first_order_fmu) -> Path:
    d = tmp_path_factory.mktemp("campaign")
    shutil.copy(first_order_fmu, d / "first_order.fmu")
    (d / "base.toml").write_text(
        'stop_time = 2.0\nstep = 0.01\nrecord = ["p.y"]\n'
        '[units.p]\nfmu = "first_order.fmu"\n'
        "[units.p.parameters]\ny0 = 1.0\n"
        "[units.p.start]\nu = 1.0\n")
    (d / "campaign.toml").write_text(
        'base = "base.toml"\nplan = "lhs"\nsamples = 30\nseed = 7\nmetrics = "signals"\nsignals = ["p.y", "p.ku"]\n'
        '[[factors]]\ntarget = "p.k"\nuniform = [0.5, 2.0]\n'
        '[[factors]]\ntarget = "p.fail_at"\nvalues = [0.5, 1e300, 1e300]\n'     # a third of the runs fail
        '[paired]\ntarget = "p.T"\nvalues = [0.5, 1.0]\nlabels = ["fast", "slow"]\n')
    return d


@pytest.fixture(scope="module")
def local_runs(fm, campaign_dir) -> bytes:
    """The local sweep's runs.csv (the threaded runner behind `fmu-master sweep`), on 2 threads."""
    report = fm.run_campaign(campaign_dir / "campaign.toml", campaign_dir / "local", jobs=2)
    assert (report.runs, report.ran, report.resumed) == (60, 60, 0)
    # a Latin hypercube puts exactly a third of the 30 samples in fail_at's stratum of 0.5 s: 10 samples fail,
    # under both arms
    assert (report.error, report.ok, report.diverged) == (20, 40, 0)
    return (campaign_dir / "local" / "runs.csv").read_bytes()


def error_rows(runs: bytes) -> list[list[str]]:
    import csv
    import io

    return [row for row in csv.reader(io.StringIO(runs.decode())) if row[6] == "error"]


def test_local_sweep_rows_are_the_same_for_one_and_two_threads(fm, campaign_dir, local_runs):
    fm.run_campaign(campaign_dir / "campaign.toml", campaign_dir / "local-1", jobs=1)
    assert (campaign_dir / "local-1" / "runs.csv").read_bytes() == local_runs
    # the runs whose fail_at (factor 2) is 0.5 s, and only those, are errors: stopped by unit p at t = 0.5 s
    import csv
    import io

    rows = list(csv.reader(io.StringIO(local_runs.decode())))
    header, rows = rows[0], rows[1:]
    assert header[:10] == ["run", "sample", "p.k", "p.fail_at", "p.T", "arm", "status", "unit", "time", "message"]
    assert len(rows) == 60
    for row in rows:
        fails = float(row[3]) == 0.5
        assert row[6] == ("error" if fails else "ok"), row
        if fails:
            assert row[7:9] == ["p", "0.5"] and "fail_at reached" in row[9]
            assert row[10:] == [""] * (len(header) - 10)


def test_runs_parquet_holds_the_rows_of_runs_csv(fm, client, campaign_dir, local_runs):
    """runs.parquet, read by pyarrow (an independent reader), has runs.csv's columns and values: integers as
    INT64, numbers as the same f64 (runs.csv's shortest round-trip text parses to it exactly), empty fields as
    nulls (the metrics of error rows; unit, time and message of ok rows). The Dask path writes the same bytes."""
    import csv
    import io
    import math

    import pyarrow.parquet as pq

    rows = list(csv.reader(io.StringIO(local_runs.decode())))
    header, rows = rows[0], rows[1:]
    table = pq.read_table(campaign_dir / "local" / "runs.parquet")
    assert table.column_names == header
    assert table.num_rows == len(rows) == 60
    assert str(table.schema.field("run").type) == "int64" and str(table.schema.field("p.k").type) == "double"
    assert str(table.schema.field("status").type) == "string"
    columns = table.to_pydict()
    for i, row in enumerate(rows):
        for name, text in zip(header, row):
            value = columns[name][i]
            if text == "":
                assert value is None, (name, i)
            elif name in ("run", "sample"):
                assert value == int(text), (name, i)
            elif isinstance(value, float):
                assert value == float(text) or (math.isnan(value) and text == "NaN"), (name, i, value, text)
            else:
                assert value == text, (name, i)
    assert sum(v is None for v in columns["p.y:final"]) == 20  # the error rows
    out = campaign_dir / "dask-parquet"
    fm.run_campaign(campaign_dir / "campaign.toml", out, client, timeout=TIMEOUT)
    assert (out / "runs.parquet").read_bytes() == (campaign_dir / "local" / "runs.parquet").read_bytes()


@pytest.mark.parametrize("chunk_size", [None, 1, 7])
def test_dask_runs_csv_is_the_local_sweeps(fm, client, campaign_dir, local_runs, chunk_size):
    out = campaign_dir / f"dask-{chunk_size}"
    report = fm.run_campaign(campaign_dir / "campaign.toml", out, client, chunk_size=chunk_size, timeout=TIMEOUT)
    assert (out / "runs.csv").read_bytes() == local_runs
    assert (report.runs, report.ran, report.resumed, report.workers) == (60, 60, 0, 2)
    assert report.error == len(error_rows(local_runs)) and report.ok == 60 - report.error
    timing = (out / "timing.csv").read_text().splitlines()
    assert timing[0] == "run,worker,wall_s"
    assert [int(line.split(",")[0]) for line in timing[1:]] == list(range(60))


def test_each_worker_process_loads_the_fmus_once(fm, client, campaign_dir, local_runs):
    """20 chunks of 3 runs on 2 single-threaded workers: each process makes one native worker (one unzip and
    dlopen of the FMU) for the campaign, and reuses it for every later chunk."""
    from fmu_master.campaign import workers_made

    out = campaign_dir / "dask-reuse"
    fm.run_campaign(campaign_dir / "campaign.toml", out, client, chunk_size=3, timeout=TIMEOUT)
    assert (out / "runs.csv").read_bytes() == local_runs
    made = client.run(workers_made)
    key = str((campaign_dir / "campaign.toml").resolve())
    assert len(made) == 2
    assert all(counts.get(key) == 1 for counts in made.values()), made
    # and both took part
    workers = {line.split(",")[1] for line in (out / "timing.csv").read_text().splitlines()[1:]}
    assert workers == {"0", "1"}


def test_several_threads_per_worker_process(fm, campaign_dir, local_runs):
    """One worker process with 2 threads: the runs release the GIL and each thread gets its own native worker
    (never one shared by two threads at once); same rows."""
    from distributed import Client, LocalCluster
    from fmu_master.campaign import workers_made

    with LocalCluster(n_workers=1, threads_per_worker=2, processes=True, host="127.0.0.1", scheduler_port=0,
                      dashboard_address="127.0.0.1:0") as cluster, Client(cluster, timeout=TIMEOUT) as client:
        client.wait_for_workers(1, timeout=TIMEOUT)
        out = campaign_dir / "dask-threads"
        report = fm.run_campaign(campaign_dir / "campaign.toml", out, client, chunk_size=2, timeout=TIMEOUT)
        assert report.workers == 2
        assert (out / "runs.csv").read_bytes() == local_runs
        (made,) = client.run(workers_made).values()
        # 30 chunks on 2 threads that release the GIL: both threads run chunks at once, each with its own
        # native worker; the process makes exactly two, however many chunks follow.
        assert made[str((campaign_dir / "campaign.toml").resolve())] == 2, made


def test_dask_resumes_an_interrupted_campaign(fm, client, campaign_dir, local_runs):
    out = campaign_dir / "dask-resumed"
    out.mkdir()
    lines = local_runs.decode().splitlines(keepends=True)
    # the header, 25 complete rows in scrambled order, and a row cut off by a kill mid-write
    kept = lines[1:26]
    (out / "runs.csv").write_text(lines[0] + "".join(kept[::-1]) + lines[26][:17])
    with pytest.raises(fm.CampaignError, match="exists: pass resume=True"):
        fm.run_campaign(campaign_dir / "campaign.toml", out, client, timeout=TIMEOUT)
    report = fm.run_campaign(campaign_dir / "campaign.toml", out, client, resume=True, timeout=TIMEOUT)
    assert (report.resumed, report.ran, report.runs) == (25, 35, 60)
    assert (out / "runs.csv").read_bytes() == local_runs


def test_resume_refuses_another_campaigns_rows(fm, client, campaign_dir, local_runs):
    out = campaign_dir / "dask-other"
    out.mkdir()
    lines = local_runs.decode().splitlines(keepends=True)
    other = lines[1].replace(lines[1].split(",")[2], "1.25", 1)  # sample 0 with another k
    (out / "runs.csv").write_text(lines[0] + other)
    with pytest.raises(fm.CampaignError, match="run 0: its factor values are not this campaign's"):
        fm.run_campaign(campaign_dir / "campaign.toml", out, client, resume=True, timeout=TIMEOUT)


def test_bad_campaigns_raise_campaign_errors(fm, client, campaign_dir, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text((campaign_dir / "campaign.toml").read_text().replace("uniform = [0.5, 2.0]", "uniform = [2.0]"))
    with pytest.raises(fm.CampaignError, match=r"bad\.toml") as caught:
        fm.run_campaign(bad, tmp_path / "out", client, timeout=TIMEOUT)
    assert isinstance(caught.value, ValueError)
    with pytest.raises(fm.CampaignError, match=r"missing\.toml: cannot read"):
        fm.run_campaign(tmp_path / "missing.toml", tmp_path / "out", client, timeout=TIMEOUT)
    # a campaign whose FMU is missing fails on the workers; the error comes back as the same exception
    (tmp_path / "base.toml").write_text((campaign_dir / "base.toml").read_text().replace("first_order.fmu",
                                                                                        "absent.fmu"))
    shutil.copy(campaign_dir / "campaign.toml", tmp_path / "campaign.toml")
    with pytest.raises(fm.CampaignError, match=r"campaign\.toml: base: .*absent\.fmu"):
        fm.run_campaign(tmp_path / "campaign.toml", tmp_path / "out-absent", client, timeout=TIMEOUT)
    # nothing ran, and the (empty) runs.csv has the header: resume=True continues from it
    assert (tmp_path / "out-absent" / "runs.csv").read_text().count("\n") == 1


def test_dask_equals_fmu_master_sweep_on_the_robustness_campaign(fm, client, master_bin, fmu_paths, tmp_path):
    """scenarios/campaigns/robustness.toml (AUV metrics, paired controllers), 6 samples of 30 s (the AUV metrics need more than 25 s): the Dask path's
    runs.csv, summary.md and summary.json are the bytes `fmu-master sweep --jobs 2` writes."""
    import subprocess

    from bench_dask import REPO, campaign_text

    campaign = tmp_path / "robustness-small.toml"
    campaign.write_text(campaign_text(6, 30.0))
    proc = subprocess.run([str(master_bin), "sweep", str(campaign), "--out", str(tmp_path / "cli"), "--jobs", "2"],
                          cwd=REPO, capture_output=True, text=True, timeout=TIMEOUT)
    assert proc.returncode == 0, proc.stderr
    report = fm.run_campaign(campaign, tmp_path / "dask", client, timeout=TIMEOUT)
    assert (report.runs, report.ok) == (12, 12)
    for name in ("runs.csv", "summary.md", "summary.json"):
        assert (tmp_path / "dask" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    header = (tmp_path / "dask" / "runs.csv").read_text().splitlines()[0].split(",")
    assert header[:9] == ["run", "sample", "current_speed", "current_direction", "disturbance_scale",
                          "fault_thruster", "fault_time", "fault_effectiveness", "controller"]


def test_the_native_pieces_reject_bad_input(fm, campaign_dir, tmp_path):
    from fmu_master import _native

    campaign = fm.Campaign(campaign_dir / "campaign.toml")
    assert (campaign.run_count, campaign.arm_labels) == (60, ["fast", "slow"])
    worker = _native.Worker(campaign)
    with pytest.raises(IndexError, match="run 60 is not a run of this campaign"):
        worker.run([0, 60])
    (run, line, wall), = worker.run([5])
    assert run == 5 and line.startswith("5,2,") and line.endswith("\n") and wall > 0
    with pytest.raises(fm.CampaignError, match="is not a run of this campaign|header"):
        campaign.assemble(["not,a,row\n"])
    unknown = tmp_path / "unknown.toml"
    unknown.write_text((campaign_dir / "campaign.toml").read_text().replace('metrics = "signals"',
                                                                             'metrics = "vibes"'))
    with pytest.raises(fm.CampaignError, match=r"unknown\.toml: metrics: `vibes` is not a metric provider"):
        fm.Campaign(unknown)
    with pytest.raises(TypeError):
        worker.run(["zero"])


def test_units_are_read_where_the_fmus_are(fm, client, campaign_dir, local_runs, tmp_path):
    """Campaign.units(): the factors' units from first_order.xml (k: none, fail_at: s), the signals provider's none;
    the Dask path reads them on a worker (fmu_master.campaign.units_of) and its summary equals the local one; units
    of the wrong length are refused, naming the campaign file."""
    from fmu_master.campaign import units_of

    path = campaign_dir / "campaign.toml"
    campaign = fm.Campaign(path)
    metrics, factors = campaign.units()
    assert factors == [None, "s"]
    assert metrics == [None] * len(metrics) and len(metrics) == 6  # p.y, p.ku × final, max_abs, mean_abs
    assert client.submit(units_of, str(path), path.read_text(), pure=False).result(timeout=TIMEOUT) == (metrics,
                                                                                                        factors)
    out = tmp_path / "summary"
    out.mkdir()
    (out / "runs.csv").write_bytes(local_runs)
    campaign.write_summary(out, (metrics, factors))
    assert (out / "summary.md").read_bytes() == (campaign_dir / "local" / "summary.md").read_bytes()
    with pytest.raises(fm.CampaignError, match=r"campaign\.toml: .*units: 6 metric and 1 factor units"):
        campaign.write_summary(out, (metrics, factors[:1]))
