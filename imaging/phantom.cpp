// Phantom stacks.
#include "imaging/phantom.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace pavetwin::imaging {

PhantomTruth write_phantom(const std::vector<PhantomSphere>& spheres, const PhantomOptions& o,
                           const std::filesystem::path& folder) {
  if (o.width < 1 || o.height < 1 || o.depth < 1 || !(o.voxel_m > 0) || o.subsamples < 1) {
    throw InputError("phantom: the size, voxel and sub-samples must be positive");
  }
  if (o.bits != 8 && o.bits != 16) throw InputError("phantom: bits must be 8 or 16");
  for (const auto& s : spheres) {
    if (!(s.radius_m > 0) || !(s.core_m >= 0) || s.core_m > s.radius_m || !std::isfinite(s.x_m + s.y_m + s.z_m)) {
      throw InputError(fmt::format("phantom: sphere at ({}, {}, {}) m has radius {} and core {}: radii must be positive, the core "
                                   "within the coat, positions finite",
                                   s.x_m, s.y_m, s.z_m, s.radius_m, s.core_m));
    }
  }
  std::filesystem::create_directories(folder);
  const int ss = o.subsamples;
  const int W = o.width * ss, H = o.height * ss;
  const double h = o.voxel_m / ss;               // sub-sample size [m]
  const double cx = 0.5 * o.width * o.voxel_m, cy = 0.5 * o.height * o.voxel_m;  // specimen axis
  std::vector<std::uint8_t> phase(static_cast<std::size_t>(W) * H);  // 0 void, 1 mortar, 2 aggregate
  std::vector<const PhantomSphere*> order;
  for (const auto& s : spheres) order.push_back(&s);
  std::sort(order.begin(), order.end(), [](auto a, auto b) { return a->z_m - a->radius_m < b->z_m - b->radius_m; });
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, o.noise_grey);
  PhantomTruth truth;
  std::string csv = "slice,z_bottom [mm],z_top [mm],void_fraction\n";
  double tv = 0, tn = 0;
  const double R = o.core_radius_m;
  for (int k = 0; k < o.depth; ++k) {
    cv::Mat acc(o.height, o.width, CV_64F, cv::Scalar(0));
    long n_in = 0, n_void = 0;
    for (int sz = 0; sz < ss; ++sz) {
      const double z = (k * ss + sz + 0.5) * h;
      std::fill(phase.begin(), phase.end(), 0);
      for (const PhantomSphere* s : order) {
        if (s->z_m - s->radius_m > z) break;
        const double dz = z - s->z_m;
        if (std::abs(dz) >= s->radius_m) continue;
        const double rc = std::sqrt(s->radius_m * s->radius_m - dz * dz);
        const double ra2 = s->core_m * s->core_m - dz * dz;
        const int i0 = std::max(0, static_cast<int>((s->x_m - rc) / h)), i1 = std::min(W - 1, static_cast<int>((s->x_m + rc) / h));
        const int j0 = std::max(0, static_cast<int>((s->y_m - rc) / h)), j1 = std::min(H - 1, static_cast<int>((s->y_m + rc) / h));
        for (int j = j0; j <= j1; ++j) {
          const double dy = (j + 0.5) * h - s->y_m;
          for (int i = i0; i <= i1; ++i) {
            const double dx = (i + 0.5) * h - s->x_m;
            const double d2 = dx * dx + dy * dy;
            auto& p = phase[static_cast<std::size_t>(j) * W + i];
            if (s->shape) {
              const double l = std::sqrt(d2 + dz * dz);
              if (l > s->radius_m) continue;
              const double f = l > 0 ? s->shape(dx / l, dy / l, dz / l) : 1.0;
              if (l <= s->core_m * f) {
                p = 2;
              } else if (l <= s->radius_m * f && p == 0) {
                p = 1;
              }
            } else if (ra2 > 0 && d2 <= ra2) {
              p = 2;
            } else if (d2 <= rc * rc && p == 0) {
              p = 1;
            }
          }
        }
      }
      for (int j = 0; j < H; ++j) {
        const double y = (j + 0.5) * h - cy;
        for (int i = 0; i < W; ++i) {
          const double x = (i + 0.5) * h - cx;
          const double r = std::sqrt(x * x + y * y);
          const std::uint8_t p = phase[static_cast<std::size_t>(j) * W + i];
          double grey = o.void_grey;
          const double zs = o.surface_m + o.surface_amplitude_m * std::sin(2 * M_PI * (i + 0.5) * h / (0.5 * o.width * o.voxel_m)) *
                                              std::sin(2 * M_PI * (j + 0.5) * h / (0.5 * o.height * o.voxel_m));
          if (r <= R && (o.surface_m <= 0 || z <= zs)) {
            ++n_in;
            if (p == 0) ++n_void;
            grey = p == 0 ? o.void_grey : p == 1 ? o.mortar_grey : o.aggregate_grey;
          } else if (o.ring_gap_m > 0 && r >= R + o.ring_gap_m && r <= R + o.ring_gap_m + o.ring_thickness_m) {
            grey = o.ring_grey;
          }
          acc.at<double>(j / ss, i / ss) += grey;
        }
      }
    }
    acc /= static_cast<double>(ss * ss * ss);
    if (o.blur_px > 0) cv::GaussianBlur(acc, acc, cv::Size(0, 0), o.blur_px);
    const double top = o.bits == 8 ? 255.0 : 65535.0;
    const double scale = (o.full_scale > 0 ? o.full_scale : top) / 255.0;
    const double step = std::max(1.0, o.grey_step);
    cv::Mat out(o.height, o.width, o.bits == 8 ? CV_8U : CV_16U);
    for (int y = 0; y < o.height; ++y) {
      for (int x = 0; x < o.width; ++x) {
        const double rx = (x + 0.5) * o.voxel_m - cx, ry = (y + 0.5) * o.voxel_m - cy;
        const double cup = (1.0 + o.beam_hardening * (rx * rx + ry * ry) / (R * R)) *
                           (1.0 + o.vertical_drift * ((k + 0.5) / o.depth - 0.5));
        const double v = std::clamp(step * std::round((acc.at<double>(y, x) * cup + noise(rng)) * scale / step), 0.0, top);
        if (o.bits == 8) {
          out.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::lround(v));
        } else {
          out.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(std::lround(v));
        }
      }
    }
    std::uniform_int_distribution<int> px(0, o.width * o.height - 1);
    for (int i = 0; i < o.hot_pixels; ++i) {
      const int at = px(rng);
      if (o.bits == 8) {
        out.at<std::uint8_t>(at / o.width, at % o.width) = 255;
      } else {
        out.at<std::uint16_t>(at / o.width, at % o.width) = 65535;
      }
    }
    const auto file = folder / fmt::format("slice_{:04}.tif", k);
    if (!cv::imwrite(file.string(), out)) throw InputError(fmt::format("{}: cannot be written", file.string()));
    const double vf = n_in > 0 ? static_cast<double>(n_void) / static_cast<double>(n_in) : 0.0;
    truth.void_fraction.push_back(vf);
    tv += static_cast<double>(n_void);
    tn += static_cast<double>(n_in);
    csv += fmt::format("{},{:.4f},{:.4f},{:.6f}\n", k, k * o.voxel_m * 1e3, (k + 1) * o.voxel_m * 1e3, vf);
  }
  truth.total_void = tn > 0 ? tv / tn : 0.0;
  write_file_atomically(folder / "truth.csv", csv);
  return truth;
}

}  // namespace pavetwin::imaging
