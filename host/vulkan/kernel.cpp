#include "host/vulkan/kernel.h"

#include "host/vulkan/device_info.h"
#include "host/vulkan/result.h"

namespace kpe::vk {
namespace {

std::string needs(const KernelRequirements& r) {
  std::string text = "features " + feature_names(r.features);
  if (r.subgroup_operations)
    text += ", subgroup operations " + subgroup_operation_names(r.subgroup_operations);
  if (r.min_subgroup_size) text += ", subgroup size >= " + std::to_string(r.min_subgroup_size);
  return text;
}

}  // namespace

bool satisfies(const DeviceInfo& device, const KernelRequirements& r) {
  if (!has_features(device.features, r.features)) return false;
  if (r.subgroup_operations) {
    if (!(device.subgroup_stages & VK_SHADER_STAGE_COMPUTE_BIT)) return false;
    if ((device.subgroup_operations & r.subgroup_operations) != r.subgroup_operations) return false;
  }
  return device.subgroup_size >= r.min_subgroup_size;
}

const KernelVariant& choose_variant(std::string_view kernel, std::span<const KernelVariant> variants,
                                    const DeviceInfo& device) {
  for (const KernelVariant& variant : variants)
    if (satisfies(device, variant.requirements)) return variant;
  std::string wanted;
  for (const KernelVariant& variant : variants)
    wanted += (wanted.empty() ? "" : "; ") + variant.name + " needs " + needs(variant.requirements);
  fail("kernel '" + std::string(kernel) + "': device " + device.name + " satisfies none of its " +
       std::to_string(variants.size()) + " variants (" + wanted + ")");
}

Kernel::Kernel(std::string name, std::vector<KernelVariant> variants, const DeviceInfo& device,
               uint32_t host_push_constant_bytes)
    : name_(std::move(name)),
      variant_(choose_variant(name_, variants, device)),
      interface_(reflect_spirv(variant_.spirv, variant_.name)) {
  const std::string shader = "shader '" + variant_.name + "'";
  if (interface_.has_capability(kSpirvCapabilityInt64) && !variant_.requirements.features.shader_int64)
    fail(shader + ": uses 64-bit integers but its variant does not require int64");
  if (interface_.push_constant_bytes != host_push_constant_bytes)
    fail(shader + ": declares " + std::to_string(interface_.push_constant_bytes) +
         " bytes of push constants but the host passes " + std::to_string(host_push_constant_bytes));
}

PipelineDesc Kernel::pipeline_desc(std::vector<SpecConstant> spec_constants) const {
  return {variant_.name, variant_.spirv, interface_.bindings, interface_.push_constant_bytes,
          std::move(spec_constants)};
}

}  // namespace kpe::vk
