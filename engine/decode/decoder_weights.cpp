#include "engine/decode/decoder_weights.h"

#include <cmath>
#include <limits>

#include "engine/base/error.h"

namespace kpe::decode {
namespace {

constexpr const char* kActionBiases = "actionBiases";

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

// The state_dict prefix of the decoder layer that runs i-th.
std::string layer_prefix(const DecoderConfig& c, int i) {
  if (c.architecture == Architecture::actor) return "seqTransDecoder.layers." + std::to_string(i) + ".";
  const int blocks = c.num_layers / 2;
  if (i < blocks) return "decoder.input_blocks." + std::to_string(i) + ".";
  if (i == blocks) return "decoder.middle_block.";
  return "decoder.output_blocks." + std::to_string(i - blocks - 1) + ".";
}

std::string skip_projection_prefix(int j) { return "decoder.linear_blocks." + std::to_string(j) + "."; }

const char* final_layer_prefix(const DecoderConfig& c) {
  return c.architecture == Architecture::actor ? "finallayer." : "final_layer.";
}

constexpr const char* kQueryPositions = "query_pos_decoder.pe";

int64_t element_count(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t s : shape) n *= s;
  return n;
}

void check_values(const std::string& name, const Tensor& t, const std::string& context) {
  if (static_cast<int64_t>(t.values.size()) != element_count(t.shape))
    throw InputError(context + ": decoder tensor " + name + " holds " + std::to_string(t.values.size()) +
                     " values for shape " + shape_text(t.shape));
  for (float v : t.values)
    if (!std::isfinite(v)) throw InputError(context + ": decoder tensor " + name + " has a non-finite value");
}

}  // namespace

std::vector<std::pair<std::string, std::vector<int64_t>>> required_tensors(const DecoderConfig& c) {
  const int64_t d = c.d_model, ff = c.dim_feedforward;
  std::vector<std::pair<std::string, std::vector<int64_t>>> out;
  for (int i = 0; i < c.num_layers; ++i) {
    const std::string layer = layer_prefix(c, i);
    for (const char* attn : {"self_attn.", "multihead_attn."}) {
      out.push_back({layer + attn + "in_proj_weight", {3 * d, d}});
      out.push_back({layer + attn + "in_proj_bias", {3 * d}});
      out.push_back({layer + attn + "out_proj.weight", {d, d}});
      out.push_back({layer + attn + "out_proj.bias", {d}});
    }
    out.push_back({layer + "linear1.weight", {ff, d}});
    out.push_back({layer + "linear1.bias", {ff}});
    out.push_back({layer + "linear2.weight", {d, ff}});
    out.push_back({layer + "linear2.bias", {d}});
    for (const char* norm : {"norm1.", "norm2.", "norm3."}) {
      out.push_back({layer + norm + "weight", {d}});
      out.push_back({layer + norm + "bias", {d}});
    }
  }
  if (c.architecture == Architecture::mld) {
    for (int j = 0; j < c.num_layers / 2; ++j) {
      out.push_back({skip_projection_prefix(j) + "weight", {d, 2 * d}});
      out.push_back({skip_projection_prefix(j) + "bias", {d}});
    }
    out.push_back({"decoder.norm.weight", {d}});
    out.push_back({"decoder.norm.bias", {d}});
    out.push_back({kQueryPositions, {c.max_length, 1, d}});
  }
  const std::string final_layer = final_layer_prefix(c);
  out.push_back({final_layer + "weight", {c.output_dim, d}});
  out.push_back({final_layer + "bias", {c.output_dim}});
  return out;
}

void check_weights(DecoderWeights& w, const std::string& context) {
  check_tensor_shapes(w, context);
  for (const auto& [name, tensor] : w.tensors) check_values(name, tensor, context);
}

void check_tensor_shapes(DecoderWeights& w, const std::string& context) {
  check_config(w.config, context);
  if (w.config.architecture == Architecture::mld) {
    // The learned table fixes the longest sequence; its shape is checked below.
    auto positions = w.tensors.find(kQueryPositions);
    if (positions != w.tensors.end() && !positions->second.shape.empty() && positions->second.shape[0] > 0)
      w.config.max_length = positions->second.shape[0];
  }
  const auto required = required_tensors(w.config);
  for (const auto& [name, shape] : required) {
    auto it = w.tensors.find(name);
    if (it == w.tensors.end()) throw InputError(context + ": decoder tensor " + name + " is missing");
    if (it->second.shape != shape)
      throw InputError(context + ": decoder tensor " + name + " has shape " + shape_text(it->second.shape) +
                       ", expected " + shape_text(shape) + " from the attributes");
  }
  w.config.num_classes = 0;
  for (const auto& [name, tensor] : w.tensors) {
    if (name == kActionBiases && w.config.architecture == Architecture::actor) {
      if (tensor.shape.size() != 2 || tensor.shape[1] != w.config.d_model || tensor.shape[0] < 1 ||
          tensor.shape[0] > std::numeric_limits<int>::max())
        throw InputError(context + ": decoder tensor actionBiases has shape " + shape_text(tensor.shape) +
                         ", expected [classes, " + std::to_string(w.config.d_model) + "]");
      w.config.num_classes = static_cast<int>(tensor.shape[0]);
      continue;
    }
    bool known = false;
    for (const auto& r : required) known = known || r.first == name;
    if (!known) throw InputError(context + ": decoder tensor " + name + " is not part of this decoder");
  }
}

const float* DecoderWeights::data(const std::string& name) const {
  auto it = tensors.find(name);
  if (it == tensors.end()) throw Error("decoder tensor " + name + " is missing");
  return it->second.values.data();
}

const float* DecoderWeights::action_biases() const {
  return config.num_classes > 0 ? data(kActionBiases) : nullptr;
}

ActorLayerWeights DecoderWeights::layer(int i) const {
  const std::string prefix = layer_prefix(config, i);
  auto t = [&](const char* suffix) { return data(prefix + suffix); };
  return {t("self_attn.in_proj_weight"),      t("self_attn.in_proj_bias"),      t("self_attn.out_proj.weight"),
          t("self_attn.out_proj.bias"),       t("multihead_attn.in_proj_weight"), t("multihead_attn.in_proj_bias"),
          t("multihead_attn.out_proj.weight"), t("multihead_attn.out_proj.bias"), t("linear1.weight"),
          t("linear1.bias"),                  t("linear2.weight"),              t("linear2.bias"),
          t("norm1.weight"),                  t("norm1.bias"),                  t("norm2.weight"),
          t("norm2.bias"),                    t("norm3.weight"),                t("norm3.bias")};
}

const float* DecoderWeights::final_weight() const { return data(std::string(final_layer_prefix(config)) + "weight"); }

const float* DecoderWeights::final_bias() const { return data(std::string(final_layer_prefix(config)) + "bias"); }

SkipProjectionWeights DecoderWeights::skip_projection(int j) const {
  return {data(skip_projection_prefix(j) + "weight"), data(skip_projection_prefix(j) + "bias")};
}

}  // namespace kpe::decode
