// Exact mass properties of a closed triangle mesh: each triangle with the origin is a signed
// tetrahedron; its volume a.(b x c)/6, its first moment V (a + b + c)/4 and its second moment
// V/20 (a a' + b b' + c c' + s s') with s = a + b + c (the canonical tetrahedron's covariance).
#include <fmt/format.h>

#include "common/errors.h"
#include "reconstruct/surface_mesh.h"

namespace pavetwin::reconstruct {
namespace {

// The signed volume of the tetrahedron of the origin and a, b, c: a.(b x c)/6.
double tetra_volume(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
}

}  // namespace

double signed_volume_m3(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += tetra_volume(m.vertices_m[t[0]], m.vertices_m[t[1]], m.vertices_m[t[2]]);
  return v;
}

MassProperties mesh_mass_properties(const TriangleMesh& m) {
  double vol = 0;
  Vec3d first{};
  std::array<double, 9> second{};
  // About a vertex of the mesh (not the frame's origin), so far-off meshes keep their precision.
  const Vec3d o = m.vertices_m.empty() ? Vec3d{} : m.vertices_m.front();
  for (const auto& t : m.triangles) {
    Vec3d p[3];
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) p[k][static_cast<std::size_t>(d)] = m.vertices_m[t[static_cast<std::size_t>(k)]][static_cast<std::size_t>(d)] - o[static_cast<std::size_t>(d)];
    const Vec3d& a = p[0];
    const Vec3d& b = p[1];
    const Vec3d& c = p[2];
    const double v = tetra_volume(a, b, c);
    vol += v;
    const Vec3d s{a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]};
    for (std::size_t i = 0; i < 3; ++i) {
      first[i] += v * s[i] / 4.0;
      for (std::size_t j = 0; j < 3; ++j) second[3 * i + j] += v / 20.0 * (a[i] * a[j] + b[i] * b[j] + c[i] * c[j] + s[i] * s[j]);
    }
  }
  if (!(vol > 0)) throw InputError(fmt::format("{}: the surface encloses no volume ({:.3g} m^3): is it inside out or flat?", m.source, vol));
  Vec3d g{}, centroid{};
  for (std::size_t i = 0; i < 3; ++i) {
    g[i] = first[i] / vol;
    centroid[i] = o[i] + g[i];
  }
  std::array<double, 9> cov{};  // about the centroid
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) cov[3 * i + j] = second[3 * i + j] - vol * g[i] * g[j];
  return mass_properties_from_moments(vol, centroid, cov);
}

}  // namespace pavetwin::reconstruct
