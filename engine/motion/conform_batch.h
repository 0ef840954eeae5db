// A ragged batch of whole source sequences in memory -> KP form, the
// sequences (or pieces of frames of them, at 30 fps) conformed in parallel:
// the in-memory arrays of the Python module (kpe.extract, kpe.kpg.evaluate).
// CorpusReader conforms its batches itself, because they may hold pieces of
// sequences split across batches with halo frames.
#pragma once

#include <cstdint>
#include <functional>
#include <span>

#include "engine/base/thread_pool.h"
#include "engine/motion/conform.h"
#include "engine/motion/skeleton.h"

namespace kpe {

struct SourceBatch {
  const float* joints = nullptr;     // frames offsets[0] .. offsets[N]-1, [num_joints, 3] each
  int num_joints = 0;
  std::span<const int64_t> offsets;  // [N + 1]
  SourceFormat format;               // every sequence's, unless `fps` gives its rate
  std::span<const double> fps;       // [N] rates, or empty

  int64_t sequences() const { return static_cast<int64_t>(offsets.size()) - 1; }
  SourceFormat format_of(int64_t n) const {
    SourceFormat f = format;
    if (!fps.empty()) f.fps = fps[n];
    return f;
  }
};

// Called with each piece of source frames before it is conformed: sequence
// n, the piece's first frame within it and its coordinates. It throws to
// refuse the input.
using SourcePieceCheck = std::function<void(int64_t sequence, int64_t frame, std::span<const float> values)>;

// Conforms every sequence of `source` into `out` at `kp_offsets` ([N + 1] KP
// frames, resampled_length of each sequence). Pieces run in frame order on
// `pool`, which reports the lowest failing one: an error names the first bad
// sequence, as a serial pass would.
void conform_batch(const Skeleton& skeleton, const SourceBatch& source, std::span<const int64_t> kp_offsets,
                   float* out, ThreadPool& pool, const SourcePieceCheck& check);

}  // namespace kpe
