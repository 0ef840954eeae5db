// Numbers in error lines: short whatever their magnitude.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/base/number_text.h"

namespace {

using kpe::count_text;
using kpe::number_text;

TEST(NumberText, SixSignificantDigitsAtMost) {
  EXPECT_EQ(number_text(29.97), "29.97");
  EXPECT_EQ(number_text(30.0), "30");
  EXPECT_EQ(number_text(1e300), "1e+300");  // std::to_string writes 301 digits
  EXPECT_EQ(number_text(-1e-300), "-1e-300");  // and std::to_string "-0.000000"
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(number_text(std::nan("")), "nan");
}

TEST(NumberText, CountsAreWholeUntilTheyAreAbsurd) {
  EXPECT_EQ(count_text(3000001), "3000001");
  EXPECT_EQ(count_text(999999999999999.0), "999999999999999");
  EXPECT_EQ(count_text(3e301), "3e+301");
  EXPECT_EQ(count_text(std::numeric_limits<double>::infinity()), "inf");
}

}  // namespace
