#include "host/vulkan/result.h"

#include <cstdio>

#include "engine/base/error.h"

namespace kpe::vk {

std::string result_name(VkResult result) {
  switch (result) {
#define KPE_VK_RESULT(name) \
  case name:                \
    return #name;
    KPE_VK_RESULT(VK_SUCCESS)
    KPE_VK_RESULT(VK_NOT_READY)
    KPE_VK_RESULT(VK_TIMEOUT)
    KPE_VK_RESULT(VK_EVENT_SET)
    KPE_VK_RESULT(VK_EVENT_RESET)
    KPE_VK_RESULT(VK_INCOMPLETE)
    KPE_VK_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
    KPE_VK_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    KPE_VK_RESULT(VK_ERROR_INITIALIZATION_FAILED)
    KPE_VK_RESULT(VK_ERROR_DEVICE_LOST)
    KPE_VK_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
    KPE_VK_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
    KPE_VK_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
    KPE_VK_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
    KPE_VK_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
    KPE_VK_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
    KPE_VK_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
    KPE_VK_RESULT(VK_ERROR_FRAGMENTED_POOL)
    KPE_VK_RESULT(VK_ERROR_UNKNOWN)
    KPE_VK_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
    KPE_VK_RESULT(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    KPE_VK_RESULT(VK_ERROR_FRAGMENTATION)
    KPE_VK_RESULT(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    KPE_VK_RESULT(VK_PIPELINE_COMPILE_REQUIRED)
    KPE_VK_RESULT(VK_ERROR_INVALID_SHADER_NV)
#undef KPE_VK_RESULT
    default:
      return "VkResult(" + std::to_string(static_cast<int>(result)) + ")";
  }
}

void check(VkResult result, std::string_view call, std::string_view what) {
  if (result == VK_SUCCESS) return;
  std::string message = std::string(call) + " failed: " + result_name(result);
  if (!what.empty()) message += " (" + std::string(what) + ")";
  fail(message);
}

void fail(std::string_view message) { throw DeviceError("vulkan: " + std::string(message)); }

}  // namespace kpe::vk
