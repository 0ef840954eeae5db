// How many items (frames, tokens, rows) one dispatch may cover on a device:
// every binding within maxStorageBufferRange, every element index within 32
// bits (GLSL indexes with uint), and the workgroup count within
// maxComputeWorkGroupCount[0]. Work larger than that is split into several
// dispatches.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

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

struct ItemRange {
  int64_t first = 0, count = 0;
};

// `items` in order, as consecutive ranges of at most `max_per_dispatch`
// (the last one may be shorter); none for 0 items. Throws kpe::Error when
// `max_per_dispatch` < 1 and there are items.
std::vector<ItemRange> split_items(int64_t items, int64_t max_per_dispatch);

}  // namespace kpe::vk
