#include "engine/base/huge_page_buffer.h"

#include <sys/mman.h>

#include <cstdlib>
#include <new>
#include <utility>

namespace kpe {
namespace {

constexpr size_t kHugePage = size_t{2} << 20;

}  // namespace

HugePageBuffer::HugePageBuffer(size_t bytes) {
  if (bytes == 0) return;
  if (bytes < kHugePage) {
    // A huge page would be mostly unused, and the kernel clears all of it.
    data_ = static_cast<uint8_t*>(std::calloc(bytes, 1));
    if (!data_) throw std::bad_alloc();
    size_ = bytes;
    return;
  }
  const size_t size = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  // Advice only: where huge pages are off, this fails and 4 KiB pages serve.
  madvise(p, size, MADV_HUGEPAGE);
  data_ = static_cast<uint8_t*>(p);
  size_ = size;
}

HugePageBuffer::~HugePageBuffer() {
  if (size_ < kHugePage)
    std::free(data_);
  else
    munmap(data_, size_);
}

HugePageBuffer::HugePageBuffer(HugePageBuffer&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}

HugePageBuffer& HugePageBuffer::operator=(HugePageBuffer&& other) noexcept {
  std::swap(data_, other.data_);
  std::swap(size_, other.size_);
  return *this;
}

void HugePageBuffer::reserve(size_t bytes) {
  if (bytes > size_) *this = HugePageBuffer(bytes);
}

}  // namespace kpe
