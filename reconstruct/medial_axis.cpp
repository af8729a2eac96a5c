// Inner Voronoi poles with CGAL's Delaunay triangulation (one translation unit for CGAL's triangulations).
#include "reconstruct/medial_axis.h"

#include <cmath>
#include <set>
#include <tuple>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

namespace pavetwin::reconstruct {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::size_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_3<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;

}  // namespace

std::vector<Vec3d> boundary_face_centres(const VoxelGrain& g) {
  std::vector<Vec3d> pts;
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        if (!g.mask[g.index(x, y, z)]) continue;
        const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& s : d)
          if (!g.inside(x + s[0], y + s[1], z + s[2])) pts.push_back({x + 0.5 * s[0], y + 0.5 * s[1], z + 0.5 * s[2]});
      }
  return pts;
}

std::vector<Ball> inner_pole_balls(const VoxelGrain& g, double min_radius) {
  std::vector<Vec3d> samples = boundary_face_centres(g);
  // Half of the faces (a checkerboard of their doubled coordinates) keep the poles of every ball
  // wider than a voxel or two, at half the triangulation's cost.
  std::erase_if(samples, [](const Vec3d& p) { return (std::lround(2 * p[0]) + std::lround(2 * p[1]) + std::lround(2 * p[2])) % 4 >= 2; });
  std::vector<std::pair<Kernel::Point_3, std::size_t>> pts;
  pts.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) pts.push_back({Kernel::Point_3(samples[i][0], samples[i][1], samples[i][2]), i});
  const Delaunay dt(pts.begin(), pts.end());
  // Each sample's inner pole: the circumcentre in the grain farthest from it over its incident cells,
  // which is the incident cell with the largest circumradius whose centre is inside.
  std::vector<double> best_r2(samples.size(), 0.0);
  std::vector<Vec3d> best_c(samples.size());
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    const Kernel::Point_3 cc = CGAL::circumcenter(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point());
    const int x = static_cast<int>(std::lround(cc.x())), y = static_cast<int>(std::lround(cc.y())), z = static_cast<int>(std::lround(cc.z()));
    if (!g.inside(x, y, z)) continue;
    const double r2 = CGAL::squared_distance(cc, c->vertex(0)->point());
    for (int k = 0; k < 4; ++k) {
      const std::size_t v = c->vertex(k)->info();
      if (r2 > best_r2[v]) {
        best_r2[v] = r2;
        best_c[v] = {cc.x(), cc.y(), cc.z()};
      }
    }
  }
  std::set<std::tuple<long, long, long, long>> seen;
  std::vector<Ball> out;
  for (std::size_t v = 0; v < samples.size(); ++v) {
    const double r = std::sqrt(best_r2[v]);
    if (r < min_radius) continue;
    const auto key = std::make_tuple(std::lround(4 * best_c[v][0]), std::lround(4 * best_c[v][1]), std::lround(4 * best_c[v][2]), std::lround(4 * r));
    if (!seen.insert(key).second) continue;
    out.push_back({best_c[v], r});
  }
  return out;
}

}  // namespace pavetwin::reconstruct
