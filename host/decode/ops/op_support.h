// What every decoder op on Vulkan shares: shape checks of its tensor views
// with one-line errors, and dispatching a count of items over x and y
// workgroups as shaders/decode/flat_index.glsl reads them.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>

#include "host/vulkan/command_sequence.h"
#include "host/vulkan/tensor_view.h"

namespace kpe::vk {
struct DeviceInfo;
}

namespace kpe::decode {

// How an op's kernel reads its large inputs: `best` as storage texel
// buffers where the views allow it (the fast form on lavapipe, which loads
// a storage buffer one lane at a time at any address its compiler cannot
// prove uniform; the linear layer only on a CPU driver, see
// host/vulkan/device_kind.h), `storage_buffers` always as storage buffers
// (tests force it to check that kernel on a device that runs both),
// `texel_buffers` as texel buffers wherever the views allow it, whatever the
// device (so that tests and benchmarks run the texel kernels on a GPU too).
enum class Loads { best, storage_buffers, texel_buffers };

// Whether `view` can be bound as an rgba32f storage texel buffer on `device`:
// its offset aligned to minTexelBufferOffsetAlignment, its size whole
// texels within maxTexelBufferElements.
bool fits_quad_texels(const vk::TensorView& view, const vk::DeviceInfo& device);

// Workgroup size of every decoder kernel (spec constant 0).
inline constexpr uint32_t kOpLocalSize = 64;

// The loop iterations one invocation of a decoder kernel may run: lavapipe
// ends a shader's loops silently after 65535 iterations of an invocation
// (its loop limiter), so every op refuses work that would need more, on
// every device, rather than return truncated sums. The margin covers the
// short loops beside the long one.
inline constexpr int64_t kMaxLoopIterations = 65000;

// Throws kpe::Error "decode <op>: <what> needs N loop iterations per
// invocation, above the 65000 ..." when `iterations` exceed kMaxLoopIterations.
void check_loop_iterations(const char* op, const std::string& what, int64_t iterations);

// Throws kpe::Error "decode <op>: <role> is float32[2, 3], expected float32[2, 4]"
// unless `view` has a buffer, exactly `shape` and `type`.
void check_view(const char* op, const char* role, const vk::TensorView& view, std::initializer_list<int64_t> shape,
                vk::ElementType type = vk::ElementType::float32);

// Records one dispatch of at least `items` invocations (none for 0). Throws
// kpe::Error naming `op` when the items overflow 32-bit indices or the
// device's workgroup counts.
void dispatch_items(vk::CommandSequence& seq, const vk::DeviceInfo& device, const char* op, uint64_t items);

}  // namespace kpe::decode
