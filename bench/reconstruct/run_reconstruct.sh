#!/usr/bin/env bash
# Reconstruction benchmark (issue 6): shape error against the sphere budget N and fit time, for the
# greedy set cover, the medial (CGAL Voronoi-pole) set cover and the plain Euclidean baseline (CLUMP's
# approach), on the analytic controls and on six irregular grains (three rounded, three crushed) at
# 100 voxels across, one thread. Writes bench/results/reconstruct.{csv,md}.
# Usage: bash bench/reconstruct/run_reconstruct.sh        (after scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/../.."
exe=build/apps/pavetwin
work=$(mktemp -d)
csv=bench/results/reconstruct.csv
budgets=1,2,5,10,20,50,100,200
export OMP_NUM_THREADS=1
first=1
for shape in sphere ellipsoid cube octahedron torus capsule dumbbell rounded:1 rounded:2 rounded:3 crushed:1 crushed:2 crushed:3; do
  "$exe" -q reconstruct --shape "$shape" --spheres "$budgets" --method all --voxels-across 100 --out "$work/$shape" > /dev/null
  if [[ $first == 1 ]]; then sed -n 1p "$work/$shape/quality.csv" | sed 's/^/shape,/' > "$csv"; first=0; fi
  tail -n +2 "$work/$shape/quality.csv" | sed "s/^/$shape,/" >> "$csv"
done
python3 - "$csv" > bench/results/reconstruct.md <<'PY'
import csv, sys, statistics as st
rows = list(csv.DictReader(open(sys.argv[1])))
irregular = [r for r in rows if ":" in r["shape"]]
methods = ["greedy", "medial", "euclidean"]
budgets = sorted({int(r["budget"]) for r in rows})
def mean(rs, key, f=float):
    return st.mean(f(r[key]) for r in rs)
print("# Reconstruction: shape error against sphere budget and time\n")
print("Command: `bash bench/reconstruct/run_reconstruct.sh` (one thread; `pavetwin reconstruct --shape S --spheres "
      "1,2,5,10,20,50,100,200 --method all --voxels-across 100`). Raw rows: reconstruct.csv.\n")
print("Since issue 19: the Dice is scored on independent rows against the grain's surface (reconstruct/row_overlap.h), "
      "not on the voxel centres the fit optimised (there it read 0.001-0.005 high); greedy and medial clusters are "
      "volume-matched (every radius grown by one bisected delta); grains over 64 voxels across (all of these) are fitted "
      "coarse to fine (a copy about 50 voxels across, then refined on their own grid).\n")
print("## Irregular grains (3 rounded + 3 crushed, 100 voxels across): means over the six\n")
print("| N | method | spheres used | Dice | volume error [%] | outside [%] | mean surface dev. [% of d_eq] | max surface dev. [% of d_eq] | moment error [%] | fit time [s] |")
print("|---|---|---|---|---|---|---|---|---|---|")
for n in budgets:
    for m in methods:
        rs = [r for r in irregular if r["method"] == m and int(r["budget"]) == n]
        print(f"| {n} | {m} | {mean(rs,'spheres'):.1f} | {mean(rs,'dice'):.4f} | {st.mean(abs(float(r['volume_ratio'])-1) for r in rs)*100:.2f} | "
              f"{mean(rs,'outside_fraction')*100:.2f} | {mean(rs,'mean_surface_deviation_per_diameter')*100:.2f} | "
              f"{mean(rs,'max_surface_deviation_per_diameter')*100:.2f} | {mean(rs,'principal_moment_error')*100:.2f} | {mean(rs,'fit_time [s]'):.3f} |")
print("\n## Against the Euclidean baseline (ratios of the means above; below 1 is better)\n")
print("| N | method | (1 - Dice) ratio | volume error ratio | mean surface dev. ratio | time ratio |")
print("|---|---|---|---|---|---|")
for n in budgets:
    base = [r for r in irregular if r["method"] == "euclidean" and int(r["budget"]) == n]
    for m in ["greedy", "medial"]:
        rs = [r for r in irregular if r["method"] == m and int(r["budget"]) == n]
        d = st.mean(1 - float(r["dice"]) for r in rs) / st.mean(1 - float(r["dice"]) for r in base)
        v = st.mean(abs(float(r["volume_ratio"]) - 1) for r in rs) / max(1e-12, st.mean(abs(float(r["volume_ratio"]) - 1) for r in base))
        s = mean(rs, "mean_surface_deviation_per_diameter") / mean(base, "mean_surface_deviation_per_diameter")
        t = mean(rs, "fit_time [s]") / mean(base, "fit_time [s]")
        print(f"| {n} | {m} | {d:.2f} | {v:.2f} | {s:.2f} | {t:.1f} |")
print("\n## Analytic controls at N = 200: cluster volume against the exact volume\n")
print("| shape | method | spheres used | cluster / exact volume | Dice |")
print("|---|---|---|---|---|")
for r in rows:
    if ":" not in r["shape"] and int(r["budget"]) == 200:
        print(f"| {r['shape']} | {r['method']} | {r['spheres']} | {float(r['exact_volume_ratio']):.4f} | {float(r['dice']):.4f} |")
worst = max(float(r["fit_time [s]"]) for r in irregular if r["method"] != "euclidean" and int(r["budget"]) <= 100)
print(f"\nSlowest fit of an irregular grain at N <= 100 (greedy or medial): {worst:.2f} s.")
PY
rm -rf "$work"
cat bench/results/reconstruct.md
