// Device specs on the command line and the device listing:
//   "vulkan"    the best device: discrete GPU, then integrated, virtual, CPU
//   "vulkan:N"  the N-th device of enumeration (as `kpe info --devices` lists)
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "host/vulkan/device_info.h"

namespace kpe::vk {

struct DeviceSpec {
  std::optional<uint32_t> index;  // empty: choose automatically
};

// Throws kpe::Error for anything but "vulkan" or "vulkan:N".
DeviceSpec parse_device_spec(std::string_view spec);

// Index into `devices` of the device `spec` names; throws kpe::Error when
// there is none, it is out of range, or it cannot run kpe.
uint32_t select_device(const std::vector<DeviceInfo>& devices, std::string_view spec);

// Every device with its limits, one block per device, the automatic choice
// marked "(default)". For `kpe info --devices`.
std::string format_device_list(const std::vector<DeviceInfo>& devices);

// The devices of a fresh instance; throws "no Vulkan device found" when there
// is no driver.
std::vector<DeviceInfo> list_devices();

// A real GPU (discrete, integrated or virtual) that can run kpe exists. A CPU
// driver (lavapipe) does not count: it runs on the same cores as the CPU
// paths, which bench/ measured faster there, so "auto" takes a CPU path
// without a GPU. No loader or no driver: false.
bool has_gpu();

}  // namespace kpe::vk
