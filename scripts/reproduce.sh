#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper reproduction.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j"$(nproc)"
build/bin/rkse design "$@"
