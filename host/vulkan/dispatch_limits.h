// How many items (frames, tokens, rows) one dispatch may cover on a device:
// every binding within maxStorageBufferRange, every element index within 32
// bits (GLSL indexes with uint), and the workgroup count within
// maxComputeWorkGroupCount[0]. Callers split larger work along their own
// boundaries (extraction with halo frames, decoding by whole sequences).
#pragma once

#include <cstdint>
#include <span>

namespace kpe::vk {

struct DeviceInfo;

// What one binding holds per item of a dispatch.
struct BindingFootprint {
  uint64_t bytes_per_item = 0;
  uint64_t element_bytes = 4;  // the type the shader indexes the binding by
  uint64_t halo_items = 0;     // items it holds beyond the dispatch's own (neighbours)
};

// The largest item count one dispatch of `local_size` invocations per
// workgroup, one invocation per item, may cover; 0 when not even one fits.
int64_t max_items_per_dispatch(const DeviceInfo& device, std::span<const BindingFootprint> bindings,
                               uint32_t local_size);

}  // namespace kpe::vk
