#include "host/vulkan/buffer_growth.h"

#include <algorithm>

#include "host/vulkan/context.h"

namespace kpe::vk {

VkDeviceSize round_up_to_growth_step(VkDeviceSize bytes) {
  return (bytes + kBufferGrowthStep - 1) / kBufferGrowthStep * kBufferGrowthStep;
}

void grow_to_fit(Context& context, Buffer& buffer, VkDeviceSize bytes, BufferKind kind) {
  bytes = std::max<VkDeviceSize>(bytes, 1);
  if (buffer.handle() != VK_NULL_HANDLE && buffer.size() >= bytes && buffer.kind() == kind) return;
  buffer = context.create_buffer(round_up_to_growth_step(bytes), kind);
}

}  // namespace kpe::vk
