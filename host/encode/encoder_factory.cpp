#include "host/encode/encoder_factory.h"

#include "engine/encode/cpu_encoder.h"
#include "host/decode/device_choice.h"
#include "host/encode/vulkan_encoder.h"

namespace kpe {

std::unique_ptr<encode::Encoder> make_encoder(const std::string& device, const encode::EncoderWeights& weights,
                                              ThreadPool& pool) {
  const DeviceChoice choice = choose_device(device);
  if (choice.vulkan) return encode::VulkanEncoder::open(choice.spec, weights);
  return std::make_unique<encode::CpuEncoder>(weights, pool);
}

}  // namespace kpe
