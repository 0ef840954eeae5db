// fill_buffer/read_buffer on both paths: mapped (unified memory, the shared
// test context on lavapipe) and staged (a context with map_device_buffers =
// false behaves like a discrete GPU). A kernel between fill and read proves
// the device sees what the host wrote and the host sees what it computed.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "host/vulkan/command_sequence.h"
#include "host/vulkan/host_access.h"
#include "host/vulkan/kernel.h"
#include "kpe_vulkan_test_shaders.h"
#include "tests/support/vulkan_test_support.h"

namespace kpe::vk {
namespace {

using HostAccess = testing::VulkanTest;

constexpr uint32_t kLocalSize = 64;

struct SaxpyParams {
  float a;
  uint32_t n;
};

// y = 2 x + y over n floats, x and y filled by gathers, y read by a scatter.
void check_round_trip(Context& context) {
  const uint32_t n = 1000;
  Buffer x = context.create_buffer(n * sizeof(float));
  Buffer y = context.create_buffer(n * sizeof(float));
  fill_buffer(context, x, n * sizeof(float), [&](std::byte* dst) {
    for (uint32_t i = 0; i < n; ++i) {
      const float v = static_cast<float>(i);
      std::memcpy(dst + i * sizeof(float), &v, sizeof v);
    }
  });
  fill_buffer(context, y, n * sizeof(float), [&](std::byte* dst) {
    for (uint32_t i = 0; i < n; ++i) {
      const float v = 0.5f;
      std::memcpy(dst + i * sizeof(float), &v, sizeof v);
    }
  });
  const Kernel saxpy("saxpy", {{"runtime_saxpy", shaders::vulkan_test::runtime_saxpy(), {}}}, context.info(),
                     sizeof(SaxpyParams));
  CommandSequence sequence(context, 0);
  sequence.begin();
  sequence.bind_pipeline(context.pipeline(saxpy.pipeline_desc({{0, kLocalSize}})));
  sequence.bind_buffers({x, y});
  sequence.push_constants(SaxpyParams{2.0f, n});
  sequence.dispatch((n + kLocalSize - 1) / kLocalSize);
  sequence.submit();
  sequence.wait();

  // Every other element, read in place where mapped.
  std::vector<float> odd(n / 2);
  read_buffer(context, y, n * sizeof(float), [&](const std::byte* src) {
    for (uint32_t k = 0; k < n / 2; ++k) std::memcpy(&odd[k], src + (2 * k + 1) * sizeof(float), sizeof(float));
  });
  for (uint32_t k = 0; k < n / 2; ++k) ASSERT_EQ(odd[k], 2.0f * (2 * k + 1) + 0.5f) << "element " << 2 * k + 1;
}

TEST_F(HostAccess, MappedPath) {
  if (!context().maps_device_buffers()) GTEST_SKIP() << "the device has no unified memory";
  EXPECT_NE(context().create_buffer(16).mapped(), nullptr);
  check_round_trip(context());
}

TEST_F(HostAccess, StagedPath) {
  ContextOptions options;
  options.map_device_buffers = false;
  const std::unique_ptr<Context> staged = Context::create(options);
  EXPECT_EQ(staged->create_buffer(16).mapped(), nullptr);
  check_round_trip(*staged);
}

TEST_F(HostAccess, OverrunIsAnError) {
  Buffer small = context().create_buffer(16);
  EXPECT_THROW(fill_buffer(context(), small, 17, [](std::byte*) {}), DeviceError);
  EXPECT_THROW(read_buffer(context(), small, 17, [](const std::byte*) {}), DeviceError);
}

}  // namespace
}  // namespace kpe::vk
