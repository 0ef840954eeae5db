// Host access to a device buffer without caring where it lives: in place
// where the buffer is mapped (unified memory), else through host memory and
// a staged transfer. The callbacks see the bytes either way, so a caller
// can gather or scatter (not only memcpy) without a copy on unified memory.
// For a plain copy from or to host memory, Context::upload/download suffice.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "host/vulkan/context.h"

namespace kpe::vk {

// Throws kpe::DeviceError when `bytes` exceed the buffer (`verb`: "fill", "read").
void check_host_access(const Buffer& buffer, size_t bytes, const char* verb);

// `fill(std::byte* dst)` writes the first `bytes` bytes of `buffer`.
template <typename Fill>
void fill_buffer(Context& context, Buffer& buffer, size_t bytes, Fill&& fill) {
  check_host_access(buffer, bytes, "fill");
  if (std::byte* mapped = buffer.mapped()) {
    std::forward<Fill>(fill)(mapped);
    return;
  }
  std::vector<std::byte> host(bytes);
  std::forward<Fill>(fill)(host.data());
  context.upload(buffer, host.data(), bytes);
}

// `read(const std::byte* src)` reads the first `bytes` bytes of `buffer`.
template <typename Read>
void read_buffer(Context& context, const Buffer& buffer, size_t bytes, Read&& read) {
  check_host_access(buffer, bytes, "read");
  if (const std::byte* mapped = buffer.mapped()) {
    std::forward<Read>(read)(static_cast<const std::byte*>(mapped));
    return;
  }
  std::vector<std::byte> host(bytes);
  context.download(buffer, host.data(), bytes);
  std::forward<Read>(read)(static_cast<const std::byte*>(host.data()));
}

}  // namespace kpe::vk
