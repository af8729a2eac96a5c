# Plate test (paper sec. 4.4): both particles all mortar (Fig. 8); plates close at 0.5 mm/s each for 8 s (8 mm),
# hold 1 s, then open at 0.5 mm/s. The history's pair columns give force, overlap and time (Fig. 8-11).
# Written by scripts/make_plate_scenes.py; aggregate stiffness unscaled (52 GPa).
name: plate_mortar_0p5mm_s
materials:
  - {name: grain, density: 2650 kg/m^3, youngs_modulus: 52 GPa, poisson_ratio: 0.3, mortar_core: true}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
temperature: 150 C
interactions:
  - {between: [grain, grain], normal: evcm, restitution: 0.3, friction: 0.7, bond_damping: 0.1}
  - {between: [grain, steel], normal: hertz, restitution: 0.5, friction: 0.3}
particles:
  file: plate_mortar_0p5mm_s_particles.csv
  material: grain
  coat_factor: 1.0
walls:
  - {name: left, shape: plane, point: [-25.500000 mm, 0 mm, 0 mm], normal: [1, 0, 0], material: steel}
  - {name: right, shape: plane, point: [25.500000 mm, 0 mm, 0 mm], normal: [-1, 0, 0], material: steel}
gravity: [0 m/s^2, 0 m/s^2, 0 m/s^2]
time: {step_fraction: 0.2}
stages:
  - name: close
    duration: 8.0 s
    walls:
      - {wall: left, velocity: [0.5 mm/s, 0 mm/s, 0 mm/s]}
      - {wall: right, velocity: [-0.5 mm/s, 0 mm/s, 0 mm/s]}
  - name: hold
    duration: 1 s
    walls:
      - {wall: left, velocity: [0 mm/s, 0 mm/s, 0 mm/s]}
      - {wall: right, velocity: [0 mm/s, 0 mm/s, 0 mm/s]}
  - name: open
    duration: 9.0 s
    walls:
      - {wall: left, velocity: [-0.5 mm/s, 0 mm/s, 0 mm/s]}
      - {wall: right, velocity: [0.5 mm/s, 0 mm/s, 0 mm/s]}
output: {folder: out/plate_mortar_0p5mm_s, history_every: 10 ms, snapshot_every: 1 s, pair: [0, 1]}
