// A VkBuffer placed in suballocated memory. Move-only; frees its range on
// destruction (so it must not outlive its Context).
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>

#include "host/vulkan/allocator.h"
#include "host/vulkan/handle.h"

namespace kpe::vk {

enum class BufferKind {
  Device,    // storage for kernels; host-mapped on unified-memory devices
  Upload,    // host-visible staging the host writes and the device reads
  Download,  // host-visible (cached when possible) the device writes and the host reads
};

class Buffer {
 public:
  Buffer() = default;
  // `map_device_memory`: Device buffers expose mapped() (unified memory).
  Buffer(VkDevice device, MemoryAllocator& allocator, VkDeviceSize bytes, BufferKind kind,
         bool map_device_memory);
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  ~Buffer();

  VkBuffer handle() const { return buffer_.get(); }
  VkDeviceSize size() const { return size_; }
  BufferKind kind() const { return kind_; }
  // Host address of byte 0 when the host may read and write the buffer
  // directly (Upload, Download, and Device on unified memory); else null.
  std::byte* mapped() const { return mapped_; }
  const Allocation& allocation() const { return allocation_; }

 private:
  void release();

  UniqueBuffer buffer_;
  MemoryAllocator* allocator_ = nullptr;
  Allocation allocation_;
  VkDeviceSize size_ = 0;
  BufferKind kind_ = BufferKind::Device;
  std::byte* mapped_ = nullptr;
};

// "storage buffer", "upload buffer", "download buffer".
const char* buffer_kind_name(BufferKind kind);

}  // namespace kpe::vk
