// Writing files so that a kill never leaves a half-written one: write a temporary file beside the
// target, flush it, then rename it over the target (rename is atomic on POSIX file systems).
#pragma once

#include <filesystem>
#include <string_view>

namespace pavetwin {

// Writes `content` to `file` atomically; creates missing parent folders. Throws InputError when the
// folder cannot be created or written.
void write_file_atomically(const std::filesystem::path& file, std::string_view content);

// Reads a whole file; throws InputError naming the file when it is missing or unreadable.
std::string read_file(const std::filesystem::path& file);

}  // namespace pavetwin
