#!/usr/bin/env bash
# The whole test suite: install missing packages, configure, build, run ctest.
# Usage: scripts/test.sh   (builds the preset `ci`, -O1, in build/ci; idempotent; CI runs
#        exactly this). The suite at -O1 keeps CI under 30 minutes on 2 cores; the release
#        preset users build and reproduce runs is -O2 (build/release):
#        ASMC_PRESET=release scripts/test.sh runs the same suite on that build.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
preset=${ASMC_PRESET:-ci}
case $preset in release | ci) ;; *) echo "scripts/test.sh: ASMC_PRESET is release or ci" >&2; exit 2 ;; esac
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
# RapidCheck draws its cases from one fixed seed, so a run here predicts CI exactly; explore
# other seeds with RC_PARAMS="seed=N" scripts/test.sh (docs/contributing.md, "Property seeds")
export RC_PARAMS="${RC_PARAMS:-seed=20261215}"
ctest --preset "$preset" -j "$(nproc)" "$@"
