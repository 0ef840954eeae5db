// Device kinds by the Vulkan device type: a CPU driver (lavapipe) is the
// kind today's tuning was measured on; virtual and other devices are taken
// for discrete GPUs.
#include <gtest/gtest.h>

#include <string>

#include "host/vulkan/device_info.h"
#include "host/vulkan/device_kind.h"

namespace {

using kpe::vk::DeviceKind;
using kpe::vk::DeviceType;

DeviceKind kind_of(DeviceType type) {
  kpe::vk::DeviceInfo info;
  info.type = type;
  return kpe::vk::device_kind(info);
}

TEST(DeviceKind, ByDeviceType) {
  EXPECT_EQ(kind_of(DeviceType::Cpu), DeviceKind::cpu_driver);
  EXPECT_EQ(kind_of(DeviceType::Discrete), DeviceKind::discrete_gpu);
  EXPECT_EQ(kind_of(DeviceType::Integrated), DeviceKind::integrated_gpu);
  EXPECT_EQ(kind_of(DeviceType::Virtual), DeviceKind::discrete_gpu);
  EXPECT_EQ(kind_of(DeviceType::Other), DeviceKind::discrete_gpu);
  EXPECT_EQ(std::string(kpe::vk::device_kind_name(DeviceKind::cpu_driver)), "cpu driver");
  EXPECT_EQ(std::string(kpe::vk::device_kind_name(DeviceKind::discrete_gpu)), "discrete GPU");
  EXPECT_EQ(std::string(kpe::vk::device_kind_name(DeviceKind::integrated_gpu)), "integrated GPU");
}

}  // namespace
