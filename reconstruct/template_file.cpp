// Clump-template JSON and the library index.
#include "reconstruct/template_file.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"

namespace pavetwin::reconstruct {

void write_clump_template(const TemplateRecord& t, const std::filesystem::path& file) {
  nlohmann::json j;
  j["format"] = "pavetwin-clump-template/1";
  j["name"] = t.name;
  j["source"] = t.source;
  j["volume_m3"] = t.grain.volume_m3;
  j["principal_inertia_per_density_m5"] = t.grain.principal_m5;
  // Body frame: x_body = A^T (x - centroid), A's columns the principal axes.
  nlohmann::json spheres = nlohmann::json::array();
  for (std::size_t i = 0; i < t.cluster.radii_m.size(); ++i) {
    Vec3d d;
    for (std::size_t k = 0; k < 3; ++k) d[k] = t.cluster.centres_m[i][k] - t.grain.centroid_m[k];
    Vec3d b{};
    for (std::size_t a = 0; a < 3; ++a) b[a] = t.grain.axes[a][0] * d[0] + t.grain.axes[a][1] * d[1] + t.grain.axes[a][2] * d[2];
    spheres.push_back({{"x_m", b[0]}, {"y_m", b[1]}, {"z_m", b[2]}, {"radius_m", t.cluster.radii_m[i]}});
  }
  j["spheres"] = spheres;
  j["grain"] = {{"centroid_m", t.grain.centroid_m},
                {"principal_axes", t.grain.axes},
                {"equivalent_diameter_m", t.grain.equivalent_diameter_m()},
                {"note", "the body frame's x, y, z are these axes (scan frame), its origin the centroid"}};
  j["method"] = method_name(t.cluster.method);
  j["notes"] = t.cluster.notes;
  const ClusterQuality& q = t.quality;
  j["quality"] = {{"spheres", q.spheres},
                  {"volume_ratio", q.volume_ratio},
                  {"dice", q.dice},
                  {"outside_fraction", q.outside_fraction},
                  {"mean_surface_deviation_per_diameter", q.mean_deviation},
                  {"max_surface_deviation_per_diameter", q.max_deviation},
                  {"principal_moment_error", q.moment_error},
                  {"fit_seconds", q.seconds}};
  write_file_atomically(file, j.dump(2) + "\n");
}

std::string library_csv_header() {
  return "template,source,method,spheres,volume [m^3],equivalent_diameter [m],volume_ratio,dice,outside_fraction,"
         "mean_surface_deviation_per_diameter,max_surface_deviation_per_diameter,principal_moment_error,fit_time [s]\n";
}

std::string library_csv_row(const TemplateRecord& t, const std::string& file_name) {
  const ClusterQuality& q = t.quality;
  return fmt::format("{},\"{}\",{},{},{:.6e},{:.6e},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.4f}\n", file_name, t.source,
                     method_name(t.cluster.method), q.spheres, t.grain.volume_m3, t.grain.equivalent_diameter_m(), q.volume_ratio, q.dice,
                     q.outside_fraction, q.mean_deviation, q.max_deviation, q.moment_error, q.seconds);
}

}  // namespace pavetwin::reconstruct
