#include "host/decode/decoder_file.h"

#include "host/decode/weights_group.h"

namespace kpe {
namespace {

using decode::DecoderConfig;

constexpr const char* kPart = "decoder";

DecoderConfig read_config(const WeightsGroupReader& group, const std::string& context) {
  DecoderConfig c;
  c.architecture = decode::architecture_from_name(group.optional_text("architecture").value_or("actor"), context);
  group.read_transformer_attributes(c);
  c.output_dim = group.integer("output_dim");
  c.output = decode::output_kind_from_name(group.optional_text("output").value_or("raw"), context);
  return c;
}

}  // namespace

decode::DecoderWeights read_decoder_weights(const std::string& path) {
  const WeightsGroupReader group(path, kPart,
                                 {"architecture", "output_dim", "output"});
  decode::DecoderWeights weights;
  weights.config = read_config(group, path);
  group.read_tensors(weights.tensors, [&] { decode::check_tensor_shapes(weights, path); });
  decode::check_weights(weights, path);
  return weights;
}

void write_decoder_weights(const std::string& path, const decode::DecoderWeights& weights) {
  WeightsGroupWriter group(path, kPart);
  group.tensors(weights.tensors);
  const DecoderConfig& c = weights.config;
  group.text("architecture", decode::architecture_name(c.architecture));
  group.write_transformer_attributes(c);
  group.number("output_dim", c.output_dim);
  group.text("output", decode::output_kind_name(c.output));
}

}  // namespace kpe
