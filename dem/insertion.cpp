// Random sequential insertion and settling.
#include "dem/insertion.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <unordered_map>

#include <fmt/format.h>

#include "common/cancel.h"
#include "common/errors.h"

namespace pavetwin::dem {

std::vector<Vec3> insert_random(const InsertionRegion& region, const std::vector<double>& radii, std::uint64_t seed,
                                int attempts) {
  std::vector<Vec3> out(radii.size(), Vec3::Zero());
  if (radii.empty()) return out;
  for (double r : radii) {
    if (!(r > 0.0) || !std::isfinite(r)) throw InputError(fmt::format("insertion: radius {} m is not positive", r));
  }
  std::vector<std::size_t> order(radii.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return radii[a] > radii[b]; });
  const double rmax = radii[order.front()];
  const double h = 2.0 * rmax;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  auto key = [](long x, long y, long z) {
    return (static_cast<std::uint64_t>(x + (1 << 20)) << 42) | (static_cast<std::uint64_t>(y + (1 << 20)) << 21) |
           static_cast<std::uint64_t>(z + (1 << 20));
  };
  auto cell = [h](double v) { return static_cast<long>(std::floor(v / h)); };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t placed = 0;
  for (const std::size_t i : order) {
    const double r = radii[i];
    bool ok = false;
    for (int attempt = 0; attempt < attempts && !ok; ++attempt) {
      Vec3 c;
      if (region.shape == InsertionRegion::Shape::box) {
        const Vec3 lo = region.lo + Vec3::Constant(r), hi = region.hi - Vec3::Constant(r);
        if ((hi - lo).minCoeff() < 0) break;
        c = lo + Vec3(u(rng) * (hi.x() - lo.x()), u(rng) * (hi.y() - lo.y()), u(rng) * (hi.z() - lo.z()));
      } else {
        const double rr = region.radius_m - r;
        if (rr < 0 || region.hi.z() - region.lo.z() < 2 * r) break;
        const double rho = rr * std::sqrt(u(rng)), phi = 2.0 * std::numbers::pi * u(rng);
        c = Vec3(region.centre.x() + rho * std::cos(phi), region.centre.y() + rho * std::sin(phi),
                 region.lo.z() + r + u(rng) * (region.hi.z() - region.lo.z() - 2 * r));
      }
      const long cx = cell(c.x()), cy = cell(c.y()), cz = cell(c.z());
      ok = true;
      for (long z = cz - 1; z <= cz + 1 && ok; ++z) {
        for (long y = cy - 1; y <= cy + 1 && ok; ++y) {
          for (long x = cx - 1; x <= cx + 1 && ok; ++x) {
            const auto it = grid.find(key(x, y, z));
            if (it == grid.end()) continue;
            for (const std::size_t j : it->second) {
              if ((out[j] - c).norm() < r + radii[j]) {
                ok = false;
                break;
              }
            }
          }
        }
      }
      if (ok) {
        out[i] = c;
        grid[key(cx, cy, cz)].push_back(i);
      }
    }
    if (!ok) {
      throw InputError(fmt::format("insertion: placed {} of {} spheres; sphere of radius {:.3g} mm found no free place in "
                                   "{} tries; make the insertion region larger (taller) for a loose packing",
                                   placed, radii.size(), r * 1e3, attempts));
    }
    ++placed;
  }
  return out;
}

double kinetic_ratio(const System& s) {
  const Particles& p = s.particles();
  double ke = 0.0, mass = 0.0, d = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ke += 0.5 * p.mass[i] * p.v[i].squaredNorm();
    mass += p.mass[i];
    d += 2.0 * p.radius[i];
  }
  return kinetic_ratio(ke, mass, d, static_cast<double>(p.size()), s.options().gravity.norm());
}

double kinetic_ratio(double kinetic_J, double mass_kg, double diameters_m, double count, double gravity_m_s2) {
  if (count == 0.0) return 0.0;
  const double g = std::max(gravity_m_s2, 1e-12);
  return (kinetic_J / count) / ((mass_kg / count) * g * (diameters_m / count));
}

SettleResult settle(System& s, const SettleOptions& options) {
  SettleResult out;
  if (s.particles().size() == 0) {
    out.settled = true;
    return out;
  }
  const double t0 = s.time_s();
  while (s.time_s() - t0 < options.max_time_s && !cancel_requested()) {
    s.run(options.check_every);
    out.kinetic_ratio = kinetic_ratio(s);
    if (s.time_s() - t0 >= options.min_time_s && out.kinetic_ratio < options.kinetic_ratio) {
      out.settled = true;
      break;
    }
  }
  out.time_s = s.time_s() - t0;
  return out;
}

}  // namespace pavetwin::dem
