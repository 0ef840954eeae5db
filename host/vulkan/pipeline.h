// A compute pipeline built from embedded SPIR-V: N storage buffers or
// storage texel buffers at set 0 (bindings 0..N-1), one push-constant range,
// specialization constants.
// Kernel::pipeline_desc() (host/vulkan/kernel.h) fills the description from
// the SPIR-V itself; a hand-written PipelineDesc is for tests of this layer.
// Build pipelines through Context::pipeline(), which caches them: drivers
// compile at creation (lavapipe runs LLVM, ~1 s for a big kernel).
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "host/vulkan/handle.h"
#include "host/vulkan/spec_constant.h"
#include "host/vulkan/spirv_reflect.h"

namespace kpe::vk {

struct DeviceInfo;

struct PipelineDesc {
  std::string name;  // the shader's name, e.g. "kp_extract"; part of the cache key
  std::span<const uint32_t> spirv;
  std::vector<BindingDesc> bindings;  // set 0, bindings 0..N-1
  uint32_t push_constant_bytes = 0;
  std::vector<SpecConstant> spec_constants;
};

// How a Context builds pipelines.
struct PipelineBuilder {
  VkDevice device = VK_NULL_HANDLE;
  VkPipelineCache cache = VK_NULL_HANDLE;
  const DeviceInfo* info = nullptr;
  bool push_descriptors = false;  // VK_KHR_push_descriptor is enabled
};

class Pipeline {
 public:
  // Throws kpe::Error when the description does not fit the device.
  Pipeline(const PipelineBuilder& builder, const PipelineDesc& desc);

  VkPipeline handle() const { return pipeline_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }
  VkDescriptorSetLayout set_layout() const { return set_layout_.get(); }
  const std::string& name() const { return name_; }
  const std::vector<BindingDesc>& bindings() const { return bindings_; }
  uint32_t push_constant_bytes() const { return push_constant_bytes_; }
  // Buffers are bound with vkCmdPushDescriptorSetKHR, not descriptor sets.
  bool uses_push_descriptors() const { return push_descriptors_; }

 private:
  void create_layouts(VkDevice device);
  void create_pipeline(const PipelineBuilder& builder, const PipelineDesc& desc);

  std::string name_;
  std::vector<BindingDesc> bindings_;
  uint32_t push_constant_bytes_;
  bool push_descriptors_;
  UniqueDescriptorSetLayout set_layout_;
  UniquePipelineLayout layout_;
  UniquePipeline pipeline_;
};

}  // namespace kpe::vk
