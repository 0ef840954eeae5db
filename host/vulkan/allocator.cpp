#include "host/vulkan/allocator.h"

#include <algorithm>
#include <bit>
#include <optional>
#include <string>

#include "host/vulkan/free_list.h"
#include "host/vulkan/result.h"

namespace kpe::vk {

struct MemoryBlock {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  uint32_t memory_type = 0;
  bool dedicated = false;  // sized for one oversized request; freed with it
  std::byte* mapped = nullptr;
  FreeList free;
};

namespace {

int score(VkMemoryPropertyFlags flags, const MemoryRequest& request) {
  return std::popcount(flags & request.preferred) - std::popcount(flags & request.avoided);
}

}  // namespace

MemoryAllocator::MemoryAllocator(VkDevice device,
                                 const VkPhysicalDeviceMemoryProperties& properties,
                                 VkDeviceSize block_bytes, VkDeviceSize max_allocation_bytes)
    : device_(device),
      properties_(properties),
      block_bytes_(std::min(block_bytes, max_allocation_bytes)),
      max_allocation_bytes_(max_allocation_bytes) {}

MemoryAllocator::~MemoryAllocator() {
  for (const std::unique_ptr<MemoryBlock>& block : blocks_) {
    vkFreeMemory(device_, block->memory, nullptr);
  }
}

VkMemoryPropertyFlags MemoryAllocator::memory_flags(uint32_t memory_type) const {
  return properties_.memoryTypes[memory_type].propertyFlags;
}

uint32_t MemoryAllocator::choose_memory_type(uint32_t type_bits, const MemoryRequest& request,
                                             std::string_view what) const {
  std::optional<uint32_t> best;
  for (uint32_t i = 0; i < properties_.memoryTypeCount; ++i) {
    VkMemoryPropertyFlags flags = memory_flags(i);
    if (!(type_bits & (1u << i)) || (flags & request.required) != request.required) continue;
    if (!best || score(flags, request) > score(memory_flags(*best), request)) best = i;
  }
  if (!best) fail("no suitable memory type for " + std::string(what));
  return *best;
}

MemoryBlock& MemoryAllocator::add_block(uint32_t memory_type, VkDeviceSize size, bool dedicated,
                                        std::string_view what) {
  VkMemoryAllocateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  info.allocationSize = size;
  info.memoryTypeIndex = memory_type;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  check(vkAllocateMemory(device_, &info, nullptr, &memory), "vkAllocateMemory",
        "allocating " + std::string(what));
  auto block = std::make_unique<MemoryBlock>(
      MemoryBlock{memory, memory_type, dedicated, nullptr, FreeList(size)});
  if (memory_flags(memory_type) & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
    void* mapped = nullptr;
    VkResult result = vkMapMemory(device_, memory, 0, VK_WHOLE_SIZE, 0, &mapped);
    if (result != VK_SUCCESS) vkFreeMemory(device_, memory, nullptr);
    check(result, "vkMapMemory", "mapping " + std::string(what));
    block->mapped = static_cast<std::byte*>(mapped);
  }
  blocks_.push_back(std::move(block));
  return *blocks_.back();
}

Allocation MemoryAllocator::allocate(const VkMemoryRequirements& requirements,
                                     const MemoryRequest& request, std::string_view what) {
  if (requirements.size > max_allocation_bytes_) {
    fail("cannot allocate " + std::string(what) + ": larger than the device's " +
         format_bytes(max_allocation_bytes_) + " allocation limit");
  }
  uint32_t type = choose_memory_type(requirements.memoryTypeBits, request, what);
  auto place = [&](MemoryBlock& block) -> std::optional<Allocation> {
    std::optional<VkDeviceSize> offset =
        block.free.allocate(requirements.size, requirements.alignment);
    if (!offset) return std::nullopt;
    std::byte* mapped = block.mapped ? block.mapped + *offset : nullptr;
    return Allocation{block.memory, *offset, requirements.size, mapped, type, &block};
  };
  for (const std::unique_ptr<MemoryBlock>& block : blocks_) {
    if (block->memory_type != type || block->dedicated) continue;
    if (std::optional<Allocation> allocation = place(*block)) return *allocation;
  }
  if (requirements.size > block_bytes_)
    return *place(add_block(type, requirements.size, true, what));
  std::string block_what = format_bytes(block_bytes_) + " block for a " + std::string(what);
  return *place(add_block(type, block_bytes_, false, block_what));
}

void MemoryAllocator::free(const Allocation& allocation) {
  if (allocation.block == nullptr) return;
  MemoryBlock* block = allocation.block;
  block->free.release(allocation.offset, allocation.size);
  if (block->free.all_free() && !keep_empty_block(*block)) release_block(block);
}

// One empty block per memory type stays, so a loop that allocates and frees
// a buffer does not allocate device memory each time.
bool MemoryAllocator::keep_empty_block(const MemoryBlock& block) const {
  if (block.dedicated) return false;
  return std::none_of(blocks_.begin(), blocks_.end(),
                      [&](const std::unique_ptr<MemoryBlock>& other) {
                        return other.get() != &block && !other->dedicated &&
                               other->memory_type == block.memory_type && other->free.all_free();
                      });
}

void MemoryAllocator::release_block(MemoryBlock* block) {
  vkFreeMemory(device_, block->memory, nullptr);
  std::erase_if(blocks_,
                [&](const std::unique_ptr<MemoryBlock>& owned) { return owned.get() == block; });
}

}  // namespace kpe::vk
