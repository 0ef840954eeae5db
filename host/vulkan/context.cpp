#include "host/vulkan/context.h"

#include <cstring>

#include "host/vulkan/command_sequence.h"
#include "host/vulkan/device_select.h"
#include "host/vulkan/result.h"

namespace kpe::vk {
namespace {

UniqueCommandPool create_command_pool(VkDevice device, uint32_t queue_family) {
  VkCommandPoolCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  // Sequences re-record their own command buffer.
  info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  info.queueFamilyIndex = queue_family;
  VkCommandPool pool = VK_NULL_HANDLE;
  check(vkCreateCommandPool(device, &info, nullptr, &pool), "vkCreateCommandPool");
  return UniqueCommandPool(device, pool);
}

void check_range(const Buffer& buffer, VkDeviceSize bytes, VkDeviceSize offset, const char* verb) {
  if (offset > buffer.size() || bytes > buffer.size() - offset) {
    fail(std::string(verb) + " of " + format_bytes(bytes) + " at offset " + std::to_string(offset) +
         " overruns a " + format_bytes(buffer.size()) + " " + buffer_kind_name(buffer.kind()));
  }
}

}  // namespace

std::unique_ptr<Context> Context::create(std::string_view device_spec) {
  ContextOptions options;
  options.device = device_spec;
  return create(options);
}

std::unique_ptr<Context> Context::create(const ContextOptions& options) {
  // A malformed spec is reported as such even where there is no driver.
  parse_device_spec(options.device);
  return std::unique_ptr<Context>(new Context(options));
}

Context::Context(const ContextOptions& options) : instance_(Instance::create()) {
  std::vector<VkPhysicalDevice> physical = instance_.physical_devices();
  std::vector<DeviceInfo> devices = enumerate_devices(instance_);
  uint32_t chosen = select_device(devices, options.device);
  physical_ = physical[chosen];
  info_ = devices[chosen];
  bool push_descriptors = options.push_descriptors && info_.push_descriptors;
  device_ = std::make_unique<Device>(physical_, info_, push_descriptors);
  // A discrete GPU's host-visible VRAM is a PCIe window: uncached for host
  // reads, so it is not treated as unified memory.
  map_device_buffers_ =
      options.map_device_buffers && info_.unified_memory && info_.type != DeviceType::Discrete;
  command_pool_ = create_command_pool(device(), static_cast<uint32_t>(info_.compute_queue_family));
  VkPhysicalDeviceMemoryProperties memory;
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory);
  allocator_ = std::make_unique<MemoryAllocator>(device(), memory, options.block_bytes,
                                                 info_.max_allocation_bytes);
  pipelines_ = std::make_unique<PipelineCache>(device(), info_, push_descriptors);
}

Context::~Context() { wait_idle(); }

void Context::wait_idle() { vkDeviceWaitIdle(device()); }

Buffer Context::create_buffer(VkDeviceSize bytes, BufferKind kind) {
  return Buffer(device(), *allocator_, bytes, kind, map_device_buffers_);
}

void Context::upload(Buffer& buffer, const void* data, VkDeviceSize bytes, VkDeviceSize offset) {
  check_range(buffer, bytes, offset, "upload");
  if (bytes == 0) return;
  if (buffer.mapped() != nullptr) {
    std::memcpy(buffer.mapped() + offset, data, bytes);
    return;
  }
  Buffer staging = create_buffer(bytes, BufferKind::Upload);
  std::memcpy(staging.mapped(), data, bytes);
  CommandSequence sequence(*this, 0);
  sequence.begin();
  // Earlier submissions may still read or write the buffer.
  sequence.barrier(Barrier::ComputeToTransfer);
  sequence.copy(staging, buffer, bytes, 0, offset);
  sequence.submit();
  sequence.wait();
}

void Context::download(const Buffer& buffer, void* data, VkDeviceSize bytes, VkDeviceSize offset) {
  check_range(buffer, bytes, offset, "download");
  if (bytes == 0) return;
  if (buffer.mapped() != nullptr) {
    std::memcpy(data, buffer.mapped() + offset, bytes);
    return;
  }
  Buffer staging = create_buffer(bytes, BufferKind::Download);
  CommandSequence sequence(*this, 0);
  sequence.begin();
  sequence.barrier(Barrier::ComputeToTransfer);
  sequence.copy(buffer, staging, bytes, offset, 0);
  sequence.submit();
  sequence.wait();
  std::memcpy(data, staging.mapped(), bytes);
}

}  // namespace kpe::vk
