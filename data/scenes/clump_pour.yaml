# Dumbbell clumps (data/clumps/dumbbell.json, scaled to 6-9 mm volume-equivalent diameters) and
# spheres poured into a 60 mm mould and settled: the clump path of the engine end to end.
# Stiffness scaled down 1000x (52 MPa) as in drop_box.yaml.
name: clump_pour
materials:
  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
interactions:
  - {between: [aggregate, aggregate], restitution: 0.3, friction: 0.7, rolling: constant_torque, rolling_friction: 0.01}
  - {between: [aggregate, steel], restitution: 0.5, friction: 0.3, rolling: constant_torque, rolling_friction: 0.01}
particles:
  region: {shape: cylinder, centre: [0 mm, 0 mm, 0 mm], radius: 30 mm, bottom: 0 mm, top: 120 mm}
  seed: 11
  groups:
    - {count: 60, template: ../clumps/dumbbell.json, min_diameter: 6 mm, max_diameter: 9 mm, material: aggregate}
    - {count: 100, min_diameter: 2.5 mm, max_diameter: 5 mm, material: aggregate}
walls:
  - {name: floor, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
  - {name: mould, shape: cylinder, centre: [0 mm, 0 mm, 0 mm], axis: [0, 0, 1], radius: 30 mm, material: steel}
time: {step_fraction: 0.2}
stages:
  - name: settle
    settle: {kinetic_ratio: 1e-4, max_time: 1 s}
output: {folder: out/clump_pour, snapshot_every: 0.1 s, history_every: 2 ms}
