// The actor and mld decoders on a Vulkan device: the decoder's model graph
// (engine/model/builders/decoder_graph.h) run by the Vulkan executor
// (host/model/vulkan_executor.h), which keeps the weights on the device from
// construction, splits a batch into submissions of whole sequences that fit
// the device limits, alternates two slots so that the host packs submission
// k+1 and reads k-1 while the device computes k, and submits a slot's
// recording again while the shapes it was recorded for repeat.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "engine/decode/decoder.h"
#include "engine/decode/decoder_weights.h"
#include "host/model/vulkan_executor.h"
#include "host/vulkan/context.h"

namespace kpe::decode {

using VulkanDecodeTimes = model::VulkanRunTimes;

class VulkanDecoder final : public Decoder {
 public:
  // `max_frames_per_submission` <= 0: as many as the device limits allow.
  // `weights` (checked) and `context` must outlive the decoder.
  // `memory_tokens`: latents per sequence (as CpuDecoder's).
  VulkanDecoder(vk::Context& context, const DecoderWeights& weights, int64_t max_frames_per_submission = 0,
                int64_t memory_tokens = 1);
  // Opens the device named by `device_spec` ("vulkan", "vulkan:N") and owns it.
  static std::unique_ptr<VulkanDecoder> open(const std::string& device_spec, const DecoderWeights& weights,
                                             int64_t memory_tokens = 1);
  ~VulkanDecoder() override;

  std::string device_name() const override { return executor_->device_name(); }
  const DecoderConfig& config() const override { return weights_.config; }
  void decode(const DecodeBatch& batch, float* out) override;

  int64_t max_frames_per_submission() const { return executor_->max_rows_per_submission(); }
  // Times of the last decode().
  const VulkanDecodeTimes& last_times() const { return executor_->last_times(); }

 private:
  std::unique_ptr<vk::Context> owned_context_;
  const DecoderWeights& weights_;
  std::unique_ptr<model::VulkanExecutor> executor_;
};

}  // namespace kpe::decode
