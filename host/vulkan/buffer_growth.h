// Device buffers reused across dispatches of varying size: a buffer is
// replaced only when a request outgrows it, and then sized up to whole MiB
// so that slowly growing requests do not reallocate every time.
#pragma once

#include <vulkan/vulkan.h>

#include "host/vulkan/buffer.h"

namespace kpe::vk {

class Context;

inline constexpr VkDeviceSize kBufferGrowthStep = VkDeviceSize{1} << 20;

// `bytes` rounded up to a multiple of kBufferGrowthStep (0 stays 0).
VkDeviceSize round_up_to_growth_step(VkDeviceSize bytes);

// Makes `buffer` hold at least `bytes` (at least 1 byte is always given):
// kept when it does, else replaced by a new one of the rounded size. The
// contents are not kept; the caller must not have the old buffer in flight.
void grow_to_fit(Context& context, Buffer& buffer, VkDeviceSize bytes, BufferKind kind = BufferKind::Device);

}  // namespace kpe::vk
