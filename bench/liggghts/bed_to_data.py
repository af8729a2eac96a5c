#!/usr/bin/env python3
"""Converts a shared bench bed (CSV: x_m,y_m,z_m,radius_m) into a LIGGGHTS data file
(atom_style granular: id type diameter density x y z), type 1, density 2650 kg/m^3.
Usage: bed_to_data.py BED.csv OUT.data XLO XHI YLO YHI ZLO ZHI"""
import csv
import sys


def main() -> None:
    src, dst = sys.argv[1], sys.argv[2]
    box = [float(v) for v in sys.argv[3:9]]
    with open(src, newline="") as f:
        rows = [(float(r["x_m"]), float(r["y_m"]), float(r["z_m"]), float(r["radius_m"])) for r in csv.DictReader(f)]
    with open(dst, "w") as out:
        out.write(f"LIGGGHTS data file from {src}\n\n{len(rows)} atoms\n2 atom types\n\n")
        out.write(f"{box[0]} {box[1]} xlo xhi\n{box[2]} {box[3]} ylo yhi\n{box[4]} {box[5]} zlo zhi\n\nAtoms\n\n")
        for i, (x, y, z, r) in enumerate(rows, start=1):
            out.write(f"{i} 1 {2 * r!r} 2650 {x!r} {y!r} {z!r}\n")


if __name__ == "__main__":
    main()
