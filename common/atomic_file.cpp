// Atomic file writes (temporary file + fsync + rename) and whole-file reads.
#include "common/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "common/errors.h"

namespace pavetwin {

void write_file_atomically(const std::filesystem::path& file, std::string_view content) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  if (ec) {
    throw InputError(fmt::format("cannot create folder '{}': {}; choose a writable output folder",
                                 file.parent_path().string(), ec.message()));
  }
  const std::filesystem::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw InputError(fmt::format("cannot write '{}': {}; choose a writable output folder", tmp.string(),
                                 std::strerror(errno)));
  }
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      std::filesystem::remove(tmp, ec);
      throw InputError(fmt::format("cannot write '{}': {}", tmp.string(), std::strerror(err)));
    }
    written += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed || std::rename(tmp.c_str(), file.c_str()) != 0) {
    const int err = errno;
    std::filesystem::remove(tmp, ec);
    throw InputError(fmt::format("cannot write '{}': {}", file.string(), std::strerror(err)));
  }
}

std::string read_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    throw InputError(fmt::format("file '{}' does not exist; check the path", file.string()));
  }
  if (std::filesystem::is_directory(file, ec)) {
    throw InputError(fmt::format("'{}' is a folder, not a file", file.string()));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot read '{}': {}", file.string(), std::strerror(errno)));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace pavetwin
