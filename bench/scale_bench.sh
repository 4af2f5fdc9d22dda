#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Speed-up of the four long workloads (docs/check.md, "Speed-ups"): `asmc check`, `asmc sweep`,
# `asmc singularity map` and `asmc verify`, wall time of the whole command (start-up, work,
# outputs) on 1 thread, 2 threads, and 2 MPI ranks of 1 thread each. The workloads are sized
# so that one thread takes several seconds (a fixed start-up is then a small share); every
# run writes into a fresh --out folder (replacing a previous run's 100 MB map.csv would time
# the file system's unlink, not asmc).
#   bench/scale_bench.sh [ASMC] [REPEATS]    (default: build/bench/apps/asmc, best of 2)
# Needs an MPI build (ASMC_WITH_MPI, OpenMPI's mpirun) for the ranks column. The default
# launcher, mpirun --allow-run-as-root --oversubscribe --mca pml ob1 --mca btl self,vader -n 2,
# uses shared memory only: OpenMPI 4.1's defaults probe the network transports (UCX, OFI) in
# every rank's MPI_Init, ~0.3 s that one machine does not need (docs/check.md "Speed-ups");
# MPIRUN overrides it (MPIRUN="mpirun --allow-run-as-root --oversubscribe -n 2": the defaults).
# ONLY="map verify" times only the rows whose names contain one of those words; MAP_POINTS=N
# times an N x N map (default 1801).
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
asmc=${1:-$here/build/bench/apps/asmc}
repeats=${2:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/sweep.toml" <<TOML
scenario = "$here/scenarios/chapter5/tss_5_1_1_smc.toml"
metrics = ["total_variation_per_second", "sigma_rms"]
[[parameter]]
key = "sim.h"
low = 1e-3
high = 1e-2
steps = 60
scale = "log"
[[series]]
label = "explicit"
[[series]]
label = "implicit"
set = ["controller.discretization=implicit"]
TOML
# wall time [s] of one run of "$@" in a fresh --out folder (exit codes 0 and 1 are results)
once() {
  rm -rf "$work/o"
  t0=$(date +%s.%N)
  "$@" > /dev/null 2>&1 || [ $? -eq 1 ] || { echo "failed: $*" >&2; exit 2; }
  echo "$(date +%s.%N) - $t0" | bc
}
# the median of the arguments (numbers)
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
min() { if [ -z "$1" ] || [ "$(echo "$2 < $1" | bc)" -eq 1 ]; then echo "$2"; else echo "$1"; fi; }
# best wall time [s] of REPEATS runs of "$@"
best() {
  b=""
  i=0
  while [ $i -lt "$repeats" ]; do
    b=$(min "$b" "$(once "$@")")
    i=$((i + 1))
  done
  echo "$b"
}
load() { cut -d' ' -f1 /proc/loadavg; }
mpi=${MPIRUN:-mpirun --allow-run-as-root --oversubscribe --mca pml ob1 --mca btl self,vader -n 2}
map="$here/scenarios/singularity/semi_regular_yaw.toml"
echo "load before: $(uptime)"
echo "asmc: $asmc; launcher: $mpi; best of $repeats"
has_mpi=0
if command -v mpirun > /dev/null; then
  has_mpi=1
  # what every ranks entry pays before any work: mpirun alone, and asmc's MPI start-up and
  # finalization on a map of 11 x 11 poses (one thread of asmc on the same map beside it)
  bare=$(best $mpi true)
  tiny=$(best $mpi "$asmc" singularity map "$map" --set "singularity.map.points=[11,11]" \
    --out "$work/o" --threads 1)
  tiny1=$(best "$asmc" singularity map "$map" --set "singularity.map.points=[11,11]" \
    --out "$work/o" --threads 1)
  printf 'start-up: `%s true` %.3f s; 11 x 11 map: %.3f s on 2 ranks, %.3f s on 1 thread\n\n' \
    "$mpi" "$bare" "$tiny" "$tiny1"
fi
printf '| workload | 1 thread [s] | 2 threads [s] | 2 ranks [s] | 2 threads / 1 (median of repeats) | 2 ranks / 1 (median of repeats) | 2 ranks / 1, start-up excluded | load |\n'
printf '|---|---|---|---|---|---|---|---|\n'
row() {
  name=$1
  shift
  if [ -n "${ONLY:-}" ]; then
    hit=0
    for w in $ONLY; do case "$name" in *"$w"*) hit=1 ;; esac; done
    [ $hit -eq 1 ] || return 0
  fi
  # the three runs of a repeat one after the other (a burst of load from elsewhere then
  # hits one repeat of every column rather than every repeat of one column); best of each,
  # and the median over the repeats of each repeat's own ratios (the VM's speed drifts by
  # 20 % over minutes: a ratio within one repeat is steadier than one of two bests)
  one=""
  two=""
  r=""
  pt=""
  pr=""
  i=0
  while [ $i -lt "$repeats" ]; do
    a=$(once "$asmc" "$@" --out "$work/o" --threads 1)
    b=$(once "$asmc" "$@" --out "$work/o" --threads 2)
    one=$(min "$one" "$a")
    two=$(min "$two" "$b")
    pt="$pt $(echo "scale=3; $a / $b" | bc)"
    if [ $has_mpi -eq 1 ]; then
      c=$(once $mpi "$asmc" "$@" --out "$work/o" --threads 1)
      r=$(min "$r" "$c")
      pr="$pr $(echo "scale=3; $a / $c" | bc)"
    fi
    i=$((i + 1))
  done
  tt=$(printf '%.2fx (%.2fx)' "$(echo "scale=3; $one / $two" | bc)" "$(median $pt)")
  if [ $has_mpi -eq 1 ]; then
    ranks=$(printf '%.3f' "$r")
    rr=$(printf '%.2fx (%.2fx)' "$(echo "scale=3; $one / $r" | bc)" "$(median $pr)")
    # the fixed MPI cost (tiny map on 2 ranks minus on 1 thread) taken off the ranks time
    fixed=$(echo "$tiny - $tiny1" | bc)
    rx=$(printf '%.2fx' "$(echo "scale=3; $one / ($r - $fixed)" | bc)")
  else
    ranks="-"
    rr="-"
    rx="-"
  fi
  printf '| %s | %.3f | %.3f | %s | %s | %s | %s | %s |\n' "$name" "$one" "$two" "$ranks" \
    "$tt" "$rr" "$rx" "$(load)"
}
row "check (288 cases, 2-s TSS runs)" check "$here/scenarios/suites/tss_smc_reaching.toml" \
  --set cases=288
row "sweep (120 runs, 10-s TSS)" sweep "$work/sweep.toml"
n=${MAP_POINTS:-1801}
row "singularity map ($n x $n poses)" singularity map "$map" \
  --set "singularity.map.points=[$n,$n]"
row "verify (TSS sliding existence, x2 in +-1.5, 29089 boxes)" verify \
  "$here/scenarios/verify/tss_sliding_existence.toml" \
  --set "box.x2=[[-1.5,1.5],[-1.5,1.5]]" --set search.max_boxes=200000
echo
echo "load after: $(uptime)"
