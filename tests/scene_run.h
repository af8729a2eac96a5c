// Runs a scene given as text (its relative paths taken from `dir`) into dir/out, or reads one for its
// error, for the tests.
#pragma once

#include <filesystem>
#include <string>

#include "common/config.h"
#include "common/errors.h"
#include "dem/scene.h"
#include "dem/simulation.h"

namespace pavetwin::test {

inline dem::RunSummary run_scene_text(const std::string& text, const std::filesystem::path& dir, long long max_steps = 0,
                                      bool resume = false) {
  const auto doc = config::Document::parse(text, (dir / "scene.yaml").string());
  dem::RunOptions ro;
  ro.progress = false;
  ro.output_folder = dir / "out";
  ro.max_steps = max_steps;
  ro.resume = resume;
  return dem::run_scene(dem::read_scene(doc), doc, ro);
}

// The message of the InputError that reading a scene's text (as the file `file`) raises, or "no error".
inline std::string scene_error(const std::string& text, const std::string& file = "scene.yaml") {
  try {
    dem::read_scene(config::Document::parse(text, file));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace pavetwin::test
