#include "host/pipeline/batch_plan.h"

namespace kpe {

std::vector<SequenceRange> plan_batches(std::span<const int64_t> kp_frames, int64_t frame_budget) {
  std::vector<SequenceRange> batches;
  SequenceRange current;
  for (int64_t n = 0; n < static_cast<int64_t>(kp_frames.size()); ++n) {
    if (current.count > 0 && current.frames + kp_frames[n] > frame_budget) {
      batches.push_back(current);
      current = {n, 0, 0};
    }
    if (current.count == 0) current.first = n;
    ++current.count;
    current.frames += kp_frames[n];
  }
  if (current.count > 0) batches.push_back(current);
  return batches;
}

}  // namespace kpe
