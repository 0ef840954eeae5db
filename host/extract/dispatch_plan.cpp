#include "host/extract/dispatch_plan.h"

#include <algorithm>

namespace kpe {

std::vector<Dispatch> plan_dispatches(std::span<const int64_t> offsets, int64_t max_frames) {
  std::vector<Dispatch> dispatches;
  Dispatch current;
  auto flush = [&] {
    if (current.out_frames > 0) dispatches.push_back(std::move(current));
    current = Dispatch{};
  };
  for (size_t n = 0; n + 1 < offsets.size(); ++n) {
    const int64_t begin = offsets[n], end = offsets[n + 1];
    for (int64_t pos = begin; pos < end;) {
      if (current.out_frames == max_frames) flush();
      if (current.out_frames == 0) current.out_first = pos;
      const int64_t count = std::min(end - pos, max_frames - current.out_frames);
      const bool has_prev = pos > begin, has_next = pos + count < end;
      const int64_t in_first = pos - (has_prev ? 1 : 0);
      const int64_t in_count = count + (has_prev ? 1 : 0) + (has_next ? 1 : 0);
      const int64_t in_pos = current.in_frames + (has_prev ? 1 : 0);
      for (int64_t k = 0; k < count; ++k) {
        uint32_t info = static_cast<uint32_t>(in_pos + k);
        if (pos + k == begin) info |= kFrameStartsSequence;
        if (pos + k == end - 1) info |= kFrameEndsSequence;
        current.frame_info.push_back(info);
      }
      // Consecutive whole sequences are one contiguous copy.
      if (!current.inputs.empty() && !has_prev &&
          current.inputs.back().first + current.inputs.back().count == in_first)
        current.inputs.back().count += in_count;
      else
        current.inputs.push_back({in_first, in_count});
      current.out_frames += count;
      current.in_frames += in_count;
      pos += count;
    }
  }
  flush();
  return dispatches;
}

}  // namespace kpe
