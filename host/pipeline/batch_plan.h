// Packing sequences into batches of whole sequences whose KP-form frames fit a
// frame budget; a sequence longer than the budget is a batch of its own.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace kpe {

struct SequenceRange {
  int64_t first = 0, count = 0;  // sequences [first, first + count)
  int64_t frames = 0;            // their KP-form frames
};

// kp_frames[n] is the KP-form length of sequence n.
std::vector<SequenceRange> plan_batches(std::span<const int64_t> kp_frames, int64_t frame_budget);

}  // namespace kpe
