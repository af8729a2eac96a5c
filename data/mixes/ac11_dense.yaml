# A second mixture, for a user to start from: a dense-graded surface course (an AC 11 grading inside
# the EN 13108-1 envelope, 5.6 % binder) in a Marshall mould of 101.6 mm, 1200 g of mix. Not from the
# paper: an example of the format with a gradation unlike Table 3's.
format: pavetwin-mix/1
name: dense asphalt concrete AC 11 (example)
gradation:
  - {sieve: 16 mm, passing: 100 %}
  - {sieve: 11.2 mm, passing: 96 %}
  - {sieve: 8 mm, passing: 74 %}
  - {sieve: 5.6 mm, passing: 57 %}
  - {sieve: 4 mm, passing: 46 %}
  - {sieve: 2 mm, passing: 32 %}
  - {sieve: 1 mm, passing: 23 %}
  - {sieve: 0.5 mm, passing: 17 %}
  - {sieve: 0.25 mm, passing: 12 %}
  - {sieve: 0.063 mm, passing: 6.5 %}
aggregate_density: 2700 kg/m^3
binder: {content: 5.6 %, density: 1030 kg/m^3}
particles_from: 2 mm
specimen: {mould_diameter: 101.6 mm, mass: 1200 g}
