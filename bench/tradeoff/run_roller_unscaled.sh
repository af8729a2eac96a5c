#!/usr/bin/env bash
# The roller's speed-ups against unscaled physics (issue 18): `pavetwin tradeoff` on roller_small cut to
# its pour and first pass, over SEEDS packings (default 2): the stiffness scale 1 (run), 0.1, 0.01
# (bundled) and the density scale 1 (run), 10 (bundled); the roller scenes compress no time. Outcomes:
# the pass's air void, the drum's height and the tracked particle's height.
# Writes bench/results/tradeoff_roller_<knob>_unscaled.{csv,svg}. THREADS=N sets OpenMP threads.
# Usage: [WORK=DIR] [SEEDS=N] [THREADS=N] [PAVETWIN=binary] bash bench/tradeoff/run_roller_unscaled.sh   (about 20 min on 1 core)
set -euo pipefail
cd "$(dirname "$0")/../.."
# WORK=DIR keeps the runs there: a rerun after a failure or a kill skips the runs already done.
if [[ -n ${WORK:-} ]]; then work=$WORK; mkdir -p "$work"; else work=$(mktemp -d); trap 'rm -rf "$work"' EXIT; fi
sed -e "/- {name: pass 2, pass: backward}/d" data/scenes/roller_small.yaml > "$work/roller_pass1.yaml"
! grep -q "pass 2" "$work/roller_pass1.yaml" && grep -q "pass: forward" "$work/roller_pass1.yaml" \
  || { echo "run_roller_unscaled: roller_small.yaml changed; update the edit above" >&2; exit 1; }
seeds=${SEEDS:-2}
[[ -n ${THREADS:-} ]] && export OMP_NUM_THREADS=$THREADS
# KNOBS="KEY=V,...;KEY=V,..." runs others (the first value the reference).
IFS=';' read -ra knobs <<< "${KNOBS:-speedup.stiffness_scale=1,0.1,0.01;speedup.density_scale=1,10}"
for vary in "${knobs[@]}"; do
  key=${vary%%=*}
  "${PAVETWIN:-build/apps/pavetwin}" -q tradeoff "$work/roller_pass1.yaml" --vary "$vary" --seeds "$seeds" --out "$work/${key#*.}" > /dev/null
  out="bench/results/tradeoff_roller_${key#*.}_unscaled"
  { echo "# bench/tradeoff/run_roller_unscaled.sh: roller_small, pour and pass 1, ${THREADS:-all} thread(s), $seeds seeds a value"
    cat "$work/${key#*.}/tradeoff.csv"; } > "$out.csv"
  cp "$work/${key#*.}/tradeoff.svg" "$out.svg"
  cat "$out.csv"
done
