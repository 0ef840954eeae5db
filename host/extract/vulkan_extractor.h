// Extraction on a Vulkan device with the generated kp_extract_<profile>
// kernels, in the class-store variant the device supports (host/vulkan/
// kernel.h). A batch is split into dispatches that respect the device limits
// (binding range, index range, workgroup count; host/vulkan/dispatch_limits.h);
// two buffer slots alternate so that the host fills the inputs of dispatch
// k+1 and reads the outputs of k-1 while the device computes k.
#pragma once

#include <array>
#include <memory>

#include "engine/kp/extract.h"
#include "host/extract/dispatch_plan.h"
#include "host/vulkan/buffer.h"
#include "host/vulkan/command_sequence.h"
#include "host/vulkan/context.h"
#include "host/vulkan/kernel.h"

namespace kpe {

struct VulkanTimes {
  double kernel_seconds = 0;  // device time of the dispatches (timestamps)
  double upload_seconds = 0;  // host time filling inputs
  double download_seconds = 0;  // host time reading outputs
  int64_t dispatches = 0;
};

class VulkanExtractor final : public Extractor {
 public:
  // How the kernel stores classes: 64-bit words where the device has
  // shaderInt64 (best: the int64 variant first, int32 where it does not fit),
  // or 32-bit words everywhere (int32: only that variant, also for tests).
  enum class ClassStore { best, int32 };

  // `max_frames_per_dispatch` <= 0: as large as the device limits allow.
  VulkanExtractor(vk::Context& context, ExtractSettings settings, int64_t max_frames_per_dispatch = 0,
                  ClassStore store = ClassStore::best);
  // Opens the device named by `device_spec` ("vulkan", "vulkan:N") and owns it.
  static std::unique_ptr<VulkanExtractor> open(const std::string& device_spec, ExtractSettings settings);
  ~VulkanExtractor() override;

  std::string device_name() const override;
  void extract(const MotionView& view, KpOutput out) override;

  int64_t max_frames_per_dispatch() const { return max_frames_; }
  // The kernel variant chosen for the device, e.g. "kp_extract_paper_int64".
  const std::string& kernel_variant() const { return kernel_.variant().name; }
  // Times of the last extract().
  const VulkanTimes& last_times() const { return times_; }

 private:
  struct Slot;
  void submit(Slot& slot, const Dispatch& dispatch, const MotionView& view, bool indicators);
  void collect(Slot& slot, KpOutput out, bool indicators);

  std::unique_ptr<vk::Context> owned_context_;
  vk::Context& context_;
  ExtractSettings settings_;
  vk::Kernel kernel_;
  int64_t max_frames_;
  vk::Buffer available_;
  std::array<std::unique_ptr<Slot>, 2> slots_;
  VulkanTimes times_;
};

}  // namespace kpe
