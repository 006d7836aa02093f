#!/usr/bin/env bash
# Regenerates docs/reproduction.md and its figures (docs/reproduction/) from a full run of
# `rkse reproduce`. Run after scripts/reproduce.sh has built build/bin/rkse.
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/reproduction-docs
build/bin/rkse reproduce --out "$out" "$@"
mkdir -p docs/reproduction
cp "$out"/fig8.png "$out"/fig9.png "$out"/fig8.csv "$out"/table3.json "$out"/readings.json docs/reproduction/
sed -e 's|](fig8.png)|](reproduction/fig8.png)|; s|](fig9.png)|](reproduction/fig9.png)|' \
    -e 's|(data: fig8.csv)|(data: reproduction/fig8.csv)|; s|(data: fig9.csv)|(data: fig9.csv of the run)|' \
    "$out"/report.md > docs/reproduction.md.tmp
mv docs/reproduction.md.tmp docs/reproduction.md
echo "updated docs/reproduction.md" >&2
