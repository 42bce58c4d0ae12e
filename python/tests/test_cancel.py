"""Stopping a run: a cancel event, and Ctrl-C, keep its outputs."""

import json
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np

import stitch

LONG = {"setup": {"height": 0.86, "duration": 100000.0}, "output": {"snapshot_every": 50.0}}


def test_a_cancel_event_stops_the_run_and_keeps_its_outputs(tmp_path):
    ev = threading.Event()

    def cb(done, total, msg):
        if done >= 400:
            ev.set()

    out = tmp_path / "o"
    res = stitch.run(LONG, out=out, progress=cb, cancel=ev)
    assert res.interrupted
    # The event is seen at the report after the one that set it (every 200 steps).
    assert res.summary["stats"]["steps"] == 600
    assert res.failure.startswith("interrupted at t = 60.0000 after 600 of 1000000 steps")
    back = stitch.load(out)
    assert back.interrupted and np.array_equal(back.x, res.x)
    assert back.thread.time == res.thread.time
    # Continuing from the checkpoint of the state reached.
    more = stitch.run({"setup": {"duration": 10.0, "checkpoint": out / "checkpoint.json"}})
    assert more.t[0] == res.t[-1] + 0.1 or abs(more.t[0] - res.t[-1] - 0.1) < 1e-9


def test_an_exception_in_the_callback_stops_the_run(tmp_path):
    def cb(done, total, msg):
        if done >= 200:
            raise RuntimeError("enough")

    out = tmp_path / "o"
    try:
        stitch.run(LONG, out=out, progress=cb)
    except RuntimeError as e:
        assert str(e) == "enough"
    else:
        raise AssertionError("no exception")
    s = json.loads((out / "summary.json").read_text())
    assert s["stats"]["steps"] == 200


# The child installs Python's own SIGINT handler: a process started in the background
# by a non-interactive shell inherits SIGINT ignored, and Python then keeps it so.
CHILD = r"""
import json, signal, sys, stitch
signal.signal(signal.SIGINT, signal.default_int_handler)
out = sys.argv[1]
def cb(done, total, msg):
    if done >= 200:
        print("running", flush=True)
try:
    stitch.run({"setup": {"height": 0.86, "duration": 100000.0}}, out=out, progress=cb)
except stitch.Interrupted as e:
    print(json.dumps({"message": str(e), "steps": e.result.summary["stats"]["steps"],
                      "keyboard": isinstance(e, KeyboardInterrupt)}), flush=True)
    sys.exit(3)
"""


def test_ctrl_c_stops_a_run_cleanly_with_its_outputs(tmp_path):
    out = tmp_path / "o"
    p = subprocess.Popen([sys.executable, "-c", CHILD, str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "running"
        time.sleep(0.2)
        p.send_signal(signal.SIGINT)
        stdout, stderr = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 3, stderr
    info = json.loads(stdout.strip().splitlines()[-1])
    assert info["keyboard"]
    assert info["message"].startswith("interrupted at t = ")
    assert info["message"].endswith(
        f"(outputs so far and a checkpoint of the state reached are in {out})")
    s = json.loads((out / "summary.json").read_text())
    assert s["stats"]["steps"] == info["steps"] >= 200
    assert s["stats"]["failure"].startswith("interrupted")
    rec = np.load(out / "contact.npy")
    assert rec.shape[0] == info["steps"]
    cp = stitch.load(out).thread
    # summary.json writes times to 10 significant digits (io::round_param).
    assert float(f"{cp.time:.10g}") == s["final_time"]
    assert os.path.exists(out / "thread.png")
