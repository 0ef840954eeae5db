#include "engine/joint/gaps.h"

#include <vector>

namespace kpe::joint {
namespace {

// Calls gap(first, end, before, after) for each run [first, end) of unknown
// frames, before / after the known frames that bound it (-1 when none).
template <class Gap>
void for_each_gap(std::span<const uint8_t> known, const Gap& gap) {
  const int64_t frames = static_cast<int64_t>(known.size());
  for (int64_t i = 0; i < frames;) {
    if (known[i]) {
      ++i;
      continue;
    }
    int64_t end = i;
    while (end < frames && !known[end]) ++end;
    gap(i, end, i - 1, end < frames ? end : -1);
    i = end;
  }
}

// Value at frame i of a gap between `before` and `after` (either may be -1)
// of the per-frame quantity value(k, c).
template <class Value>
float blend(int64_t i, int64_t before, int64_t after, int c, const Value& value) {
  if (before < 0) return value(after, c);
  if (after < 0) return value(before, c);
  const double t = double(i - before) / double(after - before);
  return static_cast<float>(value(before, c) + t * (value(after, c) - value(before, c)));
}

}  // namespace

void fill_gaps(std::span<float> rows, std::span<const uint8_t> known, int width) {
  auto row = [&](int64_t k, int c) { return double(rows[k * width + c]); };
  for_each_gap(known, [&](int64_t first, int64_t end, int64_t before, int64_t after) {
    for (int64_t i = first; i < end; ++i)
      for (int c = 0; c < width; ++c) rows[i * width + c] = blend(i, before, after, c, row);
  });
}

void join_seams(std::span<float> decoded, std::span<const float> given, std::span<const uint8_t> known, int width) {
  auto residual = [&](int64_t k, int c) { return double(given[k * width + c]) - decoded[k * width + c]; };
  const int64_t frames = static_cast<int64_t>(known.size());
  std::vector<float> correction(decoded.size(), 0.0f);
  for_each_gap(known, [&](int64_t first, int64_t end, int64_t before, int64_t after) {
    if (before < 0 && after < 0) return;  // nothing known: the decoded motion as it is
    for (int64_t i = first; i < end; ++i)
      for (int c = 0; c < width; ++c) correction[i * width + c] = blend(i, before, after, c, residual);
  });
  for (int64_t i = 0; i < frames; ++i)
    for (int c = 0; c < width; ++c) {
      float& v = decoded[i * width + c];
      v = known[i] ? given[i * width + c] : v + correction[i * width + c];
    }
}

}  // namespace kpe::joint
