#!/usr/bin/env bash
# Browser test of `stitch view` (viewer/test/viewer.test.mjs): installs Debian's
# chromium when absent (scripts/install_chromium.sh, needs root), the viewer's npm
# packages from viewer/package-lock.json when absent or stale, builds the release
# binary, then runs node's test runner. Screenshots go to target/viewer-test/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_chromium.sh
if [ ! -d viewer/node_modules/playwright-core ] || [ viewer/package-lock.json -nt viewer/node_modules/.package-lock.json ]; then
  (cd viewer && npm ci --no-audit --no-fund --loglevel=error)
fi
cargo build --release --quiet
node --test viewer/test/
