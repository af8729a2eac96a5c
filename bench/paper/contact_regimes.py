#!/usr/bin/env python3
"""Where a gyratory sample carries its load (issue 18): from a run's particles_final.csv, the pairs in
each EVCM regime (PHYSICS.md sec. 2: cores touching, d < R_a + R_b; mortar only, d < lambda_a R_a +
lambda_b R_b) and the mean coordination of the aggregate skeleton, the core volume fraction and the
coated volume fraction of the sample's interior (away from the mould, base and ram by one mean
diameter, where the walls' loose layer does not count). Frictional spheres jam at a mean contact
number between 4 (infinite friction) and 6 (frictionless): a skeleton of touching cores at or above
that carries the ram's load elastically and the mortar's creep no longer compacts it.
Usage: python3 bench/paper/contact_regimes.py RUN_FOLDER [RUN_FOLDER ...]   (pure Python, no packages)"""
import csv
import json
import math
import sys
from collections import defaultdict


def load(folder):
    with open(f"{folder}/particles_final.csv") as f:
        rows = list(csv.DictReader(f))
    p = [(float(r["x [m]"]), float(r["y [m]"]), float(r["z [m]"]), float(r["radius [m]"]), float(r["core_radius [m]"]),
          int(r["clump"])) for r in rows]
    with open(f"{folder}/summary.json") as f:
        s = json.load(f)
    return p, s


def analyse(folder):
    p, s = load(folder)
    rmax = max(q[3] for q in p)
    cell = 2 * rmax
    grid = defaultdict(list)
    for i, q in enumerate(p):
        grid[(int(math.floor(q[0] / cell)), int(math.floor(q[1] / cell)), int(math.floor(q[2] / cell)))].append(i)
    core = [0] * len(p)
    mortar = [0] * len(p)
    n_core = n_mortar = 0
    for (cx, cy, cz), members in grid.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    other = grid.get((cx + dx, cy + dy, cz + dz))
                    if not other:
                        continue
                    for i in members:
                        for j in other:
                            if j <= i or (p[i][5] >= 0 and p[i][5] == p[j][5]):
                                continue
                            d = math.dist(p[i][:3], p[j][:3])
                            if d < p[i][4] + p[j][4]:
                                core[i] += 1; core[j] += 1; n_core += 1
                            elif d < p[i][3] + p[j][3]:
                                mortar[i] += 1; mortar[j] += 1; n_mortar += 1
    c = s["sample_cylinder_m"]
    x0, y0, R, bottom, top = c["x"], c["y"], c["radius"], c["bottom"], c["top"]
    margin = 2 * sum(q[3] for q in p) / len(p)  # one mean diameter
    inner = [i for i, q in enumerate(p) if math.hypot(q[0] - x0, q[1] - y0) < R - margin and bottom + margin < q[2] < top - margin]
    # Volume fractions of the interior cylinder by the spheres' centres in it (a sphere counted whole
    # when its centre is inside; the boundary error is of the order of one layer's share).
    v_in = math.pi * (R - margin) ** 2 * (top - bottom - 2 * margin)
    core_fraction = sum(4 / 3 * math.pi * p[i][4] ** 3 for i in inner) / v_in if v_in > 0 else float("nan")
    coat_fraction = sum(4 / 3 * math.pi * p[i][3] ** 3 for i in inner) / v_in if v_in > 0 else float("nan")
    z_core = sum(core[i] for i in inner) / max(len(inner), 1)
    z_core_all = sum(core) / len(p)
    z_all = sum(core[i] + mortar[i] for i in inner) / max(len(inner), 1)
    rattlers = sum(1 for i in inner if core[i] < 2) / max(len(inner), 1)
    return {"folder": folder, "particles": len(p), "height_mm": 1e3 * (top - bottom), "core_pairs": n_core, "mortar_pairs": n_mortar,
            "interior": len(inner), "core_fraction": core_fraction, "coated_fraction": coat_fraction, "Z_core": z_core,
            "Z_all": z_all, "rattlers": rattlers, "Z_core_all": z_core_all}


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("run | particles | height [mm] | core pairs | mortar-only pairs | interior spheres | core fraction | coated fraction (overlaps counted twice) | Z cores | Z all | under 2 core contacts | Z cores, whole sample")
    for folder in sys.argv[1:]:
        a = analyse(folder)
        print(f"{a['folder']} | {a['particles']} | {a['height_mm']:.2f} | {a['core_pairs']} | {a['mortar_pairs']} | {a['interior']} | "
              f"{a['core_fraction']:.3f} | {a['coated_fraction']:.3f} | {a['Z_core']:.2f} | {a['Z_all']:.2f} | {a['rattlers']:.2f}")
