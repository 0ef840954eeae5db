#include "host/extract/sequence_height.h"

#include <algorithm>

#include "engine/base/thread_pool.h"
#include "engine/kpg/amplitude_criterion.h"
#include "engine/motion/motion.h"
#include "host/pipeline/batch_plan.h"

namespace kpe {

double sequence_height(const CorpusReader& reader, int64_t n, const float* first_joints, int64_t first_frames) {
  const int64_t length = reader.kp_lengths()[n];
  const int64_t wanted = std::min(length, kHeightFrames);
  if (first_frames >= wanted) return standing_height(first_joints, first_frames);
  const SequenceRange head{n, 1, wanted, false, wanted < length, 0, wanted};
  MotionBatch batch;
  ThreadPool pool(1);
  reader.read_into(head, batch, pool);
  return standing_height(batch.joints.data(), wanted);
}

}  // namespace kpe
