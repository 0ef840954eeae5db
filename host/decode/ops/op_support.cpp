#include "host/decode/ops/op_support.h"

#include <string>

#include "engine/base/error.h"
#include "host/vulkan/device_info.h"

namespace kpe::decode {

bool fits_quad_texels(const vk::TensorView& view, const vk::DeviceInfo& device) {
  return view.offset % device.min_texel_buffer_offset_alignment == 0 && view.bytes() % 16 == 0 &&
         view.bytes() / 16 <= device.max_texel_buffer_elements;
}

void check_view(const char* op, const char* role, const vk::TensorView& view, std::initializer_list<int64_t> shape,
                vk::ElementType type) {
  const vk::TensorView expected{nullptr, 0, std::vector<int64_t>(shape), type};
  if (view.buffer == nullptr)
    throw Error(std::string("decode ") + op + ": " + role + " " + view.describe() + " has no buffer");
  if (view.shape != expected.shape || view.type != type)
    throw Error(std::string("decode ") + op + ": " + role + " is " + view.describe() + ", expected " +
                expected.describe());
}

void check_loop_iterations(const char* op, const std::string& what, int64_t iterations) {
  if (iterations > kMaxLoopIterations)
    throw Error(std::string("decode ") + op + ": " + what + " needs " + std::to_string(iterations) +
                " loop iterations per invocation, above the " + std::to_string(kMaxLoopIterations) +
                " a kernel may run");
}

void dispatch_items(vk::CommandSequence& seq, const vk::DeviceInfo& device, const char* op, uint64_t items) {
  if (items == 0) return;
  const uint64_t groups = (items + kOpLocalSize - 1) / kOpLocalSize, max_x = device.max_workgroup_count[0];
  const uint64_t x = groups < max_x ? groups : max_x, y = (groups + x - 1) / x;
  // flat_index() is a uint over all x * y groups.
  if (x * y * kOpLocalSize > (uint64_t{1} << 32) || y > device.max_workgroup_count[1])
    throw Error(std::string("decode ") + op + ": " + std::to_string(items) +
                " invocations exceed one dispatch; split the batch");
  seq.dispatch(static_cast<uint32_t>(x), static_cast<uint32_t>(y));
}

}  // namespace kpe::decode
