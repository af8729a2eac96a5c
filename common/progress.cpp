// Terminal progress line with rate and estimated time left.
#include "common/progress.h"

#include <algorithm>
#include <cmath>

#include <unistd.h>

#include <fmt/format.h>

namespace pavetwin {

Progress::Progress(std::string label, double total, std::string unit, bool enabled)
    : Progress(std::move(label), total, std::move(unit), enabled && ::isatty(STDERR_FILENO) ? stderr : nullptr) {}

Progress::Progress(std::string label, double total, std::string unit, std::FILE* out)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (!finished_ && out_ != nullptr) std::fputc('\n', out_);
}

void Progress::update(double done) {
  last_done_ = done;
  if (out_ == nullptr) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(250)) return;
  last_draw_ = now;
  draw(done);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (out_ == nullptr) return;
  draw(last_done_);
  std::fputc('\n', out_);
  std::fflush(out_);
}

void Progress::draw(double done) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(out_, "\r%s\x1b[K", line(label_, done, total_, unit_, elapsed).c_str());
  std::fflush(out_);
}

std::string Progress::duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  if (s >= 3600) return fmt::format("{}h {:02}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m {:02}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

std::string Progress::line(const std::string& label, double done, double total, const std::string& unit,
                           double elapsed_s) {
  const double fraction = total > 0 ? std::clamp(done / total, 0.0, 1.0) : 0.0;
  const double rate = elapsed_s > 0 ? done / elapsed_s : 0.0;
  std::string text = fmt::format("{}  {:5.1f} %", label, 100.0 * fraction);
  if (rate > 0) {
    text += fmt::format("  {:.3g} {}/s", rate, unit);
    text += fmt::format("  {} left", duration((total - done) / rate));
  }
  return text;
}

}  // namespace pavetwin
