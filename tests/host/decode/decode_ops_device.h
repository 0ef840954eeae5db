// What the decoder-op tests on Vulkan share: tensors moved to and from the
// device, one recording run and waited for, and the test fixture.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/base/thread_pool.h"
#include "host/vulkan/command_sequence.h"
#include "host/vulkan/context.h"
#include "host/vulkan/tensor_view.h"
#include "tests/support/vulkan_test_support.h"

namespace kpe_test {

namespace vk = kpe::vk;

// A device buffer holding one tensor, and its view.
struct DeviceTensor {
  vk::Buffer buffer;
  vk::TensorView view;
};

template <typename T>
DeviceTensor to_device(vk::Context& context, const std::vector<T>& values, std::vector<int64_t> shape,
                       vk::ElementType type = vk::ElementType::float32) {
  DeviceTensor t{context.create_buffer(std::max<size_t>(values.size() * sizeof(T), 4)), {}};
  t.view = {&t.buffer, 0, std::move(shape), type};
  if (!values.empty()) context.upload(t.buffer, values.data(), values.size() * sizeof(T));
  return t;
}

inline DeviceTensor zeros(vk::Context& context, std::vector<int64_t> shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return to_device(context, std::vector<float>(n), std::move(shape));
}

inline std::vector<float> from_device(vk::Context& context, const DeviceTensor& t) {
  std::vector<float> values(t.view.elements());
  context.download(t.buffer, values.data(), values.size() * sizeof(float));
  return values;
}

inline DeviceTensor offsets_to_device(vk::Context& context, const std::vector<int64_t>& offsets) {
  const std::vector<uint32_t> words(offsets.begin(), offsets.end());
  return to_device(context, words, {static_cast<int64_t>(words.size())}, vk::ElementType::uint32);
}

// Records what `record` records into one sequence, runs it and waits.
template <typename Record>
void run(vk::Context& context, Record&& record) {
  vk::CommandSequence seq(context);
  seq.begin();
  record(seq);
  seq.submit();
  seq.wait();
}

class DecodeOps : public vk::testing::VulkanTest {
 protected:
  kpe::ThreadPool pool_{2};
};

}  // namespace kpe_test
