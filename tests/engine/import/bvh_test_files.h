// Small BVH texts the BVH tests build their cases from, and the check of
// a parse error's message.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/import/bvh_parser.h"

namespace kpe_test {

// root (6 channels) -> mid (Z X Y) -> tip (`tip_channels`) -> End Site.
inline std::string chain_bvh(const std::string& tip_channels, const std::vector<std::string>& frames) {
  std::string text =
      "HIERARCHY\n"
      "ROOT root\n"
      "{\n"
      "  OFFSET 0 0 0\n"
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "  JOINT mid\n"
      "  {\n"
      "    OFFSET 1 0 0\n"
      "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
      "    JOINT tip\n"
      "    {\n"
      "      OFFSET 0 2 0\n"
      "      CHANNELS 3 " + tip_channels + "\n"
      "      End Site\n"
      "      {\n"
      "        OFFSET 0 0 3\n"
      "      }\n"
      "    }\n"
      "  }\n"
      "}\n"
      "MOTION\n"
      "Frames: " + std::to_string(frames.size()) + "\n"
      "Frame Time: 0.0333333\n";
  for (const std::string& f : frames) text += f + "\n";
  return text;
}

// A frame of chain_bvh: its 12 channels at zero.
inline const std::string kZeros = "0 0 0 0 0 0 0 0 0 0 0 0";

// parse_bvh(text, "bad.bvh") throws an InputError whose message is `expected`.
inline void expect_input_error(const std::string& text, const std::string& expected) {
  try {
    kpe::parse_bvh(text, "bad.bvh");
    ADD_FAILURE() << "no error, expected: " << expected;
  } catch (const kpe::InputError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

}  // namespace kpe_test
