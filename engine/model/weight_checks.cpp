#include "engine/model/weight_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/motion/humanml3d_layout.h"

namespace kpe::model {

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

int choice_index(const std::string& name, std::initializer_list<const char*> choices, const std::string& what,
                 const std::string& context) {
  std::string listed;
  int i = 0;
  for (const char* choice : choices) {
    if (name == choice) return i;
    listed += i == 0 ? "" : (i + 1 == static_cast<int>(choices.size()) ? " or " : ", ");
    listed += choice;
    ++i;
  }
  throw InputError(context + ": " + what + " " + shown_text(name) + " is not " + listed);
}

decode::Activation activation_from_name(const std::string& name, const char* part, const std::string& context) {
  constexpr decode::Activation kinds[] = {decode::Activation::gelu, decode::Activation::relu};
  return kinds[choice_index(name, {"gelu", "relu"}, std::string(part) + " attribute activation", context)];
}

decode::OutputKind row_kind_from_name(const std::string& name, const std::string& what, const std::string& context) {
  constexpr decode::OutputKind kinds[] = {decode::OutputKind::kp, decode::OutputKind::humanml3d,
                                          decode::OutputKind::raw};
  return kinds[choice_index(name, {"kp", "humanml3d", "raw"}, what, context)];
}

void require_positive_attribute(int value, const char* part, const char* name, const std::string& context) {
  if (value <= 0)
    throw InputError(context + ": " + part + " attribute " + name + " is " + std::to_string(value) +
                     ", not a positive integer");
}

void check_transformer_attributes(const TransformerAttributes& a, const std::string& context) {
  const std::string part = a.part;
  require_positive_attribute(a.d_model, a.part, "d_model", context);
  require_positive_attribute(a.nhead, a.part, "nhead", context);
  require_positive_attribute(a.num_layers, a.part, "num_layers", context);
  require_positive_attribute(a.dim_feedforward, a.part, "dim_feedforward", context);
  if (a.d_model % a.nhead != 0)
    throw InputError(context + ": " + part + " attribute nhead " + std::to_string(a.nhead) +
                     " does not divide d_model " + std::to_string(a.d_model));
  if (!(a.layer_norm_eps > 0.0f) || !std::isfinite(a.layer_norm_eps))
    throw InputError(context + ": " + part + " attribute layer_norm_eps is not a positive number");
  if (a.activation == decode::Activation::none)
    throw InputError(context + ": " + part + " attribute activation must be gelu or relu");
  if (a.skip_connected && a.num_layers % 2 == 0)
    throw InputError(context + ": " + part + " attribute num_layers is " + std::to_string(a.num_layers) +
                     ", but an mld " + part + " needs an odd number");
}

void check_humanml3d_width(decode::OutputKind kind, int width, const char* part, const char* kind_attribute,
                           const char* width_attribute, const std::string& context) {
  if (kind == decode::OutputKind::humanml3d && width != kHumanml3dFeatureWidth)
    throw InputError(context + ": " + part + " " + kind_attribute + " humanml3d needs " + width_attribute + " " +
                     std::to_string(kHumanml3dFeatureWidth) + ", not " + std::to_string(width));
}

std::string layer_prefix(const std::string& root, bool skip_connected, int num_layers, int i) {
  if (!skip_connected) return root + ".layers." + std::to_string(i) + ".";
  const int blocks = num_layers / 2;
  if (i < blocks) return root + ".input_blocks." + std::to_string(i) + ".";
  if (i == blocks) return root + ".middle_block.";
  return root + ".output_blocks." + std::to_string(i - blocks - 1) + ".";
}

void append_transformer_layer(NamedShapes& out, const std::string& prefix, int64_t d, int64_t ff,
                              bool with_cross_attention) {
  for (const char* attn : {"self_attn.", "multihead_attn."}) {
    if (!with_cross_attention && attn[0] == 'm') continue;
    out.push_back({prefix + attn + "in_proj_weight", {3 * d, d}});
    out.push_back({prefix + attn + "in_proj_bias", {3 * d}});
    out.push_back({prefix + attn + "out_proj.weight", {d, d}});
    out.push_back({prefix + attn + "out_proj.bias", {d}});
  }
  out.push_back({prefix + "linear1.weight", {ff, d}});
  out.push_back({prefix + "linear1.bias", {ff}});
  out.push_back({prefix + "linear2.weight", {d, ff}});
  out.push_back({prefix + "linear2.bias", {d}});
  for (const char* norm : {"norm1.", "norm2.", "norm3."}) {
    if (!with_cross_attention && norm[4] == '3') continue;
    out.push_back({prefix + norm + "weight", {d}});
    out.push_back({prefix + norm + "bias", {d}});
  }
}

void check_required_shapes(const std::map<std::string, Tensor>& tensors, const NamedShapes& required,
                           const char* part, const std::string& context) {
  for (const auto& [name, shape] : required) {
    auto it = tensors.find(name);
    if (it == tensors.end()) throw InputError(context + ": " + part + " tensor " + name + " is missing");
    if (it->second.shape != shape)
      throw InputError(context + ": " + part + " tensor " + name + " has shape " + shape_text(it->second.shape) +
                       ", expected " + shape_text(shape) + " from the attributes");
  }
}

bool is_required(const std::string& name, const NamedShapes& required) {
  for (const auto& r : required)
    if (r.first == name) return true;
  return false;
}

int64_t declared_rows(const std::map<std::string, Tensor>& tensors, const std::string& name) {
  auto it = tensors.find(name);
  if (it == tensors.end() || it->second.shape.empty()) return 0;
  return std::max<int64_t>(it->second.shape[0], 0);
}

int class_rows(const Tensor& t, const std::string& name, int d_model, const char* part, const std::string& context) {
  if (t.shape.size() != 2 || t.shape[1] != d_model || t.shape[0] < 1 || t.shape[0] > std::numeric_limits<int>::max())
    throw InputError(context + ": " + part + " tensor " + name + " has shape " + shape_text(t.shape) +
                     ", expected [classes, " + std::to_string(d_model) + "]");
  return static_cast<int>(t.shape[0]);
}

void throw_unknown_tensor(const std::string& name, const char* part, const std::string& context) {
  throw InputError(context + ": " + part + " tensor " + name + " is not part of this " + part);
}

void check_tensor_values(const std::string& name, const Tensor& t, const char* part, const std::string& context) {
  int64_t count = 1;
  for (int64_t s : t.shape) count *= s;
  if (static_cast<int64_t>(t.values.size()) != count)
    throw InputError(context + ": " + part + " tensor " + name + " holds " + std::to_string(t.values.size()) +
                     " values for shape " + shape_text(t.shape));
  for (float v : t.values)
    if (!std::isfinite(v))
      throw InputError(context + ": " + part + " tensor " + name + " has a non-finite value");
}

}  // namespace kpe::model
