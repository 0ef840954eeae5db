#include "host/extract/extractor_factory.h"

#include "engine/base/error.h"
#include "engine/kp/extract_cpu.h"
#include "host/vulkan/device_select.h"
#include "host/extract/vulkan_extractor.h"

namespace kpe {

std::unique_ptr<Extractor> make_extractor(const std::string& device, const ExtractSettings& settings,
                                          ThreadPool& pool) {
  if (device == "cpu") return std::make_unique<CpuExtractor>(settings, pool);
  if (device == "vulkan" || device.rfind("vulkan:", 0) == 0) return VulkanExtractor::open(device, settings);
  if (device == "auto") {
    if (vk::has_gpu()) return VulkanExtractor::open("vulkan", settings);
    return std::make_unique<CpuExtractor>(settings, pool);
  }
  throw Error("unknown device '" + device + "' (expected cpu, vulkan, vulkan:N or auto)");
}

}  // namespace kpe
