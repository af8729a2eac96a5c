// Mesh input and checks, voxelisation and surface distances with CGAL (Surface_mesh, polygon-mesh
// processing, AABB trees); the one translation unit of CGAL's mesh code.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <fmt/format.h>

#include "common/errors.h"
#include "reconstruct/row_overlap.h"
#include "reconstruct/surface_mesh.h"

namespace pavetwin::reconstruct {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Mesh to_cgal(const TriangleMesh& m) {
  Mesh sm;
  std::vector<Mesh::Vertex_index> v;
  v.reserve(m.vertices_m.size());
  for (const auto& p : m.vertices_m) v.push_back(sm.add_vertex(Point(p[0], p[1], p[2])));
  for (const auto& t : m.triangles) sm.add_face(v[t[0]], v[t[1]], v[t[2]]);
  return sm;
}

}  // namespace

TriangleMesh read_mesh(const std::filesystem::path& file) {
  const std::string name = file.string();
  if (!std::filesystem::exists(file)) throw InputError(fmt::format("{}: no such mesh file", name));
  if (std::filesystem::file_size(file) == 0) throw InputError(fmt::format("{}: the mesh file is empty", name));
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  if (!CGAL::IO::read_polygon_soup(name, points, polygons) || points.empty() || polygons.empty()) {
    throw InputError(fmt::format("{}: not a readable surface (STL, OBJ, OFF or PLY with at least one face)", name));
  }
  TriangleMesh out;
  out.source = name;
  const std::size_t n_points = points.size();
  PMP::repair_polygon_soup(points, polygons);
  if (points.size() != n_points) out.notes.push_back(fmt::format("{} duplicate or unused points merged", n_points - points.size()));
  if (!PMP::orient_polygon_soup(points, polygons)) {
    throw InputError(fmt::format("{}: the surface is not manifold (an edge or vertex is shared by more than one sheet): repair it, "
                                 "e.g. in MeshLab (Filters > Cleaning and Repairing)", name));
  }
  Mesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  if (!CGAL::is_triangle_mesh(sm)) PMP::triangulate_faces(sm);
  long border = 0;
  for (auto h : sm.halfedges())
    if (sm.is_border(h)) ++border;
  if (border > 0) {
    throw InputError(fmt::format("{}: the surface is open ({} border edges): close its holes (MeshLab: Close Holes; CGAL: "
                                 "triangulate_hole) or export the grain as a watertight solid", name, border));
  }
  if (PMP::does_self_intersect(sm)) {
    throw InputError(fmt::format("{}: the surface intersects itself: remesh it or remove the self-intersections before reconstruction", name));
  }
  if (!PMP::is_outward_oriented(sm)) {
    PMP::reverse_face_orientations(sm);
    out.notes.push_back("faces turned outward");
  }
  std::vector<std::uint32_t> index(sm.number_of_vertices());
  for (auto v : sm.vertices()) {
    index[v.idx()] = static_cast<std::uint32_t>(out.vertices_m.size());
    const Point& p = sm.point(v);
    out.vertices_m.push_back({p.x(), p.y(), p.z()});
  }
  for (auto f : sm.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[static_cast<std::size_t>(k++)] = index[v.idx()];
    out.triangles.push_back(t);
  }
  return out;
}

VoxelGrain voxelize_mesh(const TriangleMesh& m, int voxels_across, int margin) {
  if (voxels_across < 2) throw InputError(fmt::format("{}: voxels across must be at least 2 (got {})", m.source, voxels_across));
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& p : m.vertices_m)
    for (std::size_t k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(extent > 0)) throw InputError(fmt::format("{}: the surface has no extent", m.source));
  const double h = extent / voxels_across;
  VoxelGrain g;
  g.voxel_m = h;
  g.source = m.source;
  int n[3];
  for (std::size_t k = 0; k < 3; ++k) {
    n[k] = static_cast<int>(std::ceil((hi[k] - lo[k]) / h)) + 1 + 2 * margin;
    g.origin_m[k] = 0.5 * (lo[k] + hi[k]) - 0.5 * (n[k] - 1) * h;
  }
  g.nx = n[0];
  g.ny = n[1];
  g.nz = n[2];
  g.mask.assign(static_cast<std::size_t>(g.nx) * g.ny * g.nz, 0);
  const Mesh sm = to_cgal(m);
  const Tree tree(faces(sm).first, faces(sm).second, sm);
  // Each row along x: crossings of the line with the surface, filled between pairs. The row is moved by
  // a tiny irrational fraction of a voxel so that it does not graze edges and vertices.
  const double jitter_y = 1.234567e-4 * h, jitter_z = 2.345678e-4 * h;
  using Segment = Kernel::Segment_3;
  std::vector<Tree::Intersection_and_primitive_id<Segment>::Type> hits;
  std::vector<double> xs;
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y) {
      const double py = g.origin_m[1] + y * h + jitter_y, pz = g.origin_m[2] + z * h + jitter_z;
      const Segment s(Point(g.origin_m[0] - h, py, pz), Point(g.origin_m[0] + g.nx * h, py, pz));
      hits.clear();
      tree.all_intersections(s, std::back_inserter(hits));
      xs.clear();
      for (const auto& hit : hits)
        if (const Point* p = boost::get<Point>(&hit.first)) xs.push_back(p->x());
      std::sort(xs.begin(), xs.end());
      for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
        const int x0 = std::max(0, static_cast<int>(std::ceil((xs[k] - g.origin_m[0]) / h)));
        const int x1 = std::min(g.nx - 1, static_cast<int>(std::floor((xs[k + 1] - g.origin_m[0]) / h)));
        for (int x = x0; x <= x1; ++x) g.mask[g.index(x, y, z)] = 1;
      }
    }
  if (g.voxels() == 0) {
    // A thin grain: its thickness is about 2 V / A (a plate's thickness, a needle's radius); three
    // voxels across that make it a grain the fit can use.
    double area = 0.0;
    for (const auto& t : m.triangles) {
      const Vec3d& a = m.vertices_m[t[0]];
      const Vec3d& b = m.vertices_m[t[1]];
      const Vec3d& c = m.vertices_m[t[2]];
      const Vec3d u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      area += 0.5 * std::sqrt(std::pow(u[1] * v[2] - u[2] * v[1], 2) + std::pow(u[2] * v[0] - u[0] * v[2], 2) + std::pow(u[0] * v[1] - u[1] * v[0], 2));
    }
    const double thickness = 2.0 * std::abs(signed_volume_m3(m)) / area;
    const int needed = static_cast<int>(std::ceil(3.0 * extent / thickness));
    throw InputError(fmt::format("{}: no voxel centre lies inside the surface at {} voxels across (a voxel of {:.3g} mm against a grain "
                                 "about {:.3g} mm thick, 2 V / A): use --voxels-across {} or more",
                                 m.source, voxels_across, h * 1e3, thickness * 1e3, needed));
  }
  return g;
}

SurfaceDeviation surface_deviation(const TriangleMesh& grain, const std::vector<Vec3d>& centres, const std::vector<double>& radii) {
  const Mesh sm = to_cgal(grain);
  Tree tree(faces(sm).first, faces(sm).second, sm);
  tree.accelerate_distance_queries();
  auto inside_other = [&](const Vec3d& p, std::size_t skip) {
    for (std::size_t j = 0; j < centres.size(); ++j) {
      if (j == skip) continue;
      const double dx = p[0] - centres[j][0], dy = p[1] - centres[j][1], dz = p[2] - centres[j][2];
      if (dx * dx + dy * dy + dz * dz < radii[j] * radii[j]) return true;
    }
    return false;
  };
  // Samples on the exposed part of each sphere: a Fibonacci lattice, about 20 000 points over the
  // cluster in proportion to each sphere's area.
  double area = 0;
  for (double r : radii) area += r * r;
  double sum = 0, worst = 0;
  long n = 0;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const int k = std::max(12, static_cast<int>(20000.0 * radii[i] * radii[i] / area));
    for (int s = 0; s < k; ++s) {
      const double zc = 1.0 - 2.0 * (s + 0.5) / k, rho = std::sqrt(1.0 - zc * zc), phi = golden * s;
      const Vec3d p{centres[i][0] + radii[i] * rho * std::cos(phi), centres[i][1] + radii[i] * rho * std::sin(phi), centres[i][2] + radii[i] * zc};
      if (inside_other(p, i)) continue;
      const double d = std::sqrt(tree.squared_distance(Point(p[0], p[1], p[2])));
      sum += d;
      worst = std::max(worst, d);
      ++n;
    }
  }
  const double mean_cluster_to_grain = n ? sum / n : 0.0;
  // The grain's vertices to the union's boundary: |min_i (|p - c_i| - r_i)| (exact outside the union).
  double sum_g = 0;
  for (const auto& p : grain.vertices_m) {
    double d = 1e300;
    for (std::size_t j = 0; j < centres.size(); ++j) {
      const double dx = p[0] - centres[j][0], dy = p[1] - centres[j][1], dz = p[2] - centres[j][2];
      d = std::min(d, std::sqrt(dx * dx + dy * dy + dz * dz) - radii[j]);
    }
    sum_g += std::abs(d);
    worst = std::max(worst, std::abs(d));
  }
  const double mean_grain_to_cluster = grain.vertices_m.empty() ? 0.0 : sum_g / static_cast<double>(grain.vertices_m.size());
  return {0.5 * (mean_cluster_to_grain + mean_grain_to_cluster), worst};
}

RowTruth row_truth(const TriangleMesh& m, double spacing) {
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& p : m.vertices_m)
    for (std::size_t k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  RowTruth t;
  t.spacing_m = spacing;
  // An offset of an irrational share of the spacing: the rows meet neither voxel centres nor edges.
  t.y0_m = lo[1] + 0.3819660 * spacing;
  t.z0_m = lo[2] + 0.2360680 * spacing;
  t.ny = static_cast<int>(std::ceil((hi[1] - t.y0_m) / spacing)) + 1;
  t.nz = static_cast<int>(std::ceil((hi[2] - t.z0_m) / spacing)) + 1;
  t.spans.resize(static_cast<std::size_t>(t.ny) * t.nz);
  const Mesh sm = to_cgal(m);
  const Tree tree(faces(sm).first, faces(sm).second, sm);
  using Segment = Kernel::Segment_3;
  std::vector<Tree::Intersection_and_primitive_id<Segment>::Type> hits;
  std::vector<double> xs;
  for (int iz = 0; iz < t.nz; ++iz)
    for (int iy = 0; iy < t.ny; ++iy) {
      const double y = t.y0_m + iy * spacing, z = t.z0_m + iz * spacing;
      hits.clear();
      tree.all_intersections(Segment(Point(lo[0] - spacing, y, z), Point(hi[0] + spacing, y, z)), std::back_inserter(hits));
      xs.clear();
      for (const auto& hit : hits)
        if (const Point* p = boost::get<Point>(&hit.first)) xs.push_back(p->x());
      std::sort(xs.begin(), xs.end());
      auto& row = t.spans[static_cast<std::size_t>(iz) * t.ny + iy];
      for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
        row.push_back({xs[k], xs[k + 1]});
        t.grain_m3 += spacing * spacing * (xs[k + 1] - xs[k]);
      }
    }
  return t;
}

}  // namespace pavetwin::reconstruct
