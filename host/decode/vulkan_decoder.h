// The actor and mld decoders on a Vulkan device, composed of the
// host/decode/ops/ kernels in the CPU decoder's order
// (engine/decode/cpu_decoder.cpp): the
// weights live on the device from construction; a batch is split into
// submissions of whole sequences that fit the device limits, each with the
// packed frames of its sequences in one token dimension (no padding) and all
// layers and the final linear layer in one command sequence. Two slots
// alternate so that the host packs submission k+1 and reads k-1 while the
// device computes k. A slot's recording is submitted again while the shapes
// it was recorded for repeat (the offsets and inputs it reads are buffer
// contents, refilled per submission), so a stream of equal batches records
// once per slot.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/decode/decoder.h"
#include "engine/decode/decoder_weights.h"
#include "host/decode/ops/add_sequence_rows_op.h"
#include "host/decode/ops/layer_norm_op.h"
#include "host/decode/ops/linear_op.h"
#include "host/decode/ops/self_attention_op.h"
#include "host/vulkan/buffer.h"
#include "host/vulkan/context.h"
#include "host/vulkan/tensor_view.h"

namespace kpe::decode {

struct VulkanDecodeTimes {
  double kernel_seconds = 0;  // device time of the submissions (timestamps; 0 without them)
  int64_t submissions = 0;
  int64_t recordings = 0;     // submissions that had to record their commands
};

class VulkanDecoder final : public Decoder {
 public:
  // `max_frames_per_submission` <= 0: as many as the device limits allow.
  // `weights` (checked) and `context` must outlive the decoder.
  VulkanDecoder(vk::Context& context, const DecoderWeights& weights, int64_t max_frames_per_submission = 0);
  // Opens the device named by `device_spec` ("vulkan", "vulkan:N") and owns it.
  static std::unique_ptr<VulkanDecoder> open(const std::string& device_spec, const DecoderWeights& weights);
  ~VulkanDecoder() override;

  std::string device_name() const override;
  const DecoderConfig& config() const override { return weights_.config; }
  void decode(const DecodeBatch& batch, float* out) override;

  int64_t max_frames_per_submission() const { return max_frames_; }
  // Times of the last decode().
  const VulkanDecodeTimes& last_times() const { return times_; }

 private:
  // One layer's tensors as views into the weights buffer; the cross
  // attention's in-projection only by its value rows (W_v, b_v).
  struct LayerViews {
    vk::TensorView self_in_w, self_in_b, self_out_w, self_out_b;
    vk::TensorView cross_v_w, cross_v_b, cross_out_w, cross_out_b;
    vk::TensorView linear1_w, linear1_b, linear2_w, linear2_b;
    vk::TensorView norm1_w, norm1_b, norm2_w, norm2_b, norm3_w, norm3_b;
  };
  // mld's linear_blocks[j] split into its two [d, d] halves, so that the
  // projection of concat(x, skip) is two products without the concatenation.
  struct SkipProjectionViews {
    vk::TensorView x_weight, skip_weight, bias;
  };
  struct Slot;
  struct Shape {
    int64_t sequences = 0, frames = 0, longest = 0;
  };

  void upload_weights();
  void submit(Slot& slot, const DecodeBatch& batch, int64_t first, int64_t count, int64_t out_row);
  void record(Slot& slot, const Shape& shape, const std::vector<int64_t>& offsets);
  // mld: x = linear_blocks[j](concat(x, skip of input block skip_blocks_ - 1 - j)).
  void record_skip_projection(vk::CommandSequence& seq, Slot& slot, int j, const vk::TensorView& x);
  // The queries' positional rows 0 .. longest-1, [longest, d_model].
  const float* query_positions(int64_t longest);
  void collect(Slot& slot, float* out);

  std::unique_ptr<vk::Context> owned_context_;
  vk::Context& context_;
  const DecoderWeights& weights_;
  LinearOp linear_;
  LayerNormOp layer_norm_;
  SelfAttentionOp self_attention_;
  AddSequenceRowsOp add_rows_;
  int64_t max_frames_;
  vk::Buffer weight_buffer_;
  std::vector<LayerViews> layers_;
  vk::TensorView final_w_, final_b_;
  int skip_blocks_ = 0;  // mld's input (and output) blocks; 0 for actor
  std::vector<SkipProjectionViews> skip_projections_;
  vk::TensorView final_norm_w_, final_norm_b_;  // mld only
  std::vector<float> positions_;  // actor's sinusoidal table, grown to the longest sequence seen
  std::array<std::unique_ptr<Slot>, 2> slots_;
  VulkanDecodeTimes times_;
};

}  // namespace kpe::decode
