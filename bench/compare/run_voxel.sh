#!/usr/bin/env bash
# The virtual scan's voxel as a speed-up knob (issue 9): `pavetwin compare` of the bundled sample's
# simulated packing at voxels of 0.6, 0.3, 0.15 and 0.1 mm, the virtual-scan profile against the
# exact one (30 bins): bias, RMSE, largest difference, and the compare stage's wall time.
# Needs the sample's outputs (`pavetwin run`, out/run by default). Writes bench/results/voxel_size.md.
# Usage: bash bench/compare/run_voxel.sh [RUN_FOLDER, default out/run]
set -euo pipefail
cd "$(dirname "$0")/../.."
run=${1:-out/run}
[[ -f "$run/simulate/particles_final.csv" ]] || { echo "run_voxel: $run has no simulation; run 'build/apps/pavetwin run' first" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out=bench/results/voxel_size.md
{
  echo "# The virtual scan's voxel: error against the exact profile, and time"
  echo
  echo "Command: \`bash bench/compare/run_voxel.sh\` (the bundled sample's gyratory packing, 361 coated spheres; 30 bins)."
  echo
  echo "| voxel [mm] | compare wall time [s] | bias [points] | RMSE [points] | largest difference [points] |"
  echo "|---|---|---|---|---|"
} > "$out"
for v in 0.6 0.3 0.15 0.1; do
  /usr/bin/time -f "%e" -o "$work/t" build/apps/pavetwin -q compare --lab "$run/segment" --sim "$run/simulate" --voxel "$v mm" --out "$work/$v" > /dev/null
  python3 - "$work/$v/metrics.json" "$v" "$(cat "$work/t")" >> "$out" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["exact_vs_virtual_scan"]
print(f"| {sys.argv[2]} | {float(sys.argv[3]):.1f} | {100 * m['bias']:+.2f} | {100 * m['rmse']:.2f} | {100 * m['max_abs_diff']:.2f} |")
PY
done
cat "$out"
