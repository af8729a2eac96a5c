// The DEM system's EVCM path: which side of a pair is mortar or coated, and one step of a pair's
// (or a particle and a wall's) bond: forming, advancing, breaking (dem/laws/evcm.h).
#include "dem/system.h"

namespace pavetwin::dem {

System::EvcmSide System::evcm_side(std::size_t i) const {
  const Particles& p = particles_;
  return {model_.materials()[p.material[i]].mortar_core, p.core(i) < p.radius[i], p.core(i)};
}

[[gnu::noinline]] bool System::evcm_step(const EvcmParams& e, const ContactState& c, const EvcmSide& a, const EvcmSide& b,
                                          double distance, BondState& bond, double& viscous_J, ContactForce& out) const {
  const bool has_mortar = a.coated || b.coated || a.mortar || b.mortar;
  EvcmPair pair;
  pair.distance_m = distance;
  pair.core_reach_m = a.core_m + b.core_m;
  pair.cores_elastic = !a.mortar && !b.mortar;
  pair.both_coated = (a.coated || a.mortar) && (b.coated || b.mortar);
  pair.inertia_eq = 1.0 / c.inv_inertia_sum;
  pair.mortar_bond = has_mortar;
  if (!bond.bonded) {
    if (c.overlap_m <= 0.0) return false;
    if (has_mortar) {
      // Mortar bonds form in the step that reaches T_b0 for every contact, later only if re-bonding
      // is on. Bare aggregate has no bond: its elastic contact forms whenever the spheres touch.
      const bool window = force_time_s_ >= e.bond_start_s && (e.rebond || force_time_s_ < e.bond_start_s + step_s_);
      if (!window || (bond.broken && !e.rebond)) return false;
    }
    bond = BondState{};
    bond.bonded = 1;
    bond.length_m = distance;
    bond.normal = c.normal;
  }
  if (!has_mortar && distance >= pair.core_reach_m) {
    bond = BondState{};  // bare aggregate: the elastic contact ended
    return false;
  }
  bool broke = false;
  out = evcm_bonded(e, c, pair, bond, viscous_J, broke);
  return true;
}
}  // namespace pavetwin::dem
