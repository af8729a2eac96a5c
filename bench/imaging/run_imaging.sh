#!/usr/bin/env bash
# Imaging benchmark (issue 3): segment + profile of a large phantom (512 x 512 x 200, 8-bit, 52 M
# voxels) by pavetwin and by an independent NumPy/scikit-image implementation of the same job
# (skimage_profile.py; needs Debian's python3-skimage, run by /usr/bin/python3), with wall time and peak memory (GNU time).
# Writes bench/results/imaging.{csv,md}. Usage: bash bench/imaging/run_imaging.sh [runs, default 3]
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${1:-3}
exe=build/apps/pavetwin
work=$(mktemp -d)
"$exe" -q phantom --out "$work/ph" --size 512 512 200 --voxel "0.25 mm" --count 3000 --min-diameter 2 --max-diameter 6 \
  --subsamples 1 --seed 7
cx=256; cy=256; r=230  # the phantom's specimen: 0.45 x 512 px
csv=bench/results/imaging.csv
echo "tool,run,seconds,voxels_per_s,peak_rss_MiB,total_void,thresholds" > "$csv"
for i in $(seq 1 "$runs"); do
  /usr/bin/time -f "%e %M" -o "$work/t" "$exe" -q segment "$work/ph" --glob "slice_*.tif" --core circle --core-circle $cx $cy $r \
    --inset 0 --method otsu3 --otsu-only --no-trim --out "$work/seg" > /dev/null
  read -r sec kb < "$work/t"
  python3 - "$work/seg/summary.json" "$sec" "$kb" "$i" >> "$csv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); sec = float(sys.argv[2]); kb = float(sys.argv[3])
vox = s["slices"] * s["size_px"][0] * s["size_px"][1]
print(f"pavetwin,{sys.argv[4]},{sec:.2f},{vox / sec:.3g},{kb / 1024:.0f},{s['total_void']:.5f},{'/'.join(str(int(t)) for t in s['thresholds'])}")
PY
  /usr/bin/time -f "%e %M" -o "$work/t" /usr/bin/python3 bench/imaging/skimage_profile.py "$work/ph" $cx $cy $r > "$work/sk.json"
  read -r sec kb < "$work/t"
  python3 - "$work/sk.json" "$sec" "$kb" "$i" >> "$csv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); sec = float(sys.argv[2]); kb = float(sys.argv[3])
vox = s["voxels_per_s"] * s["seconds"]
print(f"scikit-image,{sys.argv[4]},{sec:.2f},{vox / sec:.3g},{kb / 1024:.0f},{s['total_void']:.5f},{'/'.join(str(t) for t in s['thresholds'])}")
PY
done
python3 - "$csv" > bench/results/imaging.md <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
best = {}
for r in rows:
    t = r["tool"]
    if t not in best or float(r["seconds"]) < float(best[t]["seconds"]):
        best[t] = r
p, s = best["pavetwin"], best["scikit-image"]
print("# Imaging: segment + profile of a 512 x 512 x 200 8-bit phantom (52 M voxels)\n")
print("Command: `bash bench/imaging/run_imaging.sh` (best of the runs; wall time of the whole process, reading")
print("the TIFF slices included; peak resident memory from GNU time).\n")
print("| tool | seconds | voxels/s | peak memory [MiB] | air void | thresholds |\n|---|---|---|---|---|---|")
for r in (p, s):
    print(f"| {r['tool']} | {r['seconds']} | {r['voxels_per_s']} | {r['peak_rss_MiB']} | {float(r['total_void']) * 100:.3f} % | {r['thresholds']} |")
print(f"\npavetwin / scikit-image speed: {float(s['seconds']) / float(p['seconds']):.2f}x; "
      f"air void difference {abs(float(p['total_void']) - float(s['total_void'])) * 100:.3f} points.")
PY
cat bench/results/imaging.md
rm -rf "$work"
