#include "engine/joint/frame_times.h"

#include <algorithm>
#include <cmath>

namespace kpe::joint {
namespace {

// The source frames around output frame i and the weight of the second.
struct Bracket {
  int64_t a = 0, b = 0;
  double t = 0;
};

Bracket bracket(int64_t i, double out_fps, int64_t frames, double fps) {
  // 1e-9 keeps a time that lands on a source frame (i / 30 at 15 fps) on it.
  const double position = std::clamp(i * fps / out_fps, 0.0, static_cast<double>(frames - 1));
  const int64_t a = std::min(static_cast<int64_t>(std::floor(position + 1e-9)), frames - 1);
  const double t = position - a;
  if (t <= 1e-9) return {a, a, 0.0};
  return {a, std::min(a + 1, frames - 1), t};
}

}  // namespace

std::vector<float> rows_at_rate(std::span<const float> rows, int64_t frames, double fps, int width,
                                int64_t out_frames, double out_fps) {
  std::vector<float> out(out_frames * width);
  for (int64_t i = 0; i < out_frames; ++i) {
    const Bracket k = bracket(i, out_fps, frames, fps);
    const float* a = rows.data() + k.a * width;
    const float* b = rows.data() + k.b * width;
    for (int c = 0; c < width; ++c) out[i * width + c] = static_cast<float>(a[c] + k.t * (double(b[c]) - a[c]));
  }
  return out;
}

std::vector<uint8_t> known_at_rate(std::span<const uint8_t> known, double fps, int64_t out_frames, double out_fps) {
  const int64_t frames = static_cast<int64_t>(known.size());
  std::vector<uint8_t> out(out_frames);
  for (int64_t i = 0; i < out_frames; ++i) {
    const Bracket k = bracket(i, out_fps, frames, fps);
    out[i] = known[k.a] && known[k.b];
  }
  return out;
}

}  // namespace kpe::joint
