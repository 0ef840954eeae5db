// Packing sequences into batches whose KP-form frames fit a frame budget.
// plan_batches keeps sequences whole (a sequence longer than the budget is a
// batch of its own); plan_split_batches splits such a sequence into pieces
// of at most the budget, so that a batch never exceeds it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace kpe {

// Sequences [first, first + count) of a batch, each whole except where split:
// when `split_before`, the first sequence starts in an earlier batch and
// this one has its KP frames from `begin` on; when `split_after`, the last
// goes on in the next batch and this one ends before its KP frame `end`.
// A split is read with one halo frame beyond it (the neighbour that the
// differenced phrases and velocities of the frames next to it need).
struct SequenceRange {
  int64_t first = 0, count = 0;  // sequences [first, first + count)
  int64_t frames = 0;            // their KP-form frames in this batch, halos aside
  bool split_before = false, split_after = false;
  int64_t begin = 0;  // the first sequence's first KP frame here (0 unless split_before)
  int64_t end = 0;    // the last sequence's KP frame after this batch's (its length unless split_after)

  int64_t halo_before() const { return split_before ? 1 : 0; }
  int64_t halo_after() const { return split_after ? 1 : 0; }
};

// The offsets [n + 1] of a batch's own rows (from 0), given the offsets of
// the batch as read with its halos, whose first halo_before() and last
// halo_after() rows belong to neighbouring batches.
std::vector<int64_t> offsets_without_halos(const SequenceRange& range, std::span<const int64_t> read_offsets);

// The part of one sequence in a batch: `frames` KP frames from its frame
// `first_frame`, at row `row` of the batch's own rows (halos aside).
struct SequencePiece {
  int64_t sequence = 0;
  int64_t first_frame = 0;
  int64_t frames = 0;
  int64_t row = 0;
  bool last = false;  // the sequence ends in this batch
};

// The pieces of batch `range` of a plan over `kp_frames`, in order: for
// consumers that carry a sequence's state from batch to batch.
std::vector<SequencePiece> sequence_pieces(const SequenceRange& range, std::span<const int64_t> kp_frames);

// The memory a run has for its batches once the reader's chunk cache is
// taken out of `memory_budget`: the cache takes at most half of it. Chunks
// larger than that exceed the budget by the rest (HDF5 inflates a whole
// chunk to read any part of it, so that memory is spent in any case) rather
// than shrinking batches to a few frames.
int64_t batch_memory(int64_t memory_budget, int64_t chunk_cache_bytes);

// The frame budget of a batch: the KP frames `memory` bytes hold at
// `bytes_per_frame` each, but no more than the input has (kp_frames, the
// lengths of all its sequences), so that --memory is a ceiling, not a
// reservation: a large budget on a small input takes what the input needs.
// At least 1.
int64_t frames_per_batch(double memory, double bytes_per_frame, std::span<const int64_t> kp_frames);

// kp_frames[n] is the KP-form length of sequence n.
std::vector<SequenceRange> plan_batches(std::span<const int64_t> kp_frames, int64_t frame_budget);
// Batches of at most frame_budget frames (plus their halos), in order;
// whole sequences that fit a batch are not split.
std::vector<SequenceRange> plan_split_batches(std::span<const int64_t> kp_frames, int64_t frame_budget);

}  // namespace kpe
