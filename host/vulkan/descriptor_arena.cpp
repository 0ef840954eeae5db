#include "host/vulkan/descriptor_arena.h"

#include "host/vulkan/result.h"

namespace kpe::vk {
namespace {

constexpr uint32_t kSetsPerPool = 64;
constexpr uint32_t kBuffersPerPool = kSetsPerPool * 16;

}  // namespace

VkDescriptorSet DescriptorArena::allocate(VkDescriptorSetLayout layout) {
  VkDescriptorSet set = VK_NULL_HANDLE;
  for (; current_ < pools_.size(); ++current_) {
    if (try_allocate(layout, set)) return set;
  }
  add_pool();
  if (!try_allocate(layout, set)) fail("a descriptor set does not fit an empty descriptor pool");
  return set;
}

void DescriptorArena::reset() {
  for (const UniqueDescriptorPool& pool : pools_) vkResetDescriptorPool(device_, pool.get(), 0);
  current_ = 0;
}

bool DescriptorArena::try_allocate(VkDescriptorSetLayout layout, VkDescriptorSet& set) {
  VkDescriptorSetAllocateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  info.descriptorPool = pools_[current_].get();
  info.descriptorSetCount = 1;
  info.pSetLayouts = &layout;
  VkResult result = vkAllocateDescriptorSets(device_, &info, &set);
  // A full pool is reported either way depending on the driver.
  if (result == VK_ERROR_OUT_OF_POOL_MEMORY || result == VK_ERROR_FRAGMENTED_POOL) return false;
  check(result, "vkAllocateDescriptorSets");
  return true;
}

void DescriptorArena::add_pool() {
  VkDescriptorPoolSize size[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBuffersPerPool},
                                   {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, kBuffersPerPool}};
  VkDescriptorPoolCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  info.maxSets = kSetsPerPool;
  info.poolSizeCount = 2;
  info.pPoolSizes = size;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  check(vkCreateDescriptorPool(device_, &info, nullptr, &pool), "vkCreateDescriptorPool");
  pools_.emplace_back(device_, pool);
  current_ = pools_.size() - 1;
}

}  // namespace kpe::vk
