// Registry of contact laws and the per-material-pair table.
#include "dem/contact_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string_view>

#include <fmt/format.h>

#include "common/config.h"
#include "common/errors.h"

namespace pavetwin::dem {
namespace {

double eta_from(const InteractionSpec& s, const std::string& where) {
  if (s.damping == "exact") return hertz_eta_for_restitution(s.restitution);
  if (s.damping == "liggghts") return liggghts_eta_for_restitution(s.restitution);
  throw InputError(fmt::format("{}: damping '{}' is not exact or liggghts", where, s.damping));
}

CoulombCap cap_from(const InteractionSpec& s) {
  if (s.coulomb_cap == "total") return CoulombCap::total;
  if (s.coulomb_cap == "liggghts") return CoulombCap::liggghts;
  throw InputError(fmt::format("coulomb_cap '{}' is not total or liggghts", s.coulomb_cap));
}

PairLaw make_hertz(const InteractionSpec& s, const Material& a, const Material& b) {
  PairLaw law;
  law.normal = NormalLaw::hertz;
  law.hertz.E_eff_Pa = effective_youngs_modulus(a, b);
  law.hertz.G_eff_Pa = effective_shear_modulus(a, b);
  law.hertz.eta_n = eta_from(s, a.name + "-" + b.name);
  law.hertz.eta_t = law.hertz.eta_n;
  law.hertz.tangential = s.tangential == "mindlin";
  law.hertz.friction = s.friction;
  law.hertz.cap = cap_from(s);
  law.hertz.sqrt_st_over_sn = std::sqrt(4.0 * law.hertz.G_eff_Pa / law.hertz.E_eff_Pa);
  return law;
}

PairLaw make_linear(const InteractionSpec& s, const Material&, const Material&) {
  PairLaw law;
  law.normal = NormalLaw::linear;
  law.linear.k_n_N_m = s.k_n_N_m;
  law.linear.k_t_N_m = s.k_t_N_m;
  law.linear.zeta = linear_zeta_for_restitution(s.restitution);
  law.linear.tangential = s.tangential == "linear";
  law.linear.friction = s.friction;
  law.linear.cap = cap_from(s);
  return law;
}

double maxwell_e_eq(const BurgersMaterial& mortar, double aggregate_E, double aggregate_nu) {
  const Material m{"mortar", 0.0, mortar.E1_Pa, mortar.poisson};
  const Material a{"aggregate", 0.0, aggregate_E, aggregate_nu};
  return effective_youngs_modulus(m, a);  // eq. 25
}

PairLaw make_evcm(const InteractionSpec& s, const Material& a, const Material& b) {
  PairLaw law = make_hertz(s, a, b);  // the unbonded contact on the coats
  law.normal = NormalLaw::evcm;
  EvcmParams& e = law.evcm;
  e.unbonded = law.hertz;
  e.mortar = s.mortar;
  e.core_E_eq_Pa = law.hertz.E_eff_Pa;
  e.core_G_eq_Pa = law.hertz.G_eff_Pa;
  // The stiffer of the two as the aggregate of a mortar-aggregate bond.
  const Material& agg = a.youngs_modulus_Pa >= b.youngs_modulus_Pa ? a : b;
  e.aggregate_E_Pa = agg.youngs_modulus_Pa;
  e.aggregate_nu = agg.poisson_ratio;
  e.maxwell_E_eq_Pa = maxwell_e_eq(s.mortar, e.aggregate_E_Pa, e.aggregate_nu);
  e.friction = s.friction;
  e.bond_damping = s.bond_damping;
  e.strength = s.strength;
  e.strength_ref = s.strength;
  e.strength_T_ref_K = s.strength_T_ref_K;
  e.strength_decay_per_K = s.strength_decay_per_K;
  e.bond_start_s = s.bond_start_s;
  e.rebond = s.rebond;
  return law;
}

}  // namespace

const std::map<std::string, NormalLawFactory>& normal_law_registry() {
  static const std::map<std::string, NormalLawFactory> registry{
      {"hertz", make_hertz}, {"linear", make_linear}, {"evcm", make_evcm}};
  return registry;
}

PairLaw make_pair_law(const InteractionSpec& spec, const Material& a, const Material& b, const std::string& where) {
  const auto& reg = normal_law_registry();
  const auto it = reg.find(spec.normal);
  if (it == reg.end()) throw InputError(fmt::format("{}: normal law '{}' is not hertz or linear", where, spec.normal));
  // Incompatible combinations, rejected at set-up.
  if (spec.normal == "hertz" && spec.tangential == "linear") {
    throw InputError(fmt::format("{}: tangential 'linear' goes with normal 'linear'; with hertz use 'mindlin' or 'none'", where));
  }
  if (spec.normal == "linear" && spec.tangential == "mindlin") {
    throw InputError(fmt::format("{}: tangential 'mindlin' goes with normal 'hertz'; with linear use 'linear' or 'none'", where));
  }
  if (spec.normal == "evcm" && !(spec.mortar.E1_Pa > 0.0)) {
    throw InputError(fmt::format("{}: evcm needs the mortar's Burgers constants: give the scene a temperature "
                                 "(Table 2) or a mortar: section",
                                 where));
  }
  if ((spec.normal == "hertz" || spec.normal == "evcm") && (a.youngs_modulus_Pa <= 0.0 || b.youngs_modulus_Pa <= 0.0)) {
    throw InputError(fmt::format("{}: hertz needs a Young's modulus for both '{}' and '{}'", where, a.name, b.name));
  }
  if (spec.normal == "linear" && spec.k_n_N_m <= 0.0) {
    throw InputError(fmt::format("{}: the linear law needs normal_stiffness > 0 (e.g. 1e5 N/m)", where));
  }
  if (spec.normal == "linear" && spec.tangential == "linear" && spec.k_t_N_m <= 0.0) {
    throw InputError(fmt::format("{}: tangential 'linear' needs tangential_stiffness > 0", where));
  }
  if (spec.lever_arm != "contact_point" && spec.lever_arm != "radius") {
    throw InputError(fmt::format("{}: lever_arm '{}' is not contact_point or radius", where, spec.lever_arm));
  }
  PairLaw law = it->second(spec, a, b);
  law.lever_radius = spec.lever_arm == "radius";
  if (spec.rolling == "constant_torque") {
    law.rolling_friction = spec.rolling_friction;
  } else if (spec.rolling != "none") {
    throw InputError(fmt::format("{}: rolling '{}' is not constant_torque or none", where, spec.rolling));
  }
  return law;
}

ContactModel::ContactModel(std::vector<Material> materials)
    : materials_(std::move(materials)), n_(materials_.size()), table_(n_ * n_) {}

void ContactModel::set(std::uint16_t a, std::uint16_t b, const PairLaw& law) {
  table_[a * n_ + b] = law;
  table_[b * n_ + a] = law;
}

std::uint16_t ContactModel::material_index(const std::string& name) const {
  std::string known;
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    if (materials_[i].name == name) return static_cast<std::uint16_t>(i);
    known += (known.empty() ? "" : ", ") + materials_[i].name;
  }
  throw InputError(fmt::format("no material '{}'; the scene defines: {}", name, known));
}

bool ContactModel::any_tangential() const {
  for (const auto& l : table_) {
    if (l.tangential()) return true;
  }
  return false;
}

bool ContactModel::any_evcm() const {
  for (const auto& l : table_) {
    if (l.normal == NormalLaw::evcm) return true;
  }
  return false;
}

double ContactModel::first_bond_start_s() const {
  double first = std::numeric_limits<double>::infinity();
  for (const auto& l : table_) {
    if (l.normal == NormalLaw::evcm) first = std::min(first, l.evcm.bond_start_s);
  }
  return first;
}

void ContactModel::update_mortar(const BurgersMaterial& mortar, double temperature_K) {
  for (auto& l : table_) {
    if (l.normal != NormalLaw::evcm) continue;
    EvcmParams& e = l.evcm;
    e.mortar = mortar;
    e.maxwell_E_eq_Pa = maxwell_e_eq(mortar, e.aggregate_E_Pa, e.aggregate_nu);
    const double f = std::exp(-e.strength_decay_per_K * (temperature_K - e.strength_T_ref_K));
    e.strength = {e.strength_ref.tensile_Pa * f, e.strength_ref.compressive_Pa * f, e.strength_ref.shear_Pa * f};
  }
  if (bond_dt_s_ > 0.0) prepare_bonds(bond_dt_s_);
}

void ContactModel::prepare_bonds(double dt_s) {
  bond_dt_s_ = dt_s;
  for (auto& l : table_) {
    if (l.normal == NormalLaw::evcm) l.evcm.units = bond_units(l.evcm.mortar, l.evcm.maxwell_E_eq_Pa, dt_s);
  }
}

bool ContactModel::any_rolling() const {
  for (const auto& l : table_) {
    if (l.rolling_friction > 0.0) return true;
  }
  return false;
}

InteractionSpec read_interaction(const config::Section& s, const BurgersMaterial& mortar, double temperature_K) {
  namespace dims = units::dims;
  static constexpr std::array<std::string_view, 3> kNormal{"hertz", "linear", "evcm"};
  static constexpr std::array<std::string_view, 2> kDamping{"exact", "liggghts"};
  static constexpr std::array<std::string_view, 3> kTangential{"mindlin", "linear", "none"};
  static constexpr std::array<std::string_view, 2> kRolling{"constant_torque", "none"};
  static constexpr std::array<std::string_view, 2> kCap{"total", "liggghts"};
  static constexpr std::array<std::string_view, 2> kLever{"contact_point", "radius"};
  InteractionSpec spec;
  spec.normal = s.choice_or("normal", kNormal, "hertz");
  spec.damping = s.choice_or("damping", kDamping, "exact");
  spec.restitution = s.number_or("restitution", 1.0, config::Range{0.0, 1.0, true, false});
  spec.tangential = s.choice_or("tangential", kTangential, spec.normal == "linear" ? "linear" : "mindlin");
  spec.friction = s.number_or("friction", 0.0, config::Range::non_negative());
  spec.coulomb_cap = s.choice_or("coulomb_cap", kCap, "total");
  spec.lever_arm = s.choice_or("lever_arm", kLever, "contact_point");
  spec.rolling = s.choice_or("rolling", kRolling, "none");
  spec.rolling_friction = s.number_or("rolling_friction", 0.0, config::Range::non_negative());
  if (spec.normal == "evcm") {
    spec.mortar = mortar;
    spec.bond_damping = s.number_or("bond_damping", 0.1, config::Range::closed(0.0, 1.0));
    spec.bond_start_s = s.quantity_or("bond_start", dims::time, "0 s", config::Range::non_negative());
    spec.rebond = s.boolean_or("rebond", false);
    // No defaults for strengths: without them bonds never break (PHYSICS.md §5: the paper prints none).
    const double inf = std::numeric_limits<double>::infinity();
    spec.strength.tensile_Pa = s.optional_quantity("tensile_strength", dims::pressure, config::Range::positive()).value_or(inf);
    spec.strength.compressive_Pa =
        s.optional_quantity("compressive_strength", dims::pressure, config::Range::positive()).value_or(inf);
    spec.strength.shear_Pa = s.optional_quantity("shear_strength", dims::pressure, config::Range::positive()).value_or(inf);
    // Fig. 7: strength falls exponentially with temperature; given at strength_temperature (default:
    // the scene's), falling by strength_decay per kelvin (default 0: constant). Both assumptions.
    spec.strength_decay_per_K =
        s.quantity_or("strength_decay", units::dims::temperature.pow(-1), "0 1/K", config::Range::non_negative());
    spec.strength_T_ref_K = s.quantity_or("strength_temperature", dims::temperature,
                                          fmt::format("{} K", temperature_K), config::Range::positive());
  }
  if (spec.normal == "linear") {
    spec.k_n_N_m = s.quantity("normal_stiffness", dims::stiffness, config::Range::positive());
    if (spec.tangential == "linear") {
      spec.k_t_N_m = s.quantity_or("tangential_stiffness", dims::stiffness, fmt::format("{} N/m", spec.k_n_N_m * 2.0 / 7.0),
                                   config::Range::positive());
    }
  }
  return spec;
}

}  // namespace pavetwin::dem
