// A fresh, empty folder under the system's temporary directory for a test's files:
// <tmp>/pavetwin_<name>, emptied first.
#pragma once

#include <filesystem>
#include <string>

namespace pavetwin::test {

inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("pavetwin_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace pavetwin::test
