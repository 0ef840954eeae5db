#include "host/decode/decoder_factory.h"

#include "engine/base/error.h"
#include "engine/decode/cpu_decoder.h"
#include "host/decode/vulkan_decoder.h"
#include "host/vulkan/device_select.h"

namespace kpe {

std::unique_ptr<decode::Decoder> make_decoder(const std::string& device, const decode::DecoderWeights& weights,
                                              ThreadPool& pool) {
  if (device == "cpu") return std::make_unique<decode::CpuDecoder>(weights, pool);
  if (device == "vulkan" || device.rfind("vulkan:", 0) == 0) return decode::VulkanDecoder::open(device, weights);
  if (device == "auto") {
    // Not on lavapipe, which shares the CPU decoder's cores.
    if (vk::has_gpu()) return decode::VulkanDecoder::open("vulkan", weights);
    return std::make_unique<decode::CpuDecoder>(weights, pool);
  }
  throw Error("unknown device '" + device + "' (expected cpu, vulkan, vulkan:N or auto)");
}

}  // namespace kpe
