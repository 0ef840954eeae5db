#include "host/decode/device_choice.h"

#include "engine/base/error.h"
#include "host/vulkan/device_select.h"

namespace kpe {

DeviceChoice choose_device(const std::string& device) {
  if (device == "cpu") return {};
  if (device == "vulkan" || device.rfind("vulkan:", 0) == 0) return {true, device};
  if (device == "auto") return vk::has_gpu() ? DeviceChoice{true, "vulkan"} : DeviceChoice{};
  throw Error("unknown device '" + device + "' (expected cpu, vulkan, vulkan:N or auto)");
}

}  // namespace kpe
