// Moving a clip's rows between frame rates on a common clock: frame i of a
// clip at rate r is at time i / r, every clip starting at 0 (as conformance
// to 30 fps and the model's even frames are). The joint-space commands bring
// the model's 15 fps rows back to the input's own frames this way.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace kpe::joint {

// `rows` [frames, width] at `fps` -> [out_frames, width] at `out_fps`, each
// output row linearly interpolated between the two rows around its time,
// the first or last row held outside them.
std::vector<float> rows_at_rate(std::span<const float> rows, int64_t frames, double fps, int width,
                                int64_t out_frames, double out_fps);

// Which of `out_frames` frames at `out_fps` are known, from `known` [frames]
// at `fps`: a frame is known when the frames it is interpolated from (the
// two around its time, or the one at it) are.
std::vector<uint8_t> known_at_rate(std::span<const uint8_t> known, double fps, int64_t out_frames, double out_fps);

}  // namespace kpe::joint
