#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Speed-up of the four long workloads (docs/check.md, "Speed-ups"): `asmc check`, `asmc sweep`,
# `asmc singularity map` and `asmc verify`, wall time of the whole command (start-up, work,
# outputs) on 1 thread, 2 threads, and 2 MPI ranks of 1 thread each.
#   bench/scale_bench.sh [ASMC] [REPEATS]    (default: build/bench/apps/asmc, best of 2)
# Needs an MPI build (ASMC_WITH_MPI, OpenMPI's mpirun) for the ranks column.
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
steps = 8
scale = "log"
[[series]]
label = "explicit"
[[series]]
label = "implicit"
set = ["controller.discretization=implicit"]
TOML
# best wall time [s] of REPEATS runs of "$@" (exit codes 0 and 1 are results, not failures)
best() {
  b=""
  i=0
  while [ $i -lt "$repeats" ]; do
    t0=$(date +%s.%N)
    "$@" > /dev/null 2>&1 || [ $? -eq 1 ] || { echo "failed: $*" >&2; exit 2; }
    t=$(echo "$(date +%s.%N) - $t0" | bc)
    if [ -z "$b" ] || [ "$(echo "$t < $b" | bc)" -eq 1 ]; then b=$t; fi
    i=$((i + 1))
  done
  echo "$b"
}
mpi="mpirun --allow-run-as-root --oversubscribe -n 2"
printf '| workload | 1 thread [s] | 2 threads [s] | 2 ranks [s] | 2 threads / 1 | 2 ranks / 1 |\n'
printf '|---|---|---|---|---|---|\n'
row() {
  name=$1
  shift
  one=$(best "$asmc" "$@" --out "$work/o1" --threads 1)
  two=$(best "$asmc" "$@" --out "$work/o2" --threads 2)
  if command -v mpirun > /dev/null; then
    ranks=$(printf '%.3f' "$(best $mpi "$asmc" "$@" --out "$work/o3" --threads 1)")
    rr=$(printf '%.2f' "$(echo "scale=3; $one / $ranks" | bc)")
  else
    ranks="-"
    rr="-"
  fi
  printf '| %s | %.3f | %.3f | %s | %.2fx | %sx |\n' "$name" "$one" "$two" "$ranks" \
    "$(echo "scale=3; $one / $two" | bc)" "$rr"
}
row "check (32 cases, 2-s TSS runs)" check "$here/scenarios/suites/tss_smc_reaching.toml" \
  --set cases=32
row "sweep (16 runs, 10-s TSS)" sweep "$work/sweep.toml"
row "singularity map (601 x 601 poses)" singularity map \
  "$here/scenarios/singularity/semi_regular_yaw.toml" --set "singularity.map.points=[601,601]"
row "verify (TSS sliding existence)" verify "$here/scenarios/verify/tss_sliding_existence.toml"
echo "load: $(uptime)"
