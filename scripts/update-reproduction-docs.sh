#!/usr/bin/env bash
# Regenerates docs/reproduction.md and its figures and data (docs/reproduction/) from a full run
# of `rkse reproduce`. Run after scripts/reproduce.sh has built build/bin/rkse.
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/reproduction-docs
build/bin/rkse reproduce --out "$out" "$@"
rm -rf docs/reproduction && mkdir -p docs/reproduction
cp "$out"/*.png "$out"/*.json "$out"/fig8.csv "$out"/rates.csv "$out"/estimators.csv docs/reproduction/
sed -e 's|](\(fig[0-9a-z_]*\.png\))|](reproduction/\1)|g' \
    -e 's#data: \(fig8.csv\|rates.csv\)#data: reproduction/\1#' \
    "$out"/report.md > docs/reproduction.md.partial
mv docs/reproduction.md.partial docs/reproduction.md
echo "updated docs/reproduction.md" >&2
