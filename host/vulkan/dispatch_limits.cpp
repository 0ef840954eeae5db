#include "host/vulkan/dispatch_limits.h"

#include <algorithm>

#include "host/vulkan/device_info.h"

namespace kpe::vk {

int64_t max_items_per_dispatch(const DeviceInfo& device, std::span<const BindingFootprint> bindings,
                               uint32_t local_size) {
  constexpr int64_t kIndexRange = UINT32_MAX;
  int64_t items = std::min<int64_t>(kIndexRange, int64_t{device.max_workgroup_count[0]} * local_size);
  const int64_t range = static_cast<int64_t>(device.max_storage_buffer_range);
  for (const BindingFootprint& b : bindings) {
    if (b.bytes_per_item == 0) continue;
    const int64_t halo = static_cast<int64_t>(b.halo_items);
    const int64_t elements_per_item =
        static_cast<int64_t>((b.bytes_per_item + b.element_bytes - 1) / b.element_bytes);
    items = std::min(items, range / static_cast<int64_t>(b.bytes_per_item) - halo);
    items = std::min(items, kIndexRange / elements_per_item - halo);
  }
  return std::max<int64_t>(items, 0);
}

}  // namespace kpe::vk
