# A small demo: 400 aggregate spheres (Table 5's two finest bands, coated with lambda = 1.08736)
# poured into a 60 x 60 mm steel box, settled, then pressed by a lid under a servo holding 20 kPa.
# Stiffness scaled down 1000x (52 MPa instead of 52 GPa) to allow a 100x larger time step; see
# docs/scenes.md. Runs in about a minute on 2 cores.
name: drop_box
materials:
  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
interactions:
  - {between: [aggregate, aggregate], normal: hertz, restitution: 0.3, friction: 0.7,
     rolling: constant_torque, rolling_friction: 0.01}
  - {between: [aggregate, steel], normal: hertz, restitution: 0.5, friction: 0.3,
     rolling: constant_torque, rolling_friction: 0.01}
particles:
  region: {shape: box, min: [0 mm, 0 mm, 0 mm], max: [60 mm, 60 mm, 150 mm]}
  seed: 7
  groups:
    - {count: 100, min_diameter: 6.09 mm, max_diameter: 8.70 mm, material: aggregate}
    - {count: 300, min_diameter: 2.17 mm, max_diameter: 6.09 mm, material: aggregate}
walls:
  - {name: floor, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
  - {name: x0, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [1, 0, 0], material: steel}
  - {name: x1, shape: plane, point: [60 mm, 0 mm, 0 mm], normal: [-1, 0, 0], material: steel}
  - {name: y0, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 1, 0], material: steel}
  - {name: y1, shape: plane, point: [0 mm, 60 mm, 0 mm], normal: [0, -1, 0], material: steel}
  - {name: lid, shape: plane, point: [0 mm, 0 mm, 160 mm], normal: [0, 0, -1], material: steel}
time:
  step_fraction: 0.2
stages:
  - name: settle
    settle: {kinetic_ratio: 1e-4, max_time: 1.5 s}
  - name: press
    duration: 0.5 s
    walls:
      - {wall: lid, servo: {pressure: 20 kPa, area: 3600 mm^2, max_speed: 0.5 m/s}}
output:
  folder: out/drop_box
  snapshot_every: 0.05 s
  history_every: 1 ms
  checkpoint_every: 0.25 s
