#!/usr/bin/env bash
# Issue 10 on the real stack: the shared 100-slice soil CT (../shared/data/ct/soil_xct_100) segmented
# with vertical and radial drift correction and the uncertainty over the reasonable choices, then the
# scan report (the profile for each method, the band, the drift found). Writes bench/results/real_stack.md
# and keeps the report at out/real_stack/report.html (not recorded: 0.9 MB of pictures).
# Usage: bash bench/imaging/run_real_stack.sh [STACK, default ../shared/data/ct/soil_xct_100]
set -euo pipefail
cd "$(dirname "$0")/../.."
stack=${1:-../shared/data/ct/soil_xct_100}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/time -f "%e" -o "$work/t" build/apps/pavetwin -q segment "$stack" --voxel "0.1 mm" --core none --drift both --uncertainty \
  --out "$work/seg" > /dev/null
build/apps/pavetwin -q report --lab "$work/seg" --out out/real_stack/report.html > /dev/null
python3 - "$work/seg" "$(cat "$work/t")" "$stack" > bench/results/real_stack.md <<'PY'
import csv, json, sys
seg, sec, stack = sys.argv[1], float(sys.argv[2]), sys.argv[3]
s = json.load(open(f"{seg}/summary.json"))
u = s["uncertainty"]
print("# The real soil stack: the profile for each method, its band, the drift found\n")
print(f"Command: `bash bench/imaging/run_real_stack.sh` (`pavetwin segment {stack} --voxel \"0.1 mm\" --core none --drift both "
      f"--uncertainty`, then `pavetwin report --lab`); {s['slices']} slices of {s['size_px'][0]} x {s['size_px'][1]} px, {sec:.1f} s in all. "
      "The report: out/real_stack/report.html.\n")
print(f"Chosen: {s['method']}; thresholds {s['thresholds']}; mean air void {100 * s['total_void']:.2f} %.\n")
print(f"Band over {u['variants']} variants ({u['choices']}): mean air void {100 * u['mean_void_min']:.2f} to {100 * u['mean_void_max']:.2f} %.\n")
print("| variant | thresholds [grey] | mean air void [%] |")
print("|---|---|---|")
for r in csv.DictReader(open(f"{seg}/variants.csv")):
    print(f"| {r['variant']} | {r['thresholds']} | {float(r['mean_void [%]']):.2f} |")
print(f"\nThe band holds every variant in every bin: {u['band_holds_every_variant']}; duplicates left out: {u['duplicates_left_out']}.")
d = s.get("drift_found", {})
print("\nDrift found (fitted class medians, drift.csv): " + ("; ".join(f"{k}: {v}" for k, v in d.items()) if d else "nothing") + ".")
rows = [r for r in csv.DictReader(open(f"{seg}/drift.csv")) if r["where"] == "slice"]
if rows:
    print("\n| slice | void median, measured / fitted [grey] | densest class median, measured / fitted [grey] | gain | offset [grey] |")
    print("|---|---|---|---|---|")
    for r in rows[:: max(1, len(rows) // 10)] + [rows[-1]]:
        print(f"| {r['index']} | {float(r['void_anchor_grey']):.1f} / {float(r['void_fit_grey']):.1f} | "
              f"{float(r['solid_anchor_grey']):.1f} / {float(r['solid_fit_grey']):.1f} | {float(r['gain']):.4f} | {float(r['offset_grey']):.2f} |")
PY
cat bench/results/real_stack.md
