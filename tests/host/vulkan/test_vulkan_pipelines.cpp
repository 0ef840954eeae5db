// Vulkan pipelines and command sequences: the pipeline cache, errors of
// pipelines, dispatches and bindings, submission rules, sequences in flight
// and submitted again, timestamps; checked against plain CPU loops.
#include <gtest/gtest.h>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <memory>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "host/vulkan/command_sequence.h"
#include "host/vulkan/context.h"
#include "host/vulkan/device_select.h"
#include "host/vulkan/free_list.h"
#include "host/vulkan/result.h"
#include "kpe_vulkan_test_shaders.h"
#include "tests/host/vulkan/runtime_test_kernels.h"
#include "tests/support/vulkan_test_support.h"

namespace kpe::vk {
namespace {

using namespace runtime_test;

// ---------------------------------------------------------------------------
// Pipelines, limits and sequences.

TEST_F(VulkanRuntime, PipelineCacheReturnsOnePipelinePerKey) {
  Context& ctx = context();
  const Pipeline& first = ctx.pipeline(saxpy_desc(64));
  size_t cached = ctx.pipelines().size();
  EXPECT_EQ(&ctx.pipeline(saxpy_desc(64)), &first);
  EXPECT_EQ(ctx.pipelines().size(), cached);
  const Pipeline& wider = ctx.pipeline(saxpy_desc(128));
  EXPECT_NE(&wider, &first);
  EXPECT_NE(wider.handle(), first.handle());
  EXPECT_NE(&ctx.pipeline(mirror_desc(0.5f)), &ctx.pipeline(mirror_desc(2.0f)));
  std::vector<uint32_t> copy(shaders::vulkan_test::runtime_saxpy().begin(), shaders::vulkan_test::runtime_saxpy().end());
  PipelineDesc same_code = saxpy_desc(64);
  same_code.spirv = copy;
  EXPECT_EQ(&ctx.pipeline(same_code), &first);
}

TEST_F(VulkanRuntime, PipelineErrorsAreClear) {
  Context& ctx = context();
  PipelineDesc impostor = saxpy_desc(64);
  impostor.spirv = shaders::vulkan_test::runtime_mirror();
  ctx.pipeline(saxpy_desc(64));
  expect_error([&] { ctx.pipeline(impostor); },
               "two different shaders are both named 'runtime_saxpy'");
  std::vector<uint32_t> garbage = {1, 2, 3, 4, 5, 6};
  expect_error(
      [&] {
        ctx.pipeline({"garbage", garbage, std::vector<BindingDesc>(1), 0, {}});
      },
      "shader 'garbage': not SPIR-V");
  PipelineDesc odd_push = saxpy_desc(32);
  odd_push.push_constant_bytes = 6;
  expect_error([&] { ctx.pipeline(odd_push); }, "6 bytes of push constants");
}

TEST_F(VulkanRuntime, DispatchBeyondWorkgroupLimitIsRejected) {
  Context& ctx = context();
  Buffer x = ctx.create_buffer(64), y = ctx.create_buffer(64);
  CommandSequence sequence(ctx);
  sequence.begin();
  sequence.bind_pipeline(ctx.pipeline(saxpy_desc()));
  sequence.bind_buffers({x, y});
  sequence.push_constants(SaxpyParams{1.0f, 16});
  uint32_t limit = ctx.info().max_workgroup_count[0];
  expect_error([&] { sequence.dispatch(limit + 1); },
               "dispatch of " + std::to_string(limit + 1) +
                   " x 1 x 1 workgroups for 'runtime_saxpy' exceeds the device limit");
  EXPECT_NO_THROW(sequence.dispatch(1));
  sequence.submit();
  sequence.wait();
}

TEST_F(VulkanRuntime, BindingBeyondStorageRangeIsRejected) {
  Context& ctx = context();
  VkDeviceSize limit = ctx.max_binding_bytes();
  Buffer small = ctx.create_buffer(256);
  CommandSequence sequence(ctx);
  sequence.begin();
  sequence.bind_pipeline(ctx.pipeline(saxpy_desc()));
  expect_error(
      [&] {
        sequence.bind_buffers({small, BufferBinding(small, 0, limit + 4)});
      },
      "limit for one storage binding (maxStorageBufferRange)");
  if (limit > (VkDeviceSize{256} << 20)) return;  // a real oversized buffer only where cheap
  Buffer big = ctx.create_buffer(limit + 256);
  expect_error([&] { sequence.bind_buffers({small, big}); }, "binding 1 of 'runtime_saxpy'");
  EXPECT_NO_THROW(sequence.bind_buffers({small, BufferBinding(big, 0, limit)}));
}

TEST_F(VulkanRuntime, BindingsAreChecked) {
  Context& ctx = context();
  Buffer a = ctx.create_buffer(256), b = ctx.create_buffer(256);
  CommandSequence sequence(ctx);
  expect_error([&] { sequence.bind_pipeline(ctx.pipeline(saxpy_desc())); }, "call begin() first");
  sequence.begin();
  sequence.bind_pipeline(ctx.pipeline(saxpy_desc()));
  expect_error([&] { sequence.dispatch(1); }, "before bind_buffers");
  expect_error([&] { sequence.bind_buffers({a}); }, "takes 2 buffers, 1 given");
  expect_error(
      [&] {
        sequence.bind_buffers({a, BufferBinding(b, 256)});
      },
      "past the 256 bytes buffer");
  expect_error([&] { sequence.bind_buffers({a, BufferBinding(b, 128, 200)}); }, "does not fit");
  VkDeviceSize alignment = ctx.info().min_storage_buffer_offset_alignment;
  if (alignment > 4) {
    expect_error(
        [&] {
          sequence.bind_buffers({a, BufferBinding(b, 4, 16)});
        },
        "minStorageBufferOffsetAlignment");
  }
  sequence.bind_buffers({a, b});
  expect_error([&] { sequence.dispatch(1); }, "before push_constants");
  sequence.bind_pipeline(ctx.pipeline(texels_desc()));
  expect_error([&] { sequence.bind_buffers({BufferBinding(a, 0, 40), b, b}); },
               "binding 0 of 'runtime_texels': 40 bytes is not a whole number of 16-byte texels");
  const VkDeviceSize texel_alignment = ctx.info().min_texel_buffer_offset_alignment;
  if (texel_alignment > 4) {
    expect_error([&] { sequence.bind_buffers({a, BufferBinding(b, 4, 16), b}); },
                 "binding 1 of 'runtime_texels': offset 4 is not a multiple of " + std::to_string(texel_alignment) +
                     " (minTexelBufferOffsetAlignment)");
  }
  EXPECT_NO_THROW(sequence.bind_buffers({a, b, b}));
  sequence.bind_pipeline(ctx.pipeline(saxpy_desc()));
  expect_error([&] { sequence.push_constants(uint32_t{1}); },
               "takes 8 bytes of push constants, 4 given");
}

TEST_F(VulkanRuntime, SubmitRules) {
  Context& ctx = context();
  CommandSequence sequence(ctx);
  expect_error([&] { sequence.submit(); }, "submit() before begin()");
  sequence.begin();
  sequence.submit();
  expect_error([&] { sequence.submit(); }, "submitted again before wait()");
  sequence.wait();
  EXPECT_FALSE(sequence.running());
}

TEST_F(VulkanRuntime, TwoSequencesInFlight) {
  Context& ctx = context();
  const uint32_t n = 4099;
  std::vector<float> x = random_floats(n, 11), y1 = random_floats(n, 12), y2 = random_floats(n, 13);
  Buffer x_buffer = buffer_with(ctx, x);
  Buffer y1_buffer = buffer_with(ctx, y1), y2_buffer = buffer_with(ctx, y2);
  CommandSequence first(ctx), second(ctx);
  first.begin();
  record_saxpy(ctx, first, x_buffer, y1_buffer, 0.5f, n);
  second.begin();
  record_saxpy(ctx, second, x_buffer, y2_buffer, -0.25f, n);
  first.submit();
  second.submit();
  second.wait();
  first.wait();
  EXPECT_FALSE(first.running());
  expect_near_relative(cpu_saxpy(0.5f, x, y1), read_floats(ctx, y1_buffer, n), 1e-6);
  expect_near_relative(cpu_saxpy(-0.25f, x, y2), read_floats(ctx, y2_buffer, n), 1e-6);
}

TEST_F(VulkanRuntime, RecordedSequenceCanBeSubmittedAgain) {
  Context& ctx = context();
  const uint32_t n = 777;
  std::vector<float> x = random_floats(n, 21), y = random_floats(n, 22);
  Buffer x_buffer = buffer_with(ctx, x), y_buffer = buffer_with(ctx, y);
  CommandSequence sequence(ctx);
  sequence.begin();
  record_saxpy(ctx, sequence, x_buffer, y_buffer, 1.5f, n);
  for (int run = 0; run < 2; ++run) {
    sequence.submit();
    sequence.wait();
  }
  expect_near_relative(cpu_saxpy(1.5f, x, cpu_saxpy(1.5f, x, y)), read_floats(ctx, y_buffer, n),
                       1e-6);
}

TEST_F(VulkanRuntime, TimestampsMeasureKernelTime) {
  Context& ctx = context();
  if (!ctx.timestamps_supported()) GTEST_SKIP() << "the compute queue has no timestamps";
  const uint32_t n = 65537;
  Buffer x = buffer_with(ctx, random_floats(n, 31)), y = buffer_with(ctx, random_floats(n, 32));
  CommandSequence sequence(ctx, 2);
  sequence.begin();
  uint32_t start = sequence.write_timestamp();
  record_saxpy(ctx, sequence, x, y, 1.0f, n);
  uint32_t end = sequence.write_timestamp();
  expect_error([&] { sequence.write_timestamp(); }, "more than 2 timestamps");
  expect_error([&] { sequence.elapsed_seconds(start, end); }, "not both results");
  sequence.submit();
  sequence.wait();
  double seconds = sequence.elapsed_seconds(start, end);
  EXPECT_GE(seconds, 0.0);
  EXPECT_LT(seconds, 10.0);
}

}  // namespace
}  // namespace kpe::vk
