// A ragged batch of source sequences in memory -> KP form, conformed in
// parallel in pieces of KP frames. One code path for corpus files
// (CorpusReader, whose batches may hold pieces of sequences split across
// batches, with halo frames) and in-memory arrays (the Python module).
#pragma once

#include <cstdint>
#include <functional>
#include <span>

#include "engine/base/thread_pool.h"
#include "engine/motion/conform.h"
#include "engine/motion/skeleton.h"

namespace kpe {

struct SourceBatch {
  const float* joints = nullptr;     // source frames from `first_frame` on, [num_joints, 3] each
  int64_t first_frame = 0;           // the frame of `offsets`' count that joints[0] holds
  int num_joints = 0;
  std::span<const int64_t> offsets;  // [N + 1]: sequence n is frames offsets[n] .. offsets[n+1]-1
  SourceFormat format;               // every sequence's, unless `fps` gives its rate
  std::span<const double> fps;       // [N] rates, or empty

  int64_t sequences() const { return static_cast<int64_t>(offsets.size()) - 1; }
  SourceFormat format_of(int64_t n) const {
    SourceFormat f = format;
    if (!fps.empty()) f.fps = fps[n];
    return f;
  }
};

// KP frames [k0, k1) of sequence `sequence`: the whole sequence (0 to its
// resampled_length) or a piece of one.
struct SourceEntry {
  int64_t sequence, k0, k1;
};

// The source frames (of its sequence) entry `e` reads: those its KP frames
// interpolate between and on to where the next piece starts, or to the
// sequence's end for its last piece, so that every source frame is checked,
// also those resampling skips.
SourceSpan entry_source_frames(const SourceBatch& source, const SourceEntry& e);

// Called with the source frames of each piece before it is conformed:
// sequence n, the piece's first frame within it and its coordinates. It
// throws to refuse the input.
using SourcePieceCheck = std::function<void(int64_t sequence, int64_t frame, std::span<const float> values)>;

// Checks and conforms `entries` into `out`, entry i at KP frame
// out_offsets[i]. `source.joints` must hold every frame the entries read
// (entry_source_frames). Pieces run in frame order on `pool`, which reports
// the lowest failing one: an error names the first bad sequence, as a
// serial pass would.
void conform_entries(const Skeleton& skeleton, const SourceBatch& source, std::span<const SourceEntry> entries,
                     std::span<const int64_t> out_offsets, float* out, ThreadPool& pool,
                     const SourcePieceCheck& check);

// conform_entries of every whole sequence of `source`, sequence n at KP
// frame kp_offsets[n] ([N + 1], resampled_length of each sequence).
void conform_batch(const Skeleton& skeleton, const SourceBatch& source, std::span<const int64_t> kp_offsets,
                   float* out, ThreadPool& pool, const SourcePieceCheck& check);

}  // namespace kpe
