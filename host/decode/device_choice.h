// What a --device value of the model commands (decode, encode) asks for:
// "cpu", "vulkan", "vulkan:N" or "auto" (Vulkan on a real GPU when one
// exists, otherwise the CPU: a CPU driver such as lavapipe shares the CPU
// path's cores). Each command's factory then opens its own CPU or Vulkan model.
#pragma once

#include <string>

namespace kpe {

struct DeviceChoice {
  bool vulkan = false;
  std::string spec;  // for Vulkan: "vulkan" or "vulkan:N"
};

// Error "unknown device 'X' (expected cpu, vulkan, vulkan:N or auto)" otherwise.
DeviceChoice choose_device(const std::string& device);

}  // namespace kpe
