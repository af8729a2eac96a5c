#!/usr/bin/env bash
# Issue 15: pavetwin's default segmentation against an independent implementation of the same method,
# ../shared/tools/skimage_reference_profile.py (NumPy / SciPy / scikit-image from Debian:
# python3-skimage python3-tifffile), on the same voxels:
#   A. agreement on the real CT stacks (the bundled 10-slice crop and the shared 100 slices):
#      default 3-class (multi-Otsu, refined) and 2-class (Otsu) against threshold_multiotsu and
#      threshold_otsu, the largest per-slice difference and the means;
#   B. speed and peak memory of read + threshold + profile on volumes made here by NumPy (not by
#      pavetwin's phantom): 512^3 voxels, 16-bit files holding 12-bit values and 8-bit, three grey
#      populations with noise; best of N runs, alternating; wall time of the whole process;
#   C. grains: distance transform + h-maxima markers + watershed, and connected components alone, on
#      the first half of the 16-bit volume (size/2 slices) against bench/imaging/skimage_grains.py.
# Writes bench/results/imaging_reference.md. Usage: bash bench/imaging/run_reference.sh [runs, default 3] [size, default 512]
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${1:-3}
size=${2:-512}
exe=build/apps/pavetwin
ref=../shared/tools/skimage_reference_profile.py
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out=bench/results/imaging_reference.md

# A. agreement on real data
agree() {  # name stack
  local name=$1 stack=$2
  "$exe" -q segment "$stack" --core none --no-trim --out "$work/$name.p3" > /dev/null
  "$exe" -q segment "$stack" --core none --no-trim --method otsu2 --out "$work/$name.p2" > /dev/null
  "$py" "$ref" "$stack" --threshold multiotsu --min-roi-frac 0 --csv "$work/$name.s3.csv" > "$work/$name.s3.json"
  "$py" "$ref" "$stack" --threshold otsu --min-roi-frac 0 --csv "$work/$name.s2.csv" > "$work/$name.s2.json"
}
agree crop data/ct/soil_xct_10
agree real100 ../shared/data/ct/soil_xct_100

# B. speed: volumes written by NumPy as uncompressed TIFF slices.
"$py" - "$work" "$size" <<'PY'
import sys, numpy as np, tifffile, os
work, n = sys.argv[1], int(sys.argv[2])
rng = np.random.default_rng(1)
for bits in (16, 8):
    d = f"{work}/vol{bits}"
    os.makedirs(d)
    scale = 4095 / 255 if bits == 16 else 1.0
    for k in range(n):
        # three phases in blobs: a smooth random field cut at two levels, plus noise
        f = rng.standard_normal((n // 8, n // 8)).astype(np.float32)
        f = np.kron(f, np.ones((8, 8), np.float32))
        grey = np.where(f < -0.4, 40, np.where(f < 0.6, 120, 200)).astype(np.float32)
        grey += rng.normal(0, 8, grey.shape)
        v = np.clip(grey * scale, 0, 4095 if bits == 16 else 255)
        tifffile.imwrite(f"{d}/slice_{k:04d}.tif", v.astype(np.uint16 if bits == 16 else np.uint8))
PY
csv=$work/speed.csv
echo "tool,bits,run,seconds,peak_MiB,void" > "$csv"
for i in $(seq 1 "$runs"); do
  for bits in 16 8; do
    /usr/bin/time -f "%e %M" -o "$work/t" "$exe" -q segment "$work/vol$bits" --core none --no-trim --envelope off --out "$work/seg$bits" > /dev/null
    read -r sec kb < "$work/t"
    v=$("$py" -c "import json,sys; print(json.load(open(sys.argv[1]))['total_void'])" "$work/seg$bits/summary.json")
    echo "pavetwin,$bits,$i,$sec,$((kb / 1024)),$v" >> "$csv"
    /usr/bin/time -f "%e %M" -o "$work/t" "$py" "$ref" "$work/vol$bits" --threshold multiotsu --min-roi-frac 0 > "$work/sk$bits.json"
    read -r sec kb < "$work/t"
    v=$("$py" -c "import json,sys; print(json.load(open(sys.argv[1]))['voxel_weighted'])" "$work/sk$bits.json")
    echo "scikit-image,$bits,$i,$sec,$((kb / 1024)),$v" >> "$csv"
  done
done

# C. grains on the first size/2 slices of the 16-bit volume
half=$((size / 2))
mkdir -p "$work/half"
for k in $(seq 0 $((half - 1))); do ln -s "$work/vol16/$(printf 'slice_%04d.tif' "$k")" "$work/half/"; done
gcsv=$work/grains.csv
echo "tool,run,what,seconds,whole_s,peak_MiB,grains" > "$gcsv"
for i in $(seq 1 "$runs"); do
  for what in watershed components; do
    flag=""; [[ $what == components ]] && flag="--components"
    /usr/bin/time -f "%e %M" -o "$work/t" "$exe" -q grains "$work/half" --core none --no-trim --envelope off --method otsu2 $flag --out "$work/g" > /dev/null 2>&1
    read -r sec kb < "$work/t"
    "$py" -c "import json,sys; j=json.load(open(sys.argv[1])); print(f\"pavetwin,$i,$what,{j['seconds']['labelling']:.3f},$sec,$((kb / 1024)),{j['grains']}\")" "$work/g/grains.json" >> "$gcsv"
  done
  /usr/bin/time -f "%e %M" -o "$work/t" "$py" bench/imaging/skimage_grains.py "$work/half" > "$work/skg.json"
  read -r sec kb < "$work/t"
  "$py" -c "import json,sys; j=json.load(open(sys.argv[1])); s=j['seconds']; print(f\"scikit-image,$i,watershed,{j['distance_markers_watershed']:.3f},$sec,$((kb / 1024)),{j['grains']}\"); print(f\"scikit-image,$i,components,{s['components']:.3f},$sec,$((kb / 1024)),{j['components']}\")" "$work/skg.json" >> "$gcsv"
done

"$py" - "$work" "$csv" "$runs" "$size" "$(nproc)" "$gcsv" > "$out" <<'PY'
import csv, json, sys
work, speed, runs, size, cores, grains = sys.argv[1:7]
def per_slice(path, col):
    return [float(r[col]) for r in csv.DictReader(open(path))]
print("# Imaging against scikit-image: agreement on real CT, speed and memory\n")
print("Command: `bash bench/imaging/run_reference.sh " + runs + " " + size + "`; the independent implementation is "
      "`../shared/tools/skimage_reference_profile.py` (NumPy, SciPy, scikit-image from Debian).\n")
print("## Agreement on the real soil CT (`--core none --no-trim`, the whole frame)\n")
print("| stack | method | pavetwin mean void [%] | scikit-image [%] | largest per-slice difference [points] | pavetwin thresholds | scikit-image thresholds |")
print("|---|---|---|---|---|---|---|")
for name, label in (("crop", "data/ct/soil_xct_10"), ("real100", "shared soil_xct_100")):
    for cls, sk in (("3", "multiotsu"), ("2", "otsu")):
        p = per_slice(f"{work}/{name}.p{cls}/profile.csv", "void [%]")
        s = [100 * v for v in per_slice(f"{work}/{name}.s{cls}.csv", "void_fraction")]
        ps = json.load(open(f"{work}/{name}.p{cls}/summary.json"))
        ss = json.load(open(f"{work}/{name}.s{cls}.json"))
        worst = max(abs(a - b) for a, b in zip(p, s))
        print(f"| {label} | {cls}-class | {100 * ps['total_void']:.4f} | {100 * ss['voxel_weighted']:.4f} | {worst:.4f} | "
              f"{ps['thresholds']} ({', '.join(ps['threshold_rules'])}) | {ss['thresholds'][sk]} (void <= t) |")
print("\npavetwin's thresholds lie in the middle of the gap between two occupied grey levels (void < t); "
      "scikit-image's at the last void level (void <= t): the same classes.\n")
rows = list(csv.DictReader(open(speed)))
print(f"## Speed and memory: read + threshold + profile of {size}^3 voxels (NumPy-made TIFF slices), best of {runs}\n")
print(f"Machine: {cores} cores; pavetwin reads the slices in parallel and holds the volume (2 bytes a voxel); "
      "scikit-image's script holds the volume and its masks.\n")
print("| data | pavetwin [s] | scikit-image [s] | speed-up | pavetwin peak [MiB] | scikit-image peak [MiB] | mean void pavetwin / scikit-image [%] |")
print("|---|---|---|---|---|---|---|")
for bits in ("16", "8"):
    def best(tool):
        rs = [r for r in rows if r["tool"] == tool and r["bits"] == bits]
        return min(rs, key=lambda r: float(r["seconds"]))
    a, b = best("pavetwin"), best("scikit-image")
    label = "16-bit files, 12-bit values" if bits == "16" else "8-bit"
    print(f"| {label} | {float(a['seconds']):.2f} | {float(b['seconds']):.2f} | {float(b['seconds']) / float(a['seconds']):.2f}x | "
          f"{a['peak_MiB']} | {b['peak_MiB']} | {100 * float(a['void']):.3f} / {100 * float(b['void']):.3f} |")
g = list(csv.DictReader(open(grains)))
print(f"\n## Grains: labelling of {int(size) // 2} x {size}^2 voxels (the 16-bit volume's first half), best of {runs}\n")
print("pavetwin: `grains --method otsu2` (the solid), its labelling time from grains.json (mask, distance transform, h-maxima, "
      "watershed, statistics); scikit-image: distance_transform_edt + h_maxima (6-connected) + label + watershed, and label alone. "
      "The whole command (pavetwin: read, segment, label, void clusters, labels.vti) beside it.\n")
print("| step | pavetwin [s] | scikit-image [s] | speed-up | pavetwin whole command [s] | scikit-image whole script [s] | peak MiB pavetwin / scikit-image | grains pavetwin / scikit-image |")
print("|---|---|---|---|---|---|---|---|")
for what, label in (("watershed", "distance transform + markers + watershed"), ("components", "3D connected components only")):
    def best(tool):
        return min((r for r in g if r["tool"] == tool and r["what"] == what), key=lambda r: float(r["seconds"]))
    a, b = best("pavetwin"), best("scikit-image")
    print(f"| {label} | {float(a['seconds']):.2f} | {float(b['seconds']):.2f} | {float(b['seconds']) / float(a['seconds']):.1f}x | "
          f"{float(a['whole_s']):.2f} | {float(b['whole_s']):.2f} | {a['peak_MiB']} / {b['peak_MiB']} | {a['grains']} / {b['grains']} |")
print("\nGrain counts differ where the methods do: pavetwin drops grains under 8 voxels and floods ties in arrival order "
      "on distances quantised to 1/16 voxel; the components agree where both label every component.")
PY
cat "$out"
