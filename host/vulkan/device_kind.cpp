#include "host/vulkan/device_kind.h"

#include "host/vulkan/device_info.h"

namespace kpe::vk {

DeviceKind device_kind(const DeviceInfo& device) {
  switch (device.type) {
    case DeviceType::Cpu: return DeviceKind::cpu_driver;
    case DeviceType::Integrated: return DeviceKind::integrated_gpu;
    case DeviceType::Discrete:
    case DeviceType::Virtual:
    case DeviceType::Other: return DeviceKind::discrete_gpu;
  }
  return DeviceKind::discrete_gpu;
}

const char* device_kind_name(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::cpu_driver: return "cpu driver";
    case DeviceKind::discrete_gpu: return "discrete GPU";
    case DeviceKind::integrated_gpu: return "integrated GPU";
  }
  return "discrete GPU";
}

}  // namespace kpe::vk
