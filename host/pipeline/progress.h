// A one-line progress bar, by default on stderr and drawn only when stderr is
// a terminal and not silenced with --quiet, at most ten times a second.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace kpe {

class Progress {
 public:
  // On stderr, drawn when draws_on(stderr, quiet). `unit` names what is
  // counted ("frames", "files").
  Progress(std::string label, int64_t total, bool quiet, std::string unit = "frames");
  // On `out`, drawn exactly when `draw` (a test captures the bar in a file).
  Progress(std::string label, int64_t total, std::FILE* out, bool draw, std::string unit = "frames");
  ~Progress();
  void advance(int64_t amount);
  void finish();

  // Whether a bar belongs on `out`: a terminal, and not quiet.
  static bool draws_on(std::FILE* out, bool quiet);

 private:
  void draw(bool final);
  std::string label_, unit_;
  int64_t total_, done_ = 0;
  std::FILE* out_;
  bool enabled_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace kpe
