#include "host/decode/decoder_file.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "engine/base/shown_text.h"
#include "host/decode/h5_arrays.h"
#include "host/hdf5/h5.h"

namespace kpe {
namespace {

using decode::DecoderConfig;

constexpr std::array<const char*, 10> kAttributes = {"architecture", "d_model",  "nhead",      "num_layers",
                                                     "dim_feedforward", "output_dim", "activation", "norm_first",
                                                     "layer_norm_eps",  "output"};

int integer_attribute(hid_t group, const char* name, const std::string& context) {
  if (!has_attribute(group, name)) throw InputError(context + ": decoder attribute " + name + " is missing");
  const double v = read_number_attribute(group, name, context);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw InputError(context + ": decoder attribute " + std::string(name) + " is not an integer");
  return static_cast<int>(v);
}

DecoderConfig read_config(hid_t group, const std::string& context) {
  for (const std::string& name : attribute_names(group))
    if (std::find(kAttributes.begin(), kAttributes.end(), name) == kAttributes.end())
      throw InputError(context + ": unknown decoder attribute " + shown_text(name));
  DecoderConfig c;
  c.architecture = decode::architecture_from_name(
      read_optional_string_attribute(group, "architecture", context).value_or("actor"), context);
  c.d_model = integer_attribute(group, "d_model", context);
  c.nhead = integer_attribute(group, "nhead", context);
  c.num_layers = integer_attribute(group, "num_layers", context);
  c.dim_feedforward = integer_attribute(group, "dim_feedforward", context);
  c.output_dim = integer_attribute(group, "output_dim", context);
  if (!has_attribute(group, "activation")) throw InputError(context + ": decoder attribute activation is missing");
  c.activation = decode::activation_from_name(read_string_attribute(group, "activation", context), context);
  const int norm_first = integer_attribute(group, "norm_first", context);
  if (norm_first != 0 && norm_first != 1)
    throw InputError(context + ": decoder attribute norm_first is " + std::to_string(norm_first) + ", not 0 or 1");
  c.norm_first = norm_first == 1;
  if (!has_attribute(group, "layer_norm_eps"))
    throw InputError(context + ": decoder attribute layer_norm_eps is missing");
  c.layer_norm_eps = static_cast<float>(read_number_attribute(group, "layer_norm_eps", context));
  c.output = decode::output_kind_from_name(read_optional_string_attribute(group, "output", context).value_or("raw"),
                                           context);
  return c;
}

}  // namespace

decode::DecoderWeights read_decoder_weights(const std::string& path) {
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path);
  if (!has_link(file.get(), "decoder")) throw InputError(path + ": missing group /decoder (not a weights file)");
  const H5Handle group = checked_h5(H5Gopen2(file.get(), "decoder", H5P_DEFAULT), path, "cannot open /decoder",
                                    ErrorCategory::input);
  decode::DecoderWeights weights;
  weights.config = read_config(group.get(), path);
  // Shapes first: a tensor is read only once the attributes say it has the
  // shape it declares, so the declared shape alone costs no memory.
  const std::string context = path + ": /decoder";
  for (const std::string& name : member_names(group.get()))
    weights.tensors[name].shape = float_array_shape(group.get(), name, context);
  decode::check_tensor_shapes(weights, path);
  for (auto& [name, tensor] : weights.tensors) tensor = read_float_array(group.get(), name, context);
  decode::check_weights(weights, path);
  return weights;
}

void write_decoder_weights(const std::string& path, const decode::DecoderWeights& weights) {
  Hdf5Lock lock;
  const H5Handle file = checked_h5(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), path,
                                   "cannot create the file");
  const H5Handle group = checked_h5(H5Gcreate2(file.get(), "decoder", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                                    path, "cannot create /decoder");
  for (const auto& [name, tensor] : weights.tensors)
    write_float_array(group.get(), name, tensor.shape, tensor.values.data(), path);
  const DecoderConfig& c = weights.config;
  write_string_attribute(group.get(), "architecture", decode::architecture_name(c.architecture), path);
  for (const auto& [name, value] : {std::pair<const char*, int>{"d_model", c.d_model}, {"nhead", c.nhead},
                                    {"num_layers", c.num_layers}, {"dim_feedforward", c.dim_feedforward},
                                    {"output_dim", c.output_dim}, {"norm_first", c.norm_first ? 1 : 0}})
    write_double_attribute(group.get(), name, value, path);
  write_double_attribute(group.get(), "layer_norm_eps", c.layer_norm_eps, path);
  write_string_attribute(group.get(), "activation", decode::activation_name(c.activation), path);
  write_string_attribute(group.get(), "output", decode::output_kind_name(c.output), path);
}

}  // namespace kpe
