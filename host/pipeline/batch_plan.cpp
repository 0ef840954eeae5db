#include "host/pipeline/batch_plan.h"

#include <algorithm>

namespace kpe {

int64_t batch_memory(int64_t memory_budget, int64_t chunk_cache_bytes) {
  return std::max(memory_budget / 2, memory_budget - chunk_cache_bytes);
}

int64_t frames_per_batch(double memory, double bytes_per_frame, std::span<const int64_t> kp_frames) {
  int64_t total = 0;
  for (int64_t n : kp_frames) total += n;
  const double fit = memory / bytes_per_frame;
  return std::max<int64_t>(1, fit < static_cast<double>(total) ? static_cast<int64_t>(fit) : total);
}

std::vector<int64_t> offsets_without_halos(const SequenceRange& range, std::span<const int64_t> read_offsets) {
  std::vector<int64_t> own(read_offsets.begin(), read_offsets.end());
  for (size_t n = 1; n < own.size(); ++n) own[n] -= range.halo_before();
  own.back() -= range.halo_after();
  return own;
}

std::vector<SequencePiece> sequence_pieces(const SequenceRange& range, std::span<const int64_t> kp_frames) {
  std::vector<SequencePiece> pieces;
  int64_t row = 0;
  for (int64_t i = 0; i < range.count; ++i) {
    const int64_t n = range.first + i;
    const int64_t begin = i == 0 ? range.begin : 0;
    const int64_t end = i == range.count - 1 ? range.end : kp_frames[n];
    pieces.push_back({n, begin, end - begin, row, end == kp_frames[n]});
    row += end - begin;
  }
  return pieces;
}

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
    current.end = kp_frames[n];
  }
  if (current.count > 0) batches.push_back(current);
  return batches;
}

std::vector<SequenceRange> plan_split_batches(std::span<const int64_t> kp_frames, int64_t frame_budget) {
  frame_budget = std::max<int64_t>(1, frame_budget);
  std::vector<SequenceRange> batches;
  SequenceRange current;
  auto flush = [&] {
    if (current.count > 0) batches.push_back(current);
    current = SequenceRange{};
  };
  for (int64_t n = 0; n < static_cast<int64_t>(kp_frames.size()); ++n) {
    const int64_t length = kp_frames[n];
    // A sequence that fits an empty batch but not this one starts the next.
    if (current.frames + length > frame_budget && length <= frame_budget) flush();
    for (int64_t pos = 0; pos < length;) {
      if (current.frames == frame_budget) flush();
      const int64_t take = std::min(length - pos, frame_budget - current.frames);
      // Only a batch just flushed is empty at a piece after a sequence's first.
      if (current.count == 0) {
        current.first = n;
        current.split_before = pos > 0;
        current.begin = pos;
      }
      if (pos == 0 || current.count == 0) ++current.count;
      current.frames += take;
      pos += take;
      current.end = pos;
      current.split_after = pos < length;
    }
  }
  flush();
  return batches;
}

}  // namespace kpe
