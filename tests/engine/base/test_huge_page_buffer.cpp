// HugePageBuffer: zeros, in whole huge pages from 2 MiB on, kept by
// reserve() while large enough, moved without copying.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <utility>

#include "engine/base/huge_page_buffer.h"

namespace kpe {
namespace {

constexpr size_t kMiB = size_t{1} << 20;

TEST(HugePageBuffer, WholeHugePagesOfZeros) {
  const HugePageBuffer empty;
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_EQ(empty.data(), nullptr);
  const HugePageBuffer small(1000);  // from malloc
  EXPECT_EQ(small.size(), 1000u);
  EXPECT_EQ(small.data()[999], 0);
  const HugePageBuffer buffer(5 * kMiB + 3);
  ASSERT_EQ(buffer.size(), 6 * kMiB);
  EXPECT_TRUE(std::all_of(buffer.data(), buffer.data() + buffer.size(), [](uint8_t b) { return b == 0; }));
}

TEST(HugePageBuffer, ReserveKeepsWhatIsLargeEnough) {
  HugePageBuffer buffer(3 * kMiB);
  std::memset(buffer.data(), 7, buffer.size());
  uint8_t* const first = buffer.data();
  buffer.reserve(4 * kMiB);  // within the 4 MiB mapped
  EXPECT_EQ(buffer.data(), first);
  EXPECT_EQ(buffer.data()[4 * kMiB - 1], 7);
  buffer.reserve(4 * kMiB + 1);
  EXPECT_NE(buffer.data(), nullptr);
  EXPECT_EQ(buffer.size(), 6 * kMiB);
  buffer.data()[buffer.size() - 1] = 1;  // all of it is writable
}

TEST(HugePageBuffer, MovesTheMemory) {
  HugePageBuffer a(kMiB);
  a.data()[0] = 42;
  uint8_t* const memory = a.data();
  HugePageBuffer b(std::move(a));
  EXPECT_EQ(b.data(), memory);
  EXPECT_EQ(a.size(), 0u);
  HugePageBuffer c(3 * kMiB);
  std::swap(b, c);
  EXPECT_EQ(c.data(), memory);
  EXPECT_EQ(c.data()[0], 42);
  EXPECT_EQ(b.size(), 4 * kMiB);
}

}  // namespace
}  // namespace kpe
