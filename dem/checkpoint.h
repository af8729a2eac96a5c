// Checkpoints of a run: the System's full state plus where the run stands in its stages, written
// atomically (temporary file, fsync, rename) with a CRC-32 of the payload, so a killed run resumes
// from its last checkpoint and continues bit for bit (same build, same thread count).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "dem/system.h"

namespace pavetwin::dem {

struct RunProgress {
  std::uint32_t stage = 0;          // index of the stage being run
  bool stage_started = false;       // its wall motions have been applied
  double stage_start_s = 0.0;       // simulated time at which it started [s]
  std::uint64_t snapshots = 0;      // snapshots written so far
  double next_snapshot_s = 0.0;
  double next_history_s = 0.0;
  double next_checkpoint_s = 0.0;
};

// `device`: the compaction device's recorder state (gyrations, passes), opaque here.
void write_checkpoint(const std::filesystem::path& file, const System& s, const RunProgress& progress,
                      const std::string& device = {});
// Restores `s` and `progress` and returns the device state; throws InputError when the file is
// corrupt (checksum), of another scene or of another version.
std::string read_checkpoint(const std::filesystem::path& file, System& s, RunProgress& progress);

}  // namespace pavetwin::dem
