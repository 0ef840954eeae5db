// The Vulkan compute runtime: contexts, memory and transfers in each
// configuration, checked against plain CPU loops on lavapipe (or any
// device); device choice and free lists: test_vulkan_selection.cpp;
// pipelines and command sequences: test_vulkan_pipelines.cpp.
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
// Devices and contexts.

TEST_F(VulkanRuntime, EnumerationFindsADevice) {
  std::vector<DeviceInfo> devices = list_devices();
  ASSERT_FALSE(devices.empty());
  std::string listing = format_device_list(devices);
  EXPECT_NE(listing.find("vulkan:0  "), std::string::npos) << listing;
  EXPECT_NE(listing.find("(default)"), std::string::npos) << listing;
  const DeviceInfo& chosen = context().info();
  EXPECT_TRUE(chosen.usable());
  EXPECT_GT(chosen.max_storage_buffer_range, 0u);
  EXPECT_GT(chosen.max_workgroup_count[0], 0u);
  EXPECT_GT(chosen.subgroup_size, 0u);
  EXPECT_FALSE(chosen.heaps.empty());
}

TEST_F(VulkanRuntime, ContextRejectsBadSpecs) {
  size_t count = list_devices().size();
  expect_error([] { Context::create("vulkan:99"); },
               "does not exist: " + std::to_string(count) + " Vulkan device");
  expect_error([] { Context::create("gpu"); }, "unknown device 'gpu'");
  EXPECT_NO_THROW(Context::create("vulkan:0"));
}

TEST_F(VulkanRuntime, UnifiedMemoryBuffersAreMapped) {
  Context& ctx = context();
  Buffer device = ctx.create_buffer(64);
  Buffer upload = ctx.create_buffer(64, BufferKind::Upload);
  Buffer download = ctx.create_buffer(64, BufferKind::Download);
  EXPECT_EQ(device.mapped() != nullptr, ctx.maps_device_buffers());
  EXPECT_NE(upload.mapped(), nullptr);
  EXPECT_NE(download.mapped(), nullptr);
  expect_error([&] { ctx.create_buffer(0); }, "empty storage buffer");
}

TEST_F(VulkanRuntime, BufferBeyondAllocationLimitIsAnError) {
  Context& ctx = context();
  VkDeviceSize limit = ctx.info().max_allocation_bytes;
  if (limit > (VkDeviceSize{64} << 30)) GTEST_SKIP() << "allocation limit too large to probe";
  // Rejected by the allocator's limit check or by the driver; either way an error.
  expect_error([&] { ctx.create_buffer(limit + 1); }, "storage buffer");
}

// ---------------------------------------------------------------------------
// Memory.

class Allocator : public VulkanRuntime {
 protected:
  static constexpr VkDeviceSize kBlock = 1 << 20;
  void SetUp() override {
    VulkanRuntime::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    ContextOptions options;
    options.block_bytes = kBlock;
    ctx_ = Context::create(options);
  }
  std::unique_ptr<Context> ctx_;
};

TEST_F(Allocator, ManyBuffersShareOneBlockWithoutOverlap) {
  std::vector<Buffer> buffers;
  for (int i = 0; i < 200; ++i) buffers.push_back(ctx_->create_buffer(1000 + i % 7));
  EXPECT_EQ(ctx_->allocator().block_count(), 1u);
  std::vector<const Allocation*> placed;
  for (const Buffer& buffer : buffers) {
    EXPECT_EQ(buffer.allocation().memory, buffers[0].allocation().memory);
    VkMemoryRequirements requirements;
    vkGetBufferMemoryRequirements(ctx_->device(), buffer.handle(), &requirements);
    EXPECT_EQ(buffer.allocation().offset % requirements.alignment, 0u);
    placed.push_back(&buffer.allocation());
  }
  std::sort(placed.begin(), placed.end(), [](auto* a, auto* b) { return a->offset < b->offset; });
  for (size_t i = 1; i < placed.size(); ++i) {
    EXPECT_LE(placed[i - 1]->offset + placed[i - 1]->size, placed[i]->offset);
  }
}

TEST_F(Allocator, RespectsLargeAlignments) {
  Buffer probe = ctx_->create_buffer(4);
  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(ctx_->device(), probe.handle(), &requirements);
  for (VkDeviceSize alignment : {256u, 4096u, 65536u}) {
    VkMemoryRequirements odd{3, alignment, requirements.memoryTypeBits};
    Allocation allocation = ctx_->allocator().allocate(odd, {}, "test range");
    EXPECT_EQ(allocation.offset % alignment, 0u);
    ctx_->allocator().free(allocation);
  }
}

TEST_F(Allocator, FreedRangeIsReused) {
  Buffer a = ctx_->create_buffer(3000);
  auto b = std::make_unique<Buffer>(ctx_->create_buffer(3000));
  Buffer c = ctx_->create_buffer(3000);
  Allocation freed = b->allocation();
  b.reset();
  Buffer d = ctx_->create_buffer(3000);
  EXPECT_EQ(d.allocation().memory, freed.memory);
  EXPECT_EQ(d.allocation().offset, freed.offset);
}

TEST_F(Allocator, OversizedBufferGetsItsOwnBlock) {
  Buffer small = ctx_->create_buffer(100);
  EXPECT_EQ(ctx_->allocator().block_count(), 1u);
  {
    Buffer big = ctx_->create_buffer(3 * kBlock + 5);
    EXPECT_EQ(ctx_->allocator().block_count(), 2u);
    EXPECT_NE(big.allocation().memory, small.allocation().memory);
    EXPECT_EQ(big.allocation().offset, 0u);
  }
  EXPECT_EQ(ctx_->allocator().block_count(), 1u);
}

TEST_F(Allocator, KeepsOneEmptyBlock) {
  {
    std::vector<Buffer> buffers;
    for (int i = 0; i < 5; ++i) buffers.push_back(ctx_->create_buffer(kBlock / 2));
    EXPECT_EQ(ctx_->allocator().block_count(), 3u);
  }
  EXPECT_EQ(ctx_->allocator().block_count(), 1u);
}

// ---------------------------------------------------------------------------
// Contexts in each configuration: the default, descriptor sets instead of push
// descriptors, and staging copies as on a discrete GPU.

enum class Config { Default, DescriptorSets, Staging };

const char* config_text(Config config) {
  static const char* kNames[] = {"Default", "DescriptorSets", "Staging"};
  return kNames[static_cast<int>(config)];
}

void PrintTo(Config config, std::ostream* out) { *out << config_text(config); }

std::string config_name(const ::testing::TestParamInfo<Config>& info) {
  return config_text(info.param);
}

class Configured : public VulkanRuntime, public ::testing::WithParamInterface<Config> {
 protected:
  void SetUp() override {
    VulkanRuntime::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    if (GetParam() == Config::Default) {
      ctx_ = &context();
      return;
    }
    ContextOptions options;
    options.push_descriptors = GetParam() != Config::DescriptorSets;
    options.map_device_buffers = GetParam() != Config::Staging;
    owned_ = Context::create(options);
    ctx_ = owned_.get();
  }
  std::unique_ptr<Context> owned_;
  Context* ctx_ = nullptr;
};

INSTANTIATE_TEST_SUITE_P(Runtime, Configured,
                         ::testing::Values(Config::Default, Config::DescriptorSets,
                                           Config::Staging),
                         config_name);

TEST_P(Configured, UploadDownloadRoundTripsOddSizes) {
  std::mt19937 random(7);
  for (size_t bytes : {1u, 3u, 4u, 5u, 4097u, (1u << 20) + 3}) {
    std::vector<unsigned char> data(bytes);
    for (unsigned char& byte : data) byte = static_cast<unsigned char>(random());
    Buffer buffer = ctx_->create_buffer(bytes);
    ctx_->upload(buffer, data.data(), bytes);
    std::vector<unsigned char> back(bytes);
    ctx_->download(buffer, back.data(), bytes);
    EXPECT_EQ(back, data) << bytes << " bytes";
  }
}

TEST_P(Configured, UploadAndDownloadAtOffsets) {
  std::vector<unsigned char> zeros(4097, 0);
  Buffer buffer = ctx_->create_buffer(zeros.size());
  ctx_->upload(buffer, zeros.data(), zeros.size());
  const unsigned char tail[3] = {7, 8, 9};
  ctx_->upload(buffer, tail, 3, 4094);
  unsigned char back[5];
  ctx_->download(buffer, back, 5, 4092);
  EXPECT_EQ(std::vector<unsigned char>(back, back + 5),
            (std::vector<unsigned char>{0, 0, 7, 8, 9}));
  expect_error([&] { ctx_->upload(buffer, tail, 3, 4095); },
               "overruns a 4.0 KiB (4097 bytes) storage buffer");
}

TEST_P(Configured, SaxpyMatchesCpu) {
  for (uint32_t n : {1u, 7u, 1000u, 65537u}) {
    std::vector<float> x = random_floats(n, 1000 + n);
    std::vector<float> y = random_floats(n, 2000 + n);
    Buffer x_buffer = buffer_with(*ctx_, x);
    Buffer y_buffer = buffer_with(*ctx_, y);
    CommandSequence sequence(*ctx_);
    sequence.begin();
    record_saxpy(*ctx_, sequence, x_buffer, y_buffer, 1.75f, n);
    sequence.submit();
    sequence.wait();
    expect_near_relative(cpu_saxpy(1.75f, x, y), read_floats(*ctx_, y_buffer, n), 1e-6);
  }
}

TEST_P(Configured, BarrierOrdersTwoDispatches) {
  const uint32_t n = 1001;
  std::vector<float> x = random_floats(n, 3), y = random_floats(n, 4);
  Buffer x_buffer = buffer_with(*ctx_, x);
  Buffer y_buffer = buffer_with(*ctx_, y);
  Buffer result = ctx_->create_buffer(n * sizeof(float));
  CommandSequence sequence(*ctx_);
  sequence.begin();
  record_saxpy(*ctx_, sequence, x_buffer, y_buffer, 3.0f, n);
  sequence.barrier(Barrier::ComputeToCompute);
  sequence.bind_pipeline(ctx_->pipeline(mirror_desc(0.5f)));
  sequence.bind_buffers({y_buffer, result});
  sequence.push_constants(MirrorParams{n});
  sequence.dispatch(groups_for(n));
  sequence.submit();
  sequence.wait();

  std::vector<float> updated = cpu_saxpy(3.0f, x, y), expected(n);
  for (uint32_t i = 0; i < n; ++i) expected[i] = 0.5f * (updated[i] + updated[n - 1 - i]);
  expect_near_relative(expected, read_floats(*ctx_, result, n), 1e-6);
}

TEST_P(Configured, RecordedCopyFeedsADispatch) {
  const uint32_t n = 300;
  std::vector<float> x = random_floats(n, 5), y = random_floats(n, 6);
  Buffer staging = ctx_->create_buffer(n * sizeof(float), BufferKind::Upload);
  std::memcpy(staging.mapped(), x.data(), n * sizeof(float));
  Buffer x_buffer = ctx_->create_buffer(n * sizeof(float));
  Buffer y_buffer = buffer_with(*ctx_, y);
  Buffer readback = ctx_->create_buffer(n * sizeof(float), BufferKind::Download);
  CommandSequence sequence(*ctx_);
  sequence.begin();
  sequence.copy(staging, x_buffer, n * sizeof(float));
  sequence.barrier(Barrier::TransferToCompute);
  record_saxpy(*ctx_, sequence, x_buffer, y_buffer, 2.0f, n);
  sequence.barrier(Barrier::ComputeToTransfer);
  sequence.copy(y_buffer, readback, n * sizeof(float));
  sequence.submit();
  sequence.wait();
  std::vector<float> got(n);
  std::memcpy(got.data(), readback.mapped(), n * sizeof(float));
  expect_near_relative(cpu_saxpy(2.0f, x, y), got, 1e-6);
}

// More binds than one descriptor pool holds (the DescriptorSets path grows
// its pools), recorded twice so the pools are also reset and reused.
TEST_P(Configured, ManyDispatchesInOneRecording) {
  const uint32_t n = 129, dispatches = 150;
  Buffer x = buffer_with(*ctx_, std::vector<float>(n, 1.0f));
  Buffer y = buffer_with(*ctx_, std::vector<float>(n, 0.0f));
  CommandSequence sequence(*ctx_);
  for (int recording = 0; recording < 2; ++recording) {
    sequence.begin();
    for (uint32_t i = 0; i < dispatches; ++i) {
      record_saxpy(*ctx_, sequence, x, y, 1.0f, n);
      sequence.barrier(Barrier::ComputeToCompute);
    }
    sequence.submit();
    sequence.wait();
  }
  EXPECT_EQ(read_floats(*ctx_, y, n), std::vector<float>(n, 2.0f * dispatches));
}

// Texel bindings at an offset into their buffers: each recording makes its
// own views, and a re-recording (new views over other offsets) reads anew.
TEST_P(Configured, TexelBuffersReadThroughViews) {
  const uint32_t n = 333;
  const uint32_t align = static_cast<uint32_t>(std::max<uint64_t>(ctx_->info().min_texel_buffer_offset_alignment, 16));
  std::vector<float> quads = random_floats(4 * n + 4 * align, 11), singles = random_floats(n + align, 12);
  Buffer quad_buffer = buffer_with(*ctx_, quads), single_buffer = buffer_with(*ctx_, singles);
  Buffer result = ctx_->create_buffer(n * sizeof(float));
  CommandSequence sequence(*ctx_);
  for (uint32_t shift : {0u, align}) {  // bytes into both buffers
    sequence.begin();
    sequence.bind_pipeline(ctx_->pipeline(texels_desc()));
    sequence.bind_buffers({BufferBinding(quad_buffer, shift, 16 * n), BufferBinding(single_buffer, shift, 4 * n), result});
    sequence.push_constants(n);
    sequence.dispatch(groups_for(n));
    sequence.submit();
    sequence.wait();
    std::vector<float> expected(n);
    const float* q = quads.data() + shift / 4;
    const float* s = singles.data() + shift / 4;
    for (uint32_t i = 0; i < n; ++i) {
      expected[i] = q[4 * i] + 2 * q[4 * i + 1] + 3 * q[4 * i + 2] + 4 * q[4 * i + 3] + s[n - 1 - i];
    }
    SCOPED_TRACE("offset " + std::to_string(shift));
    expect_near_relative(expected, read_floats(*ctx_, result, n), 1e-5);
  }
}

}  // namespace
}  // namespace kpe::vk
