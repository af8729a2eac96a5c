// Checkpoint files: "PTCK", format version, payload length, CRC-32 (zlib), payload.
#include "dem/checkpoint.h"

#include <cstring>

#include <fmt/format.h>
#include <zlib.h>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "dem/binary_io.h"

namespace pavetwin::dem {
namespace {

constexpr char kMagic[4] = {'P', 'T', 'C', 'K'};
// Version 2: progress, System state, device. Version 3 adds the portable flag before the state.
constexpr std::uint32_t kVersion = 3;

std::uint32_t crc(std::string_view bytes) {
  uLong c = crc32(0L, Z_NULL, 0);
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(bytes.size() - pos, 1u << 30));
    c = crc32(c, reinterpret_cast<const Bytef*>(bytes.data() + pos), chunk);
    pos += chunk;
  }
  return static_cast<std::uint32_t>(c);
}

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c) {
  BinaryWriter payload;
  payload.put(c.progress);
  payload.put(c.portable);
  payload.put(c.state);
  payload.put(c.device);
  BinaryWriter head;
  head.put(kMagic);
  head.put(kVersion);
  head.put<std::uint64_t>(payload.bytes().size());
  head.put(crc(payload.bytes()));
  write_file_atomically(file, head.bytes() + payload.bytes());
}

Checkpoint read_checkpoint(const std::filesystem::path& file) { return parse_checkpoint(read_file(file), file.string()); }

Checkpoint parse_checkpoint(std::string_view bytes, const std::string& name) {
  BinaryReader head(bytes, name);
  const auto magic = head.get<std::array<char, 4>>();
  if (std::memcmp(magic.data(), kMagic, 4) != 0) throw InputError(fmt::format("{}: not a pavetwin checkpoint", name));
  const auto version = head.get<std::uint32_t>();
  if (version != kVersion && version != 2) throw InputError(fmt::format("{}: checkpoint of another format version", name));
  const auto length = head.get<std::uint64_t>();
  const auto sum = head.get<std::uint32_t>();
  const std::size_t header = 4 + 4 + 8 + 4;
  if (bytes.size() != header + length) {
    throw InputError(fmt::format("{}: checkpoint is truncated ({} of {} bytes); delete it to start over", name,
                                 bytes.size() - std::min(bytes.size(), header), length));
  }
  const std::string_view payload(bytes.data() + header, length);
  if (crc(payload) != sum) throw InputError(fmt::format("{}: checkpoint is corrupt (checksum mismatch); delete it to start over", name));
  BinaryReader r(payload, name);
  Checkpoint c;
  c.progress = r.get<RunProgress>();
  if (version >= 3) c.portable = r.get<bool>();
  c.state = r.get_string();
  c.device = r.get_string();
  if (!r.done()) throw InputError(fmt::format("{}: checkpoint has trailing bytes; it is not one of this build", name));
  return c;
}

}  // namespace pavetwin::dem
