// Pipelines built once per process and reused: keyed by shader name,
// binding count, push-constant size and specialization constants, and backed
// by a VkPipelineCache so variants of one shader share driver work.
#pragma once

#include <memory>
#include <string>
#include <unordered_map>

#include "host/vulkan/handle.h"
#include "host/vulkan/pipeline.h"

namespace kpe::vk {

class PipelineCache {
 public:
  PipelineCache(VkDevice device, const DeviceInfo& info, bool push_descriptors);

  // The pipeline for `desc`, built on first request. References stay valid
  // for the cache's lifetime. Throws if `desc.name` was used before with
  // different SPIR-V.
  const Pipeline& get(const PipelineDesc& desc);

  size_t size() const { return pipelines_.size(); }

 private:
  // The SPIR-V is remembered by address and hash, not kept: callers may pass
  // a temporary copy of the same code.
  struct Entry {
    std::unique_ptr<Pipeline> pipeline;
    const uint32_t* code = nullptr;
    size_t words = 0;
    size_t hash = 0;
  };

  UniquePipelineCache cache_;
  PipelineBuilder builder_;
  std::unordered_map<std::string, Entry> pipelines_;
};

}  // namespace kpe::vk
