#include "host/decode/vulkan_decoder.h"

#include "engine/model/builders/decoder_graph.h"

namespace kpe::decode {

VulkanDecoder::VulkanDecoder(vk::Context& context, const DecoderWeights& weights, int64_t max_frames_per_submission,
                             int64_t memory_tokens)
    : weights_(weights),
      executor_(std::make_unique<model::VulkanExecutor>(
          context, model::build_decoder_graph(weights.config, memory_tokens), weights.tensors,
          max_frames_per_submission)) {}

std::unique_ptr<VulkanDecoder> VulkanDecoder::open(const std::string& device_spec, const DecoderWeights& weights,
                                                   int64_t memory_tokens) {
  std::unique_ptr<vk::Context> context = vk::Context::create(device_spec);
  auto decoder = std::make_unique<VulkanDecoder>(*context, weights, 0, memory_tokens);
  decoder->owned_context_ = std::move(context);
  return decoder;
}

VulkanDecoder::~VulkanDecoder() {
  executor_.reset();  // before the context it runs on
}

void VulkanDecoder::decode(const DecodeBatch& batch, float* out) {
  float* const outputs[] = {out};
  executor_->run({batch.lengths, batch.labels, nullptr, batch.z.data()}, outputs);
}

}  // namespace kpe::decode
