// What kpe needs to know about one physical device, gathered once from the
// many Vulkan property structs: limits that size dispatches and bindings,
// memory layout, queue and extension support.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "host/vulkan/device_features.h"

namespace kpe::vk {

class Instance;

// Spelled out because its macro lives in vulkan_beta.h.
inline constexpr const char* kPortabilitySubsetExtension = "VK_KHR_portability_subset";

enum class DeviceType { Discrete, Integrated, Virtual, Cpu, Other };

// "discrete", "integrated", "virtual", "cpu", "other".
const char* device_type_name(DeviceType type);

struct MemoryHeapInfo {
  uint64_t bytes = 0;
  bool device_local = false;
};

struct DeviceInfo {
  uint32_t index = 0;  // position in enumeration: "vulkan:<index>"
  std::string name;
  DeviceType type = DeviceType::Other;
  std::string driver;  // "llvmpipe (Mesa 22.3.6 (LLVM 15.0.6))"; empty before Vulkan 1.2
  uint32_t api_version = 0;

  uint64_t max_storage_buffer_range = 0;
  uint64_t max_allocation_bytes = 0;
  uint64_t min_storage_buffer_offset_alignment = 1;
  uint64_t max_texel_buffer_elements = 0;
  uint64_t min_texel_buffer_offset_alignment = 1;
  std::array<uint32_t, 3> max_workgroup_count{};
  std::array<uint32_t, 3> max_workgroup_size{};
  uint32_t max_workgroup_invocations = 0;
  uint32_t shared_memory_bytes = 0;
  uint32_t max_push_constant_bytes = 0;
  uint32_t subgroup_size = 0;
  VkSubgroupFeatureFlags subgroup_operations = 0;  // VkPhysicalDeviceSubgroupProperties
  VkShaderStageFlags subgroup_stages = 0;          // stages with those operations

  std::vector<MemoryHeapInfo> heaps;
  // Some memory type is DEVICE_LOCAL and HOST_VISIBLE|HOST_COHERENT.
  bool unified_memory = false;

  int compute_queue_family = -1;      // -1: the device has no compute queue
  uint32_t timestamp_valid_bits = 0;  // of that queue; 0: no timestamps
  float timestamp_period_ns = 0;

  bool push_descriptors = false;  // VK_KHR_push_descriptor
  uint32_t max_push_descriptors = 0;
  bool portability_subset = false;  // a portability driver (MoltenVK)
  DeviceFeatures features;  // optional features, all enabled when present

  // kpe can run on it: Vulkan 1.1+ with a compute queue.
  bool usable() const { return api_version >= VK_API_VERSION_1_1 && compute_queue_family >= 0; }
};

// "basic vote arithmetic ...": the operations set; "none" when empty.
std::string subgroup_operation_names(VkSubgroupFeatureFlags operations);

DeviceInfo query_device_info(VkPhysicalDevice device, uint32_t index);

// Every physical device of the instance, in enumeration order.
std::vector<DeviceInfo> enumerate_devices(const Instance& instance);

}  // namespace kpe::vk
