// Dispatch sizing against odd device limits, every number computed by hand
// in the comments.
#include <gtest/gtest.h>

#include <vector>

#include "engine/base/error.h"
#include "host/vulkan/device_info.h"
#include "host/vulkan/dispatch_limits.h"

namespace kpe::vk {
namespace {

DeviceInfo limits(uint64_t binding_bytes, uint32_t workgroups_x) {
  DeviceInfo d;
  d.max_storage_buffer_range = binding_bytes;
  d.max_workgroup_count = {workgroups_x, 1, 1};
  return d;
}

TEST(DispatchLimits, WorkgroupCountBinds) {
  const BindingFootprint bindings[] = {{12, 4, 2}, {5, 1}};
  // 7 workgroups of 3 = 21; bindings allow 1000/12 - 2 = 81 and 1000/5 = 200.
  EXPECT_EQ(max_items_per_dispatch(limits(1000, 7), bindings, 3), 21);
}

TEST(DispatchLimits, BindingRangeBindsWithItsHalo) {
  const BindingFootprint bindings[] = {{12, 4, 2}, {5, 1}};
  // 1000/12 = 83, less 2 halo items: 81 (workgroups allow 1000 * 64).
  EXPECT_EQ(max_items_per_dispatch(limits(1000, 1000), bindings, 64), 81);
  // Without the halo: 83.
  const BindingFootprint no_halo[] = {{12, 4, 0}};
  EXPECT_EQ(max_items_per_dispatch(limits(1000, 1000), no_halo, 64), 83);
}

TEST(DispatchLimits, IndexRangeBinds) {
  // 1000 float elements per item: UINT32_MAX / 1000 = 4294967, less 3 halo
  // items; the 2^40-byte range allows 2^40 / 4000 - 3 = 274877903.
  const BindingFootprint wide[] = {{4000, 4, 3}};
  EXPECT_EQ(max_items_per_dispatch(limits(uint64_t{1} << 40, UINT32_MAX), wide, 1), 4294964);
  // 10 bytes as 4-byte elements is 3 elements: UINT32_MAX / 3 = 1431655765.
  const BindingFootprint ragged[] = {{10, 4, 0}};
  EXPECT_EQ(max_items_per_dispatch(limits(uint64_t{1} << 40, UINT32_MAX), ragged, 1), 1431655765);
  // Invocation ids are 32-bit too: at most UINT32_MAX items.
  const BindingFootprint tiny[] = {{1, 1, 0}};
  EXPECT_EQ(max_items_per_dispatch(limits(uint64_t{1} << 40, UINT32_MAX), tiny, 64), int64_t{UINT32_MAX});
}

TEST(DispatchLimits, NothingFitsIsZero) {
  const BindingFootprint bindings[] = {{60, 4, 1}};  // 100/60 - 1 = 0
  EXPECT_EQ(max_items_per_dispatch(limits(100, 1000), bindings, 64), 0);
}

}  // namespace
}  // namespace kpe::vk
