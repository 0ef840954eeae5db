#include "engine/decode/decoder_config.h"

#include <cmath>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/import/humanml3d_features.h"

namespace kpe::decode {
namespace {

void require_positive(int value, const char* name, const std::string& context) {
  if (value <= 0)
    throw InputError(context + ": decoder attribute " + name + " is " + std::to_string(value) +
                     ", not a positive integer");
}

}  // namespace

void check_config(const DecoderConfig& c, const std::string& context) {
  require_positive(c.d_model, "d_model", context);
  require_positive(c.nhead, "nhead", context);
  require_positive(c.num_layers, "num_layers", context);
  require_positive(c.dim_feedforward, "dim_feedforward", context);
  require_positive(c.output_dim, "output_dim", context);
  if (c.d_model % c.nhead != 0)
    throw InputError(context + ": decoder attribute nhead " + std::to_string(c.nhead) + " does not divide d_model " +
                     std::to_string(c.d_model));
  if (!(c.layer_norm_eps > 0.0f) || !std::isfinite(c.layer_norm_eps))
    throw InputError(context + ": decoder attribute layer_norm_eps is not a positive number");
  if (c.activation == Activation::none)
    throw InputError(context + ": decoder attribute activation must be gelu or relu");
  if (c.output == OutputKind::humanml3d && c.output_dim != kHumanml3dFeatureWidth)
    throw InputError(context + ": decoder output humanml3d needs output_dim " +
                     std::to_string(kHumanml3dFeatureWidth) + ", not " + std::to_string(c.output_dim));
  // SkipTransformerDecoder pairs input and output blocks around one middle block.
  if (c.architecture == Architecture::mld && c.num_layers % 2 == 0)
    throw InputError(context + ": decoder attribute num_layers is " + std::to_string(c.num_layers) +
                     ", but an mld decoder needs an odd number");
}

Activation activation_from_name(const std::string& name, const std::string& context) {
  if (name == "gelu") return Activation::gelu;
  if (name == "relu") return Activation::relu;
  throw InputError(context + ": decoder attribute activation " + shown_text(name) + " is not gelu or relu");
}

OutputKind output_kind_from_name(const std::string& name, const std::string& context) {
  if (name == "kp") return OutputKind::kp;
  if (name == "humanml3d") return OutputKind::humanml3d;
  if (name == "raw") return OutputKind::raw;
  throw InputError(context + ": decoder attribute output " + shown_text(name) + " is not kp, humanml3d or raw");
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
  if (name == "actor") return Architecture::actor;
  if (name == "mld") return Architecture::mld;
  throw InputError(context + ": decoder architecture " + shown_text(name) + " is not actor or mld");
}

const char* architecture_name(Architecture architecture) {
  return architecture == Architecture::mld ? "mld" : "actor";
}

const char* activation_name(Activation activation) {
  return activation == Activation::relu ? "relu" : activation == Activation::gelu ? "gelu" : "none";
}

}  // namespace kpe::decode
