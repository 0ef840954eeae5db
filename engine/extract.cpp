#include "engine/extract.h"

#include "engine/error.h"

namespace kpe {

void check_extractable(const MotionView& view, std::span<const std::string> names) {
  for (int64_t n = 0; n < view.sequences(); ++n) {
    const int64_t length = view.offsets[n + 1] - view.offsets[n];
    if (length >= 2) continue;
    const std::string who = n < static_cast<int64_t>(names.size())
                                ? "'" + names[n] + "'"
                                : "#" + std::to_string(n);
    throw Error("sequence " + who + ": " + std::to_string(length) +
                " frame(s); Kinematic Phrases need at least 2");
  }
}

}  // namespace kpe
