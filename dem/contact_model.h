// The contact laws of a scene, chosen per material pair, and the registry that maps the names a
// scene uses to them.
//
// A scene declares, per pair of materials, a normal law ("hertz" or "linear"), its damping (from a
// restitution coefficient), a tangential law ("mindlin", "linear" or "none") with Coulomb friction,
// and rolling resistance ("constant_torque" or "none"). The registry (LAMMPS GRANULAR style: one
// small kernel per role, a table from keyword to factory) builds a PairLaw for each pair and rejects
// incompatible combinations at set-up. Roles no pair uses cost nothing: no pass, no history column.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "dem/laws/evcm.h"
#include "dem/laws/hertz_mindlin.h"
#include "dem/laws/linear_spring_dashpot.h"
#include "dem/material.h"

namespace pavetwin::config {
class Section;
}

namespace pavetwin::dem {

enum class NormalLaw : std::uint8_t { none, hertz, linear, evcm };

// Everything the force loop needs for one material pair, precomputed.
struct PairLaw {
  NormalLaw normal = NormalLaw::none;
  HertzMindlinParams hertz;
  LinearParams linear;
  EvcmParams evcm;                // normal == evcm only
  double rolling_friction = 0.0;  // constant-torque rolling resistance mu_r; 0 = off
  // Lever arm of the contact force about each centre: R - delta/2 (the contact point midway through
  // the overlap; angular momentum conserved exactly) or R (the Chung & Ooi benchmarks' assumption;
  // each contact then adds delta n x F_t to the total angular momentum per unit time).
  bool lever_radius = false;
  bool tangential() const {
    return (normal == NormalLaw::hertz && hertz.tangential) || (normal == NormalLaw::linear && linear.tangential) ||
           normal == NormalLaw::evcm;
  }
};

// The choices for one material pair, as a scene writes them.
struct InteractionSpec {
  std::string normal = "hertz";             // registry key
  std::string damping = "exact";            // "exact" (Hertz restitution solved exactly) or "liggghts"
  double restitution = 1.0;
  std::string tangential = "mindlin";       // "mindlin", "linear", "none"
  double friction = 0.0;
  std::string coulomb_cap = "total";        // "total" (spring + dashpot capped) or "liggghts" (spring only)
  std::string lever_arm = "contact_point";  // "contact_point" (R - delta/2) or "radius" (R)
  std::string rolling = "none";             // "constant_torque", "none"
  double rolling_friction = 0.0;
  double k_n_N_m = 0.0;                     // linear law only
  double k_t_N_m = 0.0;                     // linear law only
  // evcm only: the mortar at the scene's temperature, bond damping, strengths, bonding time.
  BurgersMaterial mortar;
  double bond_damping = 0.1;
  BondStrength strength{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::infinity()};
  double bond_start_s = 0.0;
  bool rebond = false;
  double strength_T_ref_K = 0.0;      // temperature of the given strengths
  double strength_decay_per_K = 0.0;  // their exponential fall with temperature
};

// Factory of a normal law: turns a spec and the two materials into a PairLaw, or throws InputError.
using NormalLawFactory = std::function<PairLaw(const InteractionSpec&, const Material&, const Material&)>;
// The registry of normal laws by name ("hertz", "linear"); EVCM bonds are registered beside them.
const std::map<std::string, NormalLawFactory>& normal_law_registry();

// Builds a PairLaw from a spec; `where` names the scene entry in error messages.
PairLaw make_pair_law(const InteractionSpec& spec, const Material& a, const Material& b, const std::string& where);

// The table of laws over all materials (particles and walls).
class ContactModel {
 public:
  explicit ContactModel(std::vector<Material> materials);
  void set(std::uint16_t a, std::uint16_t b, const PairLaw& law);
  const PairLaw& law(std::uint16_t a, std::uint16_t b) const { return table_[a * n_ + b]; }
  const std::vector<Material>& materials() const { return materials_; }
  std::uint16_t material_index(const std::string& name) const;  // throws InputError with the known names
  bool any_tangential() const;
  bool any_rolling() const;
  bool any_evcm() const;
  // The earliest bonding time T_b0 of the EVCM laws [s]; infinite without one.
  double first_bond_start_s() const;
  // A change of temperature for every EVCM law: the mortar's Burgers constants at T and the bond
  // strengths at T.
  void update_mortar(const BurgersMaterial& mortar, double temperature_K);
  // The EVCM laws' shared bond updates for the time step dt_s (EvcmParams::units), kept up to date
  // by update_mortar from then on.
  void prepare_bonds(double dt_s);

 private:
  std::vector<Material> materials_;
  double bond_dt_s_ = 0.0;  // the step of prepare_bonds; 0 before
  std::size_t n_;
  std::vector<PairLaw> table_;
};

// Reads one `interactions:` entry of a scene (keys: normal, damping, restitution, tangential,
// friction, coulomb_cap, lever_arm, rolling, rolling_friction, normal_stiffness, tangential_stiffness; for evcm also
// bond_damping, bond_start, rebond, tensile_strength, compressive_strength, shear_strength).
// `mortar` is the mortar at the scene's temperature (for evcm laws).
InteractionSpec read_interaction(const config::Section& s, const BurgersMaterial& mortar, double temperature_K);

}  // namespace pavetwin::dem
