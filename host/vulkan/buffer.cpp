#include "host/vulkan/buffer.h"

#include <string>
#include <utility>

#include "host/vulkan/result.h"

namespace kpe::vk {
namespace {

constexpr VkMemoryPropertyFlags kHostAccess =
    VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;

MemoryRequest memory_request(BufferKind kind, bool map_device_memory) {
  switch (kind) {
    case BufferKind::Device:
      if (map_device_memory) return {VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | kHostAccess, 0, 0};
      // Host-visible VRAM is a small window on discrete GPUs; leave it free.
      return {VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT};
    case BufferKind::Upload:
      return {kHostAccess, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT};
    case BufferKind::Download:
      // Uncached memory makes host reads crawl; cached is what downloads want.
      return {kHostAccess, VK_MEMORY_PROPERTY_HOST_CACHED_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT};
  }
  return {};
}

}  // namespace

const char* buffer_kind_name(BufferKind kind) {
  switch (kind) {
    case BufferKind::Device:
      return "storage buffer";
    case BufferKind::Upload:
      return "upload buffer";
    case BufferKind::Download:
      return "download buffer";
  }
  return "buffer";
}

Buffer::Buffer(VkDevice device, MemoryAllocator& allocator, VkDeviceSize bytes, BufferKind kind,
               bool map_device_memory)
    : allocator_(&allocator), size_(bytes), kind_(kind) {
  std::string what = format_bytes(bytes) + " " + buffer_kind_name(kind);
  if (bytes == 0) fail("cannot create an empty " + std::string(buffer_kind_name(kind)));
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = bytes;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
               VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer buffer = VK_NULL_HANDLE;
  check(vkCreateBuffer(device, &info, nullptr, &buffer), "vkCreateBuffer", "creating " + what);
  buffer_ = UniqueBuffer(device, buffer);

  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(device, buffer, &requirements);
  allocation_ = allocator.allocate(requirements, memory_request(kind, map_device_memory), what);
  VkResult bound = vkBindBufferMemory(device, buffer, allocation_.memory, allocation_.offset);
  if (bound != VK_SUCCESS) release();
  check(bound, "vkBindBufferMemory", "binding " + what);
  if (kind != BufferKind::Device || map_device_memory) mapped_ = allocation_.mapped;
}

Buffer::Buffer(Buffer&& other) noexcept
    : buffer_(std::move(other.buffer_)),
      allocator_(std::exchange(other.allocator_, nullptr)),
      allocation_(std::exchange(other.allocation_, {})),
      size_(std::exchange(other.size_, 0)),
      kind_(other.kind_),
      mapped_(std::exchange(other.mapped_, nullptr)) {}

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    release();
    buffer_ = std::move(other.buffer_);
    allocator_ = std::exchange(other.allocator_, nullptr);
    allocation_ = std::exchange(other.allocation_, {});
    size_ = std::exchange(other.size_, 0);
    kind_ = other.kind_;
    mapped_ = std::exchange(other.mapped_, nullptr);
  }
  return *this;
}

Buffer::~Buffer() { release(); }

void Buffer::release() {
  buffer_.reset();
  if (allocator_ != nullptr) allocator_->free(allocation_);
  allocator_ = nullptr;
  allocation_ = {};
  mapped_ = nullptr;
}

}  // namespace kpe::vk
