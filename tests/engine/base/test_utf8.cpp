#include "engine/base/utf8.h"

#include <gtest/gtest.h>

#include <string>

namespace kpe {
namespace {

TEST(Utf8, WellFormedTextPasses) {
  EXPECT_TRUE(is_valid_utf8(""));
  EXPECT_TRUE(is_valid_utf8("walk 01_01"));
  EXPECT_TRUE(is_valid_utf8("séquence ü"));          // 2-byte forms
  EXPECT_TRUE(is_valid_utf8("\xe2\x82\xac 歩く"));   // 3-byte forms
  EXPECT_TRUE(is_valid_utf8("\xf0\x9f\x8f\x83"));    // U+1F3C3, 4 bytes
  EXPECT_TRUE(is_valid_utf8("\xf4\x8f\xbf\xbf"));    // U+10FFFF, the last code point
  EXPECT_TRUE(is_valid_utf8(std::string("a\0b", 3)));
}

TEST(Utf8, MalformedTextFails) {
  EXPECT_FALSE(is_valid_utf8("r\xffn"));             // never a UTF-8 byte
  EXPECT_FALSE(is_valid_utf8("caf\xe9"));            // Latin-1 é
  EXPECT_FALSE(is_valid_utf8("\x80"));               // stray continuation byte
  EXPECT_FALSE(is_valid_utf8("\xc3"));               // truncated at the end
  EXPECT_FALSE(is_valid_utf8("\xe2\x82z"));          // truncated mid-string
  EXPECT_FALSE(is_valid_utf8("\xc0\xaf"));           // overlong '/'
  EXPECT_FALSE(is_valid_utf8("\xe0\x80\xaf"));       // overlong, 3 bytes
  EXPECT_FALSE(is_valid_utf8("\xed\xa0\x80"));       // surrogate U+D800
  EXPECT_FALSE(is_valid_utf8("\xf4\x90\x80\x80"));   // U+110000
  EXPECT_FALSE(is_valid_utf8("\xf8\x88\x80\x80\x80"));  // 5-byte form
}

}  // namespace
}  // namespace kpe
