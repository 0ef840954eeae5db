#include "engine/motion/conform_batch.h"

#include <algorithm>
#include <vector>

namespace kpe {
namespace {

// KP frames [k0, k1) of entry `entry`, conformed as one task.
struct ConformTask {
  size_t entry;
  int64_t k0, k1;
};
// KP frames per task: entries are split for parallelism.
constexpr int64_t kConformTaskFrames = 4096;

}  // namespace

SourceSpan entry_source_frames(const SourceBatch& source, const SourceEntry& e) {
  const int64_t frames = source.offsets[e.sequence + 1] - source.offsets[e.sequence];
  const double rate = source.format_of(e.sequence).fps;
  const SourceSpan span = resample_source_span(frames, rate, e.k0, e.k1);
  if (e.k1 == resampled_length(frames, rate)) return {span.first, frames};
  return {span.first, std::max(span.end, source_frame_before(frames, rate, e.k1))};
}

void conform_entries(const Skeleton& skeleton, const SourceBatch& source, std::span<const SourceEntry> entries,
                     std::span<const int64_t> out_offsets, float* out, ThreadPool& pool,
                     const SourcePieceCheck& check) {
  std::vector<ConformTask> tasks;
  for (size_t i = 0; i < entries.size(); ++i)
    for (int64_t k = entries[i].k0; k < entries[i].k1; k += kConformTaskFrames)
      tasks.push_back({i, k, std::min(entries[i].k1, k + kConformTaskFrames)});
  const int j = source.num_joints;
  pool.parallel_for(static_cast<int64_t>(tasks.size()), 1, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const ConformTask& t = tasks[i];
      const SourceEntry& e = entries[t.entry];
      const SourceSpan checked = entry_source_frames(source, {e.sequence, t.k0, t.k1});
      const int64_t sequence_frame = source.offsets[e.sequence];
      const float* joints = source.joints + (sequence_frame + checked.first - source.first_frame) * j * 3;
      check(e.sequence, checked.first, {joints, static_cast<size_t>(checked.end - checked.first) * j * 3});
      const int64_t frames = source.offsets[e.sequence + 1] - sequence_frame;
      const int64_t kp_frame = out_offsets[t.entry] + (t.k0 - e.k0);
      conform_frames_into(skeleton, joints, frames, j, source.format_of(e.sequence), t.k0, t.k1,
                          out + kp_frame * kNumJoints * 3);
    }
  });
}

void conform_batch(const Skeleton& skeleton, const SourceBatch& source, std::span<const int64_t> kp_offsets,
                   float* out, ThreadPool& pool, const SourcePieceCheck& check) {
  std::vector<SourceEntry> entries;
  for (int64_t n = 0; n < source.sequences(); ++n) entries.push_back({n, 0, kp_offsets[n + 1] - kp_offsets[n]});
  conform_entries(skeleton, source, entries, kp_offsets, out, pool, check);
}

}  // namespace kpe
