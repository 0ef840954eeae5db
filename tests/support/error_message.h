// The one-line message of the error a call throws, for tests that check the
// wording: message_of<kpe::InputError>([&] { ... }). A call that throws
// nothing (or another type, which propagates) fails the test.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "engine/base/error.h"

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

}  // namespace kpe_test
