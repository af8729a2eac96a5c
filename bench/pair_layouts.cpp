// The pair pass's layout on a shared bed (issue 17: "measure a full neighbour list or a tiled pair
// pass against today's half list"): the Hertz-Mindlin pair forces of one bed, over and over, with
// the positions held (the list never changes), in two layouts, by pavetwin's own law and list:
// - half: each pair once (a < b, NeighborList's rows), its force added to a's sum and subtracted
//   from b's (the scatter that today's owner pass does within a thread's range), one thread;
// - full: each particle's row holds all its partners, so each pair is computed twice (once by
//   each side, each with its own tangential spring) and a particle only reads its partners and
//   writes its own sum: no scatter, nothing shared between threads, on 1 and on T threads.
// The velocities are random (1 mm/s, seeded) so the tangential springs and the Coulomb cap work as
// in a moving bed. Prints one line per layout: pair evaluations and particle-steps per second of
// the pass alone (no walls, no integration, no rebuild), best of REPEATS.
// Usage: pavetwin_pair_layouts SCENE.yaml [STEPS [REPEATS]]   (bench/field_bed.yaml, bench/lab_bed.yaml: the
// shared beds with their physics; the scene's spheres, first material's law and time step are used)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <omp.h>

#include "common/config.h"
#include "dem/laws/hertz_mindlin.h"
#include "dem/neighbor_list.h"
#include "dem/scene.h"
#include "dem/system.h"

using namespace pavetwin::dem;

namespace {

struct Bed {
  std::vector<Vec3> x, v, omega;
  std::vector<double> radius, inv_mass;
  HertzMindlinParams law;  // of the scene's first material with itself
  double dt_s = 0.0;
  double skin_m = 0.0;
};

// The scene's spheres (through pavetwin's own scene reader) in Morton order, as pavetwin keeps them,
// with random velocities and spins and the scene's Hertz-Mindlin law and time step.
Bed read_bed(const std::string& scene_file) {
  const Scene scene = read_scene(pavetwin::config::Document::load(scene_file));
  const Particles& p = scene.particles;
  const PairLaw& law = scene.model.law(0, 0);
  if (p.size() == 0 || law.normal != NormalLaw::hertz || !(scene.options.dt_s > 0.0)) {
    throw std::runtime_error(scene_file + ": needs spheres, a Hertz-Mindlin law between its first material and itself and a time step (bench/field_bed.yaml)");
  }
  std::vector<std::uint32_t> order;
  std::vector<std::uint64_t> code;
  NeighborList::morton_order(p.x, 2.0 * *std::max_element(p.radius.begin(), p.radius.end()), order, code);
  Bed b;
  b.law = law.hertz;
  b.dt_s = scene.options.dt_s;
  b.skin_m = scene.options.skin_m > 0.0 ? scene.options.skin_m : System::default_skin_m(p);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (const std::uint32_t i : order) {
    b.x.push_back(p.x[i]);
    b.radius.push_back(p.radius[i]);
    b.inv_mass.push_back(p.inv_mass[i]);
    b.v.emplace_back(u(rng), u(rng), u(rng));
    b.omega.emplace_back(u(rng), u(rng), u(rng));
  }
  return b;
}

// One pair's force on a (partner b), its spring `shear` updated.
[[gnu::always_inline]] inline bool pair(const Bed& s, const HertzMindlinParams& p, std::size_t a, std::size_t b, Vec3& shear, Vec3& f) {
  const Vec3 d = s.x[b] - s.x[a];
  const double touch = s.radius[a] + s.radius[b];
  const double dist2 = d.squaredNorm();
  if (dist2 >= touch * touch) return false;
  const double dist = std::sqrt(dist2);
  ContactState c;
  c.normal = (1.0 / dist) * d;
  c.overlap_m = touch - dist;
  c.v_rel = s.v[a] - s.v[b] + (s.radius[a] * s.omega[a] + s.radius[b] * s.omega[b]).cross(c.normal);
  c.r_eff_m = s.radius[a] * s.radius[b] / touch;
  c.m_eff_kg = 1.0 / (s.inv_mass[a] + s.inv_mass[b]);
  c.dt_s = s.dt_s;
  f = hertz_mindlin(p, c, shear).force();
  return true;
}

// Both layouts prefetch the partner 16 pairs ahead, as pavetwin's pair passes do on large beds.
constexpr std::uint32_t kAhead = 16;
[[gnu::always_inline]] inline void prefetch(const Bed& s, std::uint32_t b, const Vec3* sum) {
  __builtin_prefetch(&s.x[b]);
  __builtin_prefetch(&s.radius[b]);
  __builtin_prefetch(&s.v[b]);
  __builtin_prefetch(&s.omega[b]);
  if (sum != nullptr) __builtin_prefetch(sum, 1);
}

template <class Pass>
double best_seconds(int repeats, Pass&& pass) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = omp_get_wtime();
    pass();
    best = std::min(best, omp_get_wtime() - t0);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENE.yaml [STEPS [REPEATS]]\n", argv[0]);
    return 2;
  }
  const Bed s = read_bed(argv[1]);
  const int steps = argc > 2 ? std::atoi(argv[2]) : 200;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  if (steps < 1 || repeats < 1) throw std::runtime_error("STEPS and REPEATS must be whole numbers of at least 1");
  const std::size_t n = s.x.size();
  NeighborList list;
  list.build(s.x, s.radius, s.skin_m);
  const auto& row = list.row_begin();
  const auto& second = list.second();
  const auto& col = list.col_begin();
  const auto& col_pairs = list.col_pairs();
  const auto& first = list.first();
  const std::size_t np = list.pair_count();
  // The full list: particle i's partners are its column's firsts, then its row's seconds (ascending).
  std::vector<std::uint32_t> full_begin(n + 1, 0), full_partner;
  full_partner.reserve(2 * np);
  for (std::size_t i = 0; i < n; ++i) {
    full_begin[i] = static_cast<std::uint32_t>(full_partner.size());
    for (std::uint32_t q = col[i]; q < col[i + 1]; ++q) full_partner.push_back(first[col_pairs[q]]);
    for (std::uint32_t k = row[i]; k < row[i + 1]; ++k) full_partner.push_back(second[k]);
  }
  full_begin[n] = static_cast<std::uint32_t>(full_partner.size());
  const HertzMindlinParams& p = s.law;
  std::vector<Vec3> force(n), shear_half(np, Vec3::Zero()), shear_full(2 * np, Vec3::Zero());

  auto half = [&] {
    for (int step = 0; step < steps; ++step) {
      std::fill(force.begin(), force.end(), Vec3::Zero());
      for (std::size_t a = 0; a < n; ++a) {
        Vec3 fa = Vec3::Zero();
        for (std::uint32_t k = row[a]; k < row[a + 1]; ++k) {
          if (k + kAhead < np) prefetch(s, second[k + kAhead], &force[second[k + kAhead]]);
          Vec3 f;
          if (!pair(s, p, a, second[k], shear_half[k], f)) continue;
          fa += f;
          force[second[k]] -= f;
        }
        force[a] += fa;
      }
    }
  };
  auto full = [&](int threads) {
    return [&, threads] {
#pragma omp parallel num_threads(threads)
      for (int step = 0; step < steps; ++step) {
#pragma omp for schedule(static)
        for (std::size_t a = 0; a < n; ++a) {
          Vec3 fa = Vec3::Zero();
          for (std::uint32_t k = full_begin[a]; k < full_begin[a + 1]; ++k) {
            if (k + kAhead < 2 * np) prefetch(s, full_partner[k + kAhead], nullptr);
            Vec3 f;
            if (pair(s, p, a, full_partner[k], shear_full[k], f)) fa += f;
          }
          force[a] = fa;
        }
      }
    };
  };
  const int threads = omp_get_max_threads();
  auto report = [&](const char* name, int t, std::size_t evaluations, double seconds) {
    std::printf("layout=%s threads=%d particles=%zu listed_pairs=%zu pair_evaluations_per_s=%.4g particle_steps_per_s=%.4g\n", name, t,
                n, np, static_cast<double>(evaluations) * steps / seconds, static_cast<double>(n) * steps / seconds);
  };
  report("half", 1, np, best_seconds(repeats, half));
  report("full", 1, 2 * np, best_seconds(repeats, full(1)));
  if (threads > 1) report("full", threads, 2 * np, best_seconds(repeats, full(threads)));
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "pavetwin_pair_layouts: %s\n", e.what());
  return 1;
}
