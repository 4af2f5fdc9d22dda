#!/usr/bin/env bash
# The ASan+UBSan subset (docs/trust.md, "Sanitizers"): builds the preset `asan` (gcc, -O1,
# asserts on, -fsanitize=address,undefined -fno-sanitize-recover=all) for the targets below
# and runs the tests chosen by value: the formula parser and its limits, the Filippov/Utkin
# constructions and the event-driven integrator, the control laws (identity of controller and
# law in double and Interval), the interval-soundness properties of the laws and models in
# Interval and AutoDiff<Interval> (Eigen's asserts are on: mismatched derivative sizes abort),
# and the fuzz replays of the formula and
# --set parsers (the TOML reader and printer). Any
# sanitizer report fails the test that triggered it. CI (.ci/run) calls it after
# scripts/test.sh.
# `--libraries` builds every library module's tests (not the asmc binary) and runs them all:
# the library tier under the sanitizers (about half an hour of CPU on 2 cores).
# `--all` builds everything under the sanitizers and runs the whole suite (golden outputs
# included; about two hours of CPU on 2 cores). Neither is in CI: docs/trust.md gives their
# last results.
# Usage: scripts/sanitize.sh [--libraries | --all] [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
TARGETS=(test_expr test_filippov test_control replay_formula replay_set_override)
# ctest names "<module>: <case>" (docs/contributing.md); the subset, by value
SUBSET='^(fuzz: replay (formula|set_override)|filippov: |expr: |control: )'
LIBRARIES=(exec model expr control filippov singularity sim lyapunov analysis)
if [ "${1:-}" = "--libraries" ]; then
  shift
  TARGETS=("${LIBRARIES[@]/#/test_}" replay_formula replay_set_override)
  SUBSET="^(($(IFS='|'; echo "${LIBRARIES[*]}")): |fuzz: replay (formula|set_override)$)"
elif [ "${1:-}" = "--all" ]; then
  shift
  TARGETS=(all)
  SUBSET='.'
fi
cmake --preset asan >/dev/null
nice -n 10 cmake --build --preset asan -j "$(nproc)" --target "${TARGETS[@]}"
export RC_PARAMS="${RC_PARAMS:-seed=20261215}"
# leaks count as findings; UBSan prints the stack of the first report and stops
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:check_initialization_order=1}"
# the one library leak (fuzz/lsan.supp: CLN's one-time cache) is not ours
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest --preset asan -j "$(nproc)" -R "$SUBSET" "$@"
