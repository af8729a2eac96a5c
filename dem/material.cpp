// Effective contact moduli (eq. 11, 12).
#include "dem/material.h"

namespace pavetwin::dem {

double effective_youngs_modulus(const Material& a, const Material& b) {
  const double ga = a.shear_modulus_Pa();
  const double gb = b.shear_modulus_Pa();
  return 2.0 * ga * gb / (gb * (1.0 - a.poisson_ratio) + ga * (1.0 - b.poisson_ratio));  // eq. 11
}

double effective_shear_modulus(const Material& a, const Material& b) {
  const double ga = a.shear_modulus_Pa();
  const double gb = b.shear_modulus_Pa();
  return ga * gb / (gb * (2.0 - a.poisson_ratio) + ga * (2.0 - b.poisson_ratio));  // eq. 12
}

}  // namespace pavetwin::dem
