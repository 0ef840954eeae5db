#include "host/vulkan/device_features.h"

namespace kpe::vk {

VulkanFeatureChain::VulkanFeatureChain() { core.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2; }

DeviceFeatures query_device_features(VkPhysicalDevice device) {
  VulkanFeatureChain chain;
  vkGetPhysicalDeviceFeatures2(device, &chain.core);
  DeviceFeatures features;
  for (const DeviceFeatureRow& row : kDeviceFeatures) features.*row.feature = row.bit(chain) == VK_TRUE;
  return features;
}

void request_features(const DeviceFeatures& wanted, VulkanFeatureChain& chain) {
  for (const DeviceFeatureRow& row : kDeviceFeatures)
    if (wanted.*row.feature) row.bit(chain) = VK_TRUE;
}

bool has_features(const DeviceFeatures& available, const DeviceFeatures& required) {
  for (const DeviceFeatureRow& row : kDeviceFeatures)
    if (required.*row.feature && !(available.*row.feature)) return false;
  return true;
}

std::string feature_names(const DeviceFeatures& features) {
  std::string names;
  for (const DeviceFeatureRow& row : kDeviceFeatures) {
    if (!(features.*row.feature)) continue;
    if (!names.empty()) names += " ";
    names += row.name;
  }
  return names.empty() ? "none" : names;
}

}  // namespace kpe::vk
