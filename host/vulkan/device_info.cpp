#include "host/vulkan/device_info.h"

#include <cstring>
#include <utility>

#include "host/vulkan/instance.h"

namespace kpe::vk {
namespace {

DeviceType to_device_type(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return DeviceType::Discrete;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return DeviceType::Integrated;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return DeviceType::Virtual;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return DeviceType::Cpu;
    default:
      return DeviceType::Other;
  }
}

bool has_device_extension(VkPhysicalDevice device, const char* name) {
  uint32_t count = 0;
  vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> extensions(count);
  vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data());
  for (const VkExtensionProperties& extension : extensions) {
    if (std::strcmp(extension.extensionName, name) == 0) return true;
  }
  return false;
}

void copy_limits(const VkPhysicalDeviceLimits& limits, DeviceInfo& info) {
  info.max_storage_buffer_range = limits.maxStorageBufferRange;
  info.min_storage_buffer_offset_alignment = limits.minStorageBufferOffsetAlignment;
  info.max_texel_buffer_elements = limits.maxTexelBufferElements;
  info.min_texel_buffer_offset_alignment = limits.minTexelBufferOffsetAlignment;
  for (int i = 0; i < 3; ++i) {
    info.max_workgroup_count[i] = limits.maxComputeWorkGroupCount[i];
    info.max_workgroup_size[i] = limits.maxComputeWorkGroupSize[i];
  }
  info.max_workgroup_invocations = limits.maxComputeWorkGroupInvocations;
  info.shared_memory_bytes = limits.maxComputeSharedMemorySize;
  info.max_push_constant_bytes = limits.maxPushConstantsSize;
  info.timestamp_period_ns = limits.timestampPeriod;
}

// The Vulkan 1.1+ property structs; chaining one the device lacks is invalid.
void query_extended_properties(VkPhysicalDevice device, DeviceInfo& info) {
  VkPhysicalDeviceProperties2 properties{};
  properties.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  VkPhysicalDeviceSubgroupProperties subgroup{};
  subgroup.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES;
  VkPhysicalDeviceMaintenance3Properties maintenance3{};
  maintenance3.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES;
  VkPhysicalDeviceDriverProperties driver{};
  driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
  VkPhysicalDevicePushDescriptorPropertiesKHR push{};
  push.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PUSH_DESCRIPTOR_PROPERTIES_KHR;
  properties.pNext = &subgroup;
  subgroup.pNext = &maintenance3;
  void** tail = &maintenance3.pNext;
  bool has_driver = info.api_version >= VK_API_VERSION_1_2 ||
                    has_device_extension(device, VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME);
  if (has_driver) {
    *tail = &driver;
    tail = &driver.pNext;
  }
  info.push_descriptors = has_device_extension(device, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
  info.portability_subset = has_device_extension(device, kPortabilitySubsetExtension);
  if (info.push_descriptors) *tail = &push;
  vkGetPhysicalDeviceProperties2(device, &properties);

  info.subgroup_size = subgroup.subgroupSize;
  info.subgroup_operations = subgroup.supportedOperations;
  info.subgroup_stages = subgroup.supportedStages;
  info.max_allocation_bytes = maintenance3.maxMemoryAllocationSize;
  if (has_driver) info.driver = std::string(driver.driverName) + " (" + driver.driverInfo + ")";
  info.max_push_descriptors = push.maxPushDescriptors;
}

void query_memory(VkPhysicalDevice device, DeviceInfo& info) {
  VkPhysicalDeviceMemoryProperties memory;
  vkGetPhysicalDeviceMemoryProperties(device, &memory);
  for (uint32_t i = 0; i < memory.memoryHeapCount; ++i) {
    const VkMemoryHeap& heap = memory.memoryHeaps[i];
    info.heaps.push_back({heap.size, (heap.flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) != 0});
  }
  constexpr VkMemoryPropertyFlags kUnified = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT |
                                             VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                             VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    if ((memory.memoryTypes[i].propertyFlags & kUnified) == kUnified) info.unified_memory = true;
  }
}

// A compute-only family first: on discrete GPUs that is the async compute
// queue, which does not wait behind graphics work.
void choose_compute_queue(VkPhysicalDevice device, DeviceInfo& info) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  for (bool compute_only : {true, false}) {
    for (uint32_t i = 0; i < count; ++i) {
      VkQueueFlags flags = families[i].queueFlags;
      bool graphics = (flags & VK_QUEUE_GRAPHICS_BIT) != 0;
      if ((flags & VK_QUEUE_COMPUTE_BIT) && !(compute_only && graphics)) {
        info.compute_queue_family = static_cast<int>(i);
        info.timestamp_valid_bits = families[i].timestampValidBits;
        return;
      }
    }
  }
}

}  // namespace

const char* device_type_name(DeviceType type) {
  switch (type) {
    case DeviceType::Discrete:
      return "discrete";
    case DeviceType::Integrated:
      return "integrated";
    case DeviceType::Virtual:
      return "virtual";
    case DeviceType::Cpu:
      return "cpu";
    case DeviceType::Other:
      break;
  }
  return "other";
}

std::string subgroup_operation_names(VkSubgroupFeatureFlags operations) {
  static constexpr std::pair<VkSubgroupFeatureFlagBits, const char*> kNames[] = {
      {VK_SUBGROUP_FEATURE_BASIC_BIT, "basic"},
      {VK_SUBGROUP_FEATURE_VOTE_BIT, "vote"},
      {VK_SUBGROUP_FEATURE_ARITHMETIC_BIT, "arithmetic"},
      {VK_SUBGROUP_FEATURE_BALLOT_BIT, "ballot"},
      {VK_SUBGROUP_FEATURE_SHUFFLE_BIT, "shuffle"},
      {VK_SUBGROUP_FEATURE_SHUFFLE_RELATIVE_BIT, "shuffle_relative"},
      {VK_SUBGROUP_FEATURE_CLUSTERED_BIT, "clustered"},
      {VK_SUBGROUP_FEATURE_QUAD_BIT, "quad"},
  };
  std::string names;
  for (const auto& [bit, name] : kNames) {
    if (!(operations & bit)) continue;
    if (!names.empty()) names += " ";
    names += name;
  }
  return names.empty() ? "none" : names;
}

DeviceInfo query_device_info(VkPhysicalDevice device, uint32_t index) {
  VkPhysicalDeviceProperties properties;
  vkGetPhysicalDeviceProperties(device, &properties);
  DeviceInfo info;
  info.index = index;
  info.name = properties.deviceName;
  info.type = to_device_type(properties.deviceType);
  info.api_version = properties.apiVersion;
  copy_limits(properties.limits, info);
  if (info.api_version >= VK_API_VERSION_1_1) {
    query_extended_properties(device, info);
    info.features = query_device_features(device);
  }
  query_memory(device, info);
  choose_compute_queue(device, info);
  return info;
}

std::vector<DeviceInfo> enumerate_devices(const Instance& instance) {
  std::vector<DeviceInfo> devices;
  std::vector<VkPhysicalDevice> physical = instance.physical_devices();
  for (uint32_t i = 0; i < physical.size(); ++i) {
    devices.push_back(query_device_info(physical[i], i));
  }
  return devices;
}

}  // namespace kpe::vk
