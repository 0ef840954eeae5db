// The logical device with its one compute queue.
#pragma once

#include <vulkan/vulkan.h>

namespace kpe::vk {

struct DeviceInfo;

class Device {
 public:
  // `push_descriptors`: enable VK_KHR_push_descriptor (the device must have it).
  Device(VkPhysicalDevice physical, const DeviceInfo& info, bool push_descriptors);
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  ~Device();

  VkDevice get() const { return device_; }
  VkQueue queue() const { return queue_; }
  PFN_vkCmdPushDescriptorSetKHR push_descriptor_set() const { return push_descriptor_set_; }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  PFN_vkCmdPushDescriptorSetKHR push_descriptor_set_ = nullptr;
};

}  // namespace kpe::vk
