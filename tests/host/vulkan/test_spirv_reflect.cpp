// SPIR-V reflection on the test shaders and the extraction kernels, whose
// bindings and push-constant sizes are known from their GLSL, and on
// malformed modules.
#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engine/base/error.h"
#include "host/vulkan/spirv_reflect.h"
#include "kpe_kp_shaders.h"
#include "kpe_vulkan_test_shaders.h"

namespace kpe::vk {
namespace {

void expect_device_error(const std::function<void()>& action, const std::string& needle) {
  try {
    action();
    ADD_FAILURE() << "expected an error containing '" << needle << "'";
  } catch (const DeviceError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(needle), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

constexpr uint32_t kOpDecorate = 71, kBinding = 33, kDescriptorSet = 34;

// Rewrites the literal of every `OpDecorate <id> <decoration> <from>` to `to`.
std::vector<uint32_t> with_decoration(std::span<const uint32_t> spirv, uint32_t decoration, uint32_t from,
                                      uint32_t to) {
  std::vector<uint32_t> words(spirv.begin(), spirv.end());
  for (size_t at = 5; at < words.size(); at += words[at] >> 16) {
    const bool decorate = (words[at] & 0xFFFFu) == kOpDecorate && (words[at] >> 16) == 4;
    if (decorate && words[at + 2] == decoration && words[at + 3] == from) words[at + 3] = to;
  }
  return words;
}

TEST(SpirvReflect, TestShaders) {
  const ShaderInterface saxpy = reflect_spirv(shaders::vulkan_test::runtime_saxpy(), "runtime_saxpy");
  EXPECT_EQ(saxpy.bindings, std::vector<BindingDesc>(2));  // two storage buffers
  EXPECT_EQ(saxpy.push_constant_bytes, 8u);  // float a; uint n
  EXPECT_EQ(saxpy.local_size[0], 1u);        // local_size_x_id = 0 without a default
  EXPECT_EQ(saxpy.local_size_spec_ids[0], 0u);
  EXPECT_FALSE(saxpy.local_size_spec_ids[1].has_value());

  const ShaderInterface mirror = reflect_spirv(shaders::vulkan_test::runtime_mirror(), "runtime_mirror");
  EXPECT_EQ(mirror.bindings.size(), 2u);
  EXPECT_EQ(mirror.push_constant_bytes, 4u);  // uint n
  EXPECT_FALSE(mirror.has_capability(kSpirvCapabilityInt64));
}

TEST(SpirvReflect, TexelBuffersCarryTheirFormat) {
  const ShaderInterface texels = reflect_spirv(shaders::vulkan_test::runtime_texels(), "runtime_texels");
  const std::vector<BindingDesc> expected = {
      {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_FORMAT_R32G32B32A32_SFLOAT},
      {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_FORMAT_R32_SFLOAT},
      {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_FORMAT_UNDEFINED}};
  EXPECT_EQ(texels.bindings, expected);
}

// Rewrites operand `operand` (0: the result id) of every OpTypeImage from `from` to `to`.
std::vector<uint32_t> with_image_operand(std::span<const uint32_t> spirv, size_t operand, uint32_t from, uint32_t to) {
  constexpr uint32_t kOpTypeImage = 25;
  std::vector<uint32_t> words(spirv.begin(), spirv.end());
  for (size_t at = 5; at < words.size(); at += words[at] >> 16) {
    if ((words[at] & 0xFFFFu) == kOpTypeImage && words[at + 1 + operand] == from) words[at + 1 + operand] = to;
  }
  return words;
}

TEST(SpirvReflect, TexelBuffersTheRuntimeCannotBindAreErrors) {
  const std::span<const uint32_t> texels = shaders::vulkan_test::runtime_texels();
  constexpr size_t kSampled = 6, kFormat = 7;
  constexpr uint32_t kR32f = 3, kRgba16f = 2;
  expect_device_error([&] { reflect_spirv(with_image_operand(texels, kFormat, kR32f, kRgba16f), "rgba16f"); },
                      "shader 'rgba16f': binding 1 is a texel buffer of SPIR-V image format 2; the runtime binds r32f and rgba32f");
  expect_device_error([&] { reflect_spirv(with_image_operand(texels, kSampled, 2, 1), "sampled"); },
                      "binding 0 is an image; the runtime binds storage texel buffers (imageBuffer) only");
}

TEST(SpirvReflect, OffsetsVectorsArraysAndFixedLocalSize) {
  const ShaderInterface layout = reflect_spirv(shaders::vulkan_test::reflect_layout(), "reflect_layout");
  EXPECT_EQ(layout.bindings.size(), 3u);  // declared out of order
  EXPECT_EQ(layout.push_constant_bytes, 48u);
  EXPECT_EQ(layout.local_size, (std::array<uint32_t, 3>{8, 4, 2}));
  for (const auto& id : layout.local_size_spec_ids) EXPECT_FALSE(id.has_value());
}

TEST(SpirvReflect, ExtractionKernels) {
  const std::pair<const char*, std::span<const uint32_t>> kernels[] = {
      {"kp_extract_paper_int32", shaders::kp::kp_extract_paper_int32()},
      {"kp_extract_paper_int64", shaders::kp::kp_extract_paper_int64()},
      {"kp_extract_official_int32", shaders::kp::kp_extract_official_int32()},
      {"kp_extract_official_int64", shaders::kp::kp_extract_official_int64()},
  };
  for (const auto& [name, spirv] : kernels) {
    SCOPED_TRACE(name);
    const ShaderInterface k = reflect_spirv(spirv, name);
    EXPECT_EQ(k.bindings.size(), 5u);      // joints, frame info, available, kp, indicators
    EXPECT_EQ(k.push_constant_bytes, 8u);  // uint frame_count; float threshold
    EXPECT_EQ(k.local_size[0], 64u);       // KP_LOCAL_SIZE, the spec constant's default
    EXPECT_EQ(k.local_size_spec_ids[0], 0u);
    EXPECT_EQ(k.has_capability(kSpirvCapabilityInt64), std::string(name).ends_with("int64"));
  }
}

TEST(SpirvReflect, MalformedModulesAreClearErrors) {
  const std::span<const uint32_t> saxpy = shaders::vulkan_test::runtime_saxpy();
  expect_device_error([] { reflect_spirv({}, "empty"); }, "shader 'empty': not SPIR-V");
  std::vector<uint32_t> magic(saxpy.begin(), saxpy.end());
  magic[0] = 0x12345678;
  expect_device_error([&] { reflect_spirv(magic, "magic"); }, "no SPIR-V magic number");
  // The first instruction (OpCapability Shader, 2 words) cut short.
  std::vector<uint32_t> truncated(saxpy.begin(), saxpy.begin() + 6);
  expect_device_error([&] { reflect_spirv(truncated, "cut"); }, "runs past the end of the module");
  std::vector<uint32_t> zero(saxpy.begin(), saxpy.end());
  zero[5] = 0;
  expect_device_error([&] { reflect_spirv(zero, "zero"); }, "instruction at word 5 has length 0");
}

TEST(SpirvReflect, InterfacesTheRuntimeCannotBindAreErrors) {
  const std::span<const uint32_t> saxpy = shaders::vulkan_test::runtime_saxpy();
  expect_device_error([&] { reflect_spirv(with_decoration(saxpy, kBinding, 1, 3), "gap"); },
                      "shader 'gap': bindings leave a gap: 2 bindings up to binding 3");
  expect_device_error([&] { reflect_spirv(with_decoration(saxpy, kBinding, 1, 0), "twice"); },
                      "binding 0 is declared twice");
  expect_device_error([&] { reflect_spirv(with_decoration(saxpy, kDescriptorSet, 0, 1), "set"); },
                      "is in descriptor set 1; the runtime binds set 0 only");
}

}  // namespace
}  // namespace kpe::vk
