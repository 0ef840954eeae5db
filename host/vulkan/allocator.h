// Device memory suballocator: buffers are placed in large VkDeviceMemory
// blocks (drivers limit the number of allocations, often to 4096, and each one
// is slow), first-fit with alignment, freed ranges coalesced. A request larger
// than a block gets a block of its own. Host-visible blocks stay mapped.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <memory>
#include <string_view>
#include <vector>

namespace kpe::vk {

// Memory property flags a request must have, would like, and would rather not
// have (e.g. staging memory avoids the small host-visible VRAM window).
struct MemoryRequest {
  VkMemoryPropertyFlags required = 0;
  VkMemoryPropertyFlags preferred = 0;
  VkMemoryPropertyFlags avoided = 0;
};

struct MemoryBlock;

struct Allocation {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
  VkDeviceSize size = 0;
  std::byte* mapped = nullptr;  // host address of `offset`; null unless host-visible
  uint32_t memory_type = 0;
  MemoryBlock* block = nullptr;
};

class MemoryAllocator {
 public:
  MemoryAllocator(VkDevice device, const VkPhysicalDeviceMemoryProperties& properties,
                  VkDeviceSize block_bytes, VkDeviceSize max_allocation_bytes);
  MemoryAllocator(const MemoryAllocator&) = delete;
  MemoryAllocator& operator=(const MemoryAllocator&) = delete;
  ~MemoryAllocator();

  // `what` names the request in error messages ("300 MiB storage buffer").
  Allocation allocate(const VkMemoryRequirements& requirements, const MemoryRequest& request,
                      std::string_view what);
  void free(const Allocation& allocation);

  VkMemoryPropertyFlags memory_flags(uint32_t memory_type) const;
  size_t block_count() const { return blocks_.size(); }

 private:
  uint32_t choose_memory_type(uint32_t type_bits, const MemoryRequest& request,
                              std::string_view what) const;
  MemoryBlock& add_block(uint32_t memory_type, VkDeviceSize size, bool dedicated,
                         std::string_view what);
  bool keep_empty_block(const MemoryBlock& block) const;
  void release_block(MemoryBlock* block);

  VkDevice device_;
  VkPhysicalDeviceMemoryProperties properties_;
  VkDeviceSize block_bytes_;
  VkDeviceSize max_allocation_bytes_;
  std::vector<std::unique_ptr<MemoryBlock>> blocks_;
};

}  // namespace kpe::vk
