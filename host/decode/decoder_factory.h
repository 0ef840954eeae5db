// Picks the decoding path for a --device value (device_choice.h): "cpu",
// "vulkan", "vulkan:N" or "auto" (the Vulkan decoder on a real GPU when one
// exists, otherwise the CPU decoder: a CPU driver such as lavapipe shares the
// CPU path's cores).
#pragma once

#include <memory>
#include <string>

#include "engine/base/thread_pool.h"
#include "engine/decode/decoder.h"
#include "engine/decode/decoder_weights.h"

namespace kpe {

// `weights` and `pool` must outlive the decoder; `memory_tokens` latents per
// sequence (1: z; 2: the joint space's [z_m, z_p]).
std::unique_ptr<decode::Decoder> make_decoder(const std::string& device, const decode::DecoderWeights& weights,
                                              ThreadPool& pool, int64_t memory_tokens = 1);

}  // namespace kpe
