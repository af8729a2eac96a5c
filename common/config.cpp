// YAML scene/project reader with units, locations in messages, unknown-key checks and a
// resolved copy of everything read.
#include "common/config.h"

#include <algorithm>
#include <deque>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace pavetwin::config {

using units::Dimension;

struct Section::State {
  struct Visited {
    YAML::Node node;
    YAML::Node resolved;
    std::string path;
    std::vector<std::string> read;  // keys any accessor asked for, present or not
  };
  std::string name;
  YAML::Node root;
  YAML::Node resolved;
  std::deque<Visited> sections;  // a deque: adding a section keeps references to the others valid

  std::string at(const YAML::Mark& mark) const {
    if (mark.is_null()) return name;
    return fmt::format("{}:{}", name, mark.line + 1);
  }

  // Registers a mapping node; rejects non-mappings and duplicate keys.
  std::size_t add(const YAML::Node& node, YAML::Node resolved_node, std::string path, const std::string& where) {
    if (node.IsNull() || !node.IsDefined()) {
      sections.push_back({YAML::Node(YAML::NodeType::Map), resolved_node, std::move(path), {}});
      return sections.size() - 1;
    }
    if (!node.IsMap()) {
      throw InputError(fmt::format("{}: '{}' must be a mapping of 'key: value' lines, not a {}", where,
                                   path.empty() ? "(document)" : path, node.IsSequence() ? "list" : "single value"));
    }
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) {
        throw InputError(fmt::format("{}: key '{}' appears twice; keep one", at(kv.first.Mark()), join(path, key)));
      }
    }
    sections.push_back({node, resolved_node, std::move(path), {}});
    return sections.size() - 1;
  }

  static std::string join(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
  }
};

namespace {

std::string format_si(double v) { return fmt::format("{:g}", v); }

std::string nearest(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  if (best.empty() || best_d > std::max<std::size_t>(2, word.size() / 3)) return {};
  return best;
}

std::string join_words(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

}  // namespace

bool Range::contains(double v) const {
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::describe(const Dimension& dim) const {
  const bool temp = dim == units::dims::temperature;
  const std::string unit = temp ? std::string(" C") : dim == units::dims::none ? std::string() : fmt::format(" {}", units::si_unit(dim));
  auto show = [&](double v) { return format_si(temp ? v - 273.15 : v) + unit; };
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    return fmt::format("in {}{}, {}{}", min_open ? "(" : "[", show(min), show(max), max_open ? ")" : "]");
  }
  if (has_min) return fmt::format("{} {}", min_open ? ">" : ">=", show(min));
  if (has_max) return fmt::format("{} {}", max_open ? "<" : "<=", show(max));
  return "any finite value";
}

// ---- Section ----------------------------------------------------------------------------------

const std::string& Section::path() const { return state_->sections[index_].path; }

bool Section::has(std::string_view key) const {
  const YAML::Node& n = state_->sections[index_].node;
  return n[std::string(key)].IsDefined();
}

std::string Section::where(std::string_view key) const {
  const auto& v = state_->sections[index_];
  if (!key.empty()) {
    for (const auto& kv : v.node) {
      if (kv.first.Scalar() == key) return state_->at(kv.first.Mark());
    }
  }
  return state_->at(v.node.Mark());
}

void Section::fail(std::string_view key, std::string_view problem) const {
  const std::string where_text = where(key);
  const std::string key_path = State::join(path(), key);
  throw InputError(fmt::format("{}: '{}': {}", where_text, key_path, problem));
}

void Section::record(std::string_view key, const std::string& text) const {
  state_->sections[index_].resolved[std::string(key)] = text;
}

std::optional<std::string> Section::optional_scalar(std::string_view key, std::string_view what) const {
  auto& v = state_->sections[index_];
  v.read.emplace_back(key);
  const YAML::Node n = static_cast<const YAML::Node&>(v.node)[std::string(key)];
  if (!n.IsDefined()) return std::nullopt;
  if (n.IsNull()) fail(key, fmt::format("has no value; give {}", what));
  if (!n.IsScalar()) fail(key, fmt::format("must be a single value ({}), not a {}", what, n.IsMap() ? "mapping" : "list"));
  return n.Scalar();
}

std::string Section::scalar(std::string_view key, std::string_view what) const {
  auto s = optional_scalar(key, what);
  if (!s) {
    std::vector<std::string> unread;
    for (const auto& kv : state_->sections[index_].node) unread.push_back(kv.first.Scalar());
    const std::string present = unread.empty() ? "" : fmt::format(" (this mapping has: {})", join_words(unread));
    fail(key, fmt::format("is required: give {}{}", what, present));
  }
  return *s;
}

namespace {
std::string quantity_what(const Dimension& dim) {
  return fmt::format("a {} with its unit ({})", units::dimension_name(dim), units::example_units(dim));
}
}  // namespace

std::optional<double> Section::optional_quantity(std::string_view key, const Dimension& dim, const Range& range) const {
  const auto text = optional_scalar(key, quantity_what(dim));
  if (!text) return std::nullopt;
  double v = 0.0;
  try {
    v = units::parse_quantity(*text, dim);
  } catch (const InputError& e) {
    fail(key, e.what());
  }
  if (!range.contains(v)) fail(key, fmt::format("'{}' is out of range: it must be {}", *text, range.describe(dim)));
  record(key, *text);
  return v;
}

double Section::quantity(std::string_view key, const Dimension& dim, const Range& range) const {
  scalar(key, quantity_what(dim));  // fails with the "required" message when absent
  state_->sections[index_].read.pop_back();
  return *optional_quantity(key, dim, range);
}

double Section::quantity_or(std::string_view key, const Dimension& dim, std::string_view default_text,
                            const Range& range) const {
  if (auto v = optional_quantity(key, dim, range)) return *v;
  const double v = units::parse_quantity(default_text, dim);
  record(key, std::string(default_text));
  return v;
}

std::vector<double> Section::quantity_list(std::string_view key, const Dimension& dim, const Range& range) const {
  auto& v = state_->sections[index_];
  v.read.emplace_back(key);
  const YAML::Node n = static_cast<const YAML::Node&>(v.node)[std::string(key)];
  if (!n.IsDefined()) fail(key, fmt::format("is required: give a list such as [..] of {}", quantity_what(dim)));
  std::vector<YAML::Node> items;
  if (n.IsSequence()) {
    for (const auto& item : n) items.push_back(item);
  } else if (n.IsScalar()) {
    items.push_back(n);
  } else {
    fail(key, fmt::format("must be a list of {}", quantity_what(dim)));
  }
  std::vector<double> out;
  YAML::Node resolved(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!items[i].IsScalar()) fail(key, fmt::format("item {} must be {}", i + 1, quantity_what(dim)));
    const std::string& text = items[i].Scalar();
    double q = 0.0;
    try {
      q = units::parse_quantity(text, dim);
    } catch (const InputError& e) {
      fail(key, fmt::format("item {}: {}", i + 1, e.what()));
    }
    if (!range.contains(q)) fail(key, fmt::format("item {} '{}' is out of range: it must be {}", i + 1, text, range.describe(dim)));
    out.push_back(q);
    resolved.push_back(text);
  }
  v.resolved[std::string(key)] = resolved;
  return out;
}

std::vector<double> Section::quantity_list_or(std::string_view key, const Dimension& dim, std::string_view default_text,
                                             const Range& range) const {
  if (has(key)) return quantity_list(key, dim, range);
  auto& v = state_->sections[index_];
  v.read.emplace_back(key);
  const YAML::Node def = YAML::Load(std::string(default_text));
  std::vector<double> out;
  YAML::Node resolved(YAML::NodeType::Sequence);
  for (const auto& item : def) {
    out.push_back(units::parse_quantity(item.Scalar(), dim));
    resolved.push_back(item.Scalar());
  }
  v.resolved[std::string(key)] = resolved;
  return out;
}

std::vector<std::string> Section::string_list(std::string_view key) const {
  auto& v = state_->sections[index_];
  v.read.emplace_back(key);
  const YAML::Node n = static_cast<const YAML::Node&>(v.node)[std::string(key)];
  if (!n.IsDefined()) fail(key, "is required: give a list of words such as [a, b]");
  if (!n.IsSequence()) fail(key, "must be a list of words such as [a, b]");
  std::vector<std::string> out;
  YAML::Node resolved(YAML::NodeType::Sequence);
  for (const auto& item : n) {
    if (!item.IsScalar()) fail(key, "must be a list of words such as [a, b]");
    out.push_back(item.Scalar());
    resolved.push_back(item.Scalar());
  }
  v.resolved[std::string(key)] = resolved;
  return out;
}

namespace {
double parse_number(const Section& s, std::string_view key, const std::string& text, const Range& range) {
  double v = 0.0;
  try {
    v = units::parse_quantity(text, units::dims::none);
  } catch (const InputError& e) {
    s.fail(key, e.what());
  }
  if (!range.contains(v)) s.fail(key, fmt::format("'{}' is out of range: it must be {}", text, range.describe(units::dims::none)));
  return v;
}
}  // namespace

double Section::number(std::string_view key, const Range& range) const {
  const std::string text = scalar(key, "a number");
  const double v = parse_number(*this, key, text, range);
  record(key, text);
  return v;
}

double Section::number_or(std::string_view key, double default_value, const Range& range) const {
  const auto text = optional_scalar(key, "a number");
  if (!text) {
    record(key, format_si(default_value));
    return default_value;
  }
  const double v = parse_number(*this, key, *text, range);
  record(key, *text);
  return v;
}

namespace {
long long parse_integer(const Section& s, std::string_view key, const std::string& text, const Range& range) {
  long long v = 0;
  std::size_t used = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) s.fail(key, fmt::format("'{}' is not a whole number", text));
  if (!range.contains(static_cast<double>(v))) {
    s.fail(key, fmt::format("{} is out of range: it must be {}", v, range.describe(units::dims::none)));
  }
  return v;
}
}  // namespace

long long Section::integer(std::string_view key, const Range& range) const {
  const std::string text = scalar(key, "a whole number");
  const long long v = parse_integer(*this, key, text, range);
  record(key, text);
  return v;
}

long long Section::integer_or(std::string_view key, long long default_value, const Range& range) const {
  const auto text = optional_scalar(key, "a whole number");
  if (!text) {
    record(key, std::to_string(default_value));
    return default_value;
  }
  const long long v = parse_integer(*this, key, *text, range);
  record(key, *text);
  return v;
}

bool Section::boolean_or(std::string_view key, bool default_value) const {
  const auto text = optional_scalar(key, "true or false");
  if (!text) {
    record(key, default_value ? "true" : "false");
    return default_value;
  }
  bool v = false;
  if (*text == "true" || *text == "yes" || *text == "on") {
    v = true;
  } else if (*text == "false" || *text == "no" || *text == "off") {
    v = false;
  } else {
    fail(key, fmt::format("'{}' is not true or false", *text));
  }
  record(key, v ? "true" : "false");
  return v;
}

std::string Section::string(std::string_view key) const {
  std::string s = scalar(key, "a text value");
  record(key, s);
  return s;
}

std::string Section::string_or(std::string_view key, std::string_view default_value) const {
  const auto text = optional_scalar(key, "a text value");
  std::string s = text ? *text : std::string(default_value);
  record(key, s);
  return s;
}

namespace {
void check_choice(const Section& s, std::string_view key, const std::string& value, std::span<const std::string_view> allowed) {
  if (std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return;
  std::vector<std::string> words(allowed.begin(), allowed.end());
  const std::string near = nearest(value, words);
  s.fail(key, fmt::format("'{}' is not one of: {}{}", value, join_words(words),
                          near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
}
}  // namespace

std::string Section::choice(std::string_view key, std::span<const std::string_view> allowed) const {
  std::vector<std::string> words(allowed.begin(), allowed.end());
  const std::string s = scalar(key, fmt::format("one of: {}", join_words(words)));
  check_choice(*this, key, s, allowed);
  record(key, s);
  return s;
}

std::string Section::choice_or(std::string_view key, std::span<const std::string_view> allowed,
                               std::string_view default_value) const {
  std::vector<std::string> words(allowed.begin(), allowed.end());
  const auto text = optional_scalar(key, fmt::format("one of: {}", join_words(words)));
  const std::string s = text ? *text : std::string(default_value);
  check_choice(*this, key, s, allowed);
  record(key, s);
  return s;
}

std::optional<Section> Section::optional_section(std::string_view key) const {
  auto& v = state_->sections[index_];
  v.read.emplace_back(key);
  const YAML::Node n = static_cast<const YAML::Node&>(v.node)[std::string(key)];
  if (!n.IsDefined()) return std::nullopt;
  v.resolved[std::string(key)] = YAML::Node(YAML::NodeType::Map);
  YAML::Node child_resolved = v.resolved[std::string(key)];
  const std::string child_path = State::join(v.path, key);
  const std::string where_text = where(key);
  const std::size_t idx = state_->add(n, child_resolved, child_path, where_text);
  return Section(state_, idx);
}

Section Section::section(std::string_view key) const {
  if (auto s = optional_section(key)) return *s;
  fail(key, "is required: give a mapping of 'key: value' lines");
}

std::vector<Section> Section::sections(std::string_view key) const {
  auto& v = state_->sections[index_];
  v.read.emplace_back(key);
  const YAML::Node n = static_cast<const YAML::Node&>(v.node)[std::string(key)];
  std::vector<Section> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, "must be a list of mappings (lines starting with '- ')");
  v.resolved[std::string(key)] = YAML::Node(YAML::NodeType::Sequence);
  YAML::Node list_resolved = v.resolved[std::string(key)];
  std::size_t i = 0;
  for (const auto& item : n) {
    list_resolved.push_back(YAML::Node(YAML::NodeType::Map));
    YAML::Node item_resolved = list_resolved[i];
    const std::string item_path = fmt::format("{}[{}]", State::join(v.path, key), i);
    const std::size_t idx = state_->add(item, item_resolved, item_path, state_->at(item.Mark()));
    out.push_back(Section(state_, idx));
    ++i;
  }
  return out;
}

// ---- Document ---------------------------------------------------------------------------------

Document Document::parse(std::string_view text, std::string name) {
  auto state = std::make_shared<Section::State>();
  state->name = std::move(name);
  try {
    state->root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}: not valid YAML: {}; check indentation and ':' after each key",
                                 state->name, e.mark.line + 1, e.msg));
  }
  if (!state->root.IsDefined() || state->root.IsNull()) {
    throw InputError(fmt::format("{}: the file is empty; it needs 'key: value' lines", state->name));
  }
  state->resolved = YAML::Node(YAML::NodeType::Map);
  state->add(state->root, state->resolved, "", state->name);
  return Document(std::move(state));
}

Document Document::load(const std::filesystem::path& file) {
  return parse(read_file(file), file.string());
}

Section Document::root() const { return Section(state_, 0); }

const std::string& Document::name() const { return state_->name; }

void Document::finish() const {
  for (const auto& v : state_->sections) {
    for (const auto& kv : v.node) {
      const std::string key = kv.first.Scalar();
      if (std::find(v.read.begin(), v.read.end(), key) != v.read.end()) continue;
      std::vector<std::string> valid(v.read.begin(), v.read.end());
      std::sort(valid.begin(), valid.end());
      valid.erase(std::unique(valid.begin(), valid.end()), valid.end());
      const std::string near = nearest(key, valid);
      throw InputError(fmt::format("{}: unknown key '{}'{}; valid keys here: {}", state_->at(kv.first.Mark()),
                                   Section::State::join(v.path, key),
                                   near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                                   valid.empty() ? "none" : join_words(valid)));
    }
  }
}

std::string Document::resolved_yaml() const {
  YAML::Emitter out;
  out << state_->resolved;
  return fmt::format("# resolved from {} by pavetwin: every value used, defaults included\n{}\n", state_->name,
                     out.c_str());
}

void Document::write_resolved(const std::filesystem::path& file) const { write_file_atomically(file, resolved_yaml()); }

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace pavetwin::config
