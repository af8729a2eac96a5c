// CSV reader for small unit-annotated tables.
#include "common/csv_table.h"

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace pavetwin {
namespace {

std::string trim(std::string_view t) {
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t' || t.front() == '\r')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t' || t.back() == '\r')) t.remove_suffix(1);
  return std::string(t);
}

std::vector<std::string> split_fields(std::string_view line, const std::string& where) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (quoted) throw InputError(fmt::format("{}: a quoted cell is not closed; add the closing '\"'", where));
  out.push_back(trim(cur));
  return out;
}

}  // namespace

CsvTable CsvTable::load(const std::filesystem::path& file) { return parse(read_file(file), file.string()); }

CsvTable CsvTable::parse(std::string_view text, std::string name) {
  CsvTable t;
  t.name_ = std::move(name);
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty()) {
      if (end == text.size()) break;
      continue;
    }
    if (line.front() == '#') {
      if (!t.comments_.empty()) t.comments_ += '\n';
      t.comments_ += trim(std::string_view(line).substr(1));
      continue;
    }
    const std::string where = fmt::format("{}:{}", t.name_, line_no);
    auto fields = split_fields(line, where);
    if (t.columns_.empty()) {
      for (const auto& f : fields) {
        Column c;
        const auto open = f.find('[');
        if (open != std::string::npos) {
          const auto close = f.find(']', open);
          if (close == std::string::npos) {
            throw InputError(fmt::format("{}: header '{}' opens '[' without closing it; write 'name [unit]'", where, f));
          }
          c.name = trim(std::string_view(f).substr(0, open));
          c.unit = trim(std::string_view(f).substr(open + 1, close - open - 1));
          try {
            units::parse_unit(c.unit);
          } catch (const InputError& e) {
            throw InputError(fmt::format("{}: header '{}': {}", where, f, e.what()));
          }
        } else {
          c.name = f;
        }
        if (c.name.empty()) throw InputError(fmt::format("{}: a header cell is empty; name every column", where));
        t.columns_.push_back(std::move(c));
      }
      continue;
    }
    if (fields.size() != t.columns_.size()) {
      throw InputError(fmt::format("{}: {} cells where the header has {} columns", where, fields.size(), t.columns_.size()));
    }
    t.cells_.push_back(std::move(fields));
    t.lines_.push_back(line_no);
    if (end == text.size()) break;
  }
  if (t.columns_.empty()) throw InputError(fmt::format("{}: no header row; the first non-comment line must name the columns", t.name_));
  return t;
}

bool CsvTable::has_column(std::string_view name) const {
  for (const auto& c : columns_) {
    if (c.name == name) return true;
  }
  return false;
}

std::size_t CsvTable::column_index(std::string_view column) const {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i].name == column) return i;
  }
  std::string names;
  for (const auto& c : columns_) names += (names.empty() ? "" : ", ") + c.name;
  throw InputError(fmt::format("{}: no column '{}'; the columns are: {}", name_, column, names));
}

std::string CsvTable::where(std::size_t row) const { return fmt::format("{}:{}", name_, lines_.at(row)); }

const std::string& CsvTable::text(std::size_t row, std::string_view column) const {
  return cells_.at(row)[column_index(column)];
}

std::optional<double> CsvTable::optional_number(std::size_t row, std::string_view column, const units::Dimension& dim) const {
  const std::size_t c = column_index(column);
  const std::string& cell = cells_.at(row)[c];
  if (cell.empty()) return std::nullopt;
  const std::string& unit = columns_[c].unit;
  try {
    return units::parse_quantity(unit.empty() ? cell : cell + " " + unit, dim);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: column '{}': {}", where(row), columns_[c].name, e.what()));
  }
}

double CsvTable::number(std::size_t row, std::string_view column, const units::Dimension& dim) const {
  const auto v = optional_number(row, column, dim);
  if (!v) throw InputError(fmt::format("{}: column '{}' is empty; give a value", where(row), column));
  return *v;
}

}  // namespace pavetwin
