// Little binary writer and reader for checkpoints (and a domain's hand-over between ranks): plain values and vectors of trivially copyable
// types, appended to a byte string in the machine's byte order (a checkpoint is for the same build
// on the same kind of machine). The reader checks every length and throws InputError on truncation.
#pragma once

#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "common/errors.h"
#include "dem/vec.h"

namespace pavetwin::dem {

// Types stored by their bytes: trivially copyable ones, and Eigen's Vector3d (three packed doubles);
// not a string_view (trivially copyable, but its bytes are a pointer: it is stored as a string).
template <class T>
concept RawBytes = (std::is_trivially_copyable_v<T> && !std::is_same_v<T, std::string_view>) || std::is_same_v<T, Vec3>;
static_assert(sizeof(Vec3) == 3 * sizeof(double));

class BinaryWriter {
 public:
  template <RawBytes T>
  void put(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <RawBytes T>
  void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(std::string_view s) {
    put<std::uint64_t>(s.size());
    out_.append(s);
  }
  const std::string& bytes() const { return out_; }
  // Empties it for reuse (the capacity stays).
  void clear() { out_.clear(); }

 private:
  std::string out_;
};

class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, std::string name) : in_(bytes), name_(std::move(name)) {}
  template <RawBytes T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(static_cast<void*>(&v), in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <RawBytes T>
  void get(std::vector<T>& v) {
    const auto n = get<std::uint64_t>();
    need(n * sizeof(T));
    v.resize(n);
    std::memcpy(static_cast<void*>(v.data()), in_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(in_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  // The next string's bytes where they lie (valid while the reader's bytes are).
  std::string_view get_view() {
    const auto n = get<std::uint64_t>();
    need(n);
    const std::string_view s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bool done() const { return pos_ == in_.size(); }

 private:
  void need(std::size_t n) const {
    if (pos_ + n > in_.size()) throw InputError(fmt::format("{}: checkpoint is truncated; delete it to start over", name_));
  }
  std::string_view in_;
  std::string name_;
  std::size_t pos_ = 0;
};

}  // namespace pavetwin::dem
