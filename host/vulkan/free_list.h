// First-fit free list over one memory block, with coalescing of neighbours on
// release. Pure bookkeeping (no Vulkan calls), so it is cheap to test.
#pragma once

#include <cstdint>
#include <map>
#include <optional>

namespace kpe::vk {

class FreeList {
 public:
  explicit FreeList(uint64_t size);

  // Offset of `size` bytes aligned to `alignment` (a power of two), or none
  // when no free range fits.
  std::optional<uint64_t> allocate(uint64_t size, uint64_t alignment);

  // Returns a range handed out by allocate().
  void release(uint64_t offset, uint64_t size);

  bool all_free() const;
  uint64_t size() const { return size_; }

 private:
  uint64_t size_;
  std::map<uint64_t, uint64_t> free_;  // offset -> size of each free range
};

}  // namespace kpe::vk
