// Extraction: a ragged batch of KP-form motion -> int8 KP classes (and
// optionally the float indicators) for every catalog column.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/kp/catalog.h"
#include "engine/motion/motion.h"

namespace kpe {

struct ExtractSettings {
  Profile profile = Profile::paper;
  double threshold = 1e-4;
  std::vector<uint8_t> available;  // [392]; empty means all available
};

// Both arrays are [view.frames(), 392], row-major; indicators may be null.
struct KpOutput {
  int8_t* kp = nullptr;
  float* indicators = nullptr;
};

// Throws kpe::Error unless the threshold is a non-negative number and the
// availability mask is empty or has 392 entries.
void check_settings(const ExtractSettings& settings);

// Throws kpe::Error naming the first sequence shorter than 2 frames.
void check_extractable(const MotionView& view, std::span<const std::string> names = {});

class Extractor {
 public:
  virtual ~Extractor() = default;
  virtual std::string device_name() const = 0;
  virtual void extract(const MotionView& view, KpOutput out) = 0;
};

}  // namespace kpe
