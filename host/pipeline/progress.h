// A one-line progress bar, by default on stderr and drawn only when stderr is
// a terminal and not silenced with --quiet, at most ten times a second:
// label, bar, percentage, done/total in its unit, rate and, while the total
// is known (above 0) and not yet reached, the time left at the rate so far.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace kpe {

class Progress {
 public:
  // On stderr, drawn when draws_on(stderr, quiet). `unit` names what is
  // counted ("frames", "files", "motions"): every bar names its own, so that
  // none says frames while it counts something else.
  Progress(std::string label, int64_t total, bool quiet, std::string unit);
  // On `out`, drawn exactly when `draw` (a test captures the bar in a file).
  Progress(std::string label, int64_t total, std::FILE* out, bool draw, std::string unit);
  ~Progress();
  void advance(int64_t amount);
  void finish();

  // Whether a bar belongs on `out`: a terminal, and not quiet.
  static bool draws_on(std::FILE* out, bool quiet);
  // Seconds left as the bar shows them: "0:07", "12:05", "3:02:41" (whole
  // seconds, rounded up, so that a run with time left never shows 0:00).
  static std::string time_left_text(double seconds);

 private:
  void draw(bool final);
  std::string label_, unit_;
  int64_t total_, done_ = 0;
  std::FILE* out_;
  bool enabled_, finished_ = false;
  int drawn_width_ = 0;  // of the widest draw so far
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace kpe
