// Picks the decoding path for a --device value. Only the CPU decoder exists
// so far: "cpu", and "auto" (which will prefer a real GPU once a Vulkan
// decoder implements decode::Decoder); "vulkan" and "vulkan:N" are refused
// with a usage error saying so.
#pragma once

#include <memory>
#include <string>

#include "engine/base/thread_pool.h"
#include "engine/decode/decoder.h"
#include "engine/decode/decoder_weights.h"

namespace kpe {

// `weights` and `pool` must outlive the decoder.
std::unique_ptr<decode::Decoder> make_decoder(const std::string& device, const decode::DecoderWeights& weights,
                                              ThreadPool& pool);

}  // namespace kpe
