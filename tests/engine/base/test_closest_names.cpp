// closest_names, the "did you mean" of an unknown sequence name: a name
// given without its dataset prefix finds the full one, a part of a name finds
// those holding it, a typo finds the nearest, at most three, and a name
// unlike any finds none.
#include <gtest/gtest.h>

#include "engine/base/closest_names.h"

namespace kpe {
namespace {

using Names = std::vector<std::string>;

TEST(ClosestNames, ANameWithoutItsPrefixFindsTheFullOne) {
  const Names names{"bandai-namco/dataset-1_kick_normal_0010", "bandai-namco/dataset-1_kick_normal_001",
                    "bandai-namco/dataset-1_walk_normal_001"};
  EXPECT_EQ(closest_names(names, "kick_normal_001"),
            (Names{"bandai-namco/dataset-1_kick_normal_001", "bandai-namco/dataset-1_kick_normal_0010"}));
}

TEST(ClosestNames, EndingsComeFirstThenHoldersInFileOrderAtMostThree) {
  const Names names{"a/kick_x", "b/kick", "kick_y", "c/kick", "d/kick", "e/kick"};
  EXPECT_EQ(closest_names(names, "kick"), (Names{"b/kick", "c/kick", "d/kick"}));
  EXPECT_EQ(closest_names(names, "kick", 5), (Names{"b/kick", "c/kick", "d/kick", "e/kick", "a/kick_x"}));
}

TEST(ClosestNames, ATypoFindsTheNearestNames) {
  const Names names{"walk_0", "walk_1", "run_12", "run_21", "jump_long_3"};
  EXPECT_EQ(closest_names(names, "wakl_1"), (Names{"walk_1"}));  // 2 edits; walk_0 is 3
  EXPECT_EQ(closest_names(names, "run_22"), (Names{"run_12", "run_21"}));  // ties, in file order
  EXPECT_EQ(closest_names(names, "jumplong_3"), (Names{"jump_long_3"}));
}

TEST(ClosestNames, ANameUnlikeAnyFindsNone) {
  EXPECT_TRUE(closest_names({"walk_0", "walk_1"}, "somebody dances").empty());
  EXPECT_TRUE(closest_names({"walk_0"}, "").empty());
  EXPECT_TRUE(closest_names({}, "walk_0").empty());
}

}  // namespace
}  // namespace kpe
