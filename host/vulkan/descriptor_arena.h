// Descriptor sets for devices without VK_KHR_push_descriptor: one set per
// bind, taken from pools that grow on demand and are all reset together when
// the owning command sequence is re-recorded.
#pragma once

#include <vulkan/vulkan.h>

#include <vector>

#include "host/vulkan/handle.h"

namespace kpe::vk {

class DescriptorArena {
 public:
  explicit DescriptorArena(VkDevice device) : device_(device) {}

  VkDescriptorSet allocate(VkDescriptorSetLayout layout);
  // Only once no submitted command buffer uses the sets.
  void reset();

 private:
  bool try_allocate(VkDescriptorSetLayout layout, VkDescriptorSet& set);
  void add_pool();

  VkDevice device_;
  std::vector<UniqueDescriptorPool> pools_;
  size_t current_ = 0;
};

}  // namespace kpe::vk
