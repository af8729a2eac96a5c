#!/usr/bin/env bash
# Every speed-up of the small gyratory scene against unscaled physics (issue 18): `pavetwin tradeoff`
# on gyratory_small cut to 12 gyrations, one knob at a time (the others at their bundled values), over
# SEEDS packings (default 3), each against the knob's unscaled limit:
#   stiffness scale 1 (run: the small scene's 12 gyrations take 10x the steps, under 2 minutes), 0.25,
#     0.08, 0.04, 0.02, 0.01; and, as a check of the extrapolation where a knob's limit cannot be run,
#     KNOB=stiffness_ladder: 0.08, 0.04, 0.02, 0.01 -> 1 by a line in k^(-2/3) (a Hertz overlap's growth);
#   time compression 12.5, 25, 50 -> 1 by a line in the compression;
#   time step 0.05, 0.1, 0.2 of critical -> 0 by a line in the step squared (velocity Verlet);
#   density scale 1, 3, 10 and the fines cut-off 0 mm (fines kept), 5.6 mm: the unscaled value is run.
# Writes bench/results/tradeoff_<knob>_unscaled.{csv,svg} (the ladder check: _extrapolated); the run
# report's cost table reads them. KNOB="stiffness compression ..." runs those; THREADS=N sets OpenMP threads (default: all).
# Usage: [WORK=DIR] [SEEDS=N] [KNOB=name] [THREADS=N] [PAVETWIN=binary] bash bench/tradeoff/run_unscaled.sh   (about 35 min on 1 core)
set -euo pipefail
cd "$(dirname "$0")/../.."
# WORK=DIR keeps the runs there: a rerun after a failure or a kill skips the runs already done.
if [[ -n ${WORK:-} ]]; then work=$WORK; mkdir -p "$work"; else work=$(mktemp -d); trap 'rm -rf "$work"' EXIT; fi
sed -e "s/gyrate: {gyrations: 60, stop_height: 55 mm}/gyrate: {gyrations: 12}/" data/scenes/gyratory_small.yaml > "$work/gyratory_12.yaml"
grep -q "gyrations: 12}" "$work/gyratory_12.yaml" || { echo "run_unscaled: gyratory_small.yaml changed; update the edit above" >&2; exit 1; }
seeds=${SEEDS:-3}
[[ -n ${THREADS:-} ]] && export OMP_NUM_THREADS=$THREADS
declare -A vary=(
  [stiffness]="speedup.stiffness_scale=1,0.25,0.08,0.04,0.02,0.01"
  [stiffness_ladder]="speedup.stiffness_scale=0.08,0.04,0.02,0.01"
  [compression]="speedup.time_compression=12.5,25,50"
  [step]="time.step_fraction=0.05,0.1,0.2"
  [density]="speedup.density_scale=1,3,10"
  [fines]="particles.table5.fines_cutoff=0 mm,5.6 mm"
)
declare -A limit=(
  [stiffness]=""
  [stiffness_ladder]="--extrapolate-to 1 --extrapolate-in x^-0.6667"
  [compression]="--extrapolate-to 1"
  [step]="--extrapolate-to 0 --extrapolate-in x^2"
  [density]=""
  [fines]=""
)
for knob in ${KNOB:-stiffness compression step density fines}; do
  key=${vary[$knob]%%=*}
  # shellcheck disable=SC2086  # the limit options are words
  "${PAVETWIN:-build/apps/pavetwin}" -q tradeoff "$work/gyratory_12.yaml" --vary "${vary[$knob]}" --seeds "$seeds" ${limit[$knob]} --out "$work/$knob" > /dev/null
  out="bench/results/tradeoff_${key#*.}_$([[ $knob == *_ladder ]] && echo extrapolated || echo unscaled)"
  { echo "# bench/tradeoff/run_unscaled.sh (KNOB=$knob): gyratory_small cut to 12 gyrations, ${THREADS:-all} thread(s), $seeds seeds a value"; cat "$work/$knob/tradeoff.csv"; } > "$out.csv"
  cp "$work/$knob/tradeoff.svg" "$out.svg"
  cat "$out.csv"
done
