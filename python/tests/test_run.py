"""stitch.run against `stitch run`: the same scenario gives the same bits."""

import json
from pathlib import Path

import numpy as np
import pytest

import stitch
from conftest import SHORT, run_cli

# Files of a run directory that must be byte-identical between the CLI and Python
# (summary.json differs by its wall-clock timings only).
SAME_FILES = [
    "config.toml",
    "contact.csv",
    "contact.npy",
    "checkpoint.json",
    "thread.pvd",
    "thread_000000.vtp",
    "thread_000002.vtp",
    "thread.png",
    "contact.png",
    "trace.png",
]
TIMINGS = ("wall_seconds", "us_per_step", "cpu_seconds")


def without_timings(summary: dict) -> dict:
    s = json.loads(json.dumps(summary))
    for k in TIMINGS:
        s["stats"].pop(k)
    return s


@pytest.fixture(scope="module")
def pair(tmp_path_factory, cli):
    """The short scenario run by the binary and by Python (file and dict)."""
    d = tmp_path_factory.mktemp("pair")
    toml = d / "short.toml"
    toml.write_text(SHORT)
    run_cli(cli, "run", toml, "--out", d / "cli", "--quiet")
    from_file = stitch.run(toml, out=d / "py")
    from_dict = stitch.run(
        {"setup": {"height": 0.86, "duration": 30.0}, "output": {"snapshot_every": 10.0}},
        out=d / "pydict",
    )
    return d, from_file, from_dict


def test_outputs_are_the_clis_bit_for_bit(pair):
    d, _, _ = pair
    for name in SAME_FILES:
        a, b = (d / "cli" / name).read_bytes(), (d / "py" / name).read_bytes()
        assert a == b, f"{name} differs between the CLI and Python"
        assert (d / "pydict" / name).read_bytes() == a, f"{name}: dict scenario differs"
    cli_summary = json.loads((d / "cli" / "summary.json").read_text())
    py_summary = json.loads((d / "py" / "summary.json").read_text())
    assert without_timings(cli_summary) == without_timings(py_summary)


def test_arrays_are_the_clis_record(pair):
    d, res, from_dict = pair
    c = np.load(d / "cli" / "contact.npy")
    assert len(res.record) == c.shape[0] == 300
    for k, name in enumerate("txyhv"):
        col = getattr(res, name)
        assert col.dtype == np.float64
        assert np.array_equal(col, c[:, k]), name
        assert np.array_equal(getattr(from_dict, name), col), name
    assert np.array_equal(res.record.columns, c)


def test_summary_and_thread(pair):
    d, res, _ = pair
    on_disk = json.loads((d / "py" / "summary.json").read_text())
    assert res.summary == on_disk
    assert res.summary["command"] == "run"
    assert res.summary["stitch_version"] == stitch.__version__
    assert res.config["setup"]["height"] == 0.86
    assert res.failure is None and not res.interrupted
    th = res.thread
    n = res.summary["vertices"]
    assert th.positions.shape == (n, 3) and th.velocities.shape == (n, 3)
    assert th.radii.shape == (n,) and th.volumes.shape == (n - 1,)
    # summary.json writes times to 10 significant digits (io::round_param).
    assert float(f"{th.time:.10g}") == res.summary["final_time"]
    # The nozzle's exit sits at the fall height and the thread's end on the belt.
    assert th.positions[:, 2].max() == pytest.approx(res.summary["final_height"], abs=0.02)
    assert res.record.coil() == res.coil  # Record.coil's last third is the summary's
    assert th.landed.any() and np.all(th.positions[th.landed, 2] < 1e-6)
    assert np.all(th.radii > 0)
    # The thread is the checkpoint's (the state the run ended in).
    back = stitch.load(d / "py")
    assert np.array_equal(back.thread.positions, th.positions)
    assert np.array_equal(back.thread.velocities, th.velocities)


def test_load_reads_a_cli_run(pair):
    d, res, _ = pair
    back = stitch.load(d / "cli")
    assert isinstance(back, stitch.RunResult)
    assert np.array_equal(back.x, res.x) and np.array_equal(back.t, res.t)
    assert back.config == res.config
    assert back.coil == res.coil
    assert back.failure is None


def test_scenario_defaults_round_trip(tmp_path, cli):
    full = stitch.scenario({"setup": {"height": 0.7}})
    assert full["setup"]["height"] == 0.7
    assert full["fluid"] == stitch.scenario()["fluid"]
    text = stitch.scenario_toml({"setup": {"height": 0.7}})
    p = tmp_path / "full.toml"
    p.write_text(text)
    assert stitch.scenario(p) == full
    # The dict with every field (None for an absent checkpoint) is a valid scenario.
    assert stitch.scenario(full) == full


def test_numpy_scalars_and_paths_in_a_dict(tmp_path):
    sc = {"setup": {"height": np.float32(0.5), "duration": np.int64(2)},
          "output": {"sample_every": np.int32(2)}}
    full = stitch.scenario(sc)
    assert full["setup"]["height"] == float(np.float32(0.5))
    assert full["setup"]["duration"] == 2.0 and full["output"]["sample_every"] == 2
    res = stitch.run(sc, out=Path(tmp_path) / "o", plots=False)
    assert len(res.record) == 10
    assert not (tmp_path / "o" / "thread.png").exists()
    assert (tmp_path / "o" / "contact.csv").exists()


def test_progress_callback(short_toml):
    calls = []
    stitch.run(short_toml, progress=lambda done, total, msg: calls.append((done, total, msg)))
    assert calls[0] == (0, 300, "starting")
    assert [c[0] for c in calls[1:]] == [200]
    assert calls[1][2] == "t = 20.0"


def test_progress_bar_without_tqdm(short_toml, capsys, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    stitch.run(short_toml, progress=True)
    err = capsys.readouterr().err
    assert "/300 steps" in err
