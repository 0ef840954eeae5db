// The VkInstance: Vulkan 1.1+, with portability enumeration (MoltenVK) when
// the loader offers it, and a debug-utils messenger for validation layers
// (host/vulkan/validation_messages.h).
#pragma once

#include <vulkan/vulkan.h>

#include <vector>

namespace kpe::vk {

class Instance {
 public:
  // Throws "vulkan: no Vulkan device found (...)" when no driver is installed.
  static Instance create();

  Instance(Instance&& other) noexcept;
  Instance& operator=(Instance&& other) noexcept;
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;
  ~Instance();

  VkInstance get() const { return instance_; }

  // In the loader's order; "vulkan:N" indexes this list. May be empty.
  std::vector<VkPhysicalDevice> physical_devices() const;

 private:
  explicit Instance(VkInstance instance) : instance_(instance) {}
  void destroy();
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
};

// The message for "no driver or no device", shared by every place that finds it.
[[noreturn]] void fail_no_device();

}  // namespace kpe::vk
