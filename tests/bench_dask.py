"""Benchmark: the same campaign through the local sweep (threads, `fmu-master sweep`'s runner) and through Dask
(a LocalCluster of 2 worker processes, 1 thread each, on loopback), side by side in one run. Prints both
throughputs and their ratio, and whether the two runs.csv are the same bytes. Never asserts a timing.

    python tests/bench_dask.py [--samples 100] [--stop-time 180] [--jobs 2]

The campaign: scenarios/campaigns/robustness.toml (the paper's closed loop over currents, disturbances and thruster
faults, paired over the two controllers, AUV metrics) with fewer samples: 2 × samples runs of stop-time s each. The Dask time is that
of run_campaign alone (the cluster is up before; each worker's first chunk loads the FMUs, as each local thread's
first run does).
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def campaign_text(samples: int, stop_time: float) -> str:
    """scenarios/campaigns/robustness.toml with `samples` samples (and the stop time), base path made absolute."""
    source = REPO / "scenarios" / "campaigns" / "robustness.toml"
    text = source.read_text()
    base = (source.parent / "../paper-abstsmc.toml").resolve().as_posix()
    for old, new in (('base = "../paper-abstsmc.toml"', f'base = "{base}"\nstop_time = {stop_time!r}'),
                     ("samples = 1000", f"samples = {samples}")):
        assert text.count(old) == 1, f"{source} has no single `{old}`"
        text = text.replace(old, new)
    return text


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--samples", type=int, default=100)
    parser.add_argument("--stop-time", type=float, default=180.0)
    parser.add_argument("--jobs", type=int, default=2, help="local threads = Dask workers (1 thread each)")
    parser.add_argument("--repeat", type=int, default=1, help="interleaved rounds; the fastest of each is reported")
    args = parser.parse_args()

    import fmu_master
    from distributed import Client, LocalCluster

    work = Path(tempfile.mkdtemp(prefix="bench-dask-"))
    try:
        campaign = work / "campaign.toml"
        campaign.write_text(campaign_text(args.samples, args.stop_time))
        local_walls, dask_walls, same = [], [], True
        with LocalCluster(n_workers=args.jobs, threads_per_worker=1, processes=True, host="127.0.0.1",
                          dashboard_address="127.0.0.1:0") as cluster, Client(cluster) as client:
            client.wait_for_workers(args.jobs, timeout=120)
            for round_ in range(args.repeat):
                local = fmu_master.run_campaign(campaign, work / f"local-{round_}", jobs=args.jobs, summary=False)
                local_walls.append(local.wall_s)
                started = time.perf_counter()
                fmu_master.run_campaign(campaign, work / f"dask-{round_}", client, timeout=3600, summary=False)
                dask_walls.append(time.perf_counter() - started)
                same &= (work / f"local-{round_}" / "runs.csv").read_bytes() == \
                    (work / f"dask-{round_}" / "runs.csv").read_bytes()
        runs, local_wall, dask_wall = local.ran, min(local_walls), min(dask_walls)
        print(f"campaign: {args.samples} samples x 2 controllers = {runs} runs of {args.stop_time:g} s "
              f"(robustness.toml), fastest of {args.repeat} interleaved round(s)")
        print(f"  local sweep, {args.jobs} threads:                {local_wall:7.2f} s  {runs / local_wall:7.1f} runs/s")
        print(f"  Dask LocalCluster, {args.jobs} workers x 1 thread: {dask_wall:7.2f} s  {runs / dask_wall:7.1f} runs/s")
        print(f"  Dask / local throughput: {local_wall / dask_wall:.3f}  (issue 12 target: >= 0.8)")
        print(f"  runs.csv identical in every round: {'yes' if same else 'NO'}  ({local.ok} ok, {local.error} error, "
              f"{local.diverged} diverged)")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
