// Memory for a buffer of tens of megabytes that lives as long as a run (an
// inflated gzip chunk of /joints), taken from the kernel with mmap and
// marked for transparent huge pages. Touching memory malloc gets from the
// kernel faults it in a 4 KiB page at a time, and on the machines kpe is
// measured on a fault costs about 10 us: the 160 MB a reader of 40 MB
// chunks holds took 40,000 faults and 0.4 s of a 2 s run. With huge pages
// it is one fault per 2 MiB (where the system allows them for madvise,
// Debian's default). The kernel hands the pages over zeroed, so nothing
// fills them again.
#pragma once

#include <cstddef>
#include <cstdint>

namespace kpe {

class HugePageBuffer {
 public:
  HugePageBuffer() = default;
  // At least `bytes` of zeros (whole huge pages from 2 MiB on, from malloc
  // below); std::bad_alloc when the system refuses them.
  explicit HugePageBuffer(size_t bytes);
  ~HugePageBuffer();
  HugePageBuffer(HugePageBuffer&& other) noexcept;
  HugePageBuffer& operator=(HugePageBuffer&& other) noexcept;
  HugePageBuffer(const HugePageBuffer&) = delete;
  HugePageBuffer& operator=(const HugePageBuffer&) = delete;

  size_t size() const { return size_; }
  uint8_t* data() const { return data_; }
  float* floats() const { return reinterpret_cast<float*>(data_); }

  // Makes size() at least `bytes` (the contents are then unspecified):
  // kept when large enough, else replaced.
  void reserve(size_t bytes);

 private:
  uint8_t* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace kpe
