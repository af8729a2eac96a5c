// Materials of particles and walls, and the effective moduli of a contact between two of them.
#pragma once

#include <string>

namespace pavetwin::dem {

struct Material {
  std::string name;
  double density_kg_m3 = 0.0;
  double youngs_modulus_Pa = 0.0;
  double poisson_ratio = 0.0;
  // The particle's core is mortar (the EVCM's all-mortar particles, Fig. 8): its bonds stay
  // viscoelastic down to any distance, with no elastic core contact.
  bool mortar_core = false;

  double shear_modulus_Pa() const { return youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio)); }
};

// Effective Young's modulus of a contact, eq. 11 of the paper; equal to the Hertz
// E* = [(1 - nu_A^2)/E_A + (1 - nu_B^2)/E_B]^-1 [Pa].
double effective_youngs_modulus(const Material& a, const Material& b);
// Effective shear modulus, eq. 12; equal to Mindlin's G* = [(2 - nu_A)/G_A + (2 - nu_B)/G_B]^-1 [Pa].
double effective_shear_modulus(const Material& a, const Material& b);

}  // namespace pavetwin::dem
