// A typed, shaped window into a device buffer: what a kernel binding holds,
// so that byte counts are computed from shapes in one place instead of by
// hand at each binding.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

#include "host/vulkan/buffer.h"
#include "host/vulkan/command_sequence.h"

namespace kpe::vk {

enum class ElementType { float32, float16, int8, uint8, int16, uint16, int32, uint32, int64, uint64 };

uint32_t element_bytes(ElementType type);
// "float32", "int8", ...
const char* element_type_name(ElementType type);

struct TensorView {
  const Buffer* buffer = nullptr;
  VkDeviceSize offset = 0;  // bytes from the start of the buffer
  std::vector<int64_t> shape;  // outermost first; empty: a scalar
  ElementType type = ElementType::float32;

  int64_t elements() const;
  VkDeviceSize bytes() const;
  // The storage binding of exactly these bytes. Throws kpe::DeviceError when
  // the view has no buffer, a negative dimension, or overruns its buffer.
  BufferBinding binding() const;
  // "uint32[3, 17]" for messages.
  std::string describe() const;
};

}  // namespace kpe::vk
