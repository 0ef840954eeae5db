// Splitting a ragged batch into dispatches that fit the device: each dispatch
// covers at most `max_frames` output frames, as pieces of sequences. A piece
// that does not start (end) its sequence carries one halo frame before
// (after) it, so a sequence of any length can span several dispatches and
// still see its neighbouring frames. Each output frame gets one word of frame
// info (layout in shaders/kp/kp_extract_layout.h, shared with the kernels):
// where its joints are in the dispatch input and whether it starts or ends
// its sequence (a per-frame word is cheaper on the device than searching a
// piece table).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "shaders/kp/kp_extract_layout.h"

namespace kpe {

// Frame info word: joints frame index in the dispatch input, and flags.
inline constexpr uint32_t kFrameStartsSequence = KP_FRAME_STARTS_SEQUENCE;
inline constexpr uint32_t kFrameEndsSequence = KP_FRAME_ENDS_SEQUENCE;
inline constexpr uint32_t kFrameIndexMask = KP_FRAME_INDEX_MASK;
static_assert(kFrameIndexMask == kFrameStartsSequence - 1 && kFrameEndsSequence == kFrameStartsSequence << 1,
              "the index takes the bits below the two flags");

struct InputRange {
  int64_t first, count;  // frames of the batch copied, in order, to the dispatch input
};

struct Dispatch {
  int64_t out_first = 0, out_frames = 0;  // output frames of the batch it computes
  int64_t in_frames = 0;                  // joints frames it reads (with halos)
  std::vector<uint32_t> frame_info;  // [out_frames]
  std::vector<InputRange> inputs;
};

// `offsets` [n + 1] of the batch, starting at 0.
// max_frames + 2 must stay below kFrameIndexMask.
std::vector<Dispatch> plan_dispatches(std::span<const int64_t> offsets, int64_t max_frames);

}  // namespace kpe
