// The Vulkan runtime's device-free logic on synthetic data: device specs,
// the order devices are chosen in, result names, free lists.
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

}  // namespace
}  // namespace kpe::vk
