#include "host/vulkan/pipeline.h"

#include <set>

#include "host/vulkan/device_info.h"
#include "host/vulkan/result.h"

namespace kpe::vk {
namespace {

constexpr uint32_t kSpirvMagic = 0x07230203;

void validate(const PipelineDesc& desc, const DeviceInfo& info) {
  std::string shader = "shader '" + desc.name + "'";
  if (desc.spirv.size() < 5 || desc.spirv[0] != kSpirvMagic) fail(shader + ": not SPIR-V");
  if (desc.push_constant_bytes % 4 != 0 ||
      desc.push_constant_bytes > info.max_push_constant_bytes) {
    fail(shader + ": " + std::to_string(desc.push_constant_bytes) +
         " bytes of push constants; the device takes a multiple of 4 up to " +
         std::to_string(info.max_push_constant_bytes));
  }
  std::set<uint32_t> ids;
  for (const SpecConstant& constant : desc.spec_constants) {
    if (!ids.insert(constant.id).second) {
      fail(shader + ": specialization constant " + std::to_string(constant.id) + " given twice");
    }
  }
}

}  // namespace

Pipeline::Pipeline(const PipelineBuilder& builder, const PipelineDesc& desc)
    : name_(desc.name),
      bindings_(desc.bindings),
      push_constant_bytes_(desc.push_constant_bytes),
      // Push descriptors have a per-set limit (at least 32); past it, sets.
      push_descriptors_(builder.push_descriptors && !desc.bindings.empty() &&
                        desc.bindings.size() <= builder.info->max_push_descriptors) {
  validate(desc, *builder.info);
  create_layouts(builder.device);
  create_pipeline(builder, desc);
}

void Pipeline::create_layouts(VkDevice device) {
  std::string what = "pipeline '" + name_ + "'";
  std::vector<VkDescriptorSetLayoutBinding> bindings(bindings_.size());
  for (uint32_t i = 0; i < bindings.size(); ++i) {
    bindings[i] = {i, bindings_[i].type, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  }
  VkDescriptorSetLayoutCreateInfo set_info{};
  set_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  if (push_descriptors_) set_info.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  set_info.bindingCount = static_cast<uint32_t>(bindings.size());
  set_info.pBindings = bindings.data();
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  check(vkCreateDescriptorSetLayout(device, &set_info, nullptr, &set_layout),
        "vkCreateDescriptorSetLayout", what);
  set_layout_ = UniqueDescriptorSetLayout(device, set_layout);

  VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes_};
  VkPipelineLayoutCreateInfo layout_info{};
  layout_info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &set_layout;
  layout_info.pushConstantRangeCount = push_constant_bytes_ > 0 ? 1 : 0;
  layout_info.pPushConstantRanges = &push;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout), "vkCreatePipelineLayout",
        what);
  layout_ = UniquePipelineLayout(device, layout);
}

void Pipeline::create_pipeline(const PipelineBuilder& builder, const PipelineDesc& desc) {
  std::string what = "pipeline '" + name_ + "'";
  VkShaderModuleCreateInfo module_info{};
  module_info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  module_info.codeSize = desc.spirv.size_bytes();
  module_info.pCode = desc.spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(builder.device, &module_info, nullptr, &module),
        "vkCreateShaderModule", what);
  UniqueShaderModule owned_module(builder.device, module);

  std::vector<VkSpecializationMapEntry> entries;
  std::vector<uint32_t> values;
  for (const SpecConstant& constant : desc.spec_constants) {
    entries.push_back({constant.id, static_cast<uint32_t>(values.size() * 4), 4});
    values.push_back(spec_constant_bits(constant));
  }
  VkSpecializationInfo specialization{static_cast<uint32_t>(entries.size()), entries.data(),
                                      values.size() * 4, values.data()};

  VkComputePipelineCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
  info.stage = {};
  info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = &specialization;
  info.layout = layout_.get();
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(vkCreateComputePipelines(builder.device, builder.cache, 1, &info, nullptr, &pipeline),
        "vkCreateComputePipelines", what);
  pipeline_ = UniquePipeline(builder.device, pipeline);
}

}  // namespace kpe::vk
