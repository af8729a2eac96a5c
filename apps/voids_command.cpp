// `pavetwin voids`: the air void of a particle snapshot (a .vtp of `simulate`, or its
// particles_final.csv) in a box, per slice (bottom up) and sector (across y), over the whole box and
// below the packing's surface (dem/packing_voids.h). The roller measures its mat this way after each
// pass; this command measures any snapshot afterwards, with any box, slicing and voxel.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "common/atomic_file.h"
#include "common/csv_table.h"
#include "common/errors.h"
#include "common/units.h"
#include "dem/packing_voids.h"
#include "dem/vtk_output.h"

namespace pavetwin::app {
namespace {

namespace dims = units::dims;

struct VoidsOptions {
  std::string snapshot;
  std::string min, max;
  int slices = 10;
  std::vector<std::string> sectors{"all"};
  std::string voxel = "1 mm";
  std::string out;
};

// "X, Y, Z" with a unit on each ("-300 mm, -200 mm, 0 mm").
dem::Vec3 corner(const std::string& text, const char* option) {
  std::vector<double> v;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    try {
      v.push_back(units::parse_quantity(std::string_view(text).substr(start, comma - start), dims::length));
    } catch (const InputError& e) {
      throw InputError(fmt::format("voids: {} '{}': {} (write three lengths, e.g. \"-300 mm, -200 mm, 0 mm\")", option, text, e.what()));
    }
    start = comma + 1;
  }
  if (v.size() != 3) throw InputError(fmt::format("voids: {} '{}' needs 3 lengths x, y, z separated by commas", option, text));
  return {v[0], v[1], v[2]};
}

dem::Particles read_snapshot(const std::filesystem::path& file) {
  if (file.extension() == ".vtp") return dem::read_particles_vtp(file);
  if (file.extension() != ".csv") {
    throw InputError(fmt::format("{}: a snapshot is a .vtp (particles_NNNNN.vtp) or a particles .csv (particles_final.csv)", file.string()));
  }
  const CsvTable t = CsvTable::load(file);
  for (const char* c : {"x", "y", "z", "radius"}) {
    if (!t.has_column(c)) throw InputError(fmt::format("{}: no column '{}' (needs x, y, z and radius with their units)", file.string(), c));
  }
  dem::Particles p;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const dem::Vec3 c(t.number(i, "x", dims::length), t.number(i, "y", dims::length), t.number(i, "z", dims::length));
    const double r = t.number(i, "radius", dims::length);
    if (!c.allFinite() || !(r > 0.0) || !std::isfinite(r)) {
      throw InputError(fmt::format("{}: centres must be finite and radii positive", t.where(i)));
    }
    p.add(c, r, 1.0, 0);
  }
  return p;
}

// A fraction as a percentage; `missing` where it is NaN (a cell with no region below the surface).
std::string percent_or(double fraction, const char* missing) { return std::isnan(fraction) ? missing : fmt::format("{:.3f}", 100.0 * fraction); }

int run_voids(const VoidsOptions& opt) {
  const dem::Particles p = read_snapshot(opt.snapshot);
  dem::VoidGrid g;
  g.min = corner(opt.min, "--min");
  g.max = corner(opt.max, "--max");
  if (!((g.max - g.min).minCoeff() > 0.0)) throw InputError("voids: --max must exceed --min in x, y and z");
  g.voxel_m = units::parse_quantity(opt.voxel, dims::length);
  if (!(g.voxel_m > 0.0)) throw InputError(fmt::format("voids: --voxel '{}' must be a positive length", opt.voxel));
  g.nx = 1;
  g.ny = static_cast<int>(opt.sectors.size());
  g.nz = opt.slices;
  const dem::VoidCells cells = dem::void_cells(p, g);
  fmt::print("{}: {} spheres; box ({:.1f}, {:.1f}, {:.1f}) to ({:.1f}, {:.1f}, {:.1f}) mm, voxel {:.3g} mm\n", opt.snapshot, p.size(),
             g.min.x() * 1e3, g.min.y() * 1e3, g.min.z() * 1e3, g.max.x() * 1e3, g.max.y() * 1e3, g.max.z() * 1e3, g.voxel_m * 1e3);
  fmt::print("air void: {:.3f} % in the whole box, {:.3f} % below the packing's surface\n", 100.0 * cells.total_air_void(),
             100.0 * cells.below_surface.total_air_void());
  std::string csv = "slice,z_bottom [mm],z_top [mm],sector,air_void [%],air_void_below_surface [%]\n";
  const double dz = (g.max.z() - g.min.z()) / opt.slices;
  fmt::print("slice  z [mm]         sector  box [%]   below surface [%]\n");
  for (int k = 0; k < opt.slices; ++k) {
    for (std::size_t j = 0; j < opt.sectors.size(); ++j) {
      const std::size_t c = static_cast<std::size_t>(k) * opt.sectors.size() + j;
      const double z0 = (g.min.z() + k * dz) * 1e3, z1 = (g.min.z() + (k + 1) * dz) * 1e3;
      const double below = cells.below_surface.air_void_or_nan(c);
      fmt::print("{:5}  {:6.1f}-{:6.1f}  {:>6}  {:7.3f}   {:>7}\n", k + 1, z0, z1, opt.sectors[j], 100.0 * cells.air_void(c),
                 percent_or(below, "-"));
      csv += fmt::format("{},{:.2f},{:.2f},{},{:.3f},{}\n", k + 1, z0, z1, opt.sectors[j], 100.0 * cells.air_void(c), percent_or(below, ""));
    }
  }
  if (!opt.out.empty()) {
    write_file_atomically(opt.out, fmt::format("# pavetwin voids {}: total {:.3f} % (box), {:.3f} % (below surface)\n", opt.snapshot,
                                               100.0 * cells.total_air_void(), 100.0 * cells.below_surface.total_air_void()) +
                                       csv);
    spdlog::info("wrote {}", opt.out);
  }
  return 0;
}

}  // namespace

void add_voids_command(CLI::App& app, Outcome& outcome) {
  auto opt = std::make_shared<VoidsOptions>();
  CLI::App* sub = app.add_subcommand("voids", "air void of a particle snapshot in a box, per slice and sector, whole and below its surface");
  sub->add_option("snapshot", opt->snapshot, "particles_NNNNN.vtp or particles_final.csv of a `simulate` run")->required()->check(CLI::ExistingFile);
  sub->add_option("--min", opt->min, "the box's low corner, \"x, y, z\" with units (write --min=\"-300 mm, -200 mm, 0 mm\")")->required();
  sub->add_option("--max", opt->max, "the box's high corner, \"x, y, z\" with units")->required();
  sub->add_option("--slices", opt->slices, "equal slices along z, bottom up")->check(CLI::Range(1, 1000))->capture_default_str();
  sub->add_option("--sectors", opt->sectors, "names of equal sectors across y, from -y to +y (the roller's: LL,CL,CR,RR)")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--voxel", opt->voxel, "sampling voxel edge (its error is of the order of voxel / radius)")->capture_default_str();
  sub->add_option("--out", opt->out, "write the per-cell table to this CSV");
  sub->callback([opt, &outcome] { outcome.exit_code = run_voids(*opt); });
}

}  // namespace pavetwin::app
