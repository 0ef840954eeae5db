// Grow-to-fit device buffers: kept while requests fit, replaced by whole
// MiB when they outgrow them.
#include <gtest/gtest.h>

#include "host/vulkan/buffer_growth.h"
#include "host/vulkan/context.h"
#include "tests/support/vulkan_test_support.h"

namespace kpe::vk {
namespace {

using BufferGrowth = testing::VulkanTest;

constexpr VkDeviceSize kMiB = VkDeviceSize{1} << 20;

TEST(BufferGrowthStep, RoundsUpToWholeMiB) {
  EXPECT_EQ(round_up_to_growth_step(0), 0u);
  EXPECT_EQ(round_up_to_growth_step(1), kMiB);
  EXPECT_EQ(round_up_to_growth_step(kMiB), kMiB);
  EXPECT_EQ(round_up_to_growth_step(kMiB + 1), 2 * kMiB);
  EXPECT_EQ(round_up_to_growth_step(3 * kMiB - 7), 3 * kMiB);
}

TEST_F(BufferGrowth, GrowsToTheLargestRequestOnly) {
  Buffer buffer;
  grow_to_fit(context(), buffer, 10);
  EXPECT_EQ(buffer.size(), kMiB);
  const VkBuffer first = buffer.handle();
  grow_to_fit(context(), buffer, kMiB);  // fits: kept
  EXPECT_EQ(buffer.handle(), first);
  grow_to_fit(context(), buffer, kMiB + 1);  // outgrows: 2 MiB
  EXPECT_EQ(buffer.size(), 2 * kMiB);
  const VkBuffer second = buffer.handle();
  grow_to_fit(context(), buffer, 100);  // smaller: kept, never shrinks
  EXPECT_EQ(buffer.handle(), second);
  EXPECT_EQ(buffer.size(), 2 * kMiB);
  grow_to_fit(context(), buffer, 0);  // empty requests still leave a bindable buffer
  EXPECT_EQ(buffer.handle(), second);

  Buffer empty;
  grow_to_fit(context(), empty, 0);
  EXPECT_EQ(empty.size(), kMiB);
}

}  // namespace
}  // namespace kpe::vk
