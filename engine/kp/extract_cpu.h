// The CPU reference extraction. It evaluates the indicators in float64 from
// the float32 input, so its classes are the float64 classes the Vulkan path
// is checked against.
#pragma once

#include "engine/kp/extract.h"

namespace kpe {

class CpuExtractor final : public Extractor {
 public:
  // threads <= 0 uses every hardware thread.
  CpuExtractor(ExtractSettings settings, int threads = 0);

  std::string device_name() const override { return "cpu"; }
  void extract(const MotionView& view, KpOutput out) override;

 private:
  ExtractSettings settings_;
  int threads_;
};

}  // namespace kpe
