#include "host/decode/decoder_factory.h"

#include "engine/decode/cpu_decoder.h"
#include "host/decode/device_choice.h"
#include "host/decode/vulkan_decoder.h"

namespace kpe {

std::unique_ptr<decode::Decoder> make_decoder(const std::string& device, const decode::DecoderWeights& weights,
                                              ThreadPool& pool, int64_t memory_tokens) {
  const DeviceChoice choice = choose_device(device);
  if (choice.vulkan) return decode::VulkanDecoder::open(choice.spec, weights, memory_tokens);
  return std::make_unique<decode::CpuDecoder>(weights, pool, decode::CpuDecoder::kDefaultChunkFrames, memory_tokens);
}

}  // namespace kpe
