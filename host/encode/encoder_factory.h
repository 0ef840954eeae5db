// Picks the encoding path for a --device value (host/decode/device_choice.h):
// the CPU encoder or the Vulkan encoder, as make_decoder does for decoding.
#pragma once

#include <memory>
#include <string>

#include "engine/base/thread_pool.h"
#include "engine/encode/encoder.h"
#include "engine/encode/encoder_weights.h"

namespace kpe {

// `weights` and `pool` must outlive the encoder.
std::unique_ptr<encode::Encoder> make_encoder(const std::string& device, const encode::EncoderWeights& weights,
                                              ThreadPool& pool);

}  // namespace kpe
