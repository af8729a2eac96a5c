#!/usr/bin/env bash
# The 16-bit threshold bench (issue 10): 512^3 voxels, three populations; scikit-image's multi-Otsu
# (256 and 4096 bins) against pavetwin's (1024 bins, binned histogram, exhaustive two-threshold
# search). Writes bench/results/threshold16.md. Needs python3-skimage; 256 MiB of disk in /tmp.
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 bench/imaging/threshold16.py "$work/v.raw" > "$work/sk.json"
/usr/bin/time -f "%e" -o "$work/t" build/apps/pavetwin -q segment "$work/v.raw" --raw-size 512 512 512 --raw-bits 16 --core none --no-trim --otsu-only \
  --overlay 0 --out "$work/seg" > /dev/null
python3 - "$work/sk.json" "$work/seg/summary.json" "$(cat "$work/t")" > bench/results/threshold16.md <<'PY'
import json, sys
sk = json.load(open(sys.argv[1])); pt = json.load(open(sys.argv[2])); whole = float(sys.argv[3])
print("# 16-bit multi-Otsu on 512^3 voxels (three grey populations at 800, 1900, 3100, sigma 150)\n")
print("Command: `bash bench/imaging/run_threshold16.sh`. Times of the threshold search alone (pavetwin's")
print("histogram is filled while the slices are read; scikit-image's timing includes its histogram).\n")
print("| tool | bins | seconds | thresholds |\n|---|---|---|---|")
print(f"| pavetwin | 1024 | {pt['threshold_search_s']:.4f} | {', '.join(f'{t:.0f}' for t in pt['otsu_thresholds'])} |")
for b in (256, 4096):
    print(f"| scikit-image threshold_multiotsu | {b} | {sk[f'skimage_{b}_bins_s']:.3f} | "
          f"{', '.join(f'{t:.0f}' for t in sk[f'skimage_{b}_bins_thresholds'])} |")
print(f"\nThe valleys lie at 1350 and 2500. The whole `pavetwin segment` (reading 512 raw slices twice, the histogram,")
print(f"the search, the classification and the outputs) took {whole:.1f} s, that is {sk['voxels'] / whole:.3g} voxels/s;")
print("scikit-image's time is its histogram of the in-memory volume plus its search.")
PY
cat bench/results/threshold16.md
