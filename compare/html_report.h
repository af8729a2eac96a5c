// One self-contained HTML report: headings, paragraphs, tables, line charts drawn as inline SVG,
// PNG pictures inlined as base64, and lists; no script, no network, readable on a laptop screen.
// The report is built from plain data (compare/ knows nothing of how the numbers were made).
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace pavetwin::compare {

struct Series {
  Series(std::string name_, std::vector<double> x_, std::vector<double> y_, std::string colour_ = "#1f77b4", bool dashed_ = false)
      : name(std::move(name_)), x(std::move(x_)), y(std::move(y_)), colour(std::move(colour_)), dashed(dashed_) {}
  std::string name;
  std::vector<double> x, y;
  std::string colour;
  bool dashed;
  std::vector<double> band_lo, band_hi;  // optional shaded band (same x), set after construction
};

struct Chart {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  bool log_x = false;
  bool swap_axes = false;  // draw y horizontally and x vertically (profiles: height up)
};

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);
  void heading(const std::string& text);
  void paragraph(const std::string& text);
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
  void chart(const Chart& chart);
  // PNG files side by side with captions.
  void pictures(const std::vector<std::pair<std::filesystem::path, std::string>>& pngs);
  void list(const std::vector<std::string>& items);
  std::string html() const;
  void write(const std::filesystem::path& file) const;
  int charts() const { return charts_; }

 private:
  std::string title_, body_;
  int charts_ = 0;
};

// The SVG of one chart (exposed for tests).
std::string svg_chart(const Chart& chart, int width = 640, int height = 400);

// HTML-escaped text.
std::string escape(const std::string& text);

}  // namespace pavetwin::compare
