// ParaView output of a DEM system: one .vtp per snapshot (spheres as points with radius, velocity,
// angular velocity, force, material and id; contacts as lines with their force, when asked) and a
// .pvd collection that lists the snapshots with their times. VTK stays inside vtk_output.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/system.h"

namespace pavetwin::dem {

void write_particles_vtp(const std::filesystem::path& file, const System& s, bool contacts);
// The same of a particle set; with `pairs` (slots), those that overlap as contact lines.
void write_particles_vtp(const std::filesystem::path& file, const Particles& p,
                         const std::vector<std::array<std::uint32_t, 2>>* pairs = nullptr);

// The spheres of a snapshot written by write_particles_vtp (centres and `radius_m`; the other arrays
// are not read), for measuring a packing after the run. Throws InputError naming the file and what is
// missing.
Particles read_particles_vtp(const std::filesystem::path& file);

// A time series of files for ParaView (.pvd), rewritten atomically after each snapshot.
class PvdSeries {
 public:
  explicit PvdSeries(std::filesystem::path file) : file_(std::move(file)) {}
  // Adds a snapshot; the index is rewritten every kWriteEvery snapshots and by flush(), not at each
  // (an atomic, synced rewrite per snapshot cost 36 ms). A run flushes it with each checkpoint, so a
  // killed run's index lists at least the snapshots up to its checkpoint, which is what resume keeps.
  void add(double time_s, const std::filesystem::path& snapshot);
  void flush() const;
  static constexpr std::size_t kWriteEvery = 50;
  // Keeps only the entries written before `time_s` (used when a run resumes).
  void truncate_after(double time_s);
  // Reads an existing collection written by this class (resume); a missing file leaves it empty.
  void load();

 private:
  void write() const;
  std::filesystem::path file_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace pavetwin::dem
