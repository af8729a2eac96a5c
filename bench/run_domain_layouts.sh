#!/usr/bin/env bash
# The decomposition's ghost traffic by layout of boxes on the field bed (60 321 spheres, 600 x 400 x
# 90 mm): 4 and 8 ranks (oversubscribed on a small machine: the bytes are exact, the times are not),
# each layout forced with PAVETWIN_BOXES, and the layout the Domain chooses. Writes
# bench/results/domain_layouts.md. Needs the MPI build (bash scripts/build.sh -DPAVETWIN_MPI=ON).
# Usage: bash bench/run_domain_layouts.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
bench=build/bench/pavetwin_domain_bench
out=bench/results/domain_layouts.md
field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p"; }
{
  echo "# MPI domain decomposition: ghost traffic by layout of boxes (field bed)"
  echo
  echo "Command: \`bash bench/run_domain_layouts.sh\` ($(date -u +%Y-%m-%d), commit $(git rev-parse --short HEAD)). 20 steps after 5,"
  echo "oversubscribed on this machine: the bytes the ghosts' refresh sends a step (all ranks together) are"
  echo "exact; the times are not comparable. \"chosen\" is the layout the Domain picks from the bed's extent"
  echo "(dem/domain_grid.h: the least cut area)."
  echo
  echo "| ranks | boxes | refresh bytes a step | against slabs |"
  echo "|---|---|---|---|"
  for ranks in 4 8; do
    slabs=""
    for boxes in "${ranks}x1x1" $([[ $ranks == 4 ]] && echo 2x2x1 1x4x1 || echo 4x2x1 2x4x1 2x2x2) chosen; do
      line=$(if [[ $boxes == chosen ]]; then unset PAVETWIN_BOXES; else export PAVETWIN_BOXES=$boxes; fi
             mpirun -np "$ranks" --oversubscribe --bind-to none "$bench" bench/field_bed.yaml 20 5 | grep '^ranks=')
      bytes=$(field refresh_bytes_per_step <<< " $line")
      got=$(field boxes <<< " $line")
      [[ -z $slabs ]] && slabs=$bytes
      label=$([[ $boxes == chosen ]] && echo "$got (chosen)" || echo "$got")
      echo "| $ranks | $label | $(python3 -c "print(f'{$bytes/1e6:.3f} MB')") | $(python3 -c "print(f'{$bytes/$slabs:.2f}')") |"
    done
  done
} > "$out.new"
mv "$out.new" "$out"
cat "$out"
