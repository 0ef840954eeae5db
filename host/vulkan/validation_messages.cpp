#include "host/vulkan/validation_messages.h"

#include <cstdio>
#include <mutex>
#include <utility>

namespace kpe::vk {
namespace {

struct HandlerSlot {
  std::mutex mutex;
  ValidationHandler handler;
};

HandlerSlot& slot() {
  static HandlerSlot instance;
  return instance;
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                          VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data,
                                          void*) {
  const std::string message = data != nullptr && data->pMessage != nullptr ? data->pMessage : "(no text)";
  ValidationHandler handler;
  {
    const std::lock_guard<std::mutex> lock(slot().mutex);
    handler = slot().handler;
  }
  if (handler) {
    handler(message);
  } else {
    std::fprintf(stderr, "vulkan validation: %s\n", message.c_str());
  }
  return VK_FALSE;  // the call goes on as the application made it
}

}  // namespace

ValidationHandler set_validation_handler(ValidationHandler handler) {
  const std::lock_guard<std::mutex> lock(slot().mutex);
  return std::exchange(slot().handler, std::move(handler));
}

VkDebugUtilsMessengerCreateInfoEXT validation_messenger_info() {
  VkDebugUtilsMessengerCreateInfoEXT info{};
  info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
  info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  // Not GENERAL: the loader reports its own notes (a layer forced on by the
  // environment) as general warnings.
  info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
  info.pfnUserCallback = on_message;
  return info;
}

}  // namespace kpe::vk
