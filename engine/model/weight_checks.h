// The checks every transformer's weights and hyperparameters share, whatever
// part of a model they belong to (a decoder, an encoder): messages name the
// part ("decoder tensor NAME ...", "encoder attribute NAME ...") so that one
// rule reads the same for each.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "engine/decode/decode_ops.h"
#include "engine/decode/decoder_config.h"
#include "engine/decode/decoder_weights.h"

namespace kpe::model {

using decode::Tensor;
using NamedShapes = std::vector<std::pair<std::string, std::vector<int64_t>>>;

// "[3, 32]".
std::string shape_text(const std::vector<int64_t>& shape);

// The index of `name` in `choices`, or InputError
// "CONTEXT: WHAT 'NAME' is not a, b or c".
int choice_index(const std::string& name, std::initializer_list<const char*> choices, const std::string& what,
                 const std::string& context);

// "gelu" | "relu": InputError "CONTEXT: PART attribute activation 'X' is not
// gelu or relu" otherwise.
decode::Activation activation_from_name(const std::string& name, const char* part, const std::string& context);
// "kp" | "humanml3d" | "raw" (what a model's input or output rows are):
// InputError "CONTEXT: WHAT 'X' is not kp, humanml3d or raw" otherwise.
decode::OutputKind row_kind_from_name(const std::string& name, const std::string& what, const std::string& context);

// The hyperparameters a stack of torch.nn.Transformer*Layers is built from.
struct TransformerAttributes {
  const char* part;  // "decoder" | "encoder"
  int d_model, nhead, num_layers, dim_feedforward;
  float layer_norm_eps;
  decode::Activation activation;
  bool skip_connected;  // MLD's Skip* stacks: input blocks, a middle block, output blocks
};

// InputError "CONTEXT: PART attribute NAME is V, not a positive integer"
// unless value > 0.
void require_positive_attribute(int value, const char* part, const char* name, const std::string& context);
// Every size positive, nhead divides d_model, layer_norm_eps a positive
// number, activation gelu or relu, and an odd number of layers for a skip-
// connected stack (it pairs input and output blocks around one middle block).
void check_transformer_attributes(const TransformerAttributes& a, const std::string& context);

// InputError "CONTEXT: PART KIND_ATTRIBUTE humanml3d needs WIDTH_ATTRIBUTE
// 263, not W" when rows of HumanML3D's features are not 263 wide.
void check_humanml3d_width(decode::OutputKind kind, int width, const char* part, const char* kind_attribute,
                           const char* width_attribute, const std::string& context);

// The state_dict prefix of the layer that runs i-th in a stack of
// num_layers: "ROOT.layers.i." for a plain one; for a skip-connected one
// "ROOT.input_blocks.i.", "ROOT.middle_block.", "ROOT.output_blocks.j.".
std::string layer_prefix(const std::string& root, bool skip_connected, int num_layers, int i);
// The tensors of one torch.nn.TransformerEncoderLayer (with_cross_attention
// false) or TransformerDecoderLayer (true: multihead_attn and norm3 too)
// under `prefix`, appended to `out`.
void append_transformer_layer(NamedShapes& out, const std::string& prefix, int64_t d_model,
                              int64_t dim_feedforward, bool with_cross_attention);

// InputError "CONTEXT: PART tensor NAME is missing" or "... has shape S,
// expected T from the attributes" for the first required tensor that is
// absent from `tensors` or declared with another shape.
void check_required_shapes(const std::map<std::string, Tensor>& tensors, const NamedShapes& required,
                           const char* part, const std::string& context);
bool is_required(const std::string& name, const NamedShapes& required);
// The rows a tensor declares (shape[0]), or 0 when it is absent or declares
// none: a learned positional table fixes the longest sequence with them
// before the shapes are compared.
int64_t declared_rows(const std::map<std::string, Tensor>& tensors, const std::string& name);
// The rows of a table with a row per class, [classes, d_model] (ACTOR's
// actionBiases, muQuery): InputError "CONTEXT: PART tensor NAME has shape S,
// expected [classes, D]" unless it has that shape with 1 .. INT_MAX classes.
int class_rows(const Tensor& tensor, const std::string& name, int d_model, const char* part,
               const std::string& context);
// InputError "CONTEXT: PART tensor NAME is not part of this PART".
[[noreturn]] void throw_unknown_tensor(const std::string& name, const char* part, const std::string& context);
// InputError unless the tensor holds the values its shape declares, all finite.
void check_tensor_values(const std::string& name, const Tensor& tensor, const char* part,
                         const std::string& context);

}  // namespace kpe::model
