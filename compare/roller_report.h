// The report's section on a roller run (dem/roller.h's passes.csv and sector_voids.csv): per pass the
// drum's height and contact force against its load, the tracked particle (the paper's Table 6) and
// the mat's air void; the air void over the mat's depth after each pass, and per sector.
#pragma once

#include <filesystem>

#include "compare/html_report.h"

namespace pavetwin::compare {

// Adds the section when `sim` (a `pavetwin simulate` output folder) holds passes.csv; returns whether
// it did. Its depth chart is over the mat's normalised height (0 the base, 1 the mat's top), with
// `lab` (a scan's profile over its normalised height, the paper's Fig. 18 comparison) beside the
// passes when given. Errors (InputError) name the file, the line and the column.
bool add_roller_section(HtmlReport& report, const std::filesystem::path& sim, const Series* lab = nullptr);

}  // namespace pavetwin::compare
