// ACTOR's and TMR's sinusoidal positional encoding (PositionalEncoding):
// pe[t, 2i] = sin(t w_i), pe[t, 2i+1] = cos(t w_i), w_i = exp(-2i ln(10000)/d).
#pragma once

#include <cstdint>
#include <vector>

namespace kpe::decode {

// Rows 0 .. frames-1 of the table, [frames, d_model]. Computed as PyTorch's
// float32 module computes its buffer (w_i and t w_i rounded to float32), with
// correctly rounded exp, sin and cos, so that it matches the model's buffer
// to PyTorch's own last-bit accuracy.
std::vector<float> sinusoidal_encoding(int64_t frames, int d_model);

}  // namespace kpe::decode
