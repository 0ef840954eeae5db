// VkResult handling: every failing Vulkan call becomes a kpe::DeviceError with a
// one-line message naming the call, the result and what was being done, e.g.
// "vulkan: vkCreateBuffer failed: VK_ERROR_OUT_OF_DEVICE_MEMORY (allocating
// 300 MiB storage buffer)".
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "engine/base/format_bytes.h"

namespace kpe::vk {

// "VK_ERROR_OUT_OF_DEVICE_MEMORY"; "VkResult(-42)" for codes not listed.
std::string result_name(VkResult result);

// Throws kpe::DeviceError unless result is VK_SUCCESS. `what` (optional) says what
// the call was for and is shown in parentheses.
void check(VkResult result, std::string_view call, std::string_view what = {});

// Throws kpe::DeviceError("vulkan: " + message).
[[noreturn]] void fail(std::string_view message);


}  // namespace kpe::vk
