// Progress of long work (fraction done, rate, time left) on one redrawn terminal line.
//
// Quiet when standard error is not a terminal (CI logs, pipes) or when logging is set to quiet;
// the line is redrawn at most every 0.25 s so reporting costs nothing measurable in a time loop.
// Not thread-safe: call update() from one thread.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace pavetwin {

class Progress {
 public:
  // `total` work units named `unit` ("steps", "slices"). Shown only if `enabled` and stderr is a tty.
  Progress(std::string label, double total, std::string unit, bool enabled = true);
  // For tests and for writing to a chosen stream regardless of terminal detection.
  Progress(std::string label, double total, std::string unit, std::FILE* out);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void update(double done);
  // Draws the final state and ends the line.
  void finish();

  // The text of one progress line: "simulate  42.0 %  1.20e+05 steps/s  1m 23s left".
  static std::string line(const std::string& label, double done, double total, const std::string& unit,
                          double elapsed_s);
  // "3h 02m", "4m 05s", "12s".
  static std::string duration(double seconds);

 private:
  void draw(double done);
  std::string label_;
  std::string unit_;
  double total_;
  double last_done_ = 0.0;
  std::FILE* out_ = nullptr;  // null when quiet
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool finished_ = false;
};

}  // namespace pavetwin
