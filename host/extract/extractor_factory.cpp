#include "host/extract/extractor_factory.h"

#include "engine/base/error.h"
#include "engine/kp/extract_cpu.h"
#include "host/vulkan/device_select.h"
#include "host/extract/vulkan_extractor.h"

namespace kpe {
namespace {

// "auto" takes a real GPU (discrete, integrated or virtual) when there is
// one. Without one the only Vulkan device is a CPU driver (lavapipe), which
// runs on the same cores as the CPU path; bench/ measured the CPU path
// faster there, so auto takes the CPU path.
bool has_gpu() {
  try {
    for (const vk::DeviceInfo& d : vk::list_devices())
      if (d.usable() && d.type != vk::DeviceType::Cpu && d.type != vk::DeviceType::Other) return true;
  } catch (const Error&) {
    // No loader or no driver: no GPU.
  }
  return false;
}

}  // namespace

std::unique_ptr<Extractor> make_extractor(const std::string& device, const ExtractSettings& settings,
                                          ThreadPool& pool) {
  if (device == "cpu") return std::make_unique<CpuExtractor>(settings, pool);
  if (device == "vulkan" || device.rfind("vulkan:", 0) == 0) return VulkanExtractor::open(device, settings);
  if (device == "auto") {
    if (has_gpu()) return VulkanExtractor::open("vulkan", settings);
    return std::make_unique<CpuExtractor>(settings, pool);
  }
  throw Error("unknown device '" + device + "' (expected cpu, vulkan, vulkan:N or auto)");
}

}  // namespace kpe
