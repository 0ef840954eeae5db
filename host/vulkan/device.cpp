#include "host/vulkan/device.h"

#include <vector>

#include "host/vulkan/device_info.h"
#include "host/vulkan/result.h"

namespace kpe::vk {

Device::Device(VkPhysicalDevice physical, const DeviceInfo& info, bool push_descriptors) {
  float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{};
  queue_info.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  queue_info.queueFamilyIndex = static_cast<uint32_t>(info.compute_queue_family);
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;

  std::vector<const char*> extensions;
  if (push_descriptors) extensions.push_back(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
  // The spec requires enabling VK_KHR_portability_subset wherever it is
  // offered (MoltenVK).
  if (info.portability_subset) extensions.push_back(kPortabilitySubsetExtension);

  // Every optional feature the device has, so that any kernel variant it
  // satisfies can run.
  VulkanFeatureChain features;
  request_features(info.features, features);

  VkDeviceCreateInfo device_info{};
  device_info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  device_info.pNext = &features.core;
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  device_info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  device_info.ppEnabledExtensionNames = extensions.data();
  check(vkCreateDevice(physical, &device_info, nullptr, &device_), "vkCreateDevice",
        "opening " + info.name);
  vkGetDeviceQueue(device_, queue_info.queueFamilyIndex, 0, &queue_);
  if (push_descriptors) {
    push_descriptor_set_ = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
        vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetKHR"));
  }
}

Device::~Device() {
  vkDeviceWaitIdle(device_);
  vkDestroyDevice(device_, nullptr);
}

}  // namespace kpe::vk
