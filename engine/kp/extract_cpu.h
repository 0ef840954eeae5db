// The CPU reference extraction. It evaluates the indicators in float64 from
// the float32 input, so its classes are the float64 classes the Vulkan path
// is checked against.
#pragma once

#include "engine/base/thread_pool.h"
#include "engine/kp/extract.h"

namespace kpe {

class CpuExtractor final : public Extractor {
 public:
  // Extracts on `pool`, which must outlive the extractor.
  CpuExtractor(ExtractSettings settings, ThreadPool& pool);

  std::string device_name() const override { return "cpu"; }
  void extract(const MotionView& view, KpOutput out) override;

 private:
  ExtractSettings settings_;
  ThreadPool& pool_;
};

}  // namespace kpe
