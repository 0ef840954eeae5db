#include "host/vulkan/device_select.h"

#include <charconv>
#include <sstream>

#include "engine/base/error.h"
#include "host/vulkan/instance.h"
#include "host/vulkan/result.h"

namespace kpe::vk {
namespace {

constexpr std::string_view kBackend = "vulkan";

int preference(DeviceType type) {
  switch (type) {
    case DeviceType::Discrete:
      return 0;
    case DeviceType::Integrated:
      return 1;
    case DeviceType::Virtual:
      return 2;
    case DeviceType::Cpu:
      return 3;
    case DeviceType::Other:
      break;
  }
  return 4;
}

std::optional<uint32_t> best_device(const std::vector<DeviceInfo>& devices) {
  std::optional<uint32_t> best;
  for (uint32_t i = 0; i < devices.size(); ++i) {
    if (!devices[i].usable()) continue;
    if (!best || preference(devices[i].type) < preference(devices[*best].type)) best = i;
  }
  return best;
}

std::string count_phrase(size_t count) {
  std::string text = std::to_string(count) + (count == 1 ? " Vulkan device" : " Vulkan devices");
  if (count > 0) text += " (vulkan:0 .. vulkan:" + std::to_string(count - 1) + ")";
  return text;
}

void require_usable(const DeviceInfo& device) {
  if (device.usable()) return;
  fail("device vulkan:" + std::to_string(device.index) + " (" + device.name +
       ") cannot run kpe: it needs Vulkan 1.1 and a compute queue");
}

std::string version_text(uint32_t version) {
  return std::to_string(VK_API_VERSION_MAJOR(version)) + "." +
         std::to_string(VK_API_VERSION_MINOR(version)) + "." +
         std::to_string(VK_API_VERSION_PATCH(version));
}

std::string triple(const std::array<uint32_t, 3>& values) {
  return std::to_string(values[0]) + " x " + std::to_string(values[1]) + " x " +
         std::to_string(values[2]);
}

void format_device(std::ostream& out, const DeviceInfo& d, bool is_default) {
  out << "vulkan:" << d.index << "  " << d.name << "  [" << device_type_name(d.type) << "]"
      << (is_default ? "  (default)" : "") << (d.usable() ? "" : "  (unusable)") << "\n";
  out << "    driver " << (d.driver.empty() ? "unknown" : d.driver) << ", Vulkan "
      << version_text(d.api_version) << "\n";
  out << "    workgroups: count " << triple(d.max_workgroup_count) << ", size "
      << triple(d.max_workgroup_size) << ", " << d.max_workgroup_invocations << " invocations, "
      << format_bytes(d.shared_memory_bytes) << " shared\n";
  out << "    subgroups: size " << d.subgroup_size << ", operations "
      << subgroup_operation_names(d.subgroup_operations) << ", in compute "
      << ((d.subgroup_stages & VK_SHADER_STAGE_COMPUTE_BIT) ? "yes" : "no") << "\n";
  out << "    features: " << feature_names(d.features) << "\n";
  out << "    memory: storage binding max " << format_bytes(d.max_storage_buffer_range)
      << ", allocation max " << format_bytes(d.max_allocation_bytes)
      << (d.unified_memory ? ", unified" : "");
  for (size_t h = 0; h < d.heaps.size(); ++h) {
    out << ", heap " << h << " " << format_bytes(d.heaps[h].bytes)
        << (d.heaps[h].device_local ? " device-local" : " host");
  }
  out << "\n    queue family " << d.compute_queue_family << ", timestamps ";
  if (d.timestamp_valid_bits > 0) {
    out << d.timestamp_valid_bits << " bits @ " << d.timestamp_period_ns << " ns";
  } else {
    out << "none";
  }
  out << ", push descriptors "
      << (d.push_descriptors ? std::to_string(d.max_push_descriptors) : "no") << "\n";
}

}  // namespace

DeviceSpec parse_device_spec(std::string_view spec) {
  if (spec == kBackend) return {};
  std::string_view prefix = "vulkan:";
  if (spec.substr(0, prefix.size()) == prefix) {
    std::string_view digits = spec.substr(prefix.size());
    uint32_t index = 0;
    auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
    if (!digits.empty() && error == std::errc() && end == digits.data() + digits.size()) {
      return {index};
    }
  }
  fail("unknown device '" + std::string(spec) + "' (expected 'vulkan' or 'vulkan:N')");
}

uint32_t select_device(const std::vector<DeviceInfo>& devices, std::string_view spec) {
  DeviceSpec parsed = parse_device_spec(spec);
  if (devices.empty()) fail_no_device();
  if (!parsed.index) {
    std::optional<uint32_t> best = best_device(devices);
    if (!best) {
      fail("no usable Vulkan device: " + count_phrase(devices.size()) +
           " found, none with Vulkan 1.1 and a compute queue");
    }
    return *best;
  }
  if (*parsed.index >= devices.size()) {
    fail("device '" + std::string(spec) + "' does not exist: " + count_phrase(devices.size()) +
         " found");
  }
  require_usable(devices[*parsed.index]);
  return *parsed.index;
}

std::string format_device_list(const std::vector<DeviceInfo>& devices) {
  std::optional<uint32_t> best = best_device(devices);
  std::ostringstream out;
  for (uint32_t i = 0; i < devices.size(); ++i) format_device(out, devices[i], best == i);
  return out.str();
}

std::vector<DeviceInfo> list_devices() { return enumerate_devices(Instance::create()); }

bool has_gpu() {
  try {
    for (const DeviceInfo& d : list_devices())
      if (d.usable() && d.type != DeviceType::Cpu && d.type != DeviceType::Other) return true;
  } catch (const Error&) {
    // No loader or no driver: no GPU.
  }
  return false;
}

}  // namespace kpe::vk
