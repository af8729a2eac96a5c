# The paper's porous asphalt (its Table 3), as a mix file: `pavetwin generate --mix` on it gives the
# lab sample of Table 5 (3054 particles in five bands). Percent passing is of the aggregate (the
# coarse, the fines and the filler: Table 3's 95.70 % of the mix), cumulated from Table 3's retained
# column; the binder is Table 3's 4.31 % of the mix.
# The specimen is inferred, not printed: Table 5's lab volume (728.95 cm^3 of aggregate and mortar)
# is exactly the 150 mm mould at the paper's final 55.0 mm with 25 % air. The densities are
# assumptions (the paper prints none): 2650 kg/m^3 for the aggregate as in docs/physics.md, 1030 kg/m^3
# for a 70/100 bitumen.
format: pavetwin-mix/1
name: porous asphalt PA (paper, Table 3)
gradation:
  - {sieve: 22.4 mm, passing: 100 %}
  - {sieve: 16 mm, passing: 98.297 %}
  - {sieve: 11.2 mm, passing: 77.294 %}
  - {sieve: 8 mm, passing: 43.793 %}
  - {sieve: 5.6 mm, passing: 22.090 %}
  - {sieve: 2 mm, passing: 14.995 %}
  - {sieve: 0.5 mm, passing: 14.096 %}
  - {sieve: 0.18 mm, passing: 8.694 %}
  - {sieve: 0.125 mm, passing: 5.496 %}
  - {sieve: 0.063 mm, passing: 4.096 %}
aggregate_density: 2650 kg/m^3
binder: {content: 4.31 %, density: 1030 kg/m^3}
particles_from: 2 mm                # finer aggregate, the filler and the binder are the mortar coat
specimen: {mould_diameter: 150 mm, height: 55 mm, air_void: 25 %}
