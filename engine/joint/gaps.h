// The frames of a clip that are unknown (masked) during interpolation: how
// they are filled before the motion encoder sees them, and how the decoded
// motion is joined to the known frames around them.
#pragma once

#include <cstdint>
#include <span>

namespace kpe::joint {

// Each unknown row of `rows` [known.size(), width] (known[i] == 0) becomes
// the linear interpolation in frame index of the nearest known rows before
// and after it, or a copy of the one known row on its side at a clip's ends.
// The motion encoder is trained on whole clips only (tools/train_joint_space.py
// masks phrases, never motion), so it is shown a whole clip whose gaps hold
// this plain guess rather than rows it never saw. Requires a known row.
void fill_gaps(std::span<float> rows, std::span<const uint8_t> known, int width);

// Output rows: the given row at a known frame, exactly; at an unknown frame
// the decoded row plus the residual (given - decoded) at the known frames
// that bound its gap, blended linearly across the gap in frame index (the
// residual of the one bounding frame at a clip's ends), so that the motion
// is continuous at both seams and known frames are the input's. `decoded`
// becomes the output.
void join_seams(std::span<float> decoded, std::span<const float> given, std::span<const uint8_t> known, int width);

}  // namespace kpe::joint
