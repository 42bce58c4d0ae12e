"""The installed package is typed: mypy --strict finds no issue in it (its stub and
py.typed marker included)."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import stitch


def test_the_installed_package_type_checks(tmp_path):
    try:
        import mypy  # noqa: F401
    except ImportError:
        if os.environ.get("STITCH_REQUIRE_TOOLS"):
            raise
        pytest.skip("mypy is not installed (scripts/python_tests.sh installs it)")
    pkg = Path(stitch.__file__).parent
    assert (pkg / "py.typed").exists() and (pkg / "_stitch.pyi").exists()
    # By name, from an empty directory: the installed package, not the sources.
    r = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--no-incremental", "-p",
                        "stitch"], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    m = re.search(r"no issues found in (\d+) source files", r.stdout)
    assert m and int(m.group(1)) >= 7, r.stdout  # the modules and the stub


def test_every_public_name_is_documented():
    for name in stitch.__all__:
        obj = getattr(stitch, name)
        if name.startswith("__") or name == "ProgressCallback":
            continue
        assert obj.__doc__ and obj.__doc__.strip(), name
