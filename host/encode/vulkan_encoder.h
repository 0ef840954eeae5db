// The temos, tmr, actor and mld encoders on a Vulkan device: the encoder's
// model graph (engine/model/builders/encoder_graph.h) run by the Vulkan
// executor (host/model/vulkan_executor.h), as VulkanDecoder runs the
// decoder's: weights on the device from construction, batches split into
// submissions of whole sequences, two alternating slots, recordings
// resubmitted while the batch shape repeats.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/encode/encoder.h"
#include "engine/encode/encoder_weights.h"
#include "host/model/vulkan_executor.h"
#include "host/vulkan/context.h"

namespace kpe::encode {

class VulkanEncoder final : public Encoder {
 public:
  // `max_rows_per_submission` <= 0: as many as the device limits allow
  // (rows of a sequence: its frames and distribution tokens). `weights`
  // (checked) and `context` must outlive the encoder.
  VulkanEncoder(vk::Context& context, const EncoderWeights& weights, int64_t max_rows_per_submission = 0);
  // Opens the device named by `device_spec` ("vulkan", "vulkan:N") and owns it.
  static std::unique_ptr<VulkanEncoder> open(const std::string& device_spec, const EncoderWeights& weights);
  ~VulkanEncoder() override;

  std::string device_name() const override { return executor_->device_name(); }
  const EncoderConfig& config() const override { return weights_.config; }
  void encode(const EncodeBatch& batch, float* mu, float* logvar) override;

  int64_t max_rows_per_submission() const { return executor_->max_rows_per_submission(); }
  // Times of the last encode().
  const model::VulkanRunTimes& last_times() const { return executor_->last_times(); }

 private:
  std::unique_ptr<vk::Context> owned_context_;
  const EncoderWeights& weights_;
  std::unique_ptr<model::VulkanExecutor> executor_;
  std::vector<int64_t> lengths_;
  std::vector<float> unread_logvar_;  // where logvar goes when the caller passes none
};

}  // namespace kpe::encode
