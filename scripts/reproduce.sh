#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper reproduction into
# out/reproduction (report.md, table3.json, fig8/fig9 CSV and PNG). Extra arguments go to
# `rkse reproduce` (e.g. --quick).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j"$(nproc)"
build/bin/rkse design
build/bin/rkse reproduce --out out/reproduction "$@"
