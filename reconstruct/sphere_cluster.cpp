// Sphere clusters: candidates (distance-transform ridge, Voronoi poles), lazy greedy set cover,
// Dice hill-climbing refinement, and the plain Euclidean baseline.
#include "reconstruct/sphere_cluster.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <queue>
#include <span>

#include <fmt/format.h>

#include "common/errors.h"
#include "imaging/grains.h"
#include "reconstruct/ball_cover.h"
#include "reconstruct/cluster_quality.h"
#include "reconstruct/medial_axis.h"
#include "reconstruct/row_overlap.h"

namespace pavetwin::reconstruct {
namespace {

double ball_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// A ball at a grain voxel of distance d to the nearest background voxel centre holds no background
// centre when its radius is below d: the largest inscribed ball in the voxel-centre sense.
constexpr double kInscribedMargin = 1e-3;  // [voxels]

// The grain's distance to the background [voxels], per voxel.
std::vector<float> distance_of(const VoxelGrain& g) {
  const auto squared = imaging::squared_distance_3d(g.mask, g.nx, g.ny, g.nz);
  std::vector<float> d(squared.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = std::sqrt(squared[i]);
  return d;
}

Vec3d position(const VoxelGrain& g, std::size_t i) {
  return {static_cast<double>(i % g.nx), static_cast<double>((i / g.nx) % g.ny), static_cast<double>(i / (static_cast<std::size_t>(g.nx) * g.ny))};
}

// Ridge voxels of the distance: no neighbour lies uphill by `slope` per unit step or more.
std::vector<Ball> ridge_balls(const VoxelGrain& g, const std::vector<float>& dist, double slope, double min_radius) {
  std::vector<Ball> out;
  for (int z = 1; z + 1 < g.nz; ++z)
    for (int y = 1; y + 1 < g.ny; ++y)
      for (int x = 1; x + 1 < g.nx; ++x) {
        const std::size_t i = g.index(x, y, z);
        if (!g.mask[i]) continue;
        const double r = dist[i] - kInscribedMargin;
        if (r < min_radius) continue;
        bool ridge = true;
        for (int dz = -1; dz <= 1 && ridge; ++dz)
          for (int dy = -1; dy <= 1 && ridge; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              if (!dx && !dy && !dz) continue;
              const double step = std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
              if (dist[g.index(x + dx, y + dy, z + dz)] - dist[i] >= slope * step) {
                ridge = false;
                break;
              }
            }
        if (ridge) out.push_back({{double(x), double(y), double(z)}, r});
      }
  return out;
}

// Hill climbing on the Dice overlap, one centre coordinate or radius of one ball at a time, with a
// step of h voxels; true when the ball moved.
bool climb(BallCover& cover, Ball& b, double h) {
  bool moved = false;
  for (int k = 0; k < 8; ++k) {
    Ball t = b;
    const double s = (k % 2 ? -h : h);
    if (k < 6) t.c[static_cast<std::size_t>(k / 2)] += s;
    else t.r += s;
    if (!cover.fits(t) || t.r < 0.5) continue;
    if (cover.dice_after(cover.move_change(b, t)) > cover.dice() + 1e-12) {
      cover.move(b, t);
      b = t;
      moved = true;
    }
  }
  return moved;
}

// Refines the balls by hill climbing, from a step of a fiftieth of the grain's size (at least a voxel)
// halving down to a quarter voxel, until no move raises the overlap (or `rounds` sweeps per step):
// steps relative to the grain reach as far on a fine grid as on a coarse one.
void refine(BallCover& cover, std::span<Ball> balls, int rounds, double size_voxels) {
  for (double h = std::max(1.0, size_voxels / 50.0); h >= std::max(0.25, size_voxels / 200.0) - 1e-9; h *= 0.5) {
    for (int round = 0; round < rounds; ++round) {
      bool moved = false;
      for (Ball& b : balls) moved = climb(cover, b, h) || moved;
      if (!moved) break;
    }
  }
}

// What a ball must cover anew to be worth adding: a share of its volume, and at least a layer
// `min_new_layer_voxels` thick over its cross-section (less only fills the surface's voxel steps).
double least_gain(double r, const ClusterOptions& o) {
  return std::max(o.min_new_fraction * ball_volume(r), o.min_new_layer_voxels * std::numbers::pi * r * r);
}

// About a thousand lattice points a ball, whatever its size.
int gain_stride(double r) { return std::max(1, static_cast<int>(r / 5.0)); }

// Lazy greedy set cover: a ball's gain only falls as the cover grows, so a stale gain bounds the
// present one and only the top of the queue is recomputed (estimated on a lattice; the winner's exact
// gain decides).
std::vector<Ball> select_cover(BallCover& cover, const std::vector<Ball>& cand, const ClusterOptions& o) {
  struct Entry {
    double gain;
    std::size_t idx;
    int stamp;
    bool operator<(const Entry& e) const { return gain < e.gain || (gain == e.gain && idx > e.idx); }
  };
  std::priority_queue<Entry> pq;
  for (std::size_t i = 0; i < cand.size(); ++i) pq.push({ball_volume(cand[i].r + 1.0), i, -1});
  std::vector<Ball> chosen;
  int step = 0;
  while (!pq.empty() && static_cast<int>(chosen.size()) < o.max_spheres) {
    Entry e = pq.top();
    pq.pop();
    const Ball& b = cand[e.idx];
    if (e.stamp == step) {
      // The estimate won; its exact gain decides.
      if (cover.uncovered_gain(b, 1) < least_gain(b.r, o)) continue;
      cover.add(b);
      chosen.push_back(b);
      ++step;
      continue;
    }
    const double g = cover.uncovered_gain(b, gain_stride(b.r));
    if (g < least_gain(b.r, o)) continue;  // and it can only fall further
    pq.push({g, e.idx, step});
  }
  return chosen;
}

// Drops, least useful first, each sphere that alone covers less of the grain than a new one would have to.
// Shares are ranked once; a removal can only raise the others' shares, so each is checked again just
// before its own removal.
void prune(BallCover& cover, std::vector<Ball>& balls, const ClusterOptions& o) {
  const Ball none{{0, 0, 0}, 0};
  auto share = [&](const Ball& b) { return -static_cast<double>(cover.move_change(b, none).overlap_voxels) / least_gain(b.r, o); };
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < balls.size(); ++i) order.push_back({share(balls[i]), i});
  std::sort(order.begin(), order.end());
  std::vector<bool> gone(balls.size(), false);
  std::size_t left = balls.size();
  for (const auto& [first_share, i] : order) {
    if (first_share >= 1.0 || left == 1) break;
    if (share(balls[i]) >= 1.0) continue;
    cover.remove(balls[i]);
    gone[i] = true;
    --left;
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < balls.size(); ++i)
    if (!gone[i]) balls[k++] = balls[i];
  balls.resize(k);
}

std::vector<Ball> euclidean_baseline(const VoxelGrain& g, const std::vector<float>& dist, BallCover& cover, const ClusterOptions& o) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < g.mask.size(); ++i)
    if (g.mask[i]) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return dist[a] > dist[b]; });
  std::vector<Ball> out;
  std::size_t p = 0;
  while (static_cast<int>(out.size()) < o.max_spheres) {
    while (p < order.size() && cover.covered(order[p])) ++p;
    if (p == order.size()) break;
    const Ball b{position(g, order[p]), dist[order[p]] - kInscribedMargin};
    if (b.r < o.min_radius_voxels) break;
    if (o.target_dice > 0 && cover.dice() >= o.target_dice) break;
    cover.add(b);
    out.push_back(b);
  }
  return out;
}

// The union's volume in voxels (exact along x, rows a quarter voxel apart).
double union_voxels(const std::vector<Ball>& balls) {
  SphereCluster c;
  for (const Ball& b : balls) {
    c.centres_m.push_back(b.c);
    c.radii_m.push_back(b.r);
  }
  return cluster_mass_properties(c, 0.25).volume_m3;
}

// Grows (or shrinks) every radius by one delta so that the union holds the grain's voxel volume:
// inscribed balls leave the cusps between them empty, so a refined cluster falls short of its grain
// (an ellipsoid by 1 %, a torus by 2-3 % at 100 voxels across) while its template carries the grain's
// mass. Bisection on delta in [-1/2, 2 + a fiftieth of the grain's extent] voxels, to 1/1000 of a voxel.
void match_volume(const VoxelGrain& g, std::vector<Ball>& balls, double size_voxels) {
  if (balls.empty()) return;
  const double target = static_cast<double>(g.voxels());
  auto grown = [&](double d) {
    std::vector<Ball> b = balls;
    for (Ball& x : b) x.r = std::max(0.5, x.r + d);
    return b;
  };
  double lo = -0.5, hi = 2.0 + 0.02 * size_voxels;
  if (union_voxels(grown(hi)) < target || union_voxels(grown(lo)) > target) return;  // out of reach: leave it
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (union_voxels(grown(mid)) < target ? lo : hi) = mid;
  }
  balls = grown(0.5 * (lo + hi));
}

// Refinement, pruning (and refinement again when that dropped spheres), the minimum radius and the
// volume match: what every greedy or medial cluster goes through once its balls are chosen.
void polish(const VoxelGrain& g, BallCover& cover, std::vector<Ball>& balls, const ClusterOptions& o, double size_voxels) {
  if (o.refine) {
    refine(cover, balls, o.refine_rounds, size_voxels);
    const std::size_t before = balls.size();
    prune(cover, balls, o);
    if (balls.size() < before) refine(cover, balls, o.refine_rounds, size_voxels);
  }
  balls.erase(std::remove_if(balls.begin(), balls.end(), [&](const Ball& x) { return x.r < o.min_radius_voxels; }), balls.end());
  if (o.match_volume) match_volume(g, balls, size_voxels);
}

// The balls (in g's voxel units) as the cluster's spheres in metres.
void put_in_metres(const VoxelGrain& g, const std::vector<Ball>& balls, SphereCluster& out) {
  for (const Ball& b : balls) {
    out.centres_m.push_back({g.origin_m[0] + b.c[0] * g.voxel_m, g.origin_m[1] + b.c[1] * g.voxel_m, g.origin_m[2] + b.c[2] * g.voxel_m});
    out.radii_m.push_back(b.r * g.voxel_m);
  }
}

// The balls' overlap with the grain's rows, scored as the quality scores it (row_overlap.h).
double dice_of(const VoxelGrain& g, const RowTruth& truth, const std::vector<Ball>& balls) {
  SphereCluster c;
  put_in_metres(g, balls, c);
  return row_overlap(truth, c.centres_m, c.radii_m).dice();
}

}  // namespace

const char* method_name(ClusterMethod m) {
  switch (m) {
    case ClusterMethod::greedy: return "greedy";
    case ClusterMethod::medial: return "medial";
    case ClusterMethod::euclidean: return "euclidean";
  }
  return "?";
}

ClusterMethod parse_method(const std::string& name) {
  if (name == "greedy") return ClusterMethod::greedy;
  if (name == "medial") return ClusterMethod::medial;
  if (name == "euclidean") return ClusterMethod::euclidean;
  throw InputError(fmt::format("unknown sphere-cluster method '{}': use greedy, medial or euclidean", name));
}

namespace {

// Coarse to fine: the grain fitted on a copy about 50 voxels across, then its spheres refined, pruned
// and volume-matched on the grain's own grid (in a margin that holds the coarse fit's bulges). The
// selection and first refinement then see the grain as they do at 50 voxels; a cube's 20 spheres
// fitted directly lose 0.005 of Dice per doubling of the grid, but a coarse copy also caps the detail
// that many spheres can reach, so fit_spheres keeps whichever start fits better. Empty where the
// coarse copy is too thin to fit.
std::optional<SphereCluster> coarse_to_fine(const VoxelGrain& tight, double size, const ClusterOptions& o) {
  const int f = static_cast<int>(std::ceil(size / 50.0));
  SphereCluster coarse;
  try {
    coarse = fit_spheres(downsampled(tight, f), o);
  } catch (const InputError&) {
    return std::nullopt;
  }
  const int coarse_size = static_cast<int>(std::ceil(size / f));
  const VoxelGrain g = cropped(tight, (3 + (coarse_size + 19) / 20) * f + 1);
  BallCover cover(g);
  std::vector<Ball> balls;
  for (std::size_t i = 0; i < coarse.radii_m.size(); ++i) {
    Ball b;
    for (std::size_t k = 0; k < 3; ++k) b.c[k] = (coarse.centres_m[i][k] - g.origin_m[k]) / g.voxel_m;
    b.r = coarse.radii_m[i] / g.voxel_m;
    cover.add(b);
    balls.push_back(b);
  }
  polish(g, cover, balls, o, size);
  SphereCluster out;
  out.method = o.method;
  out.candidates = coarse.candidates;
  out.notes = coarse.notes;
  out.notes.push_back(fmt::format("fitted on a copy {} times coarser, then refined on the grain's grid", f));
  put_in_metres(g, balls, out);
  return out;
}

}  // namespace

SphereCluster fit_spheres(const VoxelGrain& grain_in, const ClusterOptions& o) {
  if (o.max_spheres < 1) throw InputError(fmt::format("the sphere budget must be at least 1 (got {})", o.max_spheres));
  if (!(o.min_radius_voxels > 0)) throw InputError(fmt::format("the minimum sphere radius must be positive (got {} voxels)", o.min_radius_voxels));
  if (o.target_dice < 0 || o.target_dice >= 1) throw InputError(fmt::format("the Dice target must lie in [0, 1) (got {})", o.target_dice));
  const auto t0 = std::chrono::steady_clock::now();
  // A margin that grows with the grain (3 voxels and a twentieth of its extent): refined spheres bulge
  // past the grain's faces to fill its corners, as far on a fine grid as on a coarse one.
  const VoxelGrain tight = cropped(grain_in, 0);
  const double size = std::max({tight.nx, tight.ny, tight.nz});  // the grain's extent [voxels]
  const VoxelGrain g = cropped(tight, 3 + static_cast<int>(std::ceil(size / 20.0)));
  SphereCluster out;
  out.method = o.method;
  // Coarse to fine as a second start for grains over 64 voxels across (see coarse_to_fine).
  std::optional<SphereCluster> coarse;
  if (size > 64 && o.target_dice <= 0 && o.refine && o.method != ClusterMethod::euclidean) coarse = coarse_to_fine(tight, size, o);
  const std::vector<float> dist = distance_of(g);
  const double deepest = *std::max_element(dist.begin(), dist.end()) - kInscribedMargin;
  std::vector<Ball> balls;
  bool target_missed = false;
  if (deepest < o.min_radius_voxels) {
    const long n = g.voxels();
    if (n > 27) {
      throw InputError(fmt::format("{}: the grain is at most {:.1f} voxels thick, below the smallest sphere allowed ({:.1f} voxels across): "
                                   "scan at a finer voxel or lower the minimum radius",
                                   g.source, 2 * deepest - 1, 2 * o.min_radius_voxels));
    }
    const MassProperties m = mass_properties(g);
    Ball b;
    for (int k = 0; k < 3; ++k) b.c[static_cast<std::size_t>(k)] = (m.centroid_m[static_cast<std::size_t>(k)] - g.origin_m[static_cast<std::size_t>(k)]) / g.voxel_m;
    b.r = std::cbrt(3.0 * static_cast<double>(n) / (4.0 * std::numbers::pi));
    balls.push_back(b);
    out.notes.push_back(fmt::format("a grain of {} voxels, thinner than the minimum radius: one sphere of its volume", n));
  } else {
    BallCover cover(g);
    if (o.method == ClusterMethod::euclidean) {
      balls = euclidean_baseline(g, dist, cover, o);
    } else {
      const std::vector<Ball> cand = o.method == ClusterMethod::greedy ? ridge_balls(g, dist, o.ridge_slope, o.min_radius_voxels)
                                                                       : inner_pole_balls(g, o.min_radius_voxels);
      out.candidates = static_cast<long>(cand.size());
      const std::vector<Ball> order = select_cover(cover, cand, o);
      // The first n balls of the cover's order, refined and pruned, and their overlap (row_overlap.h).
      auto finish = [&](std::size_t n, BallCover& c) {
        std::vector<Ball> b(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n));
        for (const Ball& x : b) c.add(x);
        polish(g, c, b, o, size);
        return b;
      };
      if (o.target_dice <= 0 || order.empty()) {
        BallCover c(g);
        balls = finish(order.size(), c);
      } else {
        // The fewest balls of the order whose refined cluster meets the target: doubling, then
        // bisection (the overlap grows with n but for refinement's noise). Checked after refinement,
        // on the independent overlap the quality reports.
        const RowTruth truth = row_truth(g);
        auto meets = [&](std::size_t n, std::vector<Ball>& b) {
          BallCover c(g);
          b = finish(n, c);
          return dice_of(g, truth, b) >= o.target_dice;
        };
        std::vector<Ball> best;
        std::size_t hi = 1, lo = 0;
        while (hi < order.size() && !meets(hi, best)) {
          lo = hi;
          hi = std::min(order.size(), 2 * hi);
        }
        if (hi == order.size() && !meets(hi, best)) {
          target_missed = true;
        } else {
          std::vector<Ball> trial;
          while (hi - lo > 1) {
            const std::size_t mid = (lo + hi) / 2;
            if (meets(mid, trial)) {
              hi = mid;
              best = trial;
            } else {
              lo = mid;
            }
          }
          out.notes.push_back(fmt::format("the Dice target {} was met with {} spheres (checked after refinement)", o.target_dice, best.size()));
        }
        balls = best;
      }
    }
    const bool target_met = o.target_dice > 0 && !target_missed;
    if (static_cast<int>(balls.size()) < o.max_spheres && !target_met && o.method != ClusterMethod::euclidean) {
      out.notes.push_back(fmt::format("{} of the {} spheres allowed: no further sphere covers anew {:.0f} % of its volume and a layer "
                                      "{:.2g} voxels thick over its cross-section",
                                      balls.size(), o.max_spheres, 100.0 * o.min_new_fraction, o.min_new_layer_voxels));
    }
    if (balls.empty()) {
      throw InputError(fmt::format("{}: no sphere of at least {} voxels covers enough of the grain to be kept (it is at most {:.1f} voxels "
                                   "thick): scan at a finer voxel",
                                   g.source, o.min_radius_voxels, 2 * deepest - 1));
    }
  }
  put_in_metres(g, balls, out);
  // The better of the two starts on the independent overlap the quality reports.
  if (coarse) {
    const RowTruth truth = row_truth(g);
    if (row_overlap(truth, coarse->centres_m, coarse->radii_m).dice() > row_overlap(truth, out.centres_m, out.radii_m).dice()) out = *coarse;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace pavetwin::reconstruct
