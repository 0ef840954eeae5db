#include "engine/kp/extract.h"

#include <cmath>

#include "engine/base/error.h"

namespace kpe {

void check_settings(const ExtractSettings& settings) {
  if (!(settings.threshold >= 0.0) || !std::isfinite(settings.threshold))
    throw Error("threshold " + std::to_string(settings.threshold) + " is not a non-negative number");
  if (!settings.available.empty() && settings.available.size() != static_cast<size_t>(kNumPhrases))
    throw Error("availability mask has " + std::to_string(settings.available.size()) + " entries, not " +
                std::to_string(kNumPhrases));
}

void check_extractable(const MotionView& view, std::span<const std::string> names) {
  for (int64_t n = 0; n < view.sequences(); ++n) {
    const int64_t length = view.offsets[n + 1] - view.offsets[n];
    if (length >= 2) continue;
    std::string message = "sequence ";
    if (n < static_cast<int64_t>(names.size()))
      message.append("'").append(names[n]).append("'");
    else
      message.append("#").append(std::to_string(n));
    message.append(": ").append(std::to_string(length)).append(" frame(s); Kinematic Phrases need at least 2");
    throw InputError(message);
  }
}

}  // namespace kpe
