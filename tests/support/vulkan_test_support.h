// Vulkan availability policy for tests. Without a Vulkan device, a test that
// needs one FAILS when the CI environment variable is set (CI installs
// lavapipe, so a missing device there is a broken setup) and is SKIPPED
// otherwise. One Context is shared by all tests of a process: device
// creation and pipeline compilation are paid once.
//
//   using VulkanExtract = kpe::vk::testing::VulkanTest;
//   TEST_F(VulkanExtract, Foo) { kpe::vk::Context& ctx = context(); ... }
//
// or, outside that fixture:
//
//   KPE_REQUIRE_VULKAN();
//   kpe::vk::Context& ctx = kpe::vk::testing::test_context();
//
// Under a validation layer (CI runs the suites with VK_LAYER_KHRONOS_validation
// and synchronization validation: .ci/run), every validation message fails the
// test that is running when it arrives; one that arrives outside a test (the
// shared context destroyed at exit) ends the process with status 1.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "engine/base/error.h"
#include "host/vulkan/context.h"
#include "host/vulkan/device_select.h"
#include "host/vulkan/validation_messages.h"

namespace kpe::vk::testing {

inline void fail_on_validation_message(const std::string& message) {
  if (::testing::UnitTest::GetInstance()->current_test_info() != nullptr) {
    ADD_FAILURE() << "Vulkan validation: " << message;
    return;
  }
  std::fprintf(stderr, "vulkan validation (outside a test): %s\n", message.c_str());
  std::fflush(stderr);
  std::_Exit(1);
}

// Installed before main, so before any instance exists.
inline const bool kValidationMessagesFailTests =
    (set_validation_handler(fail_on_validation_message), true);

// Set where the test run enables a validation layer (.ci/run): the test that
// makes an invalid call on purpose must then see it reported.
inline bool validation_expected() {
  const char* expected = std::getenv("KPE_EXPECT_VALIDATION");
  return expected != nullptr && *expected != '\0' && std::string(expected) != "0";
}

// Empty when a Vulkan device exists; else why there is none.
inline const std::string& missing_device_reason() {
  static const std::string reason = []() -> std::string {
    try {
      return list_devices().empty() ? "no Vulkan device found" : "";
    } catch (const kpe::Error& error) {
      return error.what();
    }
  }();
  return reason;
}

inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && *ci != '\0';
}

// The shared context; only after KPE_REQUIRE_VULKAN() passed. A device that
// exists but cannot be opened throws, which fails the test.
inline Context& test_context() {
  static const std::unique_ptr<Context> context = Context::create("vulkan");
  return *context;
}

}  // namespace kpe::vk::testing

// Returns from the test (failing in CI, skipping elsewhere) without a device.
#define KPE_REQUIRE_VULKAN()                                                            \
  do {                                                                                  \
    const std::string& kpe_reason = ::kpe::vk::testing::missing_device_reason();        \
    if (!kpe_reason.empty()) {                                                          \
      if (::kpe::vk::testing::running_in_ci()) {                                        \
        GTEST_FAIL() << kpe_reason << " (CI is set, so a missing device is a failure)"; \
      }                                                                                 \
      GTEST_SKIP() << kpe_reason << " (set CI=1 to make this a failure)";               \
    }                                                                                   \
  } while (false)

namespace kpe::vk::testing {

class VulkanTest : public ::testing::Test {
 protected:
  void SetUp() override { KPE_REQUIRE_VULKAN(); }
  Context& context() { return test_context(); }
};

}  // namespace kpe::vk::testing
