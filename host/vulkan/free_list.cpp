#include "host/vulkan/free_list.h"

#include <iterator>

namespace kpe::vk {

FreeList::FreeList(uint64_t size) : size_(size) { free_[0] = size; }

std::optional<uint64_t> FreeList::allocate(uint64_t size, uint64_t alignment) {
  for (auto it = free_.begin(); it != free_.end(); ++it) {
    auto [start, length] = *it;
    uint64_t aligned = (start + alignment - 1) / alignment * alignment;
    uint64_t padding = aligned - start;
    if (padding > length || length - padding < size) continue;
    free_.erase(it);
    // Alignment padding before the range stays free, and so does the tail.
    if (padding > 0) free_[start] = padding;
    if (length - padding > size) free_[aligned + size] = length - padding - size;
    return aligned;
  }
  return std::nullopt;
}

void FreeList::release(uint64_t offset, uint64_t size) {
  auto next = free_.lower_bound(offset);
  if (next != free_.end() && offset + size == next->first) {
    size += next->second;
    next = free_.erase(next);
  }
  if (next != free_.begin()) {
    auto previous = std::prev(next);
    if (previous->first + previous->second == offset) {
      previous->second += size;
      return;
    }
  }
  free_[offset] = size;
}

bool FreeList::all_free() const { return free_.size() == 1 && free_.begin()->second == size_; }

}  // namespace kpe::vk
