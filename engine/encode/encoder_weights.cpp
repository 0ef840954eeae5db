#include "engine/encode/encoder_weights.h"

#include "engine/base/error.h"
#include "engine/model/weight_checks.h"

namespace kpe::encode {
namespace {

constexpr const char* kPart = "encoder";
constexpr const char* kMuToken = "mu_token";
constexpr const char* kLogvarToken = "logvar_token";
constexpr const char* kQueryPositions = "query_pos_encoder.pe";

bool is_mld(const EncoderConfig& c) { return c.architecture == Architecture::mld; }

}  // namespace

std::string layer_prefix(const EncoderConfig& c, int i) {
  return model::layer_prefix(is_mld(c) ? "encoder" : "seqTransEncoder", is_mld(c), c.num_layers, i);
}

std::vector<std::pair<std::string, std::vector<int64_t>>> required_tensors(const EncoderConfig& c) {
  const int64_t d = c.d_model;
  model::NamedShapes out{{"skel_embedding.weight", {d, c.input_dim}}, {"skel_embedding.bias", {d}}};
  if (is_mld(c)) {
    out.push_back({"global_motion_token", {2, d}});
    out.push_back({kQueryPositions, {c.max_length, 1, d}});
  } else {
    // ACTOR's muQuery and sigmaQuery hold a token per class.
    const std::vector<int64_t> token = c.architecture == Architecture::actor ? std::vector<int64_t>{c.num_classes, d}
                                                                             : std::vector<int64_t>{d};
    out.push_back({kMuToken, token});
    if (c.has_logvar) out.push_back({kLogvarToken, token});
  }
  for (int i = 0; i < c.num_layers; ++i)
    model::append_transformer_layer(out, layer_prefix(c, i), d, c.dim_feedforward, /*with_cross_attention=*/false);
  if (is_mld(c)) {
    for (int j = 0; j < c.num_layers / 2; ++j) {
      const std::string block = "encoder.linear_blocks." + std::to_string(j) + ".";
      out.push_back({block + "weight", {d, 2 * d}});
      out.push_back({block + "bias", {d}});
    }
    out.push_back({"encoder.norm.weight", {d}});
    out.push_back({"encoder.norm.bias", {d}});
  }
  return out;
}

void check_weights(EncoderWeights& w, const std::string& context) {
  check_tensor_shapes(w, context);
  for (const auto& [name, tensor] : w.tensors) model::check_tensor_values(name, tensor, kPart, context);
}

void check_tensor_shapes(EncoderWeights& w, const std::string& context) {
  EncoderConfig& c = w.config;
  check_config(c, context);
  // What the tensors themselves fix, before the names and shapes are compared.
  c.num_classes = 0;
  c.has_logvar = true;
  if (c.architecture == Architecture::actor && w.tensors.count(kMuToken))
    c.num_classes = model::class_rows(w.tensors.at(kMuToken), kMuToken, c.d_model, kPart, context);
  if (c.architecture == Architecture::tmr) c.has_logvar = w.tensors.count(kLogvarToken) > 0;
  if (is_mld(c))
    if (const int64_t rows = model::declared_rows(w.tensors, kQueryPositions); rows > 0) c.max_length = rows;
  const auto required = required_tensors(c);
  model::check_required_shapes(w.tensors, required, kPart, context);
  for (const auto& [name, tensor] : w.tensors)
    if (!model::is_required(name, required)) model::throw_unknown_tensor(name, kPart, context);
  if (max_frames(c) < 1)
    throw InputError(context + ": encoder tensor " + kQueryPositions + " has " + std::to_string(c.max_length) +
                     " rows, too few for the " + std::to_string(distribution_tokens(c)) +
                     " distribution tokens and a frame");
}

const float* EncoderWeights::data(const std::string& name) const {
  auto it = tensors.find(name);
  if (it == tensors.end()) throw Error("encoder tensor " + name + " is missing");
  return it->second.values.data();
}

}  // namespace kpe::encode
