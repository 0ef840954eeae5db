#include "engine/decode/decoder_weights.h"

#include "engine/base/error.h"
#include "engine/model/weight_checks.h"

namespace kpe::decode {
namespace {

constexpr const char* kPart = "decoder";
constexpr const char* kActionBiases = "actionBiases";

// The state_dict prefix of the decoder layer that runs i-th.
std::string layer_prefix(const DecoderConfig& c, int i) {
  return model::layer_prefix(c.architecture == Architecture::actor ? "seqTransDecoder" : "decoder",
                             c.architecture == Architecture::mld, c.num_layers, i);
}

std::string skip_projection_prefix(int j) { return "decoder.linear_blocks." + std::to_string(j) + "."; }

const char* final_layer_prefix(const DecoderConfig& c) {
  return c.architecture == Architecture::actor ? "finallayer." : "final_layer.";
}

constexpr const char* kQueryPositions = "query_pos_decoder.pe";

}  // namespace

std::vector<std::pair<std::string, std::vector<int64_t>>> required_tensors(const DecoderConfig& c) {
  const int64_t d = c.d_model, ff = c.dim_feedforward;
  std::vector<std::pair<std::string, std::vector<int64_t>>> out;
  for (int i = 0; i < c.num_layers; ++i)
    model::append_transformer_layer(out, layer_prefix(c, i), d, ff, /*with_cross_attention=*/true);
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
  for (const auto& [name, tensor] : w.tensors) model::check_tensor_values(name, tensor, kPart, context);
}

void check_tensor_shapes(DecoderWeights& w, const std::string& context) {
  check_config(w.config, context);
  // The learned table fixes the longest sequence; its shape is checked below.
  if (w.config.architecture == Architecture::mld)
    if (const int64_t rows = model::declared_rows(w.tensors, kQueryPositions); rows > 0) w.config.max_length = rows;
  const auto required = required_tensors(w.config);
  model::check_required_shapes(w.tensors, required, kPart, context);
  w.config.num_classes = 0;
  for (const auto& [name, tensor] : w.tensors) {
    if (name == kActionBiases && w.config.architecture == Architecture::actor) {
      w.config.num_classes = model::class_rows(tensor, name, w.config.d_model, kPart, context);
      continue;
    }
    if (!model::is_required(name, required)) model::throw_unknown_tensor(name, kPart, context);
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
