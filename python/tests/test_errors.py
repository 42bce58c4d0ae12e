"""Errors: Python exceptions with the command line's one-line messages."""

import numpy as np
import pytest

import stitch
from conftest import cli_error, run_cli


def raised(fn, *args, **kw) -> BaseException:
    with pytest.raises(stitch.StitchError) as e:
        fn(*args, **kw)
    return e.value


@pytest.mark.parametrize(
    "text, cls, needle",
    [
        ("[setup]\nheight = -1.0\n", stitch.InvalidInputError, "`setup.height`"),
        ("[setup]\nheight = 0.5\nfoo = 1\n", stitch.ParseError, "unknown field `foo`"),
        ("[setup]\nheight = \"high\"\n", stitch.ParseError, "invalid type"),
        ("[numerics]\nh = 0.0\n", stitch.InvalidInputError, "`numerics.h`"),
        ("[output]\nsample_every = 0\n", stitch.InvalidInputError, "`output.sample_every`"),
        ("[fluid]\npi1 = -3.0\n", stitch.InvalidInputError, "pi1"),
    ],
)
def test_bad_scenario_files_give_the_clis_message(tmp_path, cli, text, cls, needle):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    msg = cli_error(cli, "run", p, "--out", tmp_path / "o", "--quiet")
    e = raised(stitch.run, p)
    assert type(e) is cls
    assert str(e) == msg
    assert needle in msg
    assert isinstance(e, ValueError)


def test_a_bad_dict_names_the_field():
    e = raised(stitch.run, {"setup": {"height": -1.0}})
    assert isinstance(e, stitch.InvalidInputError)
    assert str(e) == "invalid value for `setup.height`: must be a positive number, got -1"
    e = raised(stitch.run, {"setup": {"height": float("nan")}})
    assert "`setup.height`" in str(e) and "NaN" in str(e)
    e = raised(stitch.run, {"setp": {}})
    assert isinstance(e, stitch.ParseError) and "unknown field `setp`" in str(e)
    with pytest.raises(TypeError, match="`setup.height`: a complex"):
        stitch.run({"setup": {"height": 1j}})
    with pytest.raises(TypeError, match="a path or a dict"):
        stitch.run(42)


def test_a_missing_file(tmp_path, cli):
    p = tmp_path / "nope.toml"
    msg = cli_error(cli, "run", p, "--out", tmp_path / "o", "--quiet")
    e = raised(stitch.run, p)
    assert isinstance(e, stitch.FileError) and isinstance(e, OSError)
    assert str(e) == msg


def test_a_failed_step_keeps_its_outputs(tmp_path, cli):
    p = tmp_path / "fail.toml"
    p.write_text("[setup]\nduration = 5.0\n[numerics]\nmax_speed = 0.01\n")
    out = tmp_path / "out"
    msg = cli_error(cli, "run", p, "--out", out, "--quiet")
    e = raised(stitch.run, p, out=out)
    assert isinstance(e, stitch.StepFailedError) and isinstance(e, RuntimeError)
    assert str(e) == msg
    assert msg.startswith("step failed at t = 0: runaway velocity")
    assert e.result is not None and e.result.failure in msg
    assert (out / "contact.csv").exists() and (out / "summary.json").exists()
    assert stitch.load(out).failure == e.result.failure


def test_kinematic_errors_are_the_clis(tmp_path, cli):
    msg = cli_error(cli, "kinematic", "--pattern", "spiral", "--out", tmp_path)
    e = raised(stitch.kinematic, "spiral")
    assert isinstance(e, stitch.InvalidInputError) and str(e) == msg
    msg = cli_error(cli, "kinematic", "--pattern", "meanders", "--omega-c", "-1", "--out", tmp_path)
    assert str(raised(stitch.kinematic, "meanders", omega_c=-1.0)) == msg


def test_analysis_errors_are_the_clis(tmp_path, cli):
    rec = stitch.kinematic("meanders", duration=100.0)
    run_cli(cli, "kinematic", "--pattern", "meanders", "--duration", "100", "--out", tmp_path)
    msg = cli_error(cli, "analyze", tmp_path, "--omega-c", "1")
    e = raised(stitch.analyze, rec, omega_c=1.0)
    # A record too short for a window is named as its source is: the CLI's file, the
    # Python record as "python"; the rest of the line is the same.
    assert isinstance(e, stitch.ParseError), e
    assert str(e).split(": ", 1)[1] == msg.split(": ", 1)[1], (str(e), msg)
    assert "fewer than one analysis window" in msg
    long = stitch.kinematic("meanders")
    msg = cli_error(cli, "analyze", tmp_path, "--omega-c", "1", "--hop", "0")
    assert str(raised(stitch.analyze, long, omega_c=1.0, hop=0)) == msg
    t = long.t.copy()
    t[100] += 0.05
    e = raised(stitch.analyze, t, long.x, long.y, omega_c=1.0)
    assert "non-uniform sampling" in str(e)
    e = raised(stitch.analyze, long.t, long.x[:-1], long.y)
    assert "column `x` has" in str(e)
    e = raised(stitch.analyze, np.zeros((3, 3)), long.x, long.y)
    assert "`t`: must be a 1-D array" in str(e)


def test_load_errors(tmp_path):
    e = raised(stitch.load, tmp_path / "none")
    assert isinstance(e, stitch.FileError)
    e = raised(stitch.load, tmp_path)
    assert "neither a run" in str(e)
    (tmp_path / "contact.csv").write_text("t,x,y\n0,1,2\n")
    e = raised(stitch.load, tmp_path)
    assert isinstance(e, stitch.ParseError) and "lacks column `h`" in str(e)
