// The DEM system's side of a domain decomposition (dem/halo.h): contact histories by stable ids out
// of a rank, and a new particle set (own particles between ghosts) in, with its neighbour list.
#include "dem/system.h"

#include <algorithm>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin::dem {

void System::export_history(std::vector<PairHistory>& out) const {
  out.clear();
  if (!history_) return;
  const auto& first = neighbors_.first();
  const auto& second = neighbors_.second();
  const auto& id = particles_.id;
  for (std::size_t k = 0; k < neighbors_.pair_count(); ++k) {
    const bool bond = evcm_ && (bonds_[k].bonded || bonds_[k].broken);
    if (touching_[k] == Touch::no && !bond) continue;
    const std::uint32_t a = first[k], b = second[k];
    if (!owns(a) && !owns(b)) continue;
    out.push_back({id[a], id[b], shear_[k], evcm_ ? bonds_[k] : BondState{}});
  }
}

std::span<const Vec3> System::wall_shear_of(std::size_t i) const {
  if (wall_shear_.empty()) return {};
  return {wall_shear_.data() + i * walls_.size(), walls_.size()};
}

std::span<const BondState> System::wall_bonds_of(std::size_t i) const {
  if (wall_bonds_.empty()) return {};
  return {wall_bonds_.data() + i * walls_.size(), walls_.size()};
}

void System::adopt(Particles& p, std::size_t ghosts_before, std::size_t ghosts_after, std::vector<PairHistory>& histories,
                   std::vector<Vec3>& wall_shear, std::vector<BondState>& wall_bonds, Clumps* clumps) {
  const std::size_t n = p.size();
  const std::size_t rows = n * walls_.size();
  // Wall rows: every slot's, or none when the scene keeps none. A rank whose System started without
  // particles has no rows yet and takes the ones it is given.
  auto fits = [rows](std::size_t given, std::size_t held) { return given == rows || (given == 0 && held == 0); };
  if (ghosts_before + ghosts_after > n || !fits(wall_shear.size(), wall_shear_.size()) || !fits(wall_bonds.size(), wall_bonds_.size())) {
    throw InputError(fmt::format("domain hand-over: {} particles with {} + {} ghosts and {} / {} wall rows do not fit", n,
                                 ghosts_before, ghosts_after, wall_shear.size(), wall_bonds.size()));
  }
  std::swap(particles_, p);
  own_begin_ = ghosts_before;
  own_end_ = n - ghosts_after;
  wall_shear_.swap(wall_shear);
  wall_bonds_.swap(wall_bonds);
  if (clumps != nullptr) std::swap(clumps_, *clumps);
  if (clumps_.size() > 0 && !particles_.has_clumps()) throw InputError("domain hand-over: clumps without their member spheres");
  index_members();
  old_first_.clear();
  old_second_.clear();
  old_shear_.clear();
  old_bonds_.clear();
  if (history_) {
    id_slot_.resize(n);
    for (std::size_t i = 0; i < n; ++i) id_slot_[i] = {particles_.id[i], static_cast<std::uint32_t>(i)};
    std::sort(id_slot_.begin(), id_slot_.end());
    auto slot = [this](std::int64_t id) {
      const auto it = std::lower_bound(id_slot_.begin(), id_slot_.end(), std::pair<std::int64_t, std::uint32_t>{id, 0u});
      return it != id_slot_.end() && it->first == id ? it->second : ~0u;
    };
    for (const PairHistory& h : histories) {
      std::uint32_t a = slot(h.first), b = slot(h.second);
      if (a == ~0u || b == ~0u) {
        const std::uint32_t here = a == ~0u ? b : a;
        if (evcm_ && h.bond.bonded && here != ~0u && owns(here)) {
          throw InputError(fmt::format("the bond between particles {} and {} reaches beyond this rank's ghost layer; run "
                                       "on fewer ranks (a bond stretched that far is a blown-up run at any rank count)",
                                       h.first, h.second));
        }
        continue;
      }
      if (!owns(a) && !owns(b)) continue;
      old_first_.push_back(a);
      old_second_.push_back(b);
      old_shear_.push_back(h.shear);
      if (evcm_) old_bonds_.push_back(h.bond);
      if (a > b) {
        std::swap(old_first_.back(), old_second_.back());
        flip_history(old_first_.size() - 1);
      }
    }
  }
  build_with_history(false);
}

}  // namespace pavetwin::dem
