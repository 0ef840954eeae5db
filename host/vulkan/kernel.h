// A compute kernel described once: its name and an ordered list of SPIR-V
// variants, each with what it needs from the device. The first variant the
// device satisfies is chosen (so list the fastest first), and its bindings,
// push-constant size and workgroup size are read from its SPIR-V.
//
//   Kernel saxpy("saxpy", {{"saxpy_subgroup", spirv_a, {.subgroup_operations = ARITHMETIC}},
//                          {"saxpy", spirv_b, {}}},
//                context.info(), sizeof(SaxpyParams));
//   const Pipeline& p = context.pipeline(saxpy.pipeline_desc({{0, 64u}}));
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "host/vulkan/device_features.h"
#include "host/vulkan/pipeline.h"
#include "host/vulkan/spirv_reflect.h"

namespace kpe::vk {

struct DeviceInfo;

struct KernelRequirements {
  DeviceFeatures features;
  VkSubgroupFeatureFlags subgroup_operations = 0;  // in compute shaders
  uint32_t min_subgroup_size = 0;
};

struct KernelVariant {
  std::string name;  // the pipeline's name, e.g. "kp_extract_paper_int64"
  std::span<const uint32_t> spirv;
  KernelRequirements requirements;
};

bool satisfies(const DeviceInfo& device, const KernelRequirements& requirements);

// The first of `variants` that `device` satisfies. Throws kpe::DeviceError
// naming the kernel and the device when none does.
const KernelVariant& choose_variant(std::string_view kernel, std::span<const KernelVariant> variants,
                                    const DeviceInfo& device);

class Kernel {
 public:
  // Chooses the variant for `device` and reflects it. Throws kpe::DeviceError
  // when no variant fits, when its SPIR-V is malformed, when it uses 64-bit
  // integers without requiring them, or when `host_push_constant_bytes` (the
  // size of the host's push-constant struct) is not the size the SPIR-V
  // declares.
  Kernel(std::string name, std::vector<KernelVariant> variants, const DeviceInfo& device,
         uint32_t host_push_constant_bytes);

  const std::string& name() const { return name_; }
  const KernelVariant& variant() const { return variant_; }
  const ShaderInterface& interface() const { return interface_; }

  // What Context::pipeline() builds: the chosen variant with the reflected
  // bindings and push-constant size.
  PipelineDesc pipeline_desc(std::vector<SpecConstant> spec_constants = {}) const;

 private:
  std::string name_;
  KernelVariant variant_;
  ShaderInterface interface_;
};

}  // namespace kpe::vk
