// Kernel variant choice against fake devices, and the checks a Kernel makes
// of its chosen SPIR-V (push-constant size, 64-bit integers).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/base/error.h"
#include "host/vulkan/device_info.h"
#include "host/vulkan/kernel.h"
#include "kpe_kp_shaders.h"
#include "kpe_vulkan_test_shaders.h"

namespace kpe::vk {
namespace {

constexpr VkSubgroupFeatureFlags kArithmetic = VK_SUBGROUP_FEATURE_ARITHMETIC_BIT;

DeviceInfo fake_device(bool int64, uint32_t subgroup_size, VkSubgroupFeatureFlags operations,
                       VkShaderStageFlags stages = VK_SHADER_STAGE_COMPUTE_BIT) {
  DeviceInfo d;
  d.name = "fake";
  d.features.shader_int64 = int64;
  d.subgroup_size = subgroup_size;
  d.subgroup_operations = operations;
  d.subgroup_stages = stages;
  return d;
}

// Best first: subgroup arithmetic on wide subgroups, then 64-bit, then plain.
std::vector<KernelVariant> variants() {
  const std::span<const uint32_t> spirv = shaders::vulkan_test::runtime_saxpy();
  return {{"wide_subgroups", spirv, {.subgroup_operations = kArithmetic, .min_subgroup_size = 16}},
          {"int64", spirv, {.features = {.shader_int64 = true}}},
          {"plain", spirv, {}}};
}

std::string chosen(const DeviceInfo& device) { return choose_variant("saxpy", variants(), device).name; }

TEST(KernelVariants, FirstSatisfiedVariantIsChosen) {
  EXPECT_EQ(chosen(fake_device(true, 32, kArithmetic | VK_SUBGROUP_FEATURE_BASIC_BIT)), "wide_subgroups");
  EXPECT_EQ(chosen(fake_device(true, 16, kArithmetic)), "wide_subgroups");
  EXPECT_EQ(chosen(fake_device(true, 8, kArithmetic)), "int64");        // subgroups too narrow
  EXPECT_EQ(chosen(fake_device(true, 32, VK_SUBGROUP_FEATURE_BASIC_BIT)), "int64");  // no arithmetic
  EXPECT_EQ(chosen(fake_device(true, 32, kArithmetic, VK_SHADER_STAGE_FRAGMENT_BIT)), "int64");
  EXPECT_EQ(chosen(fake_device(false, 8, 0)), "plain");
}

TEST(KernelVariants, NoSatisfiedVariantIsAClearError) {
  std::vector<KernelVariant> only_int64 = {variants()[1]};
  try {
    choose_variant("saxpy", only_int64, fake_device(false, 8, 0));
    ADD_FAILURE() << "expected an error";
  } catch (const DeviceError& error) {
    EXPECT_STREQ(error.what(),
                 "vulkan: kernel 'saxpy': device fake satisfies none of its 1 variants (int64 needs features int64)");
  }
}

TEST(KernelVariants, KernelFillsThePipelineFromItsSpirv) {
  const Kernel saxpy("saxpy", variants(), fake_device(false, 8, 0), 8);
  EXPECT_EQ(saxpy.variant().name, "plain");
  const PipelineDesc desc = saxpy.pipeline_desc({{0, 64u}});
  EXPECT_EQ(desc.name, "plain");
  EXPECT_EQ(desc.bindings.size(), 2u);
  EXPECT_EQ(desc.push_constant_bytes, 8u);
  ASSERT_EQ(desc.spec_constants.size(), 1u);
  EXPECT_EQ(desc.spirv.data(), shaders::vulkan_test::runtime_saxpy().data());
}

TEST(KernelVariants, HostPushConstantSizeMustMatch) {
  try {
    Kernel("saxpy", variants(), fake_device(false, 8, 0), 12);
    ADD_FAILURE() << "expected an error";
  } catch (const DeviceError& error) {
    EXPECT_STREQ(error.what(), "vulkan: shader 'plain': declares 8 bytes of push constants but the host passes 12");
  }
}

TEST(KernelVariants, SixtyFourBitIntegersMustBeRequired) {
  const std::vector<KernelVariant> unmarked = {{"kp_extract_paper_int64", shaders::kp::kp_extract_paper_int64(), {}}};
  EXPECT_THROW(Kernel("kp_extract_paper", unmarked, fake_device(true, 8, 0), 8), DeviceError);
  const std::vector<KernelVariant> marked = {
      {"kp_extract_paper_int64", shaders::kp::kp_extract_paper_int64(), {.features = {.shader_int64 = true}}},
      {"kp_extract_paper_int32", shaders::kp::kp_extract_paper_int32(), {}}};
  EXPECT_EQ(Kernel("kp_extract_paper", marked, fake_device(true, 8, 0), 8).variant().name, "kp_extract_paper_int64");
  EXPECT_EQ(Kernel("kp_extract_paper", marked, fake_device(false, 8, 0), 8).variant().name, "kp_extract_paper_int32");
}

}  // namespace
}  // namespace kpe::vk
