"""Two instances of each FMU in one process, interleaved and on two threads, give the single-instance result.

The two closed loops run different scenarios (BSTSMC and ABSTSMC, different start values), so any state shared
between instances (a global, a cached library-level value) shows up as a difference. ctypes releases the GIL
during each FMI call, so the threaded variant really runs the FMUs' code concurrently.
"""

from __future__ import annotations

import threading

from cosim import ClosedLoop
from scenario_support import SHORT_STOP


def _make(scenarios, tag):
    return {law: ClosedLoop(sc, arch, instance_suffix=f"_{tag}_{law}", stop_time=SHORT_STOP)
            for law, (sc, arch) in scenarios.items()}


def test_interleaved_instances(scenarios, short_runs):
    loops = _make(scenarios, "interleaved")
    try:
        rows = {law: [] for law in loops}
        n = len(next(iter(loops.values())).times)
        for k in range(n):  # one communication point of each loop in turn
            for law, lp in loops.items():
                rows[law].append(lp.point(k))
        for law in loops:
            assert rows[law] == short_runs[law].rows, f"{law}: interleaved run differs from the single run"
    finally:
        for lp in loops.values():
            lp.free()


def test_instances_on_two_threads(scenarios, short_runs):
    loops = _make(scenarios, "threaded")
    results, errors = {}, []
    barrier = threading.Barrier(len(loops))

    def work(law, lp):
        try:
            barrier.wait()
            results[law] = lp.run()
        except BaseException as e:  # reported below, in the main thread
            errors.append((law, e))

    threads = [threading.Thread(target=work, args=item) for item in loops.items()]
    try:
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert not errors, errors
        for law in loops:
            assert results[law] == short_runs[law].rows, f"{law}: threaded run differs from the single run"
    finally:
        for lp in loops.values():
            lp.free()
