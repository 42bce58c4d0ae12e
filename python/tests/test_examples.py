"""examples/python: the script and the notebook reproduce the steady-coiling frequency
at H^ = 0.86 and a pattern's spectrum.

The notebook is executed with nbclient (installed by scripts/python_tests.sh); with
`STITCH_UPDATE_NOTEBOOK=1` the executed notebook, outputs included, is written back to
examples/python/steady_coiling.ipynb.
"""

import os
import re
import subprocess
import sys

import pytest

from conftest import ROOT

EXAMPLES = ROOT / "examples" / "python"
# Omega_c at H^ = 0.86 with the default numerics (BDF2, h = 0.1): 0.9765 over 1500
# time units (docs/validation.md, "Time stepping and landing"; h -> 0: 0.9758); the
# examples measure it over the last third of 600 time units (0.9777). The margin,
# 0.005, is 4x the difference of the two durations and a sixth of the distance to
# 0.2's implicit Euler value (1.0035): a change of numerics that moves it shows here.
OMEGA_C = 0.9765
MARGIN = 0.005


def omega_in(text: str) -> float:
    m = re.search(r"Omega_c (?:at H\^ = 0\.86: |= )([0-9.]+)", text)
    assert m, text
    return float(m.group(1))


def test_the_script(tmp_path):
    r = subprocess.run([sys.executable, str(EXAMPLES / "steady_coiling.py"), "--out",
                        str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert abs(omega_in(r.stdout) - OMEGA_C) < MARGIN, r.stdout
    assert "kinematic meanders: label meanders; peaks of x at 2.000 Omega_c, of y at " \
           "1.000 Omega_c" in r.stdout
    assert (tmp_path / "coiling" / "contact.npy").exists()


def stream_text(cell) -> str:
    return "".join(o.get("text", "") for o in cell.get("outputs", [])
                   if o.get("output_type") == "stream")


def test_the_notebook():
    try:
        import nbclient
        import nbformat
    except ImportError:
        if os.environ.get("STITCH_REQUIRE_TOOLS"):
            raise
        pytest.skip("nbclient is not installed (scripts/python_tests.sh installs it)")
    path = EXAMPLES / "steady_coiling.ipynb"
    stored = nbformat.read(path, as_version=4)
    nb = nbformat.read(path, as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(EXAMPLES)}}).execute()
    texts = [stream_text(c) for c in nb.cells if c.cell_type == "code"]
    omega_cell = next(t for t in texts if "Omega_c at H^ = 0.86" in t)
    omega = omega_in(omega_cell)
    assert abs(omega - OMEGA_C) < MARGIN, omega_cell
    pattern = next(t for t in texts if "labels of the windows" in t)
    assert "labels of the windows from t = 700: ['meanders']" in pattern, pattern
    assert "kinematic meanders: meanders" in texts[-1]
    if os.environ.get("STITCH_UPDATE_NOTEBOOK"):
        for c in nb.cells:
            c.metadata.pop("execution", None)
        nbformat.write(nb, path)
    else:
        # The results shipped in the notebook are those a run gives now (runs are
        # deterministic; the first cell prints the version).
        old = [stream_text(c) for c in stored.cells if c.cell_type == "code"]
        assert old[1:] == texts[1:], (
            "re-execute the notebook: STITCH_UPDATE_NOTEBOOK=1 scripts/python_tests.sh -k notebook"
        )
