#include "host/pipeline/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kpe {

Progress::Progress(std::string label, int64_t total, bool quiet, std::string unit)
    : Progress(std::move(label), total, stderr, draws_on(stderr, quiet), std::move(unit)) {}

Progress::Progress(std::string label, int64_t total, std::FILE* out, bool draw, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      out_(out),
      enabled_(draw),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (enabled_ && !finished_) std::fputc('\n', out_);
}

bool Progress::draws_on(std::FILE* out, bool quiet) { return !quiet && isatty(fileno(out)); }

std::string Progress::time_left_text(double seconds) {
  const long long whole = static_cast<long long>(std::ceil(std::max(seconds, 0.0)));
  char text[32];
  if (whole < 3600)
    std::snprintf(text, sizeof text, "%lld:%02lld", whole / 60, whole % 60);
  else
    std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", whole / 3600, whole / 60 % 60, whole % 60);
  return text;
}

void Progress::advance(int64_t amount) {
  done_ += amount;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(false);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  draw(true);
  finished_ = true;
}

void Progress::draw(bool final) {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = total_ > 0 ? static_cast<double>(done_) / total_ : 1.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  const double rate = seconds > 0 ? done_ / seconds : 0.0;
  // Millions where the counts are frames, whole numbers where they are files.
  char rate_text[48];
  if (rate >= 1e5)
    std::snprintf(rate_text, sizeof rate_text, "%.2f M %s/s", rate / 1e6, unit_.c_str());
  else
    std::snprintf(rate_text, sizeof rate_text, "%.0f %s/s", rate, unit_.c_str());
  // The time left, while there is some and a rate to reckon it from; a bar
  // whose total is unknown (0) has none.
  const bool counting = !final && total_ > 0 && done_ < total_ && rate > 0;
  const std::string time_left = counting ? "  ETA " + time_left_text((total_ - done_) / rate) : "";
  const int width = std::fprintf(out_, "\r%s [%.*s%*s] %5.1f%%  %lld/%lld %s  %s%s", label_.c_str(), filled,
                                 "##############################", kWidth - filled, "", 100.0 * fraction,
                                 static_cast<long long>(done_), static_cast<long long>(total_), unit_.c_str(),
                                 rate_text, time_left.c_str());
  // Blanks over what a longer draw left (the ETA the final line drops).
  if (width < drawn_width_) std::fprintf(out_, "%*s", drawn_width_ - width, "");
  drawn_width_ = std::max(drawn_width_, width);
  if (final) std::fputc('\n', out_);
  std::fflush(out_);
}

}  // namespace kpe
