#!/usr/bin/env bash
# Set up and run the seed example end to end: design, report bundle and solids.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
OUT=${1:-out/seed-L80}
mkdir -p "$(dirname "$OUT")"  # --out must have an existing parent (a typo there is an error)
.venv/bin/strainwave verify
.venv/bin/strainwave design --example seed-L80 --out "$OUT" --cad
echo "open $OUT/report.html" >&2
