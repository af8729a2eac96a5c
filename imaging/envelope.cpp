// Outer air by a rolling ball (distance transforms from grains.h).
#include "imaging/envelope.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/errors.h"
#include "imaging/grains.h"

namespace pavetwin::imaging {

Envelope outer_air(const std::vector<std::uint8_t>& phase, int nx, int ny, int nz, const EnvelopeOptions& o) {
  Envelope e;
  const std::size_t plane = static_cast<std::size_t>(nx) * ny, n = plane * nz;
  auto at = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * ny + y) * nx + x; };
  auto in_section = [&](int x, int y, int z) { return phase[at(x, y, z)] != 255; };
  // On the lateral rim: in the section with a 4-neighbour outside it or beyond the frame.
  auto on_rim = [&](int x, int y, int z) {
    if (x == 0 || y == 0 || x == nx - 1 || y == ny - 1) return true;
    return !in_section(x - 1, y, z) || !in_section(x + 1, y, z) || !in_section(x, y - 1, z) || !in_section(x, y + 1, z);
  };
  // The faces' void shares; the rim is judged slice by slice (a free surface opens it only above).
  std::array<double, 3> voids{}, all{};
  std::vector<std::uint8_t> rim_open(static_cast<std::size_t>(nz), 0);
  for (int z = 0; z < nz; ++z) {
    double rim_void = 0, rim_all = 0;
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        if (!in_section(x, y, z)) continue;
        const double v = phase[at(x, y, z)] == 0 ? 1.0 : 0.0;
        if (z == 0) voids[0] += v, all[0] += 1;
        if (z == nz - 1) voids[1] += v, all[1] += 1;
        if (on_rim(x, y, z)) rim_void += v, rim_all += 1;
      }
    }
    rim_open[static_cast<std::size_t>(z)] = o.force_open || (rim_all > 0 && rim_void >= o.open_fraction * rim_all);
    voids[2] += rim_void;
    all[2] += rim_all;
  }
  e.face_void[0] = all[0] > 0 ? voids[0] / all[0] : 0.0;
  e.face_void[1] = all[1] > 0 ? voids[1] / all[1] : 0.0;
  e.face_void[2] = all[2] > 0 ? voids[2] / all[2] : 0.0;
  e.open[0] = o.force_open || e.face_void[0] >= o.open_fraction;
  e.open[1] = o.force_open || e.face_void[1] >= o.open_fraction;
  e.open[2] = std::any_of(rim_open.begin(), rim_open.end(), [](std::uint8_t b) { return b != 0; });
  if (!e.open[0] && !e.open[1] && !e.open[2]) return e;
  // Air: the void, the outside of the section when the rim is open, and beyond each open face a
  // layer of air as thick as the ball (the air goes on there): balls centred outside the frame roll
  // into the gaps and hollows of the specimen's surface.
  const int pad = static_cast<int>(std::ceil(o.radius_px)) + 1;
  const int px0 = e.open[2] ? pad : 0, pz0 = e.open[0] ? pad : 0;
  const int NX = nx + 2 * px0, NY = ny + 2 * px0, NZ = nz + pz0 + (e.open[1] ? pad : 0);
  const std::size_t N = static_cast<std::size_t>(NX) * NY * NZ;
  // air, beyond, centre, not_kept (1 byte each), labels (4), a distance transform (4): 12 a voxel.
  if (N * 12 > o.max_bytes) {
    throw InputError(fmt::format("{}: finding the outer air in 3D needs {:.2f} GiB, above the limit of {:.2f} GiB; crop the stack, raise "
                                 "--max-memory or give --envelope off",
                                 o.name, N * 12 / 1073741824.0, o.max_bytes / 1073741824.0));
  }
  auto padded = [&](int x, int y, int z) { return (static_cast<std::size_t>(z + pz0) * NY + (y + px0)) * NX + (x + px0); };
  // beyond: outside the volume or the section, where air is taken to go on; a slice whose rim is
  // closed has none at its sides (its lateral padding is a wall).
  std::vector<std::uint8_t> air(N, 1), beyond(N, 1);
  for (int z = 0; z < nz; ++z) {
    const bool open = rim_open[static_cast<std::size_t>(z)] != 0;
    for (int y = -px0; y < ny + px0; ++y) {
      for (int x = -px0; x < nx + px0; ++x) {
        const std::size_t i = padded(x, y, z);
        if (x < 0 || y < 0 || x >= nx || y >= ny) {
          air[i] = beyond[i] = open;
          continue;
        }
        const std::uint8_t ph = phase[at(x, y, z)];
        air[i] = ph == 0 || (ph == 255 && open);
        beyond[i] = ph == 255 && open;
      }
    }
  }
  const float r2 = static_cast<float>(o.radius_px * o.radius_px);
  std::vector<std::uint8_t> centre(N);
  {
    const BigVector<float> d = squared_distance_3d(air, NX, NY, NZ);
    for (std::size_t i = 0; i < N; ++i) centre[i] = air[i] && d[i] > r2;
  }
  BigVector<std::int32_t> labels(N);
  const std::int32_t count = connected_components(centre, NX, NY, NZ, labels);
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(count) + 1, 0);
  for (std::size_t i = 0; i < N; ++i) {
    if (labels[i] && beyond[i]) keep[static_cast<std::size_t>(labels[i])] = 1;
  }
  std::vector<std::uint8_t> not_kept(N);
  for (std::size_t i = 0; i < N; ++i) not_kept[i] = !(labels[i] && keep[static_cast<std::size_t>(labels[i])]);
  BigVector<std::int32_t>().swap(labels);
  const BigVector<float> d = squared_distance_3d(not_kept, NX, NY, NZ);
  e.outside.assign(n, 0);
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const std::size_t i = at(x, y, z);
        if (phase[i] == 0 && d[padded(x, y, z)] <= r2) {
          e.outside[i] = 1;
          ++e.outside_voxels;
        }
      }
    }
  }
  if (e.outside_voxels == 0) e.outside.clear();
  return e;
}

}  // namespace pavetwin::imaging
