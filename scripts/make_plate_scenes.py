#!/usr/bin/env python3
# Writes data/scenes/plate/*.yaml and their particle files: the plate test of the paper (sec. 4.4,
# PHYSICS.md §7): three material cases at 1 mm/s, the mortar and coated cases also at 0.5 and 2 mm/s.
# Usage (from the repository root): cd data/scenes && python3 ../../scripts/make_plate_scenes.py
import os
R = 12.75  # core radius [mm]
cases = {
    "mortar": dict(coat=1.0, mortar_core="true", note="both particles all mortar (Fig. 8)"),
    "aggregate": dict(coat=1.0, mortar_core="false", note="both bare aggregate, lambda = 1 (Fig. 9)"),
    "coated": dict(coat=1.085, mortar_core="false", note="aggregate coated with mortar, lambda = 1.085 (Fig. 10)"),
}
runs = [("mortar", 0.5), ("mortar", 1.0), ("mortar", 2.0), ("aggregate", 1.0), ("coated", 0.5), ("coated", 1.0), ("coated", 2.0)]
for case, v in runs:
    c = cases[case]
    r = R * c["coat"]
    close = 4.0 / v  # s: every speed closes the gap by the same 8 mm (4 s at 1 mm/s, PHYSICS.md §7)
    name = f"plate_{case}_{str(v).replace('.', 'p')}mm_s"
    os.makedirs("plate", exist_ok=True)
    with open(f"plate/{name}_particles.csv", "w") as f:
        f.write("# Two particles of the plate test, their coats in contact by 1 um\n")
        f.write("x [mm],y [mm],z [mm],radius [mm]\n")
        f.write(f"{-r + 0.0005:.6f},0,0,{r:.6f}\n{r - 0.0005:.6f},0,0,{r:.6f}\n")
    with open(f"plate/{name}.yaml", "w") as f:
        f.write(f"""# Plate test (paper sec. 4.4): {c['note']}; plates close at {v} mm/s each for {close:g} s (8 mm),
# hold 1 s, then open at {v} mm/s. The history's pair columns give force, overlap and time (Fig. 8-11).
# Written by scripts/make_plate_scenes.py; aggregate stiffness unscaled (52 GPa).
name: {name}
materials:
  - {{name: grain, density: 2650 kg/m^3, youngs_modulus: 52 GPa, poisson_ratio: 0.3, mortar_core: {c['mortar_core']}}}
  - {{name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}}
temperature: 150 C
interactions:
  - {{between: [grain, grain], normal: evcm, restitution: 0.3, friction: 0.7, bond_damping: 0.1}}
  - {{between: [grain, steel], normal: hertz, restitution: 0.5, friction: 0.3}}
particles:
  file: {name}_particles.csv
  material: grain
  coat_factor: {c['coat']}
walls:
  - {{name: left, shape: plane, point: [{-2 * r:.6f} mm, 0 mm, 0 mm], normal: [1, 0, 0], material: steel}}
  - {{name: right, shape: plane, point: [{2 * r:.6f} mm, 0 mm, 0 mm], normal: [-1, 0, 0], material: steel}}
gravity: [0 m/s^2, 0 m/s^2, 0 m/s^2]
time: {{step_fraction: 0.2}}
stages:
  - name: close
    duration: {close} s
    walls:
      - {{wall: left, velocity: [{v} mm/s, 0 mm/s, 0 mm/s]}}
      - {{wall: right, velocity: [{-v} mm/s, 0 mm/s, 0 mm/s]}}
  - name: hold
    duration: 1 s
    walls:
      - {{wall: left, velocity: [0 mm/s, 0 mm/s, 0 mm/s]}}
      - {{wall: right, velocity: [0 mm/s, 0 mm/s, 0 mm/s]}}
  - name: open
    duration: {close + 1.0} s
    walls:
      - {{wall: left, velocity: [{-v} mm/s, 0 mm/s, 0 mm/s]}}
      - {{wall: right, velocity: [{v} mm/s, 0 mm/s, 0 mm/s]}}
output: {{folder: out/{name}, history_every: 10 ms, snapshot_every: 1 s, pair: [0, 1]}}
""")
