#!/usr/bin/env bash
# The whole test suite: install missing packages, configure, build, run ctest.
# Usage: scripts/test.sh   (build in build/release; idempotent)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset release -j "$(nproc)" "$@"
