// Splitting a ragged batch into dispatches that fit the device: each dispatch
// covers at most `max_frames` output frames, as pieces of sequences. A piece
// that does not start (end) its sequence carries one halo frame before
// (after) it, so a sequence of any length can span several dispatches and
// still see its neighbouring frames. Each output frame gets one word of frame
// info, the layout shaders/kp_extract_common.glsl reads: where its joints
// are in the dispatch input and whether it starts or ends its sequence (a
// per-frame word is cheaper on the device than searching a piece table).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace kpe {

// Frame info word: joints frame index in the dispatch input, and flags.
inline constexpr uint32_t kFrameStartsSequence = 1u << 30;
inline constexpr uint32_t kFrameEndsSequence = 1u << 31;
inline constexpr uint32_t kFrameIndexMask = kFrameStartsSequence - 1;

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
