// The validation layer is really there when the run says it is: a buffer of
// size 0 (VUID-VkBufferCreateInfo-size-00912, which the layer refuses before
// the driver sees it) must be reported through the instance's messenger, and
// so must two copies into one buffer with no barrier between them (a
// write-after-write hazard, which only synchronization validation sees).
// Without KPE_EXPECT_VALIDATION (set by .ci/run with the layer) the invalid
// calls are not made, since a driver alone need not survive them.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "host/vulkan/command_sequence.h"
#include "host/vulkan/validation_messages.h"
#include "tests/support/vulkan_test_support.h"

namespace {

using ValidationLayer = kpe::vk::testing::VulkanTest;

// The messages `calls` produces, recorded instead of failing the test.
template <typename Calls>
std::vector<std::string> messages_of(Calls calls) {
  std::vector<std::string> messages;
  const kpe::vk::ValidationHandler previous =
      kpe::vk::set_validation_handler([&](const std::string& message) { messages.push_back(message); });
  calls();
  kpe::vk::set_validation_handler(previous);
  return messages;
}

TEST_F(ValidationLayer, ReportsAnInvalidCall) {
  if (!kpe::vk::testing::validation_expected())
    GTEST_SKIP() << "no validation layer expected (KPE_EXPECT_VALIDATION is unset)";
  kpe::vk::Context& ctx = context();
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = 0;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkResult result = VK_SUCCESS;
  const std::vector<std::string> messages =
      messages_of([&] { result = vkCreateBuffer(ctx.device(), &info, nullptr, &buffer); });
  if (result == VK_SUCCESS && buffer != VK_NULL_HANDLE) vkDestroyBuffer(ctx.device(), buffer, nullptr);
  ASSERT_EQ(messages.size(), 1u) << "the validation layer reported nothing: is it loaded "
                                    "(VK_LOADER_LAYERS_ENABLE=*validation)?";
  EXPECT_NE(messages[0].find("VUID-VkBufferCreateInfo-size-00912"), std::string::npos) << messages[0];
}

TEST_F(ValidationLayer, ReportsAMissingBarrier) {
  if (!kpe::vk::testing::validation_expected())
    GTEST_SKIP() << "no validation layer expected (KPE_EXPECT_VALIDATION is unset)";
  kpe::vk::Context& ctx = context();
  const VkDeviceSize bytes = 4096;
  const kpe::vk::Buffer source = ctx.create_buffer(bytes);
  kpe::vk::Buffer destination = ctx.create_buffer(bytes);
  kpe::vk::CommandSequence sequence(ctx);
  const std::vector<std::string> messages = messages_of([&] {
    sequence.begin();
    sequence.copy(source, destination, bytes);
    sequence.copy(source, destination, bytes);  // no Barrier::TransferToTransfer between
    sequence.submit();
    sequence.wait();
  });
  ASSERT_FALSE(messages.empty()) << "synchronization validation reported nothing: is it enabled "
                                    "(VK_LAYER_ENABLES=VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT)?";
  EXPECT_NE(messages[0].find("SYNC-HAZARD-WRITE-AFTER-WRITE"), std::string::npos) << messages[0];
}

}  // namespace
