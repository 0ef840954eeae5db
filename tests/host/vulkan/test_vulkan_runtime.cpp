// The Vulkan compute runtime: device choice, memory, transfers, pipelines and
// command sequences, checked against plain CPU loops on lavapipe (or any
// device). Device-free logic (spec parsing, selection order, free lists) is
// tested on synthetic data.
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
#include "tests/support/vulkan_test_support.h"

namespace kpe::vk {
namespace {

using VulkanRuntime = testing::VulkanTest;

constexpr uint32_t kLocalSize = 64;

struct SaxpyParams {
  float a;
  uint32_t n;
};

struct MirrorParams {
  uint32_t n;
};

// Runs `action` and expects a one-line kpe::Error containing `needle`.
void expect_error(const std::function<void()>& action, const std::string& needle) {
  try {
    action();
    ADD_FAILURE() << "expected an error containing '" << needle << "'";
  } catch (const Error& error) {
    std::string message = error.what();
    EXPECT_NE(message.find(needle), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

const std::vector<BindingDesc> kTwoStorageBuffers(2);

PipelineDesc saxpy_desc(uint32_t local_size = kLocalSize) {
  return {"runtime_saxpy", shaders::vulkan_test::runtime_saxpy(), kTwoStorageBuffers, sizeof(SaxpyParams),
          {{0, local_size}}};
}

// rgba32f and r32f texel buffers in, a storage buffer out (runtime_texels.comp).
PipelineDesc texels_desc() {
  return {"runtime_texels",
          shaders::vulkan_test::runtime_texels(),
          {{VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_FORMAT_R32G32B32A32_SFLOAT},
           {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_FORMAT_R32_SFLOAT},
           {}},
          sizeof(uint32_t),
          {{0, kLocalSize}}};
}

PipelineDesc mirror_desc(float scale) {
  return {"runtime_mirror",
          shaders::vulkan_test::runtime_mirror(),
          kTwoStorageBuffers,
          sizeof(MirrorParams),
          {{0, kLocalSize}, {1, scale}}};
}

uint32_t groups_for(uint32_t n) { return (n + kLocalSize - 1) / kLocalSize; }

std::vector<float> random_floats(size_t n, uint32_t seed) {
  std::mt19937 random(seed);
  // Positive values: a*x + y never cancels, so a relative bound is fair.
  std::uniform_real_distribution<float> value(0.5f, 2.0f);
  std::vector<float> values(n);
  for (float& v : values) v = value(random);
  return values;
}

Buffer buffer_with(Context& context, const std::vector<float>& values) {
  Buffer buffer = context.create_buffer(values.size() * sizeof(float));
  context.upload(buffer, values.data(), values.size() * sizeof(float));
  return buffer;
}

std::vector<float> read_floats(Context& context, const Buffer& buffer, size_t n) {
  std::vector<float> values(n);
  context.download(buffer, values.data(), n * sizeof(float));
  return values;
}

void record_saxpy(Context& context, CommandSequence& sequence, const Buffer& x, const Buffer& y,
                  float a, uint32_t n) {
  sequence.bind_pipeline(context.pipeline(saxpy_desc()));
  sequence.bind_buffers({x, y});
  sequence.push_constants(SaxpyParams{a, n});
  sequence.dispatch(groups_for(n));
}

std::vector<float> cpu_saxpy(float a, const std::vector<float>& x, std::vector<float> y) {
  for (size_t i = 0; i < y.size(); ++i) y[i] = a * x[i] + y[i];
  return y;
}

void expect_near_relative(const std::vector<float>& expected, const std::vector<float>& actual,
                          double tolerance) {
  ASSERT_EQ(expected.size(), actual.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    ASSERT_LE(std::abs(double(actual[i]) - expected[i]), tolerance * std::abs(double(expected[i])))
        << "element " << i << " of " << expected.size();
  }
}

// ---------------------------------------------------------------------------
// Without a device.

TEST(DeviceSpec, ParsesAutomaticAndIndexed) {
  EXPECT_FALSE(parse_device_spec("vulkan").index.has_value());
  EXPECT_EQ(parse_device_spec("vulkan:0").index, 0u);
  EXPECT_EQ(parse_device_spec("vulkan:99").index, 99u);
}

TEST(DeviceSpec, RejectsOtherSpecs) {
  for (const char* spec :
       {"gpu", "cpu", "vulkan:", "vulkan:x", "vulkan:-1", "vulkan:1x", "Vulkan"}) {
    expect_error([&] { parse_device_spec(spec); }, "expected 'vulkan' or 'vulkan:N'");
  }
}

DeviceInfo fake_device(uint32_t index, DeviceType type, bool usable = true) {
  DeviceInfo device;
  device.index = index;
  device.name = "fake " + std::to_string(index);
  device.type = type;
  device.api_version = usable ? VK_API_VERSION_1_1 : VK_API_VERSION_1_0;
  device.compute_queue_family = 0;
  return device;
}

TEST(DeviceSelect, PrefersDiscreteThenIntegratedThenVirtualThenCpu) {
  std::vector<DeviceInfo> devices = {
      fake_device(0, DeviceType::Cpu), fake_device(1, DeviceType::Virtual),
      fake_device(2, DeviceType::Integrated), fake_device(3, DeviceType::Discrete)};
  EXPECT_EQ(select_device(devices, "vulkan"), 3u);
  devices.pop_back();
  EXPECT_EQ(select_device(devices, "vulkan"), 2u);
  devices.pop_back();
  EXPECT_EQ(select_device(devices, "vulkan"), 1u);
  devices.pop_back();
  EXPECT_EQ(select_device(devices, "vulkan"), 0u);
  EXPECT_EQ(select_device(devices, "vulkan:0"), 0u);
}

TEST(DeviceSelect, SkipsUnusableDevices) {
  std::vector<DeviceInfo> devices = {fake_device(0, DeviceType::Discrete, false),
                                     fake_device(1, DeviceType::Cpu)};
  EXPECT_EQ(select_device(devices, "vulkan"), 1u);
  expect_error([&] { select_device(devices, "vulkan:0"); }, "cannot run kpe");
  devices.pop_back();
  expect_error([&] { select_device(devices, "vulkan"); }, "no usable Vulkan device");
}

TEST(DeviceSelect, OutOfRangeSaysHowManyExist) {
  std::vector<DeviceInfo> devices = {fake_device(0, DeviceType::Cpu),
                                     fake_device(1, DeviceType::Cpu)};
  expect_error([&] { select_device(devices, "vulkan:99"); },
               "'vulkan:99' does not exist: 2 Vulkan devices (vulkan:0 .. vulkan:1) found");
}

TEST(DeviceSelect, NoDeviceIsAClearError) {
  expect_error([] { select_device({}, "vulkan"); },
               "no Vulkan device found (install mesa-vulkan-drivers for lavapipe)");
}

TEST(DeviceSelect, ListingMarksTheDefault) {
  std::vector<DeviceInfo> devices = {fake_device(0, DeviceType::Cpu),
                                     fake_device(1, DeviceType::Discrete)};
  std::string listing = format_device_list(devices);
  EXPECT_NE(listing.find("vulkan:0  fake 0  [cpu]\n"), std::string::npos) << listing;
  EXPECT_NE(listing.find("vulkan:1  fake 1  [discrete]  (default)"), std::string::npos) << listing;
}

TEST(DeviceSelect, ListingShowsSubgroupsAndFeatures) {
  DeviceInfo with = fake_device(0, DeviceType::Discrete);
  with.subgroup_size = 32;
  with.subgroup_operations = VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_BALLOT_BIT;
  with.subgroup_stages = VK_SHADER_STAGE_COMPUTE_BIT;
  with.features.shader_int64 = true;
  const DeviceInfo without = fake_device(1, DeviceType::Cpu);
  std::string listing = format_device_list({with, without});
  EXPECT_NE(listing.find("    subgroups: size 32, operations basic ballot, in compute yes\n    features: int64\n"),
            std::string::npos)
      << listing;
  EXPECT_NE(listing.find("    subgroups: size 0, operations none, in compute no\n    features: none\n"),
            std::string::npos)
      << listing;
}

TEST(VulkanResult, NamesAndMessages) {
  EXPECT_EQ(result_name(VK_ERROR_OUT_OF_DEVICE_MEMORY), "VK_ERROR_OUT_OF_DEVICE_MEMORY");
  EXPECT_EQ(result_name(static_cast<VkResult>(-12345)), "VkResult(-12345)");
  expect_error(
      [] {
        check(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkCreateBuffer", "allocating 300 MiB storage buffer");
      },
      "vulkan: vkCreateBuffer failed: VK_ERROR_OUT_OF_DEVICE_MEMORY (allocating 300 MiB storage "
      "buffer)");
  EXPECT_NO_THROW(check(VK_SUCCESS, "vkCreateBuffer"));
}

TEST(FreeList, AlignsAndCoalesces) {
  FreeList list(1024);
  EXPECT_EQ(list.allocate(3, 1), 0u);
  EXPECT_EQ(list.allocate(10, 256), 256u);  // padding 3..255 stays free
  EXPECT_EQ(list.allocate(200, 4), 4u);     // and is used
  EXPECT_FALSE(list.allocate(1024, 1).has_value());
  list.release(256, 10);
  list.release(0, 3);
  list.release(4, 200);
  EXPECT_TRUE(list.all_free());
  EXPECT_EQ(list.allocate(1024, 1024), 0u);
}

TEST(FreeList, ReusesAFreedRange) {
  FreeList list(300);
  EXPECT_EQ(list.allocate(100, 4), 0u);
  EXPECT_EQ(list.allocate(100, 4), 100u);
  EXPECT_EQ(list.allocate(100, 4), 200u);
  list.release(100, 100);
  EXPECT_FALSE(list.all_free());
  EXPECT_EQ(list.allocate(100, 4), 100u);
}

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
