// The report's roller section (compare/roller_report.h).
#include "compare/roller_report.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common/csv_table.h"

namespace pavetwin::compare {
namespace {

namespace dims = units::dims;

std::string millimetres(double m) { return fmt::format("{:.2f}", m * 1e3); }
std::string percent(double fraction) { return fmt::format("{:.2f} %", 100.0 * fraction); }

const char* direction_name(const std::string& d) {
  if (d == "1") return "forward";
  if (d == "-1") return "backward";
  return "before the first pass";
}

}  // namespace

bool add_roller_section(HtmlReport& report, const std::filesystem::path& sim, const Series* lab) {
  const auto passes_file = sim / "passes.csv";
  if (!std::filesystem::exists(passes_file)) return false;
  const CsvTable passes = CsvTable::load(passes_file);
  if (passes.rows() == 0) return false;
  report.heading("Roller passes");
  // Runs written before the below-surface measure have no such column; rows restored from their
  // checkpoints leave it empty.
  const bool below = passes.has_column("air_void_below_surface");
  auto below_surface = [&](std::size_t i) {
    return below && !passes.text(i, "air_void_below_surface").empty() ? percent(passes.number(i, "air_void_below_surface", dims::none))
                                                                        : std::string("-");
  };
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < passes.rows(); ++i) {
    const auto temperature = passes.text(i, "temperature");
    const bool rolled = passes.text(i, "pass") != "0";
    rows.push_back({passes.text(i, "pass"), direction_name(passes.text(i, "direction")), temperature.empty() ? "-" : temperature + " C",
                    millimetres(passes.number(i, "drum_centre_z", dims::length)),
                    rolled ? fmt::format("{:.0f} / {:.0f} / {:.0f}", passes.number(i, "mean_drum_contact_force", dims::force),
                                         passes.number(i, "steady_drum_contact_force", dims::force), passes.number(i, "drum_load", dims::force))
                           : "-",
                    fmt::format("{}, {}, {}", millimetres(passes.number(i, "tracked_x", dims::length)),
                                millimetres(passes.number(i, "tracked_y", dims::length)), millimetres(passes.number(i, "tracked_z", dims::length))),
                    percent(passes.number(i, "air_void", dims::none))});
    if (below) rows.back().push_back(below_surface(i));
  }
  std::vector<std::string> pass_header{"pass", "direction", "temperature", "drum centre z [mm]", "drum force: mean / steady / load [N]",
                                  "tracked particle x, y, z [mm]", "mat air void (fixed box)"};
  if (below) pass_header.push_back("below the mat's surface");
  report.table(pass_header, rows);
  const std::size_t last = passes.rows() - 1;
  const double sank_m = passes.number(0, "tracked_z", dims::length) - passes.number(last, "tracked_z", dims::length);
  report.paragraph(fmt::format("The mat's air void went from {} before the first pass to {} after pass {}; the tracked particle (the "
                               "one nearest the scene's track point at the start, the paper's Table 6) moved {} mm {}. The paper's "
                               "DEM field mat ends at 27.9 % (PHYSICS.md section 8).{}",
                               percent(passes.number(0, "air_void", dims::none)), percent(passes.number(last, "air_void", dims::none)),
                               passes.text(last, "pass"), millimetres(std::abs(sank_m)), sank_m >= 0.0 ? "down" : "up",
                               below ? fmt::format(" The box is fixed before rolling, so after it the box holds the air above the sunk "
                                                   "surface; below the mat's own surface (each voxel column up to its highest grain) "
                                                   "the air void went from {} to {}.",
                                                   below_surface(0), below_surface(last))
                                     : std::string()));
  const auto cells_file = sim / "sector_voids.csv";
  if (!std::filesystem::exists(cells_file)) return true;
  // Per pass: the air void of each slice (mean over the sectors) and of each sector (mean over the slices).
  const CsvTable cells = CsvTable::load(cells_file);
  std::map<long, std::map<double, std::vector<double>>> by_slice;  // pass -> slice middle [m] -> voids
  std::map<long, std::map<std::string, std::vector<double>>> by_sector;
  // The sectors under the drum, below the mat's surface (runs that wrote both columns): the paper's
  // Fig. 16 (its compacted sectors) and its 27.9 %.
  const bool rolled = cells.has_column("under_drum") && cells.has_column("air_void_below_surface");
  std::map<long, std::map<double, std::vector<double>>> rolled_by_slice;
  std::vector<std::string> sector_order;
  double base = 0.0, top = 0.0;
  for (std::size_t i = 0; i < cells.rows(); ++i) {
    base = i == 0 ? cells.number(i, "z_bottom", dims::length) : std::min(base, cells.number(i, "z_bottom", dims::length));
    top = i == 0 ? cells.number(i, "z_top", dims::length) : std::max(top, cells.number(i, "z_top", dims::length));
  }
  for (std::size_t i = 0; i < cells.rows(); ++i) {
    const long pass = std::lround(cells.number(i, "pass", dims::none));
    const double mid = 0.5 * (cells.number(i, "z_bottom", dims::length) + cells.number(i, "z_top", dims::length));
    const std::string sector = cells.text(i, "sector");
    const double v = 100.0 * cells.number(i, "air_void", dims::none);
    by_slice[pass][mid].push_back(v);
    if (rolled && cells.text(i, "under_drum") == "1" && !cells.text(i, "air_void_below_surface").empty()) {
      rolled_by_slice[pass][mid].push_back(100.0 * cells.number(i, "air_void_below_surface", dims::none));
    }
    by_sector[pass][sector].push_back(v);
    if (std::find(sector_order.begin(), sector_order.end(), sector) == sector_order.end()) sector_order.push_back(sector);
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (const double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  const char* colours[] = {"#7f7f7f", "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  Chart depth{fmt::format("Air void over the mat's height (0: the base, 1: {:.0f} mm up; the mean of its sectors), per pass{}", top * 1e3,
                           lab != nullptr ? ", and the lab scan over its own height" : ""),
              "height [-]", "air void [%]", {}, false, true};
  // One series a pass: the mean of each slice's voids over the normalised height.
  auto add_passes = [&](Chart& chart, const std::map<long, std::map<double, std::vector<double>>>& per_pass) {
    for (const auto& [pass, slices] : per_pass) {
      std::vector<double> z, v;
      for (const auto& [mid, voids] : slices) {
        z.push_back((mid - base) / std::max(top - base, 1e-12));
        v.push_back(mean(voids));
      }
      chart.series.push_back({pass == 0 ? std::string("before rolling") : fmt::format("after pass {}", pass), z, v,
                              colours[static_cast<std::size_t>(pass) % std::size(colours)], pass == 0});
    }
  };
  if (lab != nullptr) depth.series.push_back(*lab);
  add_passes(depth, by_slice);
  report.chart(depth);
  if (!rolled_by_slice.empty()) {
    Chart under{"Under the drum, below the mat's surface: air void over the height (the mean of the sectors the drum covers), per pass; "
                "the paper's compacted field mat: 27.9 %",
                "height [-]", "air void [%]", {}, false, true};
    add_passes(under, rolled_by_slice);
    report.chart(under);
    report.paragraph("Below the surface each voxel column counts up to its highest grain, so the slices the surface cuts read low "
                     "(their top voxels are solid by construction): compare the bulk slices with the paper's 27.9 %.");
  }
  std::vector<std::string> header{"pass"};
  for (const auto& s : sector_order) header.push_back(s);
  std::vector<std::vector<std::string>> sector_rows;
  for (const auto& [pass, sectors] : by_sector) {
    std::vector<std::string> row{fmt::format("{}", pass)};
    for (const auto& s : sector_order) row.push_back(fmt::format("{:.2f} %", mean(sectors.at(s))));
    sector_rows.push_back(row);
  }
  report.paragraph("Air void per sector across the mat's width (mean over its slices); the drum covers the sectors under it.");
  report.table(header, sector_rows);
  return true;
}

}  // namespace pavetwin::compare
