#include "engine/decode/decoder_config.h"

#include "engine/model/weight_checks.h"

namespace kpe::decode {
namespace {

constexpr const char* kPart = "decoder";

}  // namespace

void check_config(const DecoderConfig& c, const std::string& context) {
  model::check_transformer_attributes({kPart, c.d_model, c.nhead, c.num_layers, c.dim_feedforward, c.layer_norm_eps,
                                       c.activation, c.architecture == Architecture::mld},
                                      context);
  model::require_positive_attribute(c.output_dim, kPart, "output_dim", context);
  model::check_humanml3d_width(c.output, c.output_dim, kPart, "output", "output_dim", context);
}

Activation activation_from_name(const std::string& name, const std::string& context) {
  return model::activation_from_name(name, kPart, context);
}

OutputKind output_kind_from_name(const std::string& name, const std::string& context) {
  return model::row_kind_from_name(name, "decoder attribute output", context);
}

const char* output_kind_name(OutputKind kind) {
  switch (kind) {
    case OutputKind::kp: return "kp";
    case OutputKind::humanml3d: return "humanml3d";
    case OutputKind::raw: return "raw";
  }
  return "raw";
}

Architecture architecture_from_name(const std::string& name, const std::string& context) {
  constexpr Architecture architectures[] = {Architecture::actor, Architecture::mld};
  return architectures[model::choice_index(name, {"actor", "mld"}, "decoder architecture", context)];
}

const char* architecture_name(Architecture architecture) {
  return architecture == Architecture::mld ? "mld" : "actor";
}

const char* activation_name(Activation activation) {
  return activation == Activation::relu ? "relu" : activation == Activation::gelu ? "gelu" : "none";
}

}  // namespace kpe::decode
