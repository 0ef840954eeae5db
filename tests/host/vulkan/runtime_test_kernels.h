// What the Vulkan runtime tests share (test_vulkan_runtime.cpp,
// test_vulkan_selection.cpp, test_vulkan_pipelines.cpp): the test kernels of
// host/vulkan/shaders (saxpy, texels, mirror) with their push constants, the
// buffers they read and write, and the CPU loops they are checked against.
#pragma once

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

namespace kpe::vk::runtime_test {

using VulkanRuntime = testing::VulkanTest;

inline constexpr uint32_t kLocalSize = 64;

struct SaxpyParams {
  float a;
  uint32_t n;
};

struct MirrorParams {
  uint32_t n;
};

// Runs `action` and expects a one-line kpe::Error containing `needle`.
inline void expect_error(const std::function<void()>& action, const std::string& needle) {
  try {
    action();
    ADD_FAILURE() << "expected an error containing '" << needle << "'";
  } catch (const Error& error) {
    std::string message = error.what();
    EXPECT_NE(message.find(needle), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

inline const std::vector<BindingDesc> kTwoStorageBuffers(2);

inline PipelineDesc saxpy_desc(uint32_t local_size = kLocalSize) {
  return {"runtime_saxpy", shaders::vulkan_test::runtime_saxpy(), kTwoStorageBuffers, sizeof(SaxpyParams),
          {{0, local_size}}};
}

// rgba32f and r32f texel buffers in, a storage buffer out (runtime_texels.comp).
inline PipelineDesc texels_desc() {
  return {"runtime_texels",
          shaders::vulkan_test::runtime_texels(),
          {{VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_FORMAT_R32G32B32A32_SFLOAT},
           {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_FORMAT_R32_SFLOAT},
           {}},
          sizeof(uint32_t),
          {{0, kLocalSize}}};
}

inline PipelineDesc mirror_desc(float scale) {
  return {"runtime_mirror",
          shaders::vulkan_test::runtime_mirror(),
          kTwoStorageBuffers,
          sizeof(MirrorParams),
          {{0, kLocalSize}, {1, scale}}};
}

inline uint32_t groups_for(uint32_t n) { return (n + kLocalSize - 1) / kLocalSize; }

inline std::vector<float> random_floats(size_t n, uint32_t seed) {
  std::mt19937 random(seed);
  // Positive values: a*x + y never cancels, so a relative bound is fair.
  std::uniform_real_distribution<float> value(0.5f, 2.0f);
  std::vector<float> values(n);
  for (float& v : values) v = value(random);
  return values;
}

inline Buffer buffer_with(Context& context, const std::vector<float>& values) {
  Buffer buffer = context.create_buffer(values.size() * sizeof(float));
  context.upload(buffer, values.data(), values.size() * sizeof(float));
  return buffer;
}

inline std::vector<float> read_floats(Context& context, const Buffer& buffer, size_t n) {
  std::vector<float> values(n);
  context.download(buffer, values.data(), n * sizeof(float));
  return values;
}

inline void record_saxpy(Context& context, CommandSequence& sequence, const Buffer& x, const Buffer& y,
                  float a, uint32_t n) {
  sequence.bind_pipeline(context.pipeline(saxpy_desc()));
  sequence.bind_buffers({x, y});
  sequence.push_constants(SaxpyParams{a, n});
  sequence.dispatch(groups_for(n));
}

inline std::vector<float> cpu_saxpy(float a, const std::vector<float>& x, std::vector<float> y) {
  for (size_t i = 0; i < y.size(); ++i) y[i] = a * x[i] + y[i];
  return y;
}

inline void expect_near_relative(const std::vector<float>& expected, const std::vector<float>& actual,
                          double tolerance) {
  ASSERT_EQ(expected.size(), actual.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    ASSERT_LE(std::abs(double(actual[i]) - expected[i]), tolerance * std::abs(double(expected[i])))
        << "element " << i << " of " << expected.size();
  }
}

}  // namespace kpe::vk::runtime_test
