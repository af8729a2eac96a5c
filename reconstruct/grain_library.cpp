// Template libraries from label images.
#include "reconstruct/grain_library.h"

#include <algorithm>
#include <chrono>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/cancel.h"
#include "common/errors.h"
#include "common/progress.h"
#include "reconstruct/surface_mesh.h"

namespace pavetwin::reconstruct {

std::vector<LabelledGrain> grains_of_labels(const imaging::LabelImage& im, long min_voxels, const std::string& source, long* labelled) {
  struct Box {
    int lo[3] = {1 << 30, 1 << 30, 1 << 30}, hi[3] = {-1, -1, -1};
    long voxels = 0;
  };
  std::map<int, Box> boxes;
  for (int z = 0; z < im.nz; ++z)
    for (int y = 0; y < im.ny; ++y)
      for (int x = 0; x < im.nx; ++x) {
        const int l = im.labels[(static_cast<std::size_t>(z) * im.ny + y) * im.nx + x];
        if (l <= 0) continue;
        Box& b = boxes[l];
        const int p[3] = {x, y, z};
        for (int k = 0; k < 3; ++k) {
          b.lo[k] = std::min(b.lo[k], p[k]);
          b.hi[k] = std::max(b.hi[k], p[k]);
        }
        ++b.voxels;
      }
  if (labelled) *labelled = static_cast<long>(boxes.size());
  std::vector<LabelledGrain> out;
  constexpr int margin = 3;
  for (const auto& [label, b] : boxes) {
    if (b.voxels < min_voxels) continue;
    LabelledGrain lg;
    lg.label = label;
    lg.voxels = b.voxels;
    lg.cut = b.lo[0] == 0 || b.lo[1] == 0 || b.lo[2] == 0 || b.hi[0] == im.nx - 1 || b.hi[1] == im.ny - 1 || b.hi[2] == im.nz - 1;
    VoxelGrain& g = lg.grain;
    g.nx = b.hi[0] - b.lo[0] + 1 + 2 * margin;
    g.ny = b.hi[1] - b.lo[1] + 1 + 2 * margin;
    g.nz = b.hi[2] - b.lo[2] + 1 + 2 * margin;
    g.voxel_m = im.voxel_m;
    g.source = fmt::format("{} label {}", source, label);
    for (int k = 0; k < 3; ++k) g.origin_m[static_cast<std::size_t>(k)] = im.origin_m[static_cast<std::size_t>(k)] + (b.lo[k] - margin) * im.voxel_m;
    g.mask.assign(static_cast<std::size_t>(g.nx) * g.ny * g.nz, 0);
    for (int z = b.lo[2]; z <= b.hi[2]; ++z)
      for (int y = b.lo[1]; y <= b.hi[1]; ++y)
        for (int x = b.lo[0]; x <= b.hi[0]; ++x)
          if (im.labels[(static_cast<std::size_t>(z) * im.ny + y) * im.nx + x] == label) {
            g.mask[g.index(x - b.lo[0] + margin, y - b.lo[1] + margin, z - b.lo[2] + margin)] = 1;
          }
    out.push_back(std::move(lg));
  }
  return out;
}

TemplateRecord reconstruct_grain(const VoxelGrain& grain, const std::string& name, const ClusterOptions& options, const MassProperties& mass,
                                 const TriangleMesh* surface) {
  TemplateRecord t;
  t.name = name;
  t.source = grain.source;
  t.grain = mass;
  t.cluster = fit_spheres(grain, options);
  t.quality = measure_quality(grain, mass, t.cluster, surface);
  return t;
}

LibrarySummary build_library(const imaging::LabelImage& labels, const std::string& source, const LibraryOptions& o, const std::filesystem::path& out) {
  const auto t0 = std::chrono::steady_clock::now();
  LibrarySummary s;
  std::vector<LabelledGrain> all = grains_of_labels(labels, o.min_voxels, source, &s.grains_in_image);
  s.left_small = s.grains_in_image - static_cast<long>(all.size());
  std::vector<int> cut_labels = o.cut_labels;
  std::sort(cut_labels.begin(), cut_labels.end());
  std::vector<LabelledGrain> kept;
  for (auto& g : all) {
    if (std::binary_search(cut_labels.begin(), cut_labels.end(), g.label)) g.cut = true;
    if (g.cut && !o.keep_cut) ++s.left_cut;
    else kept.push_back(std::move(g));
  }
  if (o.max_grains > 0 && static_cast<int>(kept.size()) > o.max_grains) {
    std::stable_sort(kept.begin(), kept.end(), [](const LabelledGrain& a, const LabelledGrain& b) { return a.voxels > b.voxels; });
    s.left_over_max = static_cast<long>(kept.size()) - o.max_grains;
    kept.resize(static_cast<std::size_t>(o.max_grains));
  }
  if (kept.empty()) {
    throw InputError(fmt::format("{}: no grain to reconstruct ({} labelled; {} below {} voxels, {} cut by the edge: pass --keep-cut or lower --min-voxels)",
                                 source, s.grains_in_image, s.left_small, o.min_voxels, s.left_cut));
  }
  s.records.resize(kept.size());
  std::vector<std::string> errors(kept.size());
  std::vector<TriangleMesh> surfaces(o.surfaces ? kept.size() : 0);
  Progress bar("reconstruct", static_cast<double>(kept.size()), "grains", o.progress);
  std::size_t done = 0;
#pragma omp parallel for schedule(dynamic)
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (cancel_requested()) continue;
    try {
      if (o.surfaces) {
        // VTK's pipeline objects are made and run one at a time.
#pragma omp critical(pavetwin_vtk)
        surfaces[i] = mesh_of_grain(kept[i].grain);
      }
      s.records[i] = reconstruct_grain(kept[i].grain, fmt::format("grain_{:05d}", kept[i].label), o.cluster, mass_properties(kept[i].grain),
                                       o.surfaces ? &surfaces[i] : nullptr);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
#pragma omp critical(pavetwin_library_progress)
    bar.update(static_cast<double>(++done));
  }
  bar.finish();
  for (const auto& e : errors)
    if (!e.empty()) throw InputError(e);
  if (cancel_requested()) {
    // Nothing half-made is written: the library's files appear only complete.
    throw Cancelled(fmt::format("the library of {} was stopped after {} of {} grains; nothing was written to {}", source, done, kept.size(),
                                out.string()));
  }
  std::filesystem::create_directories(out / "templates");
  std::string csv = library_csv_header();
  nlohmann::json index = nlohmann::json::array();
  for (std::size_t i = 0; i < s.records.size(); ++i) {
    const TemplateRecord& r = s.records[i];
    const std::string file = "templates/" + r.name + ".json";
    write_clump_template(r, out / file);
    csv += library_csv_row(r, file);
    index.push_back(file);
    write_spheres_vtp(r.cluster.centres_m, r.cluster.radii_m, out / "clusters" / (r.name + ".vtp"));
    if (o.surfaces) write_mesh_vtp(surfaces[i], out / "surfaces" / (r.name + ".vtp"));
  }
  write_file_atomically(out / "library.csv", csv);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json j;
  j["format"] = "pavetwin-clump-library/1";
  j["source"] = source;
  j["method"] = method_name(o.cluster.method);
  j["max_spheres"] = o.cluster.max_spheres;
  j["target_dice"] = o.cluster.target_dice;
  j["min_radius_voxels"] = o.cluster.min_radius_voxels;
  j["templates"] = index;
  j["grains_in_image"] = s.grains_in_image;
  j["left_out"] = {{"below_min_voxels", s.left_small}, {"cut_by_edge", s.left_cut}, {"over_max_grains", s.left_over_max}};
  j["seconds"] = s.seconds;
  write_file_atomically(out / "library.json", j.dump(2) + "\n");
  return s;
}

}  // namespace pavetwin::reconstruct
