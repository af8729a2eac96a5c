// Clump-template files from reconstructed grains: the format dem/ reads ("pavetwin-clump-template/1",
// docs/formats.md), with the spheres in the grain's body frame (its centroid at the origin, its
// principal axes as x, y, z), the grain's own volume and principal moments, and the method and
// quality of the fit; and the library index of a scan's templates (library.csv, one row per grain).
#pragma once

#include <filesystem>
#include <string>

#include "reconstruct/cluster_quality.h"
#include "reconstruct/sphere_cluster.h"
#include "reconstruct/voxel_grain.h"

namespace pavetwin::reconstruct {

struct TemplateRecord {
  std::string name;
  std::string source;          // the grain: scan label, mesh file or shape
  MassProperties grain;        // from the grain itself
  SphereCluster cluster;       // in the scan's frame
  ClusterQuality quality;
};

// Writes the template (JSON) atomically.
void write_clump_template(const TemplateRecord& t, const std::filesystem::path& file);

// The header and one row of library.csv.
std::string library_csv_header();
std::string library_csv_row(const TemplateRecord& t, const std::string& file_name);

}  // namespace pavetwin::reconstruct
