// The corpus model: a ragged batch of sequences in KP form (the 17 KP joints,
// metres, z up, 30 fps), all frames concatenated, with offsets.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/motion/joints.h"

namespace kpe {

inline constexpr double kKpFps = 30.0;

struct MotionBatch {
  std::vector<float> joints;          // [frames, 17, 3]
  std::vector<int64_t> offsets{0};    // [sequences + 1], offsets[0] == 0
  std::vector<std::string> names;     // [sequences]
  std::vector<std::string> texts;     // empty, or [sequences]

  int64_t frames() const { return offsets.back(); }
  int64_t sequences() const { return static_cast<int64_t>(offsets.size()) - 1; }
  // Appends one sequence given as [T, 17, 3] KP joints.
  void append(std::string name, std::span<const float> kp_joints, std::string text = {});
};

// A non-owning view of consecutive sequences: frames offsets[0]..offsets[n]-1
// of `joints` (which points at frame offsets[0]).
struct MotionView {
  const float* joints = nullptr;       // [offsets[n] - offsets[0], 17, 3]
  std::span<const int64_t> offsets;    // [n + 1]

  int64_t frames() const { return offsets.back() - offsets.front(); }
  int64_t sequences() const { return static_cast<int64_t>(offsets.size()) - 1; }
};

inline MotionView view_of(const MotionBatch& b) { return {b.joints.data(), b.offsets}; }

}  // namespace kpe
