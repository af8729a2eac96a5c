// Small tables in CSV with the unit of each column in its header: "E1 [MPa],eta1 [MPa.s]".
//
// Lines starting with '#' are comments (the data's source). Cells may be quoted ("a, b"). Numbers are
// returned in SI through common/units.h, so a table in mm and one in m read the same. Errors name the
// file, the line and the column. For the paper's tables and user data such as DSR measurements; not
// meant for large data (everything is held as text).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/units.h"

namespace pavetwin {

class CsvTable {
 public:
  static CsvTable load(const std::filesystem::path& file);
  static CsvTable parse(std::string_view text, std::string name);

  std::size_t rows() const { return cells_.size(); }
  bool has_column(std::string_view name) const;
  // Comment lines of the file, '#' removed, joined by newlines.
  const std::string& comments() const { return comments_; }
  const std::string& name() const { return name_; }

  const std::string& text(std::size_t row, std::string_view column) const;
  // The cell as a quantity in SI; the column's header unit must have dimension `dim`.
  double number(std::size_t row, std::string_view column, const units::Dimension& dim) const;
  // As number(), but an empty cell gives nullopt.
  std::optional<double> optional_number(std::size_t row, std::string_view column, const units::Dimension& dim) const;
  // "file:line" of a data row.
  std::string where(std::size_t row) const;

 private:
  struct Column {
    std::string name;
    std::string unit;
  };
  std::size_t column_index(std::string_view column) const;
  std::string name_;
  std::string comments_;
  std::vector<Column> columns_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<std::size_t> lines_;
};

}  // namespace pavetwin
