"""Shared fixtures: the repository, the command-line binary, small scenarios."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `stitch` binary the Python results are compared with (`STITCH_CLI`, or
    `target/release/stitch` built by `cargo build --release`)."""
    p = Path(os.environ.get("STITCH_CLI", ROOT / "target" / "release" / "stitch"))
    if not p.exists():
        pytest.fail(f"no stitch binary at {p}: run `cargo build --release` or set STITCH_CLI")
    return p


def run_cli(cli: Path, *args, check: bool = True) -> subprocess.CompletedProcess:
    """Run the binary; returns the completed process (text output)."""
    r = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"stitch {' '.join(map(str, args))} failed: {r.stderr}")
    return r


def cli_error(cli: Path, *args) -> str:
    """The one-line message the binary prints for a bad invocation (after `error: `)."""
    r = run_cli(cli, *args, check=False)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    line = r.stderr.strip()
    assert "\n" not in line, line
    assert line.startswith("error: "), line
    return line[len("error: "):]


# A short coiling run: 300 steps of the default scenario at H^ = 0.86.
SHORT = "[setup]\nheight = 0.86\nduration = 30.0\n[output]\nsnapshot_every = 10.0\n"


@pytest.fixture
def short_toml(tmp_path: Path) -> Path:
    p = tmp_path / "short.toml"
    p.write_text(SHORT)
    return p
