#include "engine/decode/decoder_weights.h"

#include <cmath>

#include "engine/base/error.h"

namespace kpe::decode {
namespace {

constexpr const char* kActionBiases = "actionBiases";

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

std::string layer_name(int i, const char* suffix) {
  return "seqTransDecoder.layers." + std::to_string(i) + "." + suffix;
}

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
    for (const char* attn : {"self_attn", "multihead_attn"}) {
      const std::string a = attn;
      out.push_back({layer_name(i, (a + ".in_proj_weight").c_str()), {3 * d, d}});
      out.push_back({layer_name(i, (a + ".in_proj_bias").c_str()), {3 * d}});
      out.push_back({layer_name(i, (a + ".out_proj.weight").c_str()), {d, d}});
      out.push_back({layer_name(i, (a + ".out_proj.bias").c_str()), {d}});
    }
    out.push_back({layer_name(i, "linear1.weight"), {ff, d}});
    out.push_back({layer_name(i, "linear1.bias"), {ff}});
    out.push_back({layer_name(i, "linear2.weight"), {d, ff}});
    out.push_back({layer_name(i, "linear2.bias"), {d}});
    for (const char* norm : {"norm1", "norm2", "norm3"}) {
      out.push_back({layer_name(i, (std::string(norm) + ".weight").c_str()), {d}});
      out.push_back({layer_name(i, (std::string(norm) + ".bias").c_str()), {d}});
    }
  }
  out.push_back({"finallayer.weight", {c.output_dim, d}});
  out.push_back({"finallayer.bias", {c.output_dim}});
  return out;
}

void check_weights(DecoderWeights& w, const std::string& context) {
  check_config(w.config, context);
  const auto required = required_tensors(w.config);
  for (const auto& [name, shape] : required) {
    auto it = w.tensors.find(name);
    if (it == w.tensors.end()) throw InputError(context + ": decoder tensor " + name + " is missing");
    if (it->second.shape != shape)
      throw InputError(context + ": decoder tensor " + name + " has shape " + shape_text(it->second.shape) +
                       ", expected " + shape_text(shape) + " from the attributes");
    check_values(name, it->second, context);
  }
  w.config.num_classes = 0;
  for (const auto& [name, tensor] : w.tensors) {
    if (name == kActionBiases) {
      if (tensor.shape.size() != 2 || tensor.shape[1] != w.config.d_model || tensor.shape[0] < 1)
        throw InputError(context + ": decoder tensor actionBiases has shape " + shape_text(tensor.shape) +
                         ", expected [classes, " + std::to_string(w.config.d_model) + "]");
      check_values(name, tensor, context);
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
  auto t = [&](const char* suffix) { return data(layer_name(i, suffix)); };
  return {t("self_attn.in_proj_weight"),      t("self_attn.in_proj_bias"),      t("self_attn.out_proj.weight"),
          t("self_attn.out_proj.bias"),       t("multihead_attn.in_proj_weight"), t("multihead_attn.in_proj_bias"),
          t("multihead_attn.out_proj.weight"), t("multihead_attn.out_proj.bias"), t("linear1.weight"),
          t("linear1.bias"),                  t("linear2.weight"),              t("linear2.bias"),
          t("norm1.weight"),                  t("norm1.bias"),                  t("norm2.weight"),
          t("norm2.bias"),                    t("norm3.weight"),                t("norm3.bias")};
}

}  // namespace kpe::decode
