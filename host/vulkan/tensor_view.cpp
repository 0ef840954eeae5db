#include "host/vulkan/tensor_view.h"

#include "host/vulkan/result.h"

namespace kpe::vk {

uint32_t element_bytes(ElementType type) {
  switch (type) {
    case ElementType::int8:
    case ElementType::uint8:
      return 1;
    case ElementType::float16:
    case ElementType::int16:
    case ElementType::uint16:
      return 2;
    case ElementType::float32:
    case ElementType::int32:
    case ElementType::uint32:
      return 4;
    case ElementType::int64:
    case ElementType::uint64:
      return 8;
  }
  return 0;
}

const char* element_type_name(ElementType type) {
  switch (type) {
    case ElementType::float32: return "float32";
    case ElementType::float16: return "float16";
    case ElementType::int8: return "int8";
    case ElementType::uint8: return "uint8";
    case ElementType::int16: return "int16";
    case ElementType::uint16: return "uint16";
    case ElementType::int32: return "int32";
    case ElementType::uint32: return "uint32";
    case ElementType::int64: return "int64";
    case ElementType::uint64: return "uint64";
  }
  return "unknown";
}

int64_t TensorView::elements() const {
  int64_t count = 1;
  for (int64_t extent : shape) {
    if (extent < 0) fail("tensor " + describe() + " has a negative dimension");
    count *= extent;
  }
  return count;
}

VkDeviceSize TensorView::bytes() const {
  return static_cast<VkDeviceSize>(elements()) * element_bytes(type);
}

BufferBinding TensorView::binding() const {
  if (buffer == nullptr) fail("tensor " + describe() + " has no buffer");
  const VkDeviceSize size = bytes();
  if (offset > buffer->size() || size > buffer->size() - offset)
    fail("tensor " + describe() + " (" + format_bytes(size) + " at offset " + std::to_string(offset) +
         ") overruns its " + format_bytes(buffer->size()) + " buffer");
  return BufferBinding(*buffer, offset, size);
}

std::string TensorView::describe() const {
  std::string text = std::string(element_type_name(type)) + "[";
  for (size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
  return text + "]";
}

}  // namespace kpe::vk
