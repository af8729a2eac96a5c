#!/usr/bin/env bash
# Compaction benchmarks (issue 7): wall time of the small gyratory and roller scenes, and the
# temperature study: gyrations of the small gyratory scene to a target height at 150, 125 and 100 C
# (the paper's Fig. 21 / conclusions: 5.3x from 150 to 100 C, 2.0x 150 to 125, 2.7x 125 to 100).
# Usage: bash bench/compaction/run_compaction.sh [times|temperature|all] [target height, default 56 mm]
# Writes bench/results/compaction_times.csv and bench/results/temperature_study.{csv,md}.
set -euo pipefail
cd "$(dirname "$0")/../.."
what=${1:-all}
target=${2:-56}
exe=build/apps/pavetwin
work=$(mktemp -d)
results=bench/results
mkdir -p "$results"

if [[ $what == times || $what == all ]]; then
  echo "scene,particles,threads,wall_s,loop_s,particle_steps_per_s" > "$results/compaction_times.csv"
  for scene in gyratory_small roller_small; do
    start=$(date +%s.%N)
    "$exe" -q simulate "data/scenes/$scene.yaml" --out "$work/$scene" --threads 2
    end=$(date +%s.%N)
    python3 - "$work/$scene/summary.json" "$scene" "$start" "$end" >> "$results/compaction_times.csv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]},{s['particles']},{s['threads']},{float(sys.argv[4]) - float(sys.argv[3]):.1f},"
      f"{s['loop_wall_time_s']:.1f},{s['particle_steps_per_s']:.3g}")
PY
  done
  cat "$results/compaction_times.csv"
fi

if [[ $what == temperature || $what == all ]]; then
  for t in 150 125 100; do
    sed -e "s/^temperature: 150 C/temperature: $t C/" \
        -e "s/gyrate: {gyrations: 60, stop_height: 55 mm}/gyrate: {gyrations: 600, stop_height: $target mm}/" \
        data/scenes/gyratory_small.yaml > "$work/gyratory_$t.yaml"
    # The scene's relative paths (none) and data dir do not depend on its folder.
    "$exe" -q simulate "$work/gyratory_$t.yaml" --out "$work/t$t" --threads "${THREADS:-1}" &
  done
  wait
  python3 - "$work" "$target" "$results" <<'PY'
import csv, json, sys
work, target, results = sys.argv[1], float(sys.argv[2]), sys.argv[3]
n = {}
rows = []
for t in (150, 125, 100):
    s = json.load(open(f"{work}/t{t}/summary.json"))
    g = s["gyrations"]
    reached = s["stop_height_reached"]
    n[t] = g[-1]["gyration"] if reached else None
    rows.append((t, n[t], g[0]["height_mm"], g[-1]["height_mm"], g[-1]["air_void"], reached))
with open(f"{results}/temperature_study.csv", "w") as f:
    f.write(f"# gyratory_small, gyrations to {target} mm; bench/compaction/run_compaction.sh temperature {target}\n")
    f.write("temperature [C],gyrations,first_height [mm],last_height [mm],last_air_void [-],reached\n")
    for r in rows:
        f.write(",".join(str(x) for x in r) + "\n")
def ratio(a, b):
    return f"{n[b] / n[a]:.2f}" if n[a] and n[b] else "not reached"
with open(f"{results}/temperature_study.md", "w") as f:
    f.write(f"# Temperature study: gyrations of `gyratory_small` to {target} mm\n\n")
    f.write("| T [C] | gyrations | height after gyration 1 [mm] |\n|---|---|---|\n")
    for r in rows:
        f.write(f"| {r[0]} | {r[1] if r[1] else 'not reached'} | {r[2]:.2f} |\n")
    f.write("\n| ratio | pavetwin | paper |\n|---|---|---|\n")
    f.write(f"| 100 / 150 C | {ratio(150, 100)} | 5.3 |\n| 125 / 150 C | {ratio(150, 125)} | 2.0 |\n"
            f"| 100 / 125 C | {ratio(125, 100)} | 2.7 |\n")
print(open(f"{results}/temperature_study.md").read())
PY
fi
rm -rf "$work"
