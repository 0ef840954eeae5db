// Small encoders built from the engine's own list of names and shapes
// (encode::required_tensors), with distinct finite values, for the tests of
// the checks and of the files that hold them.
#pragma once

#include <cstdint>
#include <string>

#include "engine/encode/encoder_weights.h"

namespace kpe::test {

// d_model 4, 2 heads, ff 6, input_dim 5; 1 layer (mld: 3); actor with
// `classes` classes, mld with a table of `mld_rows` rows.
inline encode::EncoderWeights tiny_encoder(encode::Architecture architecture, int classes = 3,
                                           int64_t mld_rows = 12) {
  encode::EncoderWeights w;
  encode::EncoderConfig& c = w.config;
  c.architecture = architecture;
  c.d_model = 4;
  c.nhead = 2;
  c.num_layers = architecture == encode::Architecture::mld ? 3 : 1;
  c.dim_feedforward = 6;
  c.input_dim = 5;
  c.num_classes = architecture == encode::Architecture::actor ? classes : 0;
  if (architecture == encode::Architecture::mld) c.max_length = mld_rows;
  int k = 0;
  for (const auto& [name, shape] : encode::required_tensors(c)) {
    encode::Tensor& t = w.tensors[name];
    t.shape = shape;
    int64_t count = 1;
    for (int64_t s : shape) count *= s;
    for (int64_t i = 0; i < count; ++i) t.values.push_back(0.01f * static_cast<float>((k++ % 41) - 20));
  }
  return w;
}

}  // namespace kpe::test
