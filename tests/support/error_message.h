// The one-line message of the error a call throws, for tests that check the
// wording: message_of<kpe::InputError>([&] { ... }). A call that throws
// nothing (or another type, which propagates) fails the test. And the check
// of what a failing command printed: one clean line.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "engine/base/error.h"
#include "engine/base/utf8.h"

namespace kpe_test {

template <typename E = kpe::Error, typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error was thrown";
  return {};
}

// One line, ended by its newline, with no other control byte and nothing
// that is not UTF-8 in it.
inline void expect_one_clean_line(const std::string& err) {
  ASSERT_FALSE(err.empty());
  EXPECT_EQ(err.back(), '\n');
  const std::string line = err.substr(0, err.size() - 1);
  for (const char c : line) {
    const auto byte = static_cast<unsigned char>(c);
    EXPECT_FALSE(byte < 0x20 || byte == 0x7f) << "control byte " << int{byte} << " in: " << line;
  }
  EXPECT_TRUE(kpe::is_valid_utf8(line)) << line;
}

}  // namespace kpe_test
