// The KP the paper's interpolation is given (joint_space.h interpolate):
// a known frame's phrases as extracted, an unknown frame's 0, and for
// `kpe modify` the edited cells set to their class; `kept` marks the cells
// whose given class stays (the others take D_p's estimate).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace kpe::joint {

// kp [known.size(), kKpDim]: the rows of unknown frames set to 0; kept: 1
// on every cell of a known frame, 0 elsewhere.
std::vector<uint8_t> mask_kp(std::span<float> kp, std::span<const uint8_t> known);

// Rows [first, end) of column `column`: class `value`, kept.
void apply_kp_edit(std::span<float> kp, std::span<uint8_t> kept, int64_t first, int64_t end, int column, int value);

}  // namespace kpe::joint
