// Checkpoints of a run: the engine's full state plus where the run stands in its stages, written
// atomically (temporary file, fsync, rename) with a CRC-32 of the payload, so a killed run resumes
// from its last checkpoint and continues bit for bit (same build, same thread count; a portable
// state of a decomposed run continues to rounding, on any rank count).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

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

// What a checkpoint holds: where the run stands, the engine's state (System::save_state, or with
// `portable` a dem/portable_state.h state that any rank count reads) and the compaction device's
// recorder state (gyrations, passes), opaque here.
struct Checkpoint {
  RunProgress progress;
  std::string state;
  bool portable = false;
  std::string device;
};

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c);
// Throws InputError when the file is corrupt (checksum), truncated or of another format version.
Checkpoint read_checkpoint(const std::filesystem::path& file);
// The same from a checkpoint file's bytes (read by one rank, sent to the others); `name` for errors.
Checkpoint parse_checkpoint(std::string_view bytes, const std::string& name);

}  // namespace pavetwin::dem
