// A template library from a scan: every labelled grain of a label image (`pavetwin grains`' labels.vti)
// reconstructed as a sphere cluster, one clump-template file per grain and an index (library.csv,
// library.json), plus ParaView files of the grain surfaces and clusters. Grains cut by the image's
// edge (their box touches it, or the imaging stage flagged them cut by the core's edge) and grains
// below `min_voxels` are left out unless asked for, and counted. Grains are fitted in parallel
// (OpenMP), each on one thread, with a progress line; Ctrl-C stops before anything is written.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "imaging/grains.h"
#include "reconstruct/cluster_quality.h"
#include "reconstruct/sphere_cluster.h"
#include "reconstruct/surface_mesh.h"
#include "reconstruct/template_file.h"

namespace pavetwin::reconstruct {

struct LibraryOptions {
  ClusterOptions cluster;
  std::vector<int> cut_labels;  // labels known to be cut (the imaging stage's core edge: grains.csv); added to the box test
  long min_voxels = 27;
  bool keep_cut = false;        // also grains cut by the image's edge
  bool surfaces = true;         // mesh each grain (surface deviation, ParaView surfaces)
  int max_grains = 0;           // 0: all; else the largest this many
  bool progress = true;         // a progress line with the time left (on a terminal)
};

// The grains of a label image of at least `min_voxels`, each cropped to its box with a margin; `cut`
// flags those touching the edge. `labelled` (optional) receives how many labels the image holds.
struct LabelledGrain {
  int label = 0;
  bool cut = false;
  long voxels = 0;
  VoxelGrain grain;
};
std::vector<LabelledGrain> grains_of_labels(const imaging::LabelImage& labels, long min_voxels, const std::string& source,
                                            long* labelled = nullptr);

// One grain's template: the fit and its quality, with the grain's own mass properties (from its voxels,
// or from the mesh it was voxelised from) and, when given, its surface for the surface deviation.
TemplateRecord reconstruct_grain(const VoxelGrain& grain, const std::string& name, const ClusterOptions& options, const MassProperties& mass,
                                 const TriangleMesh* surface);

struct LibrarySummary {
  std::vector<TemplateRecord> records;
  long grains_in_image = 0, left_small = 0, left_cut = 0, left_over_max = 0;
  double seconds = 0;
};
// Writes <out>/templates/<name>.json, library.csv, library.json, and for ParaView each grain's
// surface (<out>/surfaces/<name>.vtp) and cluster (<out>/clusters/<name>.vtp).
LibrarySummary build_library(const imaging::LabelImage& labels, const std::string& source, const LibraryOptions& options,
                             const std::filesystem::path& out);

}  // namespace pavetwin::reconstruct
