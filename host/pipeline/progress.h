// A one-line progress bar on stderr, drawn only when stderr is a terminal and
// not silenced with --quiet, at most ten times a second.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace kpe {

class Progress {
 public:
  Progress(std::string label, int64_t total, bool quiet);
  ~Progress();
  void advance(int64_t amount);
  void finish();

 private:
  void draw(bool final);
  std::string label_;
  int64_t total_, done_ = 0;
  bool enabled_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace kpe
