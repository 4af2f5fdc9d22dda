#!/usr/bin/env bash
# The main job: install, configure, build, then `asmc reproduce --out out/reproduce`
# (every chapter-5 study, figures, report.md). Usage: scripts/reproduce.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target asmc
out="${1:-out/reproduce}"
build/release/apps/asmc reproduce --out "$out"
echo "asmc: report written to $out/report.md"
