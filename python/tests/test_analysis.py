"""stitch.kinematic and stitch.analyze: the command line's records and analyses."""

import csv
import json

import numpy as np
import pytest

import stitch
from conftest import run_cli


def test_presets_are_the_labels():
    assert "meanders" in stitch.presets() and len(stitch.presets()) == 9


@pytest.mark.parametrize("pattern", stitch.presets())
def test_every_preset_is_recognised(pattern):
    """The classifier names every kinematic preset, with noise, at another Omega_c
    (side kicks without it: they are planar, std(y) below 1e-3 std(x))."""
    noise = 0.0 if pattern == "side_kicks" else 0.01
    rec = stitch.kinematic(pattern, omega_c=1.7, belt_speed=0.4, duration=700.0, noise=noise)
    assert rec.info["pattern"] == pattern and rec.info["belt_speed"] == 0.4
    a = stitch.analyze(rec, omega_c=1.7)
    assert a.label == pattern, a.label_counts
    assert a.labels.count(pattern) / len(a.labels) == a.label_fraction


def test_meanders_spectrum_and_peaks():
    """Meanders as in the paper's table: y at w0 = Omega_c, x at 2 w0; the peaks are
    where the spectra are largest."""
    rec = stitch.kinematic("meanders", omega_c=1.0)
    a = stitch.analyze(rec, omega_c=1.0)
    assert a.label == "meanders" and a.label_fraction == 1.0
    n_bins = a.amp_x.shape[1]
    assert a.amp_x.shape == a.amp_y.shape == (len(a.windows), n_bins)
    assert n_bins == 2000 // 2 + 1
    assert a.omega[1] == pytest.approx(a.d_omega)
    fx, fy = a.peak_frequencies("x"), a.peak_frequencies("y")
    assert fx[0] == pytest.approx(2.0 * fy[0], rel=1e-3)
    # The strongest bin of each spectrum lies at its strongest peak (within a bin).
    assert abs(a.omega[np.argmax(a.amp_y[-1])] - fy[0]) <= a.d_omega
    assert abs(a.omega[np.argmax(a.amp_x[-1])] - fx[0]) <= a.d_omega
    assert a.peaks_x[-1][0]["omega"] == fx[0]


def test_kinematic_is_the_clis_bit_for_bit(tmp_path, cli):
    run_cli(cli, "kinematic", "--pattern", "w_pattern", "--omega-c", "1.3",
            "--noise", "0.02", "--seed", "7", "--out", tmp_path)
    rec = stitch.kinematic("w_pattern", omega_c=1.3, noise=0.02, seed=7)
    with open(tmp_path / "contact.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["t", "x", "y", "h", "v"]
    cols = np.array([[float(v) for v in r] for r in rows[1:]])
    assert np.array_equal(cols, rec.columns)


def test_analysis_is_the_clis(tmp_path, cli):
    """`stitch analyze` on the CLI's record and stitch.analyze on the same arrays:
    the same windows, labels, peaks and spectra."""
    run_cli(cli, "kinematic", "--pattern", "alternating_loops", "--noise", "0.01",
            "--out", tmp_path)
    run_cli(cli, "analyze", tmp_path, "--omega-c", "1.0", "--no-plots")
    on_disk = json.loads((tmp_path / "analysis.json").read_text())
    rec = stitch.load(tmp_path).record
    a = stitch.analyze(rec, omega_c=1.0)
    assert a.windows == on_disk["windows"]
    assert a.label == on_disk["label"] == "alternating_loops"
    assert a.data["parameters"] == on_disk["parameters"]
    with open(tmp_path / "spectra.csv") as f:
        rows = list(csv.DictReader(f))
    amp_x = np.array([float(r["amp_x"]) for r in rows]).reshape(a.amp_x.shape)
    amp_y = np.array([float(r["amp_y"]) for r in rows]).reshape(a.amp_y.shape)
    assert np.array_equal(amp_x, a.amp_x) and np.array_equal(amp_y, a.amp_y)


def test_without_omega_c_the_locked_labels_are_not_given():
    rec = stitch.kinematic("meanders", omega_c=1.0)
    a = stitch.analyze(rec.t, rec.x, rec.y)
    assert a.windows[0]["omega_c"] is None
    assert "omega_over_omega_c" not in a.windows[0]["peaks_x"][0]


def test_coiling_curve(tmp_path, root):
    """Omega_c from the shipped coiling curve at the record's height."""
    rec = stitch.kinematic("meanders", omega_c=1.0, height=0.86)
    a = stitch.analyze(rec, coiling=root / "data" / "coiling_pi3_0.csv")
    assert a.data["parameters"]["omega_c"]["source"] == "coiling"
    oc = a.windows[0]["omega_c"]
    assert 0.9 < oc < 1.1


def test_measure_coil_on_a_circle():
    t = np.arange(0, 100, 0.1)
    c = stitch.measure_coil(t, 0.2 + 0.05 * np.cos(1.3 * t), 0.05 * np.sin(1.3 * t))
    assert c.omega == pytest.approx(1.3, rel=1e-3)
    assert c.radius == pytest.approx(0.05, rel=1e-3)
    # The centre is the mean position over 20.7 turns: the unfinished turn moves it by
    # up to r / (2 pi 20.7) = 4e-4 (here 3.2e-4).
    assert c.center[0] == pytest.approx(0.2, abs=5e-4) and c.sense == 1.0
