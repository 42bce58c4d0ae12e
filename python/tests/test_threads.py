"""Runs release the GIL: threads run several scenarios at once, with the results of
sequential runs."""

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import stitch

SC = {"setup": {"height": 0.86, "duration": 60.0}, "output": {"snapshot_every": 0.0}}


def test_the_main_thread_runs_during_a_run():
    """While a run computes in a worker thread, the main thread keeps running Python:
    with the GIL held through the run it would wait for the whole run."""
    stamps = []
    with ThreadPoolExecutor(1) as ex:
        t0 = time.monotonic()
        fut = ex.submit(stitch.run, {"setup": {"height": 0.86, "duration": 400.0},
                                     "output": {"snapshot_every": 0.0}})
        while not fut.done():
            stamps.append(time.monotonic())
            time.sleep(0.001)
        res = fut.result()
        t1 = time.monotonic()
    wall = res.summary["stats"]["wall_seconds"]
    assert wall > 0.1, "the run is too short to tell"
    gaps = np.diff([t0, *stamps, t1])
    # The longest pause of the main thread is a scheduling hiccup, not the run.
    assert gaps.max() < 0.5 * wall, (gaps.max(), wall)


def test_two_runs_progress_at_the_same_time_with_sequential_results():
    alone = stitch.run(SC)
    events = []
    lock = threading.Lock()

    def job(name):
        def cb(done, total, msg):
            with lock:
                events.append((name, done, time.monotonic()))

        return stitch.run(SC, progress=cb)

    ticks = 0
    with ThreadPoolExecutor(2) as ex:
        futs = [ex.submit(job, n) for n in ("a", "b")]
        # The main thread keeps running Python while both compute.
        while not all(f.done() for f in futs):
            ticks += 1
            time.sleep(0.001)
        results = [f.result() for f in futs]
    for r in results:
        assert np.array_equal(r.x, alone.x) and np.array_equal(r.y, alone.y)
        assert np.array_equal(r.thread.positions, alone.thread.positions)
    # Each run reported (600 steps: at 0, 200, 400) while the other was under way:
    # with the GIL held through a run, one would end before the other began.
    first = {n: min(t for m, _, t in events if m == n) for n in "ab"}
    last = {n: max(t for m, _, t in events if m == n) for n in "ab"}
    assert first["a"] < last["b"] and first["b"] < last["a"], events
    assert ticks > 10
