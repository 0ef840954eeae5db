// Running a model graph (graph.h) on a batch: one interface for every
// device. The CPU executor (cpu_executor.h) and the Vulkan executor
// (host/model/vulkan_executor.h) take the same graph and give the same
// values (the CPU's within float rounding of the device's kernels).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "engine/model/graph.h"

namespace kpe::model {

// A batch of sequences: lengths[s] frames each (>= 1), labels [count] or
// empty; frames: [sum of lengths, width of graph.frames_input] when the
// graph has a frames input; memory: [count * memory_tokens, width of
// graph.memory_input] when it has a memory input.
struct ModelBatch {
  std::span<const int64_t> lengths;
  std::span<const int64_t> labels;
  const float* frames = nullptr;
  const float* memory = nullptr;

  int64_t count() const { return static_cast<int64_t>(lengths.size()); }
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::string device_name() const = 0;
  // outputs[i] receives graph.outputs[i] whole: [rows of its layout over the
  // batch, width], row-major. A sequence's rows do not depend on the other
  // sequences of the batch.
  virtual void run(const ModelBatch& batch, std::span<float* const> outputs) = 0;
};

}  // namespace kpe::model
