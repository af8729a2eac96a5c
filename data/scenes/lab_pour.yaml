# The paper's lab sample (Table 5: 3054 spheres, coat factor from the mortar volume) poured into the
# 150 mm gyratory mould and settled under gravity: the loose sample of the gyratory test (PHYSICS.md §7).
# SPEED-UP (explicit): aggregate stiffness scaled down 1000x (52 MPa for 52 GPa), so the time step
# grows about 30x; a poured loose packing depends on friction and shape, not on stiffness, while
# overlaps stay below 1e-3 of a radius. Runs in about a minute on 2 cores.
name: lab_pour
materials:
  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
interactions:
  - {between: [aggregate, aggregate], restitution: 0.3, friction: 0.7, rolling: constant_torque, rolling_friction: 0.01}
  - {between: [aggregate, steel], restitution: 0.5, friction: 0.3, rolling: constant_torque, rolling_friction: 0.01}
particles:
  region: {shape: cylinder, centre: [0 mm, 0 mm, 0 mm], radius: 75 mm, bottom: 0 mm, top: 240 mm}
  seed: 5
  table5: {sample: lab, material: aggregate}
walls:
  - {name: base, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
  - {name: mould, shape: cylinder, centre: [0 mm, 0 mm, 0 mm], axis: [0, 0, 1], radius: 75 mm, material: steel}
time: {step_fraction: 0.2}
stages:
  - name: pour
    settle: {kinetic_ratio: 1e-4, max_time: 1.5 s}
output: {folder: out/lab_pour, snapshot_every: 0.1 s, history_every: 5 ms, checkpoint_every: 0.25 s}
