#!/usr/bin/env bash
# What capping the whole tangential force (coulomb_cap: total, the default) changes against LIGGGHTS'
# spring-only cap (coulomb_cap: liggghts) on the bundled small compaction scenes (issue 16, item 1):
# the gyratory sample's height per gyration and the roller mat's air void per pass and sector.
# Usage: bash bench/physics/run_coulomb.sh   (about 5 min on 2 cores; both caps run side by side)
# Writes bench/results/coulomb_cap.csv and prints the table of bench/results/coulomb_cap.md.
set -euo pipefail
cd "$(dirname "$0")/../.."
exe=build/apps/pavetwin
work=${WORK:-$(mktemp -d)}
mkdir -p "$work"
echo "outputs in $work"
results=bench/results
for scene in gyratory_small roller_small; do
  for cap in total liggghts; do
    # Every interaction entry gets the cap (block entries after `between:`, flow entries inside braces).
    sed -E -e "s/^(\s*)- between: (.*)$/\1- between: \2\n\1  coulomb_cap: $cap/" \
        -e "s/^(\s*)- \{between: (.*)\}$/\1- {between: \2, coulomb_cap: $cap}/" \
        "data/scenes/$scene.yaml" > "$work/${scene}_$cap.yaml"
    "$exe" -q simulate "$work/${scene}_$cap.yaml" --out "$work/${scene}_$cap" --threads 1 &
  done
  wait
done
python3 - "$work" "$results" <<'PY'
import csv, json, sys
work, results = sys.argv[1], sys.argv[2]
rows = []
for scene in ("gyratory_small", "roller_small"):
    for cap in ("total", "liggghts"):
        out = f"{work}/{scene}_{cap}"
        s = json.load(open(f"{out}/summary.json"))
        if scene.startswith("gyratory"):
            g = list(csv.DictReader(l for l in open(f"{out}/gyrations.csv") if not l.startswith("#")))
            hkey = next(k for k in g[0] if k.startswith("height"))
            vkey = next(k for k in g[0] if k.startswith("air_void"))
            at = {int(r["gyration"]): r for r in g}
            for n in (1, 10, 20, 40, max(at)):
                if n in at:
                    rows.append([scene, cap, f"gyration {n}", "height [mm]", f"{float(at[n][hkey]) * (1e3 if float(at[n][hkey]) < 1 else 1):.3f}"])
                    rows.append([scene, cap, f"gyration {n}", "air void [%]", at[n][vkey]])
        else:
            p = list(csv.DictReader(l for l in open(f"{out}/passes.csv") if not l.startswith("#")))
            for r in p:
                for k, v in r.items():
                    if k != "pass":
                        rows.append([scene, cap, f"pass {r['pass']}", k, v])
with open(f"{results}/coulomb_cap.csv", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["scene", "coulomb_cap", "when", "quantity", "value"])
    w.writerows(rows)
for r in rows:
    print(",".join(r))
PY
