#!/usr/bin/env bash
# Bad and hostile inputs of issue 18 against a built asmc (docs/trust.md), counted per
# category. A "refusal" case passes when asmc exits 2 with one error line and leaves no
# --out folder; a "hostile" case passes when asmc exits 0 and the marker file is absent.
#   scripts/trust_inputs.sh [path/to/asmc]      (default build/release/apps/asmc)
set -u
ASMC=$(realpath "${1:-build/release/apps/asmc}")
S=$(realpath scenarios)
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
cd "$W" || exit 1
declare -A tried ok
M="$W/MARKER"
HOSTILE="it's \"q\" \$(touch $M) \`touch $M\` ; x' system \"touch $M\" '
[plant]
mass = 1 # ünï 中文"

refuse() {  # category, args...
  local cat=$1
  shift
  rm -rf "$W/out"
  tried[$cat]=$((${tried[$cat]:-0} + 1))
  timeout 60 "$ASMC" "$@" --out "$W/out" > "$W/log" 2>&1
  local rc=$?
  if [ $rc -eq 2 ] && [ ! -e "$W/out" ] && [ "$(grep -c . "$W/log")" -le 2 ]; then
    ok[$cat]=$((${ok[$cat]:-0} + 1))
  else
    echo "NOT REFUSED CLEANLY ($cat, exit $rc): $*" | cut -c1-200
    head -c 300 "$W/log"
    echo
  fi
}

hostile() {  # category, args... (--out is a hostile path)
  local cat=$1
  shift
  local out="$W/o'ut \$(touch $M) \`x\`; \"q\" ünï"
  rm -rf "$out" "$M"
  tried[$cat]=$((${tried[$cat]:-0} + 1))
  timeout 120 "$ASMC" "$@" --out "$out" > "$W/log" 2>&1
  local rc=$?
  if [ ! -e "$M" ] && { [ $rc -eq 0 ] || [ $rc -eq 1 ]; } && ! grep -q "figure not made" "$W/log"; then
    ok[$cat]=$((${ok[$cat]:-0} + 1))
  else
    echo "HOSTILE FAILED ($cat, exit $rc, marker $([ -e "$M" ] && echo present || echo absent)): $*" | cut -c1-200
    head -c 300 "$W/log"
    echo
  fi
}

TSS=$S/chapter5/tss_5_1_1_smc.toml
OPEN=$S/tss/open_loop.toml
Q=$S/compare/quadratic.toml
MAP=$S/singularity/semi_regular_yaw.toml
XY=$S/singularity/telescope_xy.toml
VER=$S/verify/tss_sliding_existence.toml
REF=$S/verify/tss_pure_law_refuted.toml
SUITE=$S/suites/tss_smc_reaching.toml

# security: hostile names and paths run nothing
hostile security simulate "$OPEN" --set sim.t_end=0.05 --set "name=$HOSTILE"
hostile security simulate "$TSS" --set sim.t_end=0.1 --set "sim.mode=ideal" --set "name=$HOSTILE"
hostile security verify "$REF" --set "name=$HOSTILE"
hostile security compare "$Q" --set "name=$HOSTILE"
hostile security singularity map "$MAP" --set "singularity.map.points=[21, 21]"
printf 'name = "n%s system \\"touch %s\\" %s"\nscenario = "%s"\nset = ["sim.t_end=0.2"]\nmetrics = ["peak_u"]\n[[parameter]]\nkey = "sim.h"\nlow = 1e-3\nhigh = 2e-3\nsteps = 2\n[[series]]\nlabel = "a,b \\"c\\" %s `touch %s`"\n' "'" "$M" "'" "$TSS" "'" "$M" > sweep.toml
hostile security sweep sweep.toml
hostile security verify "$S/verify/double_integrator_gain.toml" --set "name=$HOSTILE"

# silent wrong answers: integers, --set paths
printf '[plant]\ntype = "linear"\ndof = 4294967297\n[initial]\nx1 = [1.0]\n[controller]\ntype = "none"\n[sim]\nt_end = 0.1\nh = 1e-3\n' > linear.toml
refuse wrong simulate linear.toml
refuse wrong simulate "$TSS" --set sim.record_every=4294967297
refuse wrong simulate "$TSS" --set sim.substeps=4294967297
refuse wrong simulate "$TSS" --set sim..h=0.05
refuse wrong simulate "$TSS" --set sim.h.=0.05
refuse wrong simulate "$TSS" --set .sim.h=0.05
refuse wrong verify "$VER" --set search.batch=4294967297
refuse wrong verify "$VER" --set search.threads=4294967297
refuse wrong check "$SUITE" --set threads=4294967297
refuse wrong check "$SUITE" --set shrink_budget=4294967297
sed 's/surface = 1/surface = 4294967297/' "$S/compare/twisting.toml" > twisting.toml
refuse wrong compare twisting.toml
refuse wrong singularity classify "$XY" --exact 0.3.1,0,0.4,1,0,0,0
refuse wrong singularity classify "$XY" --exact 1e-999,0,0.4,1,0,0,0
refuse wrong singularity classify "$XY" --exact 0x10,0,0.4,1,0,0,0
printf 'method = "grid"\nscenario = "%s"\n[[parameter]]\nkey = "sim.h"\nlow = 1e-3\nhigh = 2e-3\nsteps = 4294967297\n' "$TSS" > steps.toml
refuse wrong sweep steps.toml

# crashes and hangs: recursion, empty lists, overflow, threads, unbounded work
python3 -c "import sys; t=open('$Q').read().replace('surfaces = [\"x1\"]', 'surfaces = [\"' + '('*100000 + 'x1' + ')'*100000 + '\"]'); open('deep.toml','w').write(t)"
refuse crash compare deep.toml
printf 'metrics = []\nscenario = "%s"\n[[parameter]]\nkey = "sim.h"\nlow = 1e-3\nhigh = 2e-3\n' "$TSS" > m.toml
refuse crash sweep m.toml
{
  printf 'scenario = "%s"\n' "$TSS"
  for k in sim.h sim.t_end plant.M plant.m plant.L plant.I_s c; do
    printf '[[parameter]]\nkey = "%s"\nlow = 1\nhigh = 2\nsteps = 10000\n' "$k"
  done
} > wide.toml
refuse crash sweep wide.toml
printf 'method = "lhs"\nsamples = 100000000\nscenario = "%s"\n[[parameter]]\nkey = "sim.h"\nlow = 1e-3\nhigh = 2e-3\n' "$TSS" > lhs.toml
refuse crash sweep lhs.toml
for t in 0 257 2000 -2 x 1.5; do
  refuse crash verify "$VER" --threads "$t"
  refuse crash singularity map "$MAP" --threads "$t"
  refuse crash check "$SUITE" --threads "$t"
  refuse crash sweep "$SUITE" --threads "$t"
done
refuse crash compare "$Q" --set run.sample_dt=1e-12
refuse crash compare "$Q" --set run.t_end=1e12 --set run.sample_dt=1
refuse crash compare "$Q" --set run.t_end=1e12
refuse crash compare "$Q" --set run.t_end=1e5 --set run.sample_dt=1
refuse crash compare "$Q" --set run.max_events=1000000000000
# formulas found by the fuzz target's first runs (proofs_tests/fuzz/formula/): internal errors
# (exit 3: "Not a 32-bit integer", "floating point overflow") or hangs before
for f in 'x1^99999999999' '9^9999^9999' '2^(2^(2^(2^9)))' '1e400' '1e-400*x1' 'x1*1e308*10'; do
  refuse crash compare "$Q" --set "system.surfaces=[\"$f\"]"
done
refuse crash simulate "$TSS" --set sim.h=1e-9 --set sim.t_end=1
refuse crash simulate "$TSS" --set sim.h=1e-7 --set sim.t_end=10
refuse crash singularity map "$MAP" --set "singularity.map.points=[20000, 20000]"
refuse crash singularity map "$MAP" --set "singularity.map.points=[1e12, 3]"
refuse crash tether "$S/tether/$(ls "$S/tether" | head -1)" --set sim.record_every=1e-9

# lost or wrong-key messages
refuse lost compare "$Q" --set "system.states=[]"
refuse lost compare "$Q" --set 'system.states=["x1","x1"]'
refuse lost singularity map "$MAP" --set "singularity.map.u_range=[1, -1]"
refuse lost singularity map "$MAP" --set "singularity.map.threads=1000"
refuse lost simulate "$TSS" --set sim.h=-1

total_t=0
total_ok=0
for c in security wrong crash lost; do
  echo "$c: ${ok[$c]:-0} of ${tried[$c]:-0} handled cleanly"
  total_t=$((total_t + ${tried[$c]:-0}))
  total_ok=$((total_ok + ${ok[$c]:-0}))
done
echo "$total_ok passed, $((total_t - total_ok)) failed"
[ "$total_ok" -eq "$total_t" ]
