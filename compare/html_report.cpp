// The HTML report writer (SVG charts by hand; base64 from VTK).
#include "compare/html_report.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <vtkBase64Utilities.h>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace pavetwin::compare {

std::string escape(const std::string& t) {
  std::string o;
  for (const char c : t) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

namespace {

// "Nice" tick positions covering [lo, hi].
std::vector<double> ticks(double lo, double hi, int want = 6) {
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / want, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 1.5 ? mag : raw / mag < 3.5 ? 2 * mag : raw / mag < 7.5 ? 5 * mag : 10 * mag;
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

// Ticks of a log10 axis spanning [lo, hi] (in log10 units): 1, 2 and 5 times the powers of ten.
std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> t;
  for (int k = static_cast<int>(std::floor(lo)); k <= static_cast<int>(std::ceil(hi)); ++k) {
    for (const double m : {1.0, 2.0, 5.0}) {
      const double v = std::log10(m) + k;
      if (v >= lo - 1e-9 && v <= hi + 1e-9) t.push_back(v);
    }
  }
  return t;
}

}  // namespace

std::string svg_chart(const Chart& c, int W, int H) {
  const double ml = 64, mr = 16, mt = 32, mb = 48;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : c.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double xv = c.log_x ? std::log10(std::max(s.x[i], 1e-300)) : s.x[i];
      x0 = std::min(x0, xv);
      x1 = std::max(x1, xv);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
      if (!s.band_lo.empty()) {
        y0 = std::min(y0, s.band_lo[i]);
        y1 = std::max(y1, s.band_hi[i]);
      }
    }
  }
  if (!std::isfinite(x0)) throw InputError(fmt::format("chart '{}': no data", c.title));
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  // Data axes: horizontal (h) and vertical (v); swap_axes puts y horizontally.
  const double h0 = c.swap_axes ? y0 : x0, h1 = c.swap_axes ? y1 : x1, v0 = c.swap_axes ? x0 : y0, v1 = c.swap_axes ? x1 : y1;
  auto px = [&](double h) { return ml + (h - h0) / (h1 - h0) * (W - ml - mr); };
  auto py = [&](double v) { return H - mb - (v - v0) / (v1 - v0) * (H - mt - mb); };
  // The legend sits below the chart, a row per series, so that no name runs over the data or out of
  // the picture however long it is.
  const int total_h = H + 16 * static_cast<int>(c.series.size()) + 6;
  std::string s = fmt::format(R"(<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {} {}" width="{}" height="{}" role="img">)", W, total_h, W,
                              total_h);
  s += fmt::format(R"(<text x="{}" y="20" font-size="15" font-weight="bold">{}</text>)", ml, escape(c.title));
  s += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#888"/>)", ml, mt, W - ml - mr, H - mt - mb);
  const bool log_h = c.log_x && !c.swap_axes, log_v = c.log_x && c.swap_axes;
  for (const double t : log_h ? log_ticks(h0, h1) : ticks(h0, h1)) {
    const bool logx = log_h;
    s += fmt::format(R"(<line x1="{0:.1f}" y1="{1}" x2="{0:.1f}" y2="{2}" stroke="#eee"/><text x="{0:.1f}" y="{3}" font-size="11" text-anchor="middle">{4}</text>)",
                     px(t), mt, H - mb, H - mb + 16, logx ? fmt::format("{:g}", std::pow(10.0, t)) : fmt::format("{:g}", t));
  }
  for (const double t : log_v ? log_ticks(v0, v1) : ticks(v0, v1)) {
    const bool logv = log_v;
    s += fmt::format(R"(<line x1="{0}" y1="{1:.1f}" x2="{2}" y2="{1:.1f}" stroke="#eee"/><text x="{3}" y="{4:.1f}" font-size="11" text-anchor="end">{5}</text>)",
                     ml, py(t), W - mr, ml - 6, py(t) + 4, logv ? fmt::format("{:g}", std::pow(10.0, t)) : fmt::format("{:g}", t));
  }
  const std::string hl = c.swap_axes ? c.y_label : c.x_label, vl = c.swap_axes ? c.x_label : c.y_label;
  s += fmt::format(R"(<text x="{}" y="{}" font-size="12" text-anchor="middle">{}</text>)", 0.5 * (ml + W - mr), H - 10, escape(hl));
  s += fmt::format(R"svg(<text x="14" y="{0}" font-size="12" text-anchor="middle" transform="rotate(-90 14 {0})">{1}</text>)svg",
                   0.5 * (mt + H - mb), escape(vl));
  int legend = 0;
  for (const auto& se : c.series) {
    auto point = [&](std::size_t i, double yv) {
      const double xv = c.log_x ? std::log10(std::max(se.x[i], 1e-300)) : se.x[i];
      return c.swap_axes ? fmt::format("{:.1f},{:.1f}", px(yv), py(xv)) : fmt::format("{:.1f},{:.1f}", px(xv), py(yv));
    };
    if (!se.band_lo.empty()) {
      std::string poly;
      for (std::size_t i = 0; i < se.x.size(); ++i) poly += point(i, se.band_lo[i]) + " ";
      for (std::size_t i = se.x.size(); i-- > 0;) poly += point(i, se.band_hi[i]) + " ";
      s += fmt::format(R"(<polygon points="{}" fill="{}" fill-opacity="0.18" stroke="none"/>)", poly, se.colour);
    }
    std::string pts;
    for (std::size_t i = 0; i < se.x.size(); ++i) pts += point(i, se.y[i]) + " ";
    s += fmt::format(R"(<polyline points="{}" fill="none" stroke="{}" stroke-width="2"{}/>)", pts, se.colour,
                     se.dashed ? R"( stroke-dasharray="6 4")" : "");
    const double ly = H + 10 + 16 * legend++;
    s += fmt::format(R"(<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="{3}" stroke-width="2"{4}/><text x="{5}" y="{6}" font-size="12">{7}</text>)",
                     ml, ly, ml + 25, se.colour, se.dashed ? R"( stroke-dasharray="6 4")" : "", ml + 30, ly + 4, escape(se.name));
  }
  return s + "</svg>";
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::heading(const std::string& t) { body_ += "<h2>" + escape(t) + "</h2>\n"; }
void HtmlReport::paragraph(const std::string& t) { body_ += "<p>" + escape(t) + "</p>\n"; }

void HtmlReport::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  body_ += "<table><tr>";
  for (const auto& h : header) body_ += "<th>" + escape(h) + "</th>";
  body_ += "</tr>\n";
  for (const auto& r : rows) {
    body_ += "<tr>";
    for (const auto& c : r) body_ += "<td>" + escape(c) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlReport::chart(const Chart& c) {
  body_ += "<figure>" + svg_chart(c) + "</figure>\n";
  ++charts_;
}

void HtmlReport::pictures(const std::vector<std::pair<std::filesystem::path, std::string>>& pngs) {
  body_ += "<div class=\"pics\">";
  for (const auto& [file, caption] : pngs) {
    const std::string bytes = read_file(file);
    std::string b64((bytes.size() + 2) / 3 * 4 + 4, '\0');
    const auto n = vtkBase64Utilities::Encode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(),
                                              reinterpret_cast<unsigned char*>(b64.data()));
    b64.resize(n);
    body_ += fmt::format(R"(<figure><img alt="{0}" src="data:image/png;base64,{1}"><figcaption>{0}</figcaption></figure>)",
                         escape(caption), b64);
  }
  body_ += "</div>\n";
}

void HtmlReport::list(const std::vector<std::string>& items) {
  body_ += "<ul>";
  for (const auto& i : items) body_ += "<li>" + escape(i) + "</li>";
  body_ += "</ul>\n";
}

std::string HtmlReport::html() const {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, "
         "initial-scale=1\"><title>" +
         escape(title_) +
         "</title><style>body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
         "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px 10px;text-align:left}"
         "th{background:#f3f3f3}figure{display:inline-block;margin:0.5em}svg{max-width:100%;height:auto}"
         ".pics img{width:380px;max-width:100%;image-rendering:pixelated;border:1px solid #ccc}</style></head><body>\n<h1>" +
         escape(title_) + "</h1>\n" + body_ + "</body></html>\n";
}

void HtmlReport::write(const std::filesystem::path& file) const {
  std::filesystem::create_directories(file.parent_path());
  write_file_atomically(file, html());
}

}  // namespace pavetwin::compare
