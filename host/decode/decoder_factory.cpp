#include "host/decode/decoder_factory.h"

#include "engine/base/error.h"
#include "engine/decode/cpu_decoder.h"

namespace kpe {

std::unique_ptr<decode::Decoder> make_decoder(const std::string& device, const decode::DecoderWeights& weights,
                                              ThreadPool& pool) {
  if (device == "cpu" || device == "auto") return std::make_unique<decode::CpuDecoder>(weights, pool);
  if (device == "vulkan" || device.rfind("vulkan:", 0) == 0)
    throw Error("device '" + device + "': this build has no Vulkan decoder yet (use --device cpu)");
  throw Error("unknown device '" + device + "' (expected cpu, vulkan, vulkan:N or auto)");
}

}  // namespace kpe
