#include "host/decode/vulkan_decoder.h"

#include <algorithm>
#include <cstring>

#include "engine/base/error.h"
#include "engine/decode/positional_encoding.h"
#include "host/decode/ops/op_support.h"
#include "host/pipeline/batch_plan.h"
#include "host/vulkan/buffer_growth.h"
#include "host/vulkan/command_sequence.h"
#include "host/vulkan/dispatch_limits.h"
#include "host/vulkan/host_access.h"

namespace kpe::decode {
namespace {

using vk::ElementType;

// Frames one submission packs by default: about 185 MB of activations per
// slot for the paper's decoder (d_model 256, ff 1024), and a few submissions
// per large batch, so that packing and reading overlap the device.
constexpr int64_t kDefaultMaxFrames = 16384;

// A tensor of the weights buffer: where its values come from and its shape.
struct WeightSource {
  const float* values;
  std::vector<int64_t> shape;
};

int64_t elements(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

// Replaces `buffer` when it is too small; says whether it did (a recording
// that binds it is then stale). A replacement is always larger, whereas a
// handle value may be reused by the driver.
bool grow(vk::Context& context, vk::Buffer& buffer, VkDeviceSize bytes) {
  const VkDeviceSize before = buffer.size();
  vk::grow_to_fit(context, buffer, bytes);
  return buffer.size() != before;
}

// A copy between compute ops: it waits for the compute before it (which
// wrote its source and read its destination), and the compute after it
// waits for the copy.
void record_copy(vk::CommandSequence& seq, const vk::Buffer& source, vk::Buffer& destination, VkDeviceSize bytes) {
  seq.barrier(vk::Barrier::ComputeToTransfer);
  seq.copy(source, destination, bytes);
  seq.barrier(vk::Barrier::TransferToCompute);
}

}  // namespace

struct VulkanDecoder::Slot {
  explicit Slot(vk::Context& context) : sequence(context, 2) {}
  // Activations of one submission: frames x (d | d | 3d | d | ff | output_dim),
  // offsets, and sequences x d for the memory tokens and the cross rows; for
  // mld also frames x d for the skip projection's output (joined) and for
  // each input block's output (skips).
  vk::Buffer x, normed, qkv, attended, hidden, out, joined, offsets, memory, value, cross;
  std::vector<vk::Buffer> skips;
  vk::CommandSequence sequence;
  Shape recorded;  // sequences 0: nothing recorded
  uint32_t start = 0, end = 0;  // timestamp indices
  bool pending = false;
  int64_t out_row = 0, frames = 0;
};

VulkanDecoder::VulkanDecoder(vk::Context& context, const DecoderWeights& weights, int64_t max_frames_per_submission)
    : context_(context),
      weights_(weights),
      linear_(context),
      layer_norm_(context),
      self_attention_(context),
      add_rows_(context) {
  const DecoderConfig& c = weights.config;
  if (c.architecture == Architecture::mld) skip_blocks_ = c.num_layers / 2;
  // The widest per-frame binding bounds the frames of one submission, within
  // maxStorageBufferRange and 32-bit element indices; the ops' dispatches of
  // at most width invocations per frame fit with it.
  const uint64_t width = std::max({3 * c.d_model, c.dim_feedforward, c.output_dim});
  const vk::BindingFootprint footprint{width * sizeof(float), sizeof(float), 0};
  const int64_t limit = vk::max_items_per_dispatch(context.info(), {&footprint, 1}, kOpLocalSize);
  max_frames_ = std::min(limit, max_frames_per_submission > 0 ? max_frames_per_submission : kDefaultMaxFrames);
  if (max_frames_ < 1) throw DeviceError("vulkan decoder: device limits leave no room for one frame");
  upload_weights();
  for (auto& slot : slots_) {
    slot = std::make_unique<Slot>(context_);
    slot->skips.resize(skip_blocks_);
  }
}

std::unique_ptr<VulkanDecoder> VulkanDecoder::open(const std::string& device_spec, const DecoderWeights& weights) {
  std::unique_ptr<vk::Context> context = vk::Context::create(device_spec);
  auto decoder = std::make_unique<VulkanDecoder>(*context, weights);
  decoder->owned_context_ = std::move(context);
  return decoder;
}

VulkanDecoder::~VulkanDecoder() {
  for (auto& slot : slots_) slot.reset();  // before the context they belong to
}

std::string VulkanDecoder::device_name() const {
  return "vulkan:" + std::to_string(context_.info().index) + " (" + context_.info().name + ")";
}

// Every tensor the kernels read, each at an offset a binding may start at
// (and 16-byte aligned, which the vec4 products need), in one buffer.
void VulkanDecoder::upload_weights() {
  const DecoderConfig& c = config();
  const int64_t d = c.d_model, ff = c.dim_feedforward;
  std::vector<WeightSource> sources;
  std::vector<vk::TensorView*> views;
  const auto add = [&](vk::TensorView& view, const float* values, std::vector<int64_t> shape) {
    sources.push_back({values, std::move(shape)});
    views.push_back(&view);
  };
  layers_.resize(c.num_layers);
  for (int i = 0; i < c.num_layers; ++i) {
    const ActorLayerWeights w = weights_.layer(i);
    LayerViews& v = layers_[i];
    add(v.self_in_w, w.self_in_w, {3 * d, d});
    add(v.self_in_b, w.self_in_b, {3 * d});
    add(v.self_out_w, w.self_out_w, {d, d});
    add(v.self_out_b, w.self_out_b, {d});
    // W_v and b_v are the last third of the packed in-projection.
    add(v.cross_v_w, w.cross_in_w + 2 * d * d, {d, d});
    add(v.cross_v_b, w.cross_in_b + 2 * d, {d});
    add(v.cross_out_w, w.cross_out_w, {d, d});
    add(v.cross_out_b, w.cross_out_b, {d});
    add(v.linear1_w, w.linear1_w, {ff, d});
    add(v.linear1_b, w.linear1_b, {ff});
    add(v.linear2_w, w.linear2_w, {d, ff});
    add(v.linear2_b, w.linear2_b, {d});
    add(v.norm1_w, w.norm1_w, {d});
    add(v.norm1_b, w.norm1_b, {d});
    add(v.norm2_w, w.norm2_w, {d});
    add(v.norm2_b, w.norm2_b, {d});
    add(v.norm3_w, w.norm3_w, {d});
    add(v.norm3_b, w.norm3_b, {d});
  }
  // mld's halves of each linear_blocks weight [d, 2d], split on the host
  // (vectors move without moving their values, which the upload reads).
  std::vector<std::vector<float>> halves;
  skip_projections_.resize(skip_blocks_);
  for (int j = 0; j < skip_blocks_; ++j) {
    const SkipProjectionWeights w = weights_.skip_projection(j);
    std::vector<float> x_half(d * d), skip_half(d * d);
    for (int64_t n = 0; n < d; ++n) {
      std::memcpy(x_half.data() + n * d, w.weight + n * 2 * d, sizeof(float) * d);
      std::memcpy(skip_half.data() + n * d, w.weight + n * 2 * d + d, sizeof(float) * d);
    }
    SkipProjectionViews& v = skip_projections_[j];
    add(v.x_weight, x_half.data(), {d, d});
    add(v.skip_weight, skip_half.data(), {d, d});
    add(v.bias, w.bias, {d});
    halves.push_back(std::move(x_half));
    halves.push_back(std::move(skip_half));
  }
  if (skip_blocks_ > 0) {
    add(final_norm_w_, weights_.final_norm_weight(), {d});
    add(final_norm_b_, weights_.final_norm_bias(), {d});
  }
  add(final_w_, weights_.final_weight(), {c.output_dim, d});
  add(final_b_, weights_.final_bias(), {c.output_dim});

  const VkDeviceSize align = std::max<VkDeviceSize>(context_.info().min_storage_buffer_offset_alignment, 16);
  std::vector<VkDeviceSize> offsets;
  VkDeviceSize bytes = 0;
  for (const WeightSource& s : sources) {
    bytes = (bytes + align - 1) / align * align;
    offsets.push_back(bytes);
    bytes += elements(s.shape) * sizeof(float);
  }
  weight_buffer_ = context_.create_buffer(bytes);
  vk::fill_buffer(context_, weight_buffer_, bytes, [&](std::byte* dst) {
    for (size_t i = 0; i < sources.size(); ++i)
      std::memcpy(dst + offsets[i], sources[i].values, elements(sources[i].shape) * sizeof(float));
  });
  for (size_t i = 0; i < sources.size(); ++i)
    *views[i] = {&weight_buffer_, offsets[i], std::move(sources[i].shape), ElementType::float32};
}

void VulkanDecoder::decode(const DecodeBatch& batch, float* out) {
  times_ = {};
  // A submission left over from a decode() that threw is waited for and dropped.
  for (auto& slot : slots_) {
    if (slot->pending) slot->sequence.wait();
    slot->pending = false;
  }
  const std::vector<SequenceRange> groups = plan_batches(batch.lengths, max_frames_);
  int64_t out_row = 0;
  for (size_t k = 0; k < groups.size(); ++k) {
    Slot& slot = *slots_[k % 2];
    collect(slot, out);
    submit(slot, batch, groups[k].first, groups[k].count, out_row);
    out_row += groups[k].frames;
  }
  for (size_t k = groups.size(); k < groups.size() + 2; ++k) collect(*slots_[k % 2], out);
}

const float* VulkanDecoder::query_positions(int64_t longest) {
  if (config().architecture == Architecture::mld) return weights_.query_positions();
  const int64_t d = config().d_model;
  if (static_cast<int64_t>(positions_.size()) < longest * d) positions_ = sinusoidal_encoding(longest, d);
  return positions_.data();
}

void VulkanDecoder::submit(Slot& slot, const DecodeBatch& batch, int64_t first, int64_t count, int64_t out_row) {
  const DecoderConfig& c = config();
  const int64_t d = c.d_model;
  std::vector<int64_t> offsets{0};
  for (int64_t s = first; s < first + count; ++s) offsets.push_back(offsets.back() + batch.lengths[s]);
  const Shape shape{count, offsets.back(), *std::max_element(batch.lengths.begin() + first,
                                                             batch.lengths.begin() + first + count)};
  const VkDeviceSize frame_bytes = shape.frames * sizeof(float), sequence_bytes = count * d * sizeof(float);
  bool replaced = false;
  for (const auto& [buffer, bytes] : {std::pair{&slot.x, frame_bytes * d},
                                      {&slot.normed, c.norm_first ? frame_bytes * d : 0},
                                      {&slot.qkv, frame_bytes * 3 * d},
                                      {&slot.attended, frame_bytes * d},
                                      {&slot.hidden, frame_bytes * c.dim_feedforward},
                                      {&slot.out, frame_bytes * c.output_dim},
                                      {&slot.joined, skip_blocks_ > 0 ? frame_bytes * d : 0},
                                      {&slot.offsets, (count + 1) * sizeof(uint32_t)},
                                      {&slot.memory, sequence_bytes},
                                      {&slot.value, sequence_bytes},
                                      {&slot.cross, sequence_bytes}})
    replaced = grow(context_, *buffer, bytes) || replaced;
  for (vk::Buffer& skip : slot.skips) replaced = grow(context_, skip, frame_bytes * d) || replaced;

  // The queries are zeros plus the encoding of each frame's index.
  const float* positions = query_positions(shape.longest);
  vk::fill_buffer(context_, slot.x, frame_bytes * d, [&](std::byte* dst) {
    for (int64_t s = 0; s < count; ++s)
      std::memcpy(dst + offsets[s] * d * sizeof(float), positions, batch.lengths[first + s] * d * sizeof(float));
  });
  vk::fill_buffer(context_, slot.offsets, (count + 1) * sizeof(uint32_t), [&](std::byte* dst) {
    for (int64_t s = 0; s <= count; ++s) {
      const uint32_t word = static_cast<uint32_t>(offsets[s]);
      std::memcpy(dst + s * sizeof(uint32_t), &word, sizeof(word));
    }
  });
  // The memory token: z, plus actionBiases[y] for a class-conditional decoder.
  const float* biases = weights_.action_biases();
  vk::fill_buffer(context_, slot.memory, sequence_bytes, [&](std::byte* dst) {
    auto* memory = reinterpret_cast<float*>(dst);
    std::memcpy(memory, batch.z.data() + first * d, sequence_bytes);
    if (biases == nullptr || batch.labels.empty()) return;
    for (int64_t s = 0; s < count; ++s)
      for (int64_t k = 0; k < d; ++k) memory[s * d + k] += biases[batch.labels[first + s] * d + k];
  });

  // The recorded commands bind the slot's buffers and bake in the shapes;
  // the offsets and the longest sequence were checked when they were recorded.
  const Shape& r = slot.recorded;
  if (replaced || r.sequences != shape.sequences || r.frames != shape.frames || r.longest < shape.longest) {
    record(slot, shape, offsets);
    ++times_.recordings;
  }
  slot.sequence.submit();
  slot.pending = true;
  slot.out_row = out_row;
  slot.frames = shape.frames;
  ++times_.submissions;
}

void VulkanDecoder::record(Slot& slot, const Shape& shape, const std::vector<int64_t>& offsets) {
  const DecoderConfig& c = config();
  const int64_t d = c.d_model, frames = shape.frames, sequences = shape.sequences;
  const float eps = c.layer_norm_eps;
  const auto view = [](vk::Buffer& buffer, std::vector<int64_t> dims, ElementType type = ElementType::float32) {
    return vk::TensorView{&buffer, 0, std::move(dims), type};
  };
  const vk::TensorView x = view(slot.x, {frames, d}), qkv = view(slot.qkv, {frames, 3 * d}),
                       attended = view(slot.attended, {frames, d}),
                       hidden = view(slot.hidden, {frames, c.dim_feedforward}),
                       out = view(slot.out, {frames, c.output_dim}),
                       offs = view(slot.offsets, {sequences + 1}, ElementType::uint32),
                       memory = view(slot.memory, {sequences, d}), value = view(slot.value, {sequences, d}),
                       cross = view(slot.cross, {sequences, d});
  const vk::TensorView normed = c.norm_first ? view(slot.normed, {frames, d}) : x;
  slot.recorded = {};
  vk::CommandSequence& seq = slot.sequence;
  seq.begin();
  const bool timed = context_.timestamps_supported();
  if (timed) slot.start = seq.write_timestamp();
  for (int i = 0; i < c.num_layers; ++i) {
    if (skip_blocks_ > 0 && i > skip_blocks_) record_skip_projection(seq, slot, i - skip_blocks_ - 1, x);
    const LayerViews& l = layers_[i];
    // Cross-attention to the one-token memory: softmax over one key is
    // exactly 1, so for every frame it is out_proj(W_v m + b_v).
    linear_.record(seq, memory, l.cross_v_w, &l.cross_v_b, Activation::none, nullptr, value);
    linear_.record(seq, value, l.cross_out_w, &l.cross_out_b, Activation::none, nullptr, cross);
    // x += out_proj(self_attention(in_proj(input))).
    const auto self_attention_block = [&](const vk::TensorView& input) {
      linear_.record(seq, input, l.self_in_w, &l.self_in_b, Activation::none, nullptr, qkv);
      self_attention_.record(seq, qkv, offs, offsets, c.nhead, attended);
      linear_.record(seq, attended, l.self_out_w, &l.self_out_b, Activation::none, &x, x);
    };
    // x += linear2(act(linear1(input))).
    const auto feed_forward_block = [&](const vk::TensorView& input) {
      linear_.record(seq, input, l.linear1_w, &l.linear1_b, c.activation, nullptr, hidden);
      linear_.record(seq, hidden, l.linear2_w, &l.linear2_b, Activation::none, &x, x);
    };
    if (c.norm_first) {
      // x + sa(norm1(x)); x + mha(norm2(x), m), where mha does not depend
      // on its query; x + ff(norm3(x)).
      layer_norm_.record(seq, x, l.norm1_w, l.norm1_b, eps, normed);
      self_attention_block(normed);
      add_rows_.record(seq, x, offs, cross, x);
      layer_norm_.record(seq, x, l.norm3_w, l.norm3_b, eps, normed);
      feed_forward_block(normed);
    } else {
      // norm1(x + sa(x)); norm2(x + mha(x, m)); norm3(x + ff(x)).
      self_attention_block(x);
      layer_norm_.record(seq, x, l.norm1_w, l.norm1_b, eps, x);
      add_rows_.record(seq, x, offs, cross, x);
      layer_norm_.record(seq, x, l.norm2_w, l.norm2_b, eps, x);
      feed_forward_block(x);
      layer_norm_.record(seq, x, l.norm3_w, l.norm3_b, eps, x);
    }
    if (i < skip_blocks_) record_copy(seq, slot.x, slot.skips[i], x.bytes());
  }
  if (skip_blocks_ > 0) layer_norm_.record(seq, x, final_norm_w_, final_norm_b_, eps, x);
  linear_.record(seq, x, final_w_, &final_b_, Activation::none, nullptr, out);
  if (timed) slot.end = seq.write_timestamp();
  slot.recorded = shape;
}

void VulkanDecoder::record_skip_projection(vk::CommandSequence& seq, Slot& slot, int j, const vk::TensorView& x) {
  const SkipProjectionViews& p = skip_projections_[j];
  // Output block j is paired with input block skip_blocks_ - 1 - j (the skips are popped).
  const vk::TensorView skip{&slot.skips[skip_blocks_ - 1 - j], 0, x.shape, ElementType::float32},
      joined{&slot.joined, 0, x.shape, ElementType::float32};
  linear_.record(seq, skip, p.skip_weight, nullptr, Activation::none, nullptr, joined);
  // Into joined, not x: other invocations still read the x it would overwrite.
  linear_.record(seq, x, p.x_weight, &p.bias, Activation::none, &joined, joined);
  record_copy(seq, slot.joined, slot.x, joined.bytes());
}

void VulkanDecoder::collect(Slot& slot, float* out) {
  if (!slot.pending) return;
  slot.sequence.wait();
  slot.pending = false;
  if (context_.timestamps_supported()) times_.kernel_seconds += slot.sequence.elapsed_seconds(slot.start, slot.end);
  const int64_t out_dim = config().output_dim;
  context_.download(slot.out, out + slot.out_row * out_dim, slot.frames * out_dim * sizeof(float));
}

}  // namespace kpe::decode
