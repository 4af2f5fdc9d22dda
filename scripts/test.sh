#!/usr/bin/env bash
# The whole test suite: install missing packages, configure, build, run ctest.
# Usage: scripts/test.sh   (build in build/release; idempotent)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
# RapidCheck draws its cases from one fixed seed, so a run here predicts CI exactly; explore
# other seeds with RC_PARAMS="seed=N" scripts/test.sh (docs/contributing.md, "Property seeds")
export RC_PARAMS="${RC_PARAMS:-seed=20261215}"
ctest --preset release -j "$(nproc)" "$@"
