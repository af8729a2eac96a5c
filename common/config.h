// The one reader for pavetwin's YAML scene and project files.
//
// A Document is loaded once; Sections hand out typed, unit-checked values. Every value read (or the
// default used in its place) is recorded, so that
//   - finish() reports keys that nothing read (typos, keys of another version) with the valid keys
//     and the nearest match, and
//   - resolved_yaml()/write_resolved() give the fully resolved file, defaults included, which every
//     run writes next to its outputs and which this reader accepts again.
// Every error is an InputError whose message names the file, the line, the key path
// ("mould.diameter") and what would be valid. Values are returned in SI (see common/units.h).
//
// Usage:
//   auto doc = config::Document::load("scene.yaml");
//   auto mould = doc.root().section("mould");
//   double d = mould.quantity("diameter", units::dims::length, config::Range::positive());
//   doc.finish();
//   doc.write_resolved(out_dir / "scene.resolved.yaml");
#pragma once

#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/units.h"

namespace pavetwin::config {

// An interval of valid SI values; open or closed at either end.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }

  bool contains(double v) const;
  // "> 0 m", "in [0, 1]", written in the SI unit of the dimension (Celsius for temperatures).
  std::string describe(const units::Dimension& dim) const;
};

class Document;

class Section {
 public:
  // Required quantity with a unit of the given dimension.
  double quantity(std::string_view key, const units::Dimension& dim, const Range& range = {}) const;
  // Optional quantity; the default is written as text ("150 mm") and goes through the same parser.
  double quantity_or(std::string_view key, const units::Dimension& dim, std::string_view default_text,
                     const Range& range = {}) const;
  std::optional<double> optional_quantity(std::string_view key, const units::Dimension& dim,
                                          const Range& range = {}) const;
  // A list of quantities: "[150 C, 100 C]".
  std::vector<double> quantity_list(std::string_view key, const units::Dimension& dim,
                                    const Range& range = {}) const;
  // As quantity_list; the default is a list written as text ("[0 m/s^2, 0 m/s^2, -9.81 m/s^2]").
  std::vector<double> quantity_list_or(std::string_view key, const units::Dimension& dim, std::string_view default_text,
                                       const Range& range = {}) const;
  // A list of words: "[aggregate, steel]".
  std::vector<std::string> string_list(std::string_view key) const;
  // Dimensionless numbers (a bare number or a percentage).
  double number(std::string_view key, const Range& range = {}) const;
  double number_or(std::string_view key, double default_value, const Range& range = {}) const;
  long long integer(std::string_view key, const Range& range = {}) const;
  long long integer_or(std::string_view key, long long default_value, const Range& range = {}) const;
  bool boolean_or(std::string_view key, bool default_value) const;
  std::string string(std::string_view key) const;
  std::string string_or(std::string_view key, std::string_view default_value) const;
  // One of a fixed set of words.
  std::string choice(std::string_view key, std::span<const std::string_view> allowed) const;
  std::string choice_or(std::string_view key, std::span<const std::string_view> allowed,
                        std::string_view default_value) const;

  Section section(std::string_view key) const;
  std::optional<Section> optional_section(std::string_view key) const;
  // A sequence of mappings; an absent key gives an empty list.
  std::vector<Section> sections(std::string_view key) const;

  bool has(std::string_view key) const;
  // Dotted path of this mapping from the root ("scene.walls[2]"); empty for the root.
  const std::string& path() const;
  // "file:line" of this mapping, or of the key when it is present.
  std::string where(std::string_view key = {}) const;
  // Throws InputError located at the key (or this mapping when the key is absent).
  [[noreturn]] void fail(std::string_view key, std::string_view problem) const;

 private:
  friend class Document;
  struct State;
  Section(std::shared_ptr<State> state, std::size_t index) : state_(std::move(state)), index_(index) {}
  std::string scalar(std::string_view key, std::string_view what) const;
  std::optional<std::string> optional_scalar(std::string_view key, std::string_view what) const;
  void record(std::string_view key, const std::string& text) const;
  std::shared_ptr<State> state_;
  std::size_t index_;
};

class Document {
 public:
  // Reads and parses a YAML file; a missing, unreadable, empty or malformed file is an InputError.
  static Document load(const std::filesystem::path& file);
  // Parses text; `name` stands for the file in messages.
  static Document parse(std::string_view text, std::string name);

  Section root() const;
  const std::string& name() const;
  // Throws InputError naming the first key that no accessor read, with the valid keys beside it.
  void finish() const;
  // The resolved document: every key read with its value or default, in reading order.
  std::string resolved_yaml() const;
  // Writes resolved_yaml() atomically (temporary file, then rename).
  void write_resolved(const std::filesystem::path& file) const;

 private:
  explicit Document(std::shared_ptr<Section::State> state) : state_(std::move(state)) {}
  std::shared_ptr<Section::State> state_;
};

// Edit distance used to suggest the nearest valid key or word.
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace pavetwin::config
