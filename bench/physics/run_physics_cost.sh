#!/usr/bin/env bash
# What each physics option costs (issue 9, "model only what a scene requires"): the shared lab bed
# (3054 settled spheres, bench/lab_bed.yaml) run for 5000 steps with the physics switched on one role
# at a time: elastic Hertz without friction; + Mindlin friction (tangential springs); + rolling
# friction (the bench scene). Time loop throughput (best of N runs, 1 thread) and the bytes the
# system holds per role (summary.json's memory_bytes). Needs ../shared/bench. Writes
# bench/results/physics_cost.md. Usage: bash bench/physics/run_physics_cost.sh [runs, default 3]
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${1:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
base=bench/lab_bed.yaml
# Variants written beside the original, so that its relative particle file resolves.
sed -e 's/friction: 0.7,/tangential: none,/; s/friction: 0.3,/tangential: none,/' -e 's/rolling: constant_torque, rolling_friction: 0.01//' \
  -e 's/restitution: 0.3, tangential: none,/restitution: 0.3, tangential: none/; s/restitution: 0.5, tangential: none,/restitution: 0.5, tangential: none/' \
  "$base" > bench/.physics_elastic.yaml
sed -e 's/rolling: constant_torque, rolling_friction: 0.01//' -e 's/friction: 0.7,/friction: 0.7/; s/friction: 0.3,/friction: 0.3/' \
  "$base" > bench/.physics_friction.yaml
cp "$base" bench/.physics_rolling.yaml
trap 'rm -rf "$work" bench/.physics_*.yaml' EXIT
export OMP_NUM_THREADS=1
out=bench/results/physics_cost.md
{
  echo "# What each physics option costs"
  echo
  echo "Command: \`bash bench/physics/run_physics_cost.sh $runs\` (the shared lab bed, 3054 spheres, 5000 steps of 5 µs, 1 thread, best of $runs runs)."
  echo
  echo "| physics | particle-steps/s | time against elastic | tangential history [KiB] | pair forces [KiB] | neighbour list [KiB] | total held [KiB] |"
  echo "|---|---|---|---|---|---|---|"
} > "$out"
ref=""
for v in elastic friction rolling; do
  best=0
  for i in $(seq 1 "$runs"); do
    build/apps/pavetwin -q simulate "bench/.physics_$v.yaml" --out "$work/$v" > /dev/null
    rate=$(python3 -c "import json;print(json.load(open('$work/$v/summary.json'))['particle_steps_per_s'])")
    best=$(python3 -c "print(max($best, $rate))")
  done
  [[ -z "$ref" ]] && ref=$best
  python3 - "$work/$v/summary.json" "$v" "$best" "$ref" >> "$out" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); m = s["memory_bytes"]; best = float(sys.argv[3]); ref = float(sys.argv[4])
names = {"elastic": "Hertz, elastic, no friction", "friction": "+ Mindlin friction", "rolling": "+ rolling friction (the bench scene)"}
k = lambda b: f"{b / 1024:.0f}"
print(f"| {names[sys.argv[2]]} | {best:.3g} | {ref / best:.2f} | {k(m['tangential_history'])} | {k(m['pair_forces'])} | {k(m['neighbour_list'])} | {k(m['total'])} |")
PY
done
{
  echo
  echo "Bonds and clumps hold nothing in these scenes (memory_bytes.bonds and .clumps are 0); tests/test_dem_scene.cpp"
  echo "asserts that a scene without friction, bonds, clumps or coats holds no bytes for them."
} >> "$out"
cat "$out"
