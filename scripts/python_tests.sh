#!/usr/bin/env bash
# The Python package's tests (python/tests): a virtual environment under target/,
# the test tools from PyPI, the package built and installed by `pip install .`
# (maturin, from pyproject.toml), then pytest. The round-trip tests compare with the
# command line built by `cargo build --release`.
#
#   bash scripts/python_tests.sh [PYTEST ARGS...]      e.g. -k notebook
#
# STITCH_FRESH_VENV=1 starts from a new environment (a clean clone always does);
# STITCH_UPDATE_NOTEBOOK=1 writes the executed notebook back to examples/python.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=target/python-venv
PYTHON=${PYTHON:-python3}
t0=$SECONDS

echo "== cargo build --release --bin stitch (the CLI the tests compare with)"
cargo build --release --bin stitch

if [ "${STITCH_FRESH_VENV:-0}" = 1 ]; then
  rm -rf "$VENV"
fi
if [ ! -x "$VENV/bin/python" ]; then
  echo "== virtual environment $VENV"
  "$PYTHON" -m venv "$VENV"
fi
echo "== pip install maturin pytest numpy pandas tqdm nbclient nbformat ipykernel matplotlib mypy"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check \
  maturin pytest numpy pandas tqdm nbclient nbformat ipykernel matplotlib mypy
t1=$SECONDS

echo "== pip install ."
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check .
t2=$SECONDS

echo "== pytest python/tests"
STITCH_CLI="$PWD/target/release/stitch" STITCH_REQUIRE_TOOLS=1 \
  "$VENV/bin/python" -m pytest python/tests -q "$@"
t3=$SECONDS
echo "python tests: tools $((t1 - t0)) s, pip install . $((t2 - t1)) s, pytest $((t3 - t2)) s"
