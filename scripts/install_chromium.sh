#!/usr/bin/env bash
# Install Debian's headless browser for the viewer's browser test (and
# playwright-core's dependencies are not needed: the test drives /usr/bin/chromium
# through the DevTools protocol). Does nothing when chromium is already there.
# Needs root (apt-get), as on the project's machines and CI.
set -euo pipefail
if command -v chromium >/dev/null 2>&1; then
  echo "chromium present: $(chromium --version 2>/dev/null || echo '?')"
  exit 0
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends chromium fonts-dejavu-core >/dev/null
echo "installed: $(chromium --version)"
