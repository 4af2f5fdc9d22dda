#!/usr/bin/env bash
# Golden outputs (docs/golden.md): runs the cases of proofs_tests/golden/cases.tsv through the
# built asmc and compares their outputs with the stored digests proofs_tests/golden/*.digest.
# Usage: scripts/golden.sh [--update] [--coverage] [--build DIR] [CASE]...
#   --update    rewrite the stored digests from this build (review the diff, then commit)
#   --coverage  only check that every scenario file and documented example has a case or a skip line
#   --build DIR the build folder holding apps/asmc (default build/release)
# Exit 0 when every case matches, 1 when one differs, 2 on bad usage.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build/release
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
if [ ! -x "$build/apps/asmc" ]; then
  echo "golden: no asmc binary at $build/apps/asmc (build first: cmake --build $build)" >&2
  exit 2
fi
if [[ " ${args[*]-} " == *" --update "* ]] && [ "${#args[@]}" -eq 1 ]; then
  # the expectation files of the tests that can fail (claims, doc example counts) too
  ASMC_UPDATE_EXPECTED=1 "$build/proofs_tests/test_apps" "[reproduce],[docs]" >/dev/null
fi
exec python3 scripts/golden.py --asmc "$build/apps/asmc" ${args[@]+"${args[@]}"}
