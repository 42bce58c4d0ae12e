#!/usr/bin/env bash
# Every test of the project, as CI runs them: the Rust suite (`cargo test --release`,
# unit, integration and doc tests), the Python package's tests (a virtual environment
# under target/, `pip install .`, pytest: scripts/python_tests.sh) and the viewer's
# browser test (Debian's chromium installed when absent: scripts/test_viewer.sh).
#
#   bash scripts/test_all.sh            all three
#   STITCH_SKIP=python,viewer bash scripts/test_all.sh    the Rust suite alone
#
# Durations on the project's machines (2 cores, idle): CONTRIBUTING.md.
set -euo pipefail
cd "$(dirname "$0")/.."
skip=",${STITCH_SKIP:-},"
t0=$SECONDS
echo "== cargo test --release"
cargo test --release
t1=$SECONDS
if [[ $skip != *,python,* ]]; then
  echo "== Python tests (scripts/python_tests.sh)"
  bash scripts/python_tests.sh
fi
t2=$SECONDS
if [[ $skip != *,viewer,* ]]; then
  echo "== browser test of the viewer (scripts/test_viewer.sh)"
  bash scripts/test_viewer.sh
fi
t3=$SECONDS
echo "tests: Rust $((t1 - t0)) s, Python $((t2 - t1)) s, viewer $((t3 - t2)) s"
