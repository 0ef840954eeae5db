#include "engine/encode/encoder_config.h"

#include "engine/model/weight_checks.h"

namespace kpe::encode {
namespace {

constexpr const char* kPart = "encoder";

}  // namespace

void check_config(const EncoderConfig& c, const std::string& context) {
  model::check_transformer_attributes({kPart, c.d_model, c.nhead, c.num_layers, c.dim_feedforward, c.layer_norm_eps,
                                       c.activation, c.architecture == Architecture::mld},
                                      context);
  model::require_positive_attribute(c.input_dim, kPart, "input_dim", context);
  model::check_humanml3d_width(c.input, c.input_dim, kPart, "input_kind", "input_dim", context);
}

Architecture architecture_from_name(const std::string& name, const std::string& context) {
  constexpr Architecture architectures[] = {Architecture::temos, Architecture::tmr, Architecture::actor,
                                            Architecture::mld};
  return architectures[model::choice_index(name, {"temos", "tmr", "actor", "mld"}, "encoder architecture", context)];
}

const char* architecture_name(Architecture architecture) {
  switch (architecture) {
    case Architecture::temos: return "temos";
    case Architecture::tmr: return "tmr";
    case Architecture::actor: return "actor";
    case Architecture::mld: return "mld";
  }
  return "temos";
}

}  // namespace kpe::encode
