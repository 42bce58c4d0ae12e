"""stitch.load on a sweep and on its jobs."""

import sys

import numpy as np
import pandas as pd
import pytest

import stitch
from conftest import run_cli


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory, cli, root):
    d = tmp_path_factory.mktemp("sweep") / "tiny"
    run_cli(cli, "sweep", root / "sweeps" / "tiny.toml", "--out", d, "--quiet", "--jobs", "1")
    return d


def test_a_sweep_and_its_patterns_table(sweep_dir):
    s = stitch.load(sweep_dir)
    assert isinstance(s, stitch.Sweep)
    assert s.config["name"] == "tiny" and s.summary["total_jobs"] == 3
    table = pd.read_csv(sweep_dir / "patterns.csv")
    assert isinstance(s.patterns, pd.DataFrame)
    assert list(s.patterns.columns) == list(table.columns)
    assert len(s.patterns) == len(table) > 0
    for c in ["h", "v", "omega_c", "t_start", "score", "omega_x1", "omega_y1"]:
        assert np.array_equal(s.patterns[c].to_numpy(), table[c].to_numpy(), equal_nan=True), c
    assert list(s.patterns["label"]) == list(table["label"])
    assert list(s.patterns["job"]) == list(table["job"])


def test_a_sweep_without_pandas(sweep_dir, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)
    s = stitch.load(sweep_dir)
    assert isinstance(s.patterns, dict)
    assert s.patterns["label"].dtype == object and len(s.patterns["h"]) > 0


def test_a_job_of_the_sweep(sweep_dir):
    s = stitch.load(sweep_dir)
    j = s.job(1)
    assert isinstance(j, stitch.Job)
    assert j.job["index"] == 1 and j.result["status"] == "done"
    assert len(j.record) > 0 and j.thread is not None
    own = s.patterns[s.patterns["job"] == 1]
    assert len(j.patterns) == len(own)
    assert stitch.load(j.dir).job == j.job
    with pytest.raises(KeyError):
        s.job(99)
