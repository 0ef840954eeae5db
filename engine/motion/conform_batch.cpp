#include "engine/motion/conform_batch.h"

#include <algorithm>
#include <vector>

namespace kpe {
namespace {

// Source frames [begin, end) of sequence `sequence`, conformed as one task:
// a whole sequence, or a piece of one that conforms frame by frame.
struct ConformPiece {
  int64_t sequence, begin, end;
};
// Frames per piece when a sequence is split.
constexpr int64_t kConformPieceFrames = 4096;

}  // namespace

void conform_batch(const Skeleton& skeleton, const SourceBatch& source, std::span<const int64_t> kp_offsets,
                   float* out, ThreadPool& pool, const SourcePieceCheck& check) {
  const std::span<const int64_t> offsets = source.offsets;
  std::vector<ConformPiece> pieces;
  for (int64_t n = 0; n < source.sequences(); ++n) {
    const int64_t frames = offsets[n + 1] - offsets[n];
    const int64_t step = conforms_frame_by_frame(source.format_of(n)) ? kConformPieceFrames : frames;
    for (int64_t f = offsets[n]; f < offsets[n + 1]; f += step)
      pieces.push_back({n, f, std::min(offsets[n + 1], f + step)});
  }
  const int j = source.num_joints;
  pool.parallel_for(static_cast<int64_t>(pieces.size()), 1, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const ConformPiece& p = pieces[i];
      const float* joints = source.joints + (p.begin - offsets.front()) * j * 3;
      const int64_t frames = p.end - p.begin;
      check(p.sequence, p.begin - offsets[p.sequence], {joints, static_cast<size_t>(frames) * j * 3});
      // A piece of a sequence is its own frames at 30 fps too.
      const int64_t kp_frame = kp_offsets[p.sequence] + (p.begin - offsets[p.sequence]);
      conform_into(skeleton, joints, frames, j, source.format_of(p.sequence), out + kp_frame * kNumJoints * 3);
    }
  });
}

}  // namespace kpe
