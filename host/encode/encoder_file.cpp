#include "host/encode/encoder_file.h"

#include "engine/model/weight_checks.h"
#include "host/decode/weights_group.h"

namespace kpe {

encode::EncoderWeights read_encoder_weights(const std::string& path, const char* part) {
  return read_weights_group<encode::EncoderWeights>(
      path, part, {"architecture", "input_dim", "input_kind"}, [&](const WeightsGroupReader& group) {
        encode::EncoderConfig c;
        c.architecture =
            encode::architecture_from_name(group.optional_text("architecture").value_or("temos"), path);
        group.read_transformer_attributes(c);
        c.input_dim = group.integer("input_dim");
        c.input = model::row_kind_from_name(group.optional_text("input_kind").value_or("raw"),
                                            "encoder attribute input_kind", path);
        return c;
      });
}

void write_encoder_weights(const std::string& path, const encode::EncoderWeights& weights, bool append) {
  WeightsGroupWriter group(path, "encoder", append);
  group.write_transformer(weights, encode::architecture_name(weights.config.architecture));
  group.number("input_dim", weights.config.input_dim);
  group.text("input_kind", decode::output_kind_name(weights.config.input));
}

}  // namespace kpe
