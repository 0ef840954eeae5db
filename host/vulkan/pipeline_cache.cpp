#include "host/vulkan/pipeline_cache.h"

#include <functional>
#include <string_view>

#include "host/vulkan/result.h"

namespace kpe::vk {
namespace {

std::string cache_key(const PipelineDesc& desc) {
  std::string bindings;
  for (const BindingDesc& b : desc.bindings) bindings += std::to_string(b.type) + ':' + std::to_string(b.texel_format) + ',';
  return desc.name + '|' + bindings + '|' + std::to_string(desc.push_constant_bytes) + '|' +
         spec_constants_key(desc.spec_constants);
}

size_t code_hash(std::span<const uint32_t> code) {
  std::string_view bytes(reinterpret_cast<const char*>(code.data()), code.size_bytes());
  return std::hash<std::string_view>{}(bytes);
}

}  // namespace

PipelineCache::PipelineCache(VkDevice device, const DeviceInfo& info, bool push_descriptors) {
  VkPipelineCacheCreateInfo cache_info{};
  cache_info.sType = VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO;
  VkPipelineCache cache = VK_NULL_HANDLE;
  check(vkCreatePipelineCache(device, &cache_info, nullptr, &cache), "vkCreatePipelineCache");
  cache_ = UniquePipelineCache(device, cache);
  builder_ = {device, cache, &info, push_descriptors};
}

const Pipeline& PipelineCache::get(const PipelineDesc& desc) {
  std::string key = cache_key(desc);
  auto found = pipelines_.find(key);
  if (found == pipelines_.end()) {
    Entry entry{std::make_unique<Pipeline>(builder_, desc), desc.spirv.data(), desc.spirv.size(),
                code_hash(desc.spirv)};
    return *pipelines_.emplace(key, std::move(entry)).first->second.pipeline;
  }
  const Entry& entry = found->second;
  bool same_address = entry.code == desc.spirv.data() && entry.words == desc.spirv.size();
  if (!same_address && entry.hash != code_hash(desc.spirv)) {
    fail("two different shaders are both named '" + desc.name + "'");
  }
  return *entry.pipeline;
}

}  // namespace kpe::vk
