#!/usr/bin/env bash
# Start-up of the asmc binary (docs/speed.md "Start-up"): wall time of `asmc info` against
# `/bin/true`, in blocks of 20 runs interleaved block by block so a busy machine slows both
# alike; prints the median milliseconds per run of each and their difference (what asmc's own
# start costs beyond starting any process).
# Usage: bench/startup.sh [ASMC] [BLOCKS]   (default build/release/apps/asmc, 25 blocks)
set -euo pipefail
asmc=${1:-build/release/apps/asmc}
blocks=${2:-25}
[ -x "$asmc" ] || { echo "bench/startup.sh: no executable $asmc (cmake --build --preset release)" >&2; exit 2; }
block() {  # nanoseconds for 20 runs of "$@"
  local start end i
  start=$(date +%s%N)
  for i in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do "$@" > /dev/null; done
  end=$(date +%s%N)
  echo $((end - start))
}
own=() base=()
for _ in $(seq "$blocks"); do
  own+=("$(block "$asmc" info)")
  base+=("$(block /bin/true)")
done
median() { printf '%s\n' "$@" | sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)] / 20e6}'; }
m_own=$(median "${own[@]}") m_base=$(median "${base[@]}")
awk -v a="$m_own" -v b="$m_base" -v n="$blocks" -v load="$(cut -d' ' -f1 /proc/loadavg)" 'BEGIN {
  printf "asmc info %.2f ms, /bin/true %.2f ms, difference %.2f ms (median of %d blocks of 20, load %s)\n",
         a, b, a - b, n, load }'
