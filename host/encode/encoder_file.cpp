#include "host/encode/encoder_file.h"

#include "engine/model/weight_checks.h"
#include "host/decode/weights_group.h"

namespace kpe {
namespace {

using encode::EncoderConfig;

constexpr const char* kPart = "encoder";

EncoderConfig read_config(const WeightsGroupReader& group, const std::string& context) {
  EncoderConfig c;
  c.architecture = encode::architecture_from_name(group.optional_text("architecture").value_or("temos"), context);
  group.read_transformer_attributes(c);
  c.input_dim = group.integer("input_dim");
  c.input = model::row_kind_from_name(group.optional_text("input_kind").value_or("raw"),
                                      "encoder attribute input_kind", context);
  return c;
}

}  // namespace

encode::EncoderWeights read_encoder_weights(const std::string& path) {
  const WeightsGroupReader group(path, kPart,
                                 {"architecture", "input_dim", "input_kind"});
  encode::EncoderWeights weights;
  weights.config = read_config(group, path);
  group.read_tensors(weights.tensors, [&] { encode::check_tensor_shapes(weights, path); });
  encode::check_weights(weights, path);
  return weights;
}

void write_encoder_weights(const std::string& path, const encode::EncoderWeights& weights, bool append) {
  WeightsGroupWriter group(path, kPart, append);
  group.tensors(weights.tensors);
  const EncoderConfig& c = weights.config;
  group.text("architecture", encode::architecture_name(c.architecture));
  group.write_transformer_attributes(c);
  group.number("input_dim", c.input_dim);
  group.text("input_kind", decode::output_kind_name(c.input));
}

}  // namespace kpe
