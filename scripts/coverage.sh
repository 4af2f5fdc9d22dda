#!/usr/bin/env bash
# Line coverage per module (docs/golden.md, "Line coverage"): configure and build the
# `coverage` preset (Debug, -O0 --coverage, build/coverage), run ctest there, then capture the
# counters with lcov and print one row per module (its src/ and include/).
# Usage: scripts/coverage.sh [--no-test] [--files] [CTEST ARGUMENTS]...
#   --no-test  reuse the counters (.gcda) of an earlier run: only capture and report
#   --files    also list every file of the project with its line coverage, lowest first
# Not run by CI (a cold -O0 build and the whole suite take long on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
run_tests=1
files=0
ctest_args=()
for a in "$@"; do
  case "$a" in
    --no-test) run_tests=0 ;;
    --files) files=1 ;;
    *) ctest_args+=("$a") ;;
  esac
done
command -v lcov >/dev/null || scripts/install_deps.sh
build=build/coverage
if [ "$run_tests" -eq 1 ]; then
  cmake --preset coverage >/dev/null
  cmake --build "$build" -j "$(nproc)"
  find "$build" -name '*.gcda' -delete  # counters of this run only
  export RC_PARAMS="${RC_PARAMS:-seed=20261215}"
  # a failing test still leaves its counters; the report says how many failed
  ctest --test-dir "$build" -j "$(nproc)" ${ctest_args[@]+"${ctest_args[@]}"} \
    >"$build/ctest.log" 2>&1 || echo "coverage: some tests failed (see $build/ctest.log)" >&2
  tail -n 3 "$build/ctest.log"
fi
lcov --quiet --capture --directory "$build" --base-directory "$PWD/$build" \
  --output-file "$build/coverage.info" 2>"$build/lcov.log"
python3 - "$PWD" "$build/coverage.info" "$files" <<'EOF'
import sys
from collections import defaultdict
root, info, list_files = sys.argv[1] + "/", sys.argv[2], sys.argv[3] == "1"
MODULES = ["exec", "model", "expr", "control", "filippov", "singularity", "sim", "lyapunov", "analysis", "apps/support",
           "apps"]
per_file = defaultdict(dict)  # file -> line -> hit (a header is counted once over all objects)
name = None
for line in open(info):
    if line.startswith("SF:"):
        name = line[3:].strip().replace(root, "")
    elif line.startswith("DA:") and name:
        n, hits = line[3:].split(",")[:2]
        per_file[name][n] = per_file[name].get(n, False) or int(hits) > 0
def module(f):
    for m in MODULES:  # apps/support before apps; tests, bench and build files are not modules
        if f.startswith(m + "/src/") or f.startswith(m + "/include/") or (
                m == "apps" and f.startswith("apps/") and f.count("/") == 1):
            return m
    return None
rows = defaultdict(lambda: [0, 0])
for f, lines in per_file.items():
    m = module(f)
    if m:
        rows[m][0] += sum(lines.values())
        rows[m][1] += len(lines)
print("| module | lines hit | lines | line coverage |")
print("| --- | ---: | ---: | ---: |")
for m in MODULES:
    hit, total = rows[m]
    print(f"| {m} | {hit} | {total} | {100.0 * hit / total if total else 0:.1f} % |")
hit, total = (sum(r[i] for r in rows.values()) for i in (0, 1))
print(f"| all | {hit} | {total} | {100.0 * hit / total if total else 0:.1f} % |")
if list_files:
    print()
    ranked = sorted((sum(l.values()) / len(l), f, sum(l.values()), len(l))
                    for f, l in per_file.items() if module(f) and l)
    for c, f, h, t in ranked:
        print(f"{100 * c:5.1f} %  {h:5d}/{t:<5d} {f}")
EOF
echo "coverage: lcov data in $build/coverage.info (HTML: genhtml $build/coverage.info -o $build/html)"
