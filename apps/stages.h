// The pipeline's stages as functions over their options, shared by their subcommands and by
// `pavetwin run`, which calls them in order. Each returns the exit code (0) or throws InputError.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "imaging/slice_stack.h"
#include "imaging/void_profile.h"

namespace pavetwin::app {

struct SegmentArgs {
  std::string stack, out = "out/segment", voxel, glob, core = "cylinder", method = "otsu3", denoise = "none", drift = "none";
  std::string mask, envelope = "auto";
  std::optional<double> sentinel;
  std::vector<double> circle, thresholds;
  std::vector<int> raw_size, overlays;
  int raw_bits = 16, first = 0, last = -1, bins = 30, rings = 5, sectors = 4;
  double inset = 2.0, envelope_radius = 8.0, min_cover = 0.99;
  bool no_trim = false, otsu_only = false, uncertainty = false, binary = false;
  double max_memory_gib = 8.0;
  double seed_depth = 1.0;  // grains: the h-maxima depth [voxels]
  bool components = false;  // grains: connected components only
};
int run_segment(const SegmentArgs& a);
// The segmentation's outputs (profiles, summary.json, the band when asked, overlays) of a profile
// already computed with options `o` on `stack`; `a` names the folder and the settings' labels.
void write_segmentation(const SegmentArgs& a, const imaging::SliceStack& stack, const imaging::SegmentOptions& o, const imaging::VoidProfile& p);
int run_grains(const SegmentArgs& a);

struct PhantomArgs {
  std::string out = "out/phantom", voxel = "0.5 mm";
  std::string grains = "spheres";  // or "irregular": crushed and rounded grains (reconstruct/shapes.h)
  std::vector<int> size{200, 200, 60};
  int count = 600, bits = 8, subsamples = 3;
  double dmin_mm = 3.0, dmax_mm = 8.0, coat = 1.25, noise = 8.0, blur = 0.7, beam = 0.0, ring_gap_mm = 0.0;
  double drift = 0.0, full_scale = 0.0, grey_step = 1.0, surface_mm = 0.0, surface_amplitude_mm = 0.0;
  int hot_pixels = 0;
  unsigned long long seed = 1;
};
int run_phantom(const PhantomArgs& a);

struct SimulateOptions {
  std::string scene;
  std::string out;
  bool resume = false;
  bool new_time_step = false;  // with resume: continue a checkpoint of another time step at the scene's
  int threads = 0;
  long long max_steps = 0;
  std::string grains;  // a template library for the scene's sample (dem::SceneOverrides::sample_grains)
};
int run_simulate(const SimulateOptions& opt, const GlobalOptions& global);

struct CompareArgs {
  std::string lab, sim, out = "out/compare", voxel = "0.25 mm";
  int bins = 30;
};
int run_compare(const CompareArgs& a);

// `pavetwin reconstruct`: a label image to a template library, or a mesh / control shape to templates.
struct ReconstructArgs {
  std::string input, shape, spheres = "20", method = "greedy", size = "10 mm", out = "out/reconstruct";
  std::string mesh_units = "m";  // the unit of a mesh's coordinates
  double target_dice = 0, min_radius_voxels = 1.0;
  int voxels_across = 100, max_grains = 0;
  long min_voxels = 27;
  bool keep_cut = false, no_surfaces = false;
};
int run_reconstruct(const ReconstructArgs& a);

struct ReportArgs {
  std::string lab, sim, compare, out = "out/report.html", title = "pavetwin: lab against simulation";
  std::string lab_curve;          // optional CSV: gyration, height [mm] of the lab compaction
  std::string temperature_study;  // optional CSV: temperature [C], gyrations (bench/compaction)
  std::string reconstruct;         // optional: output folder of `pavetwin reconstruct` on the scan's grains
  std::string grains;              // optional: output folder of `pavetwin grains` on the scan (gradation.csv)
  std::vector<std::string> notes;  // extra lines for the settings section
};
int run_report(const ReportArgs& a);

}  // namespace pavetwin::app
