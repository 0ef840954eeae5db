#include "host/encode/vulkan_encoder.h"

#include "engine/model/builders/encoder_graph.h"

namespace kpe::encode {

VulkanEncoder::VulkanEncoder(vk::Context& context, const EncoderWeights& weights, int64_t max_rows_per_submission)
    : weights_(weights),
      executor_(std::make_unique<model::VulkanExecutor>(context, model::build_encoder_graph(weights.config),
                                                        weights.tensors, max_rows_per_submission)) {}

std::unique_ptr<VulkanEncoder> VulkanEncoder::open(const std::string& device_spec, const EncoderWeights& weights) {
  std::unique_ptr<vk::Context> context = vk::Context::create(device_spec);
  auto encoder = std::make_unique<VulkanEncoder>(*context, weights);
  encoder->owned_context_ = std::move(context);
  return encoder;
}

VulkanEncoder::~VulkanEncoder() {
  executor_.reset();  // before the context it runs on
}

void VulkanEncoder::encode(const EncodeBatch& batch, float* mu, float* logvar) {
  lengths_.clear();
  for (int64_t s = 0; s < batch.count(); ++s) lengths_.push_back(batch.offsets[s + 1] - batch.offsets[s]);
  std::vector<float*> outputs{mu};
  if (config().has_logvar) {
    if (logvar == nullptr) {
      unread_logvar_.resize(batch.count() * config().d_model);
      logvar = unread_logvar_.data();
    }
    outputs.push_back(logvar);
  }
  executor_->run({lengths_, batch.labels, batch.x.data(), nullptr}, outputs);
}

}  // namespace kpe::encode
