#!/usr/bin/env bash
# libFuzzer runs of the fuzz targets (docs/trust.md, "Fuzzing"): builds the preset `fuzz`
# (clang, -fsanitize=fuzzer,address,undefined), gathers a seed corpus from scenarios/, the
# documentation's examples, fuzz/seeds/ and the regression inputs of proofs_tests/fuzz/, and
# runs each target for a bounded time. A finding (crash, sanitizer report, an exception other
# than a clean refusal, an input running longer than 10 s or above 2 GB) is kept under
# build/fuzz/work/findings/<target>/; make it a regression input of proofs_tests/fuzz/.
# Usage: scripts/fuzz.sh [--seconds N] [target...]
#   targets: formula set_override scenario (default all), N seconds each (default 60)
set -euo pipefail
cd "$(dirname "$0")/.."
each=60
targets=()
while [ $# -gt 0 ]; do
  case $1 in
    --seconds) each=$2; shift 2 ;;
    --seconds=*) each=${1#--seconds=}; shift ;;
    -h | --help) sed -n '2,9p' "$0"; exit 0 ;;
    formula | set_override | scenario) targets+=("$1"); shift ;;
    *) echo "scripts/fuzz.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case $each in '' | *[!0-9]*) echo "scripts/fuzz.sh: --seconds needs a whole number" >&2; exit 2 ;; esac
[ ${#targets[@]} -gt 0 ] || targets=(formula set_override scenario)
command -v clang++ > /dev/null || { echo "scripts/fuzz.sh: needs clang++ (apt-get install clang)" >&2; exit 2; }

cmake --preset fuzz > /dev/null
nice -n 10 cmake --build --preset fuzz -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

work=build/fuzz/work
# the ```toml scenario blocks of the documentation, one file each
doc_blocks() {
  local n=0 f
  for f in README.md docs/*.md; do
    awk -v out="$1/doc-$(basename "$f" .md)" '
      /^```toml scenario$/ { inside = 1; n++; next }
      /^```/ { inside = 0 }
      inside { print > (out "-" n ".toml") }' "$f"
    n=$((n + 1))
  done
}
# a dictionary of the section and key names the scenario files use
scenario_dict() {
  grep -ohE '^\s*(\[+[a-z_.0-9]+\]+|[a-z_0-9]+ *=)' -r scenarios --include='*.toml' |
    sed -E 's/^\s+//; s/ *=$/ = /' | sort -u | sed 's/"/\\"/g; s/.*/"&"/'
}
status=0
for t in "${targets[@]}"; do
  corpus=$work/corpus/$t findings=$work/findings/$t
  mkdir -p "$corpus" "$findings"
  case $t in
    formula) cp fuzz/seeds/formula/* "$corpus/" ;;
    set_override) cp fuzz/seeds/set_override/* "$corpus/" ;;
    scenario)
      find scenarios -name '*.toml' | while read -r f; do cp "$f" "$corpus/$(echo "$f" | tr / _)"; done
      doc_blocks "$corpus" ;;
  esac
  find "proofs_tests/fuzz/$t" -type f ! -name '.*' -exec cp {} "$corpus/" \;
  dict=()
  if [ -f "fuzz/$t.dict" ]; then dict=(-dict="fuzz/$t.dict"); fi
  if [ "$t" = scenario ]; then scenario_dict > "$work/scenario.dict"; dict=(-dict="$work/scenario.dict"); fi
  echo "== fuzz_$t: $each s, corpus $(ls "$corpus" | wc -l) inputs"
  if ! ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp" \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    nice -n 10 "build/fuzz/fuzz/fuzz_$t" "$corpus" "${dict[@]}" -max_total_time="$each" \
    -timeout=10 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
    -artifact_prefix="$findings/" > "$work/$t.log" 2>&1; then
    echo "   FINDING: see $work/$t.log and $findings/"
    status=1
  fi
  grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE' "$work/$t.log" | sed 's/^/   /' || true
done
exit $status
