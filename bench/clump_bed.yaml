# Throughput scene with clumps (issue 17): 700 two-sphere clumps (data/clumps/dumbbell.json, 6-9 mm)
# and 1200 free spheres (2.5-5 mm) poured into the lab's 150 mm mould, Hertz-Mindlin with the bench
# beds' friction and rolling resistance. bench/run_bench.sh pours it to its t = 0.3 s checkpoint and
# times 5000 steps from there against the Hertz-Mindlin lab bed (LIGGGHTS-PUBLIC has no multisphere).
name: bench_clump_bed
materials:
  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
interactions:
  - {between: [aggregate, aggregate], restitution: 0.3, friction: 0.7, rolling: constant_torque, rolling_friction: 0.01}
  - {between: [aggregate, steel], restitution: 0.5, friction: 0.3, rolling: constant_torque, rolling_friction: 0.01}
particles:
  region: {shape: cylinder, centre: [0 mm, 0 mm, 0 mm], radius: 75 mm, bottom: 0 mm, top: 150 mm}
  seed: 5
  groups:
    - {count: 700, template: ../data/clumps/dumbbell.json, min_diameter: 6 mm, max_diameter: 9 mm, material: aggregate}
    - {count: 1200, min_diameter: 2.5 mm, max_diameter: 5 mm, material: aggregate}
walls:
  - {name: floor, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
  - {name: mould, shape: cylinder, centre: [0 mm, 0 mm, 0 mm], axis: [0, 0, 1], radius: 75 mm, material: steel}
time: {step_fraction: 0.2}
stages:
  - name: pour
    settle: {kinetic_ratio: 1e-4, min_time: 0.5 s, max_time: 1 s}
output: {folder: out/bench/clump_bed, history_every: 1 s, checkpoint_every: 0.3 s}
