// The runtime's facade: instance, chosen device, its compute queue, command
// pool, memory allocator and pipeline cache. Create one per process and share
// it; it is used from one thread at a time. Buffers, pipelines and command
// sequences must not outlive it.
#pragma once

#include <vulkan/vulkan.h>

#include <memory>
#include <string>
#include <string_view>

#include "host/vulkan/allocator.h"
#include "host/vulkan/buffer.h"
#include "host/vulkan/device.h"
#include "host/vulkan/device_info.h"
#include "host/vulkan/handle.h"
#include "host/vulkan/instance.h"
#include "host/vulkan/pipeline_cache.h"

namespace kpe::vk {

struct ContextOptions {
  std::string device = "vulkan";                      // "vulkan" or "vulkan:N"
  VkDeviceSize block_bytes = VkDeviceSize{64} << 20;  // suballocation block size
  bool push_descriptors = true;  // use VK_KHR_push_descriptor where the device has it
  // On unified memory, map device buffers and copy with memcpy. false makes
  // every device behave like a discrete GPU (staging), to test that path.
  bool map_device_buffers = true;
};

class Context {
 public:
  static std::unique_ptr<Context> create(std::string_view device_spec = "vulkan");
  static std::unique_ptr<Context> create(const ContextOptions& options);
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  const DeviceInfo& info() const { return info_; }
  VkDevice device() const { return device_->get(); }
  VkQueue queue() const { return device_->queue(); }
  VkCommandPool command_pool() const { return command_pool_.get(); }
  // Null unless push descriptors are in use.
  PFN_vkCmdPushDescriptorSetKHR push_descriptor_set() const {
    return device_->push_descriptor_set();
  }

  // Device buffers are host-mapped (Buffer::mapped()) and upload/download are
  // memcpy: unified memory that is not a discrete GPU's PCIe window.
  bool maps_device_buffers() const { return map_device_buffers_; }
  // The largest range one storage binding may have (maxStorageBufferRange).
  VkDeviceSize max_binding_bytes() const { return info_.max_storage_buffer_range; }
  bool timestamps_supported() const { return info_.timestamp_valid_bits > 0; }

  Buffer create_buffer(VkDeviceSize bytes, BufferKind kind = BufferKind::Device);
  // Blocking copies between host memory and a buffer: memcpy where the buffer
  // is mapped, else through a staging buffer and a copy on the queue. For
  // copies that overlap other work, record CommandSequence::copy instead.
  void upload(Buffer& buffer, const void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);
  void download(const Buffer& buffer, void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);

  // Built on first request, then the same object for the same key.
  const Pipeline& pipeline(const PipelineDesc& desc) { return pipelines_->get(desc); }
  PipelineCache& pipelines() { return *pipelines_; }
  MemoryAllocator& allocator() { return *allocator_; }

  void wait_idle();

 private:
  explicit Context(const ContextOptions& options);

  Instance instance_;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  DeviceInfo info_;
  std::unique_ptr<Device> device_;
  bool map_device_buffers_ = false;
  UniqueCommandPool command_pool_;
  std::unique_ptr<MemoryAllocator> allocator_;
  std::unique_ptr<PipelineCache> pipelines_;
};

}  // namespace kpe::vk
