#include "host/decode/decoder_file.h"

#include "host/decode/weights_group.h"

namespace kpe {

decode::DecoderWeights read_decoder_weights(const std::string& path, const char* part) {
  return read_weights_group<decode::DecoderWeights>(
      path, part, {"architecture", "output_dim", "output"}, [&](const WeightsGroupReader& group) {
        decode::DecoderConfig c;
        c.architecture = decode::architecture_from_name(group.optional_text("architecture").value_or("actor"), path);
        group.read_transformer_attributes(c);
        c.output_dim = group.integer("output_dim");
        c.output = decode::output_kind_from_name(group.optional_text("output").value_or("raw"), path);
        return c;
      });
}

void write_decoder_weights(const std::string& path, const decode::DecoderWeights& weights) {
  WeightsGroupWriter group(path, "decoder");
  group.write_transformer(weights, decode::architecture_name(weights.config.architecture));
  group.number("output_dim", weights.config.output_dim);
  group.text("output", decode::output_kind_name(weights.config.output));
}

}  // namespace kpe
