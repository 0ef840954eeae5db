// Optional device features kernels may need, each tied to the Vulkan feature
// bit that enables it. The table is the one place a feature is named: adding
// one (e.g. 16-bit storage) is a member of DeviceFeatures and a row of
// kDeviceFeatures, and both the query and device creation follow.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <string>

namespace kpe::vk {

struct DeviceFeatures {
  bool shader_int64 = false;  // 64-bit integers in shaders
};

// The Vulkan feature structs queried and enabled together (a pNext chain).
struct VulkanFeatureChain {
  VulkanFeatureChain();
  VulkanFeatureChain(const VulkanFeatureChain&) = delete;
  VulkanFeatureChain& operator=(const VulkanFeatureChain&) = delete;

  VkPhysicalDeviceFeatures2 core{};
};

struct DeviceFeatureRow {
  const char* name;  // as `kpe info --devices` shows it
  bool DeviceFeatures::*feature;
  VkBool32& (*bit)(VulkanFeatureChain& chain);
};

inline constexpr std::array<DeviceFeatureRow, 1> kDeviceFeatures{{
    {"int64", &DeviceFeatures::shader_int64,
     [](VulkanFeatureChain& c) -> VkBool32& { return c.core.features.shaderInt64; }},
}};

// What the device supports, by vkGetPhysicalDeviceFeatures2 (Vulkan 1.1).
DeviceFeatures query_device_features(VkPhysicalDevice device);

// Sets the bits of `wanted` in `chain` (for VkDeviceCreateInfo::pNext).
void request_features(const DeviceFeatures& wanted, VulkanFeatureChain& chain);

// Every feature of `required` is in `available`.
bool has_features(const DeviceFeatures& available, const DeviceFeatures& required);

// "int64" ...: the features set, space-separated; "none" when empty.
std::string feature_names(const DeviceFeatures& features);

}  // namespace kpe::vk
