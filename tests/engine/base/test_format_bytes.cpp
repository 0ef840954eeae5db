#include "engine/base/format_bytes.h"

#include <gtest/gtest.h>

namespace kpe {
namespace {

TEST(FormatBytes, WholeUnitsAndExactCounts) {
  EXPECT_EQ(format_bytes(0), "0 bytes");
  EXPECT_EQ(format_bytes(1), "1 byte");
  EXPECT_EQ(format_bytes(17), "17 bytes");
  EXPECT_EQ(format_bytes(1023), "1023 bytes");
  EXPECT_EQ(format_bytes(4096), "4 KiB");
  EXPECT_EQ(format_bytes(300ull << 20), "300 MiB");
  EXPECT_EQ(format_bytes(3ull << 29), "1.5 GiB (1610612736 bytes)");
  EXPECT_EQ(format_bytes(4097), "4.0 KiB (4097 bytes)");
  EXPECT_EQ(format_bytes(5ull << 50), "5120 TiB");
}

}  // namespace
}  // namespace kpe
