// Splitting a ragged batch into dispatches that fit the device: each dispatch
// covers at most `max_frames` output frames, as pieces of sequences. A piece
// that does not start (end) its sequence carries one halo frame before
// (after) it, so a sequence of any length can span several dispatches and
// still see its neighbouring frames. Matches the piece layout of
// shaders/kp_extract_common.glsl.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace kpe {

inline constexpr uint32_t kPieceHasPrev = 1u, kPieceHasNext = 2u;

struct Piece {
  uint32_t out_begin, out_end;  // output frames, relative to the dispatch
  uint32_t in_first;            // joints frame (in the dispatch input) of out_begin
  uint32_t flags;               // kPieceHasPrev | kPieceHasNext
};

struct InputRange {
  int64_t first, count;  // frames of the batch copied, in order, to the dispatch input
};

struct Dispatch {
  int64_t out_first = 0, out_frames = 0;  // output frames of the batch it computes
  int64_t in_frames = 0;                  // joints frames it reads (with halos)
  std::vector<Piece> pieces;
  std::vector<InputRange> inputs;
};

// `offsets` [n + 1] of the batch, starting at 0.
std::vector<Dispatch> plan_dispatches(std::span<const int64_t> offsets, int64_t max_frames);

}  // namespace kpe
