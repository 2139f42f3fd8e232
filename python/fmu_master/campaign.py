"""Campaigns from Python: `run_campaign(campaign, out_dir)` on this machine's cores (the same threaded sweep as
`fmu-master sweep`), or `run_campaign(campaign, out_dir, client)` on a dask.distributed cluster.

On a cluster, the run ids go out in chunks (`client.map`); each worker process runs its chunks in-process through
the Rust master, with the base scenario's FMUs unpacked and loaded once per worker thread (the first chunk loads
them, later chunks of the same campaign reuse them; nothing is unzipped or dlopen'ed per run). The rows come back
as runs.csv lines; each finished chunk is appended to out_dir/runs.csv at once (a crash loses only the chunks in
flight, and `resume=True` continues from the file), and at the end the file is rewritten by run id by the
campaign crate's own formatter: the same bytes as `fmu-master sweep` gives for the campaign.

What a Dask worker needs: this package installed (the same version as the client's), and the campaign file, its
base scenario and the FMUs at the same paths as on the client (a shared file system, or the same container
image). Wall times go to out_dir/timing.csv (`run,worker,wall_s`), never into runs.csv.
"""

from __future__ import annotations

import math
import os
import queue
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from fmu_master import _native
from fmu_master._native import Campaign, CampaignError

__all__ = ["CampaignReport", "run_campaign", "run_chunk"]


@dataclass(frozen=True)
class CampaignReport:
    """What a campaign did: runs in runs.csv, runs done by this call, runs kept from a resumed file, the wall time
    of this call, the sum of the runs' own wall times, the parallelism (threads or Dask worker threads), and the
    rows by status."""

    runs_csv: Path
    runs: int
    ran: int
    resumed: int
    wall_s: float
    run_time_s: float
    workers: int
    ok: int
    error: int
    diverged: int

    @property
    def throughput(self) -> float:
        """Runs done by this call per second of wall time."""
        return self.ran / self.wall_s if self.wall_s > 0 else math.inf


def run_campaign(campaign: str | os.PathLike, out_dir: str | os.PathLike, client=None, *, jobs: int | None = None,
                 resume: bool = False, chunk_size: int | None = None, progress: bool = False,
                 timeout: float | None = None, summary: bool = True) -> CampaignReport:
    """Runs every run of the campaign file `campaign` and writes out_dir/runs.csv (and timing.csv).

    Then, with `summary`, writes runs.parquet (the rows, typed), summary.md, summary.json and the figures as
    `fmu-master sweep` does.

    Without `client`: the local sweep on `jobs` threads (default: all cores). With a `dask.distributed.Client`:
    chunks of `chunk_size` runs (default: about four chunks per worker thread, for load balance) on its workers.
    Either way the same campaign gives the same runs.csv, bit for bit. An existing runs.csv is an error unless
    `resume`, which keeps its rows and runs the rest. On Dask, `timeout` (s) bounds the wait for the chunks
    (TimeoutError; the rows that came back are kept, sorted). Raises CampaignError (a ValueError) for an invalid campaign
    or one that cannot start; failed runs are rows (status error / diverged), not exceptions.
    """
    path = Path(campaign).resolve()
    out = Path(out_dir)
    spec = Campaign(path)
    if client is None:
        report = _native.sweep(spec, out, jobs=jobs, resume=resume, progress=progress)
        if summary:
            spec.write_summary(out)
        return CampaignReport(runs_csv=out / "runs.csv", runs=report["runs"], ran=report["ran"],
                              resumed=report["resumed"], wall_s=report["wall_s"], run_time_s=report["run_time_s"],
                              workers=report["jobs"], ok=report["ok"], error=report["error"],
                              diverged=report["diverged"])
    report = _run_on_dask(path, spec, out, client, resume=resume, chunk_size=chunk_size, timeout=timeout)
    if summary:
        # The axes' units come from the FMUs' model descriptions: read on a worker, which has the FMUs
        # (the client need not).
        units = client.submit(units_of, str(path), path.read_text(), pure=False).result(timeout=timeout)
        spec.write_summary(out, units)
    return report


# ---- worker side: one pool of native workers per campaign and process ----

_pools: dict[tuple[str, str], tuple[Campaign, queue.SimpleQueue]] = {}
_pools_lock = threading.Lock()
_made: dict[str, int] = {}  # native workers made in this process, by campaign file (see workers_made)


def workers_made() -> dict[str, int]:
    """How many native workers (each one load of the FMUs) this process has made, by campaign file."""
    with _pools_lock:
        return dict(_made)


def run_chunk(path: str, text: str, ids: list[int]) -> tuple[str, list[tuple[int, str, float]]]:
    """The task a Dask worker runs: these run ids of the campaign (`text`, read from `path` on the client) through
    a native worker of this process — made on the first chunk of the campaign in this thread, reused after.
    Returns the worker's name and `(run id, runs.csv line, wall s)` per run."""
    key = (path, text)
    with _pools_lock:
        entry = _pools.get(key)
        if entry is None:
            entry = _pools[key] = (Campaign(path, text), queue.SimpleQueue())
    spec, idle = entry
    try:
        worker = idle.get_nowait()
    except queue.Empty:
        worker = _native.Worker(spec)
        with _pools_lock:
            _made[path] = _made.get(path, 0) + 1
    try:
        rows = worker.run(ids)
    finally:
        idle.put(worker)
    return _worker_name(), rows


def units_of(path: str, text: str):
    """The task that reads a campaign's units (`Campaign.units`) where the FMUs are: on a Dask worker."""
    return Campaign(path, text).units()


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return f"pid {os.getpid()}"


# ---- client side ----

def _run_on_dask(path: Path, spec: Campaign, out: Path, client, *, resume: bool, chunk_size: int | None,
                 timeout: float | None) -> CampaignReport:
    from distributed import as_completed

    started = time.perf_counter()
    text = path.read_text()
    out.mkdir(parents=True, exist_ok=True)
    runs_csv, timing_csv = out / "runs.csv", out / "timing.csv"
    kept: dict[int, str] = {}
    timing_lines: dict[int, str] = {}
    if runs_csv.exists():
        if not resume:
            raise CampaignError(f"{runs_csv}: exists: pass resume=True to continue that campaign, or choose another "
                                "out_dir")
        kept = dict(spec.read_rows(runs_csv))
        if timing_csv.exists():
            for line in timing_csv.read_text().splitlines()[1:]:
                run = line.split(",", 1)[0]
                if run.isdigit() and int(run) in kept:
                    timing_lines[int(run)] = line + "\n"
    resumed = len(kept)
    # The file as it stands (complete rows only), then appended to as chunks finish.
    _replace(runs_csv, spec.assemble(list(kept.values())))
    _replace(timing_csv, "run,worker,wall_s\n" + "".join(timing_lines[r] for r in sorted(timing_lines)))

    pending = [run for run in range(spec.run_count) if run not in kept]
    threads = sum(client.nthreads().values()) or 1
    size = chunk_size or max(1, math.ceil(len(pending) / (4 * threads)))
    chunks = [pending[i:i + size] for i in range(0, len(pending), size)]
    workers: dict[str, int] = {}
    lines: dict[int, str] = dict(kept)
    run_time = 0.0
    futures = client.map(run_chunk, [str(path)] * len(chunks), [text] * len(chunks), chunks, pure=False)
    try:
        with runs_csv.open("a") as runs_file, timing_csv.open("a") as timing_file:
            for future in as_completed(futures, timeout=timeout):
                worker, rows = future.result()
                index = workers.setdefault(worker, len(workers))
                for run, line, wall in rows:
                    lines[run] = line
                    timing_lines[run] = f"{run},{index},{wall!r}\n"
                    run_time += wall
                runs_file.write("".join(line for _, line, _ in rows))
                timing_file.write("".join(timing_lines[run] for run, _, _ in rows))
                runs_file.flush()
                timing_file.flush()
                future.release()
    finally:
        client.cancel([f for f in futures if not f.done()])
        # Complete or not, the file ends sorted by run id (what is there is kept: resume=True continues).
        _replace(runs_csv, spec.assemble(list(lines.values())))
        _replace(timing_csv, "run,worker,wall_s\n" + "".join(timing_lines[r] for r in sorted(timing_lines)))
    statuses = _statuses(runs_csv)
    return CampaignReport(runs_csv=runs_csv, runs=len(lines), ran=len(lines) - resumed, resumed=resumed,
                          wall_s=time.perf_counter() - started, run_time_s=run_time, workers=threads,
                          ok=statuses.get("ok", 0), error=statuses.get("error", 0),
                          diverged=statuses.get("diverged", 0))


def _statuses(runs_csv: Path) -> dict[str, int]:
    import csv

    with runs_csv.open(newline="") as f:
        counts: dict[str, int] = {}
        for row in csv.DictReader(f):
            counts[row["status"]] = counts.get(row["status"], 0) + 1
    return counts


def _replace(path: Path, text: str) -> None:
    """Writes through a temporary file and a rename: never a half-written file."""
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
