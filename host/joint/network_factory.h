// The joint space's networks for a --device value (host/decode/device_choice.h):
// the CPU or Vulkan encoders and decoders of make_encoder and make_decoder.
#pragma once

#include <string>

#include "engine/base/thread_pool.h"
#include "engine/joint/joint_space.h"

namespace kpe {

// `pool` must outlive the networks made. An unknown device is refused here,
// before any network is made.
joint::NetworkFactory network_factory(const std::string& device, ThreadPool& pool);

}  // namespace kpe
