// Where the messages of Vulkan validation layers go. The instance installs a
// VK_EXT_debug_utils messenger whenever the loader offers the extension; it
// passes on the validation warnings and errors (not the loader's own general
// messages), which only exist when a layer such as VK_LAYER_KHRONOS_validation
// is enabled (VK_LOADER_LAYERS_ENABLE=*validation, as the CI test run does).
// Lavapipe forgives missing barriers and wrong access masks that a GPU does
// not, so under the layer every such message is a defect: by default each one
// is a line on stderr; the tests install a handler that fails the running test
// (tests/support/vulkan_test_support.h).
#pragma once

#include <vulkan/vulkan.h>

#include <functional>
#include <string>

namespace kpe::vk {

// Called with each message, on the thread whose Vulkan call produced it.
using ValidationHandler = std::function<void(const std::string& message)>;

// Replaces the process's handler; returns the previous one. An empty handler
// restores the default (stderr).
ValidationHandler set_validation_handler(ValidationHandler handler);

// The create info of the messenger (validation type, warning and error
// severities), chained into VkInstanceCreateInfo so that the instance's own
// creation and destruction are covered too.
VkDebugUtilsMessengerCreateInfoEXT validation_messenger_info();

}  // namespace kpe::vk
