// The CPU encoder on encoders whose outputs have a closed form, computed
// here in double from the definitions (TEMOS's sinusoidal encoding,
// torch.nn.LayerNorm, softmax attention): layers that do nothing, and a
// layer whose attention is the mean of its sequence's rows.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "engine/encode/cpu_encoder.h"

namespace kpe::encode {
namespace {

using Row = std::vector<double>;

constexpr int kD = 8;
constexpr int kInput = 3;

// Every tensor the config requires, zero; the LayerNorms the identity (gain 1).
EncoderWeights zero_encoder(Architecture architecture, bool norm_first, int layers, int classes = 0) {
  EncoderWeights w;
  EncoderConfig& c = w.config;
  c.architecture = architecture;
  c.d_model = kD;
  c.nhead = 2;
  c.num_layers = layers;
  c.dim_feedforward = 6;
  c.input_dim = kInput;
  c.norm_first = norm_first;
  c.num_classes = classes;
  if (architecture == Architecture::mld) c.max_length = 64;
  for (const auto& [name, shape] : required_tensors(c)) {
    const int64_t n = std::accumulate(shape.begin(), shape.end(), int64_t{1}, std::multiplies<>());
    const bool gain = name.find("norm") != std::string::npos && name.ends_with(".weight");
    w.tensors[name] = {shape, std::vector<float>(n, gain ? 1.0f : 0.0f)};
  }
  return w;
}

// Distinct values, some negative, exactly representable.
void fill(EncoderWeights& w, const std::string& name, int seed) {
  std::vector<float>& v = w.tensors.at(name).values;
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(static_cast<int>((i * 7 + seed * 13) % 23) - 11) / 16;
}

Row sinusoidal(int64_t t) {
  Row pe(kD);
  for (int i = 0; 2 * i < kD; ++i) {
    const double w = std::exp(-2.0 * i * std::log(10000.0) / kD);
    pe[2 * i] = std::sin(t * w);
    pe[2 * i + 1] = std::cos(t * w);
  }
  return pe;
}

Row layer_norm(const Row& x, double eps = 1e-5) {
  double mean = 0, var = 0;
  for (double v : x) mean += v / x.size();
  for (double v : x) var += (v - mean) * (v - mean) / x.size();
  Row y(x.size());
  for (size_t i = 0; i < x.size(); ++i) y[i] = (x[i] - mean) / std::sqrt(var + eps);
  return y;
}

Row plus(const Row& a, const Row& b) {
  Row y(a.size());
  for (size_t i = 0; i < a.size(); ++i) y[i] = a[i] + b[i];
  return y;
}

Row row_of(const EncoderWeights& w, const std::string& name, int64_t row) {
  const float* v = w.tensors.at(name).values.data() + row * kD;
  return Row(v, v + kD);
}

void expect_near(const std::vector<float>& actual, int64_t row, const Row& expected, const std::string& what) {
  for (int c = 0; c < kD; ++c) EXPECT_NEAR(actual[row * kD + c], expected[c], 2e-5) << what << " column " << c;
}

struct Outputs {
  std::vector<float> mu, logvar;
};

// Three sequences of 1, 5 and 40 frames of distinct values.
Outputs encode(const EncoderWeights& w, std::vector<float>& x, std::vector<int64_t>& offsets,
               const std::vector<int64_t>& labels = {}) {
  offsets = {0, 1, 6, 46};
  x.resize(46 * kInput);
  for (size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(static_cast<int>((i * 5) % 17) - 8) / 8;
  ThreadPool pool(2);
  CpuEncoder encoder(w, pool, 16);
  Outputs o{std::vector<float>(3 * kD), std::vector<float>(3 * kD)};
  encoder.encode({x, offsets, labels}, o.mu.data(), o.logvar.data());
  return o;
}

// Layers of zeros add nothing but their norms: a post-norm layer maps x to
// LN(LN(x)) (norm1, then norm2 of x + 0), a pre-norm one leaves x as it is.
// So mu is the token plus its position, normalised twice per post-norm
// layer, whatever the frames.
TEST(EncoderClosedForm, LayersOfZerosKeepTheTokensAndTheirPositions) {
  for (bool norm_first : {false, true})
    for (Architecture a : {Architecture::temos, Architecture::tmr, Architecture::actor}) {
      const int classes = a == Architecture::actor ? 3 : 0;
      EncoderWeights w = zero_encoder(a, norm_first, 2, classes);
      fill(w, "mu_token", 1);
      fill(w, "logvar_token", 2);
      fill(w, "skel_embedding.weight", 3);
      check_weights(w, "zero");
      std::vector<float> x;
      std::vector<int64_t> offsets;
      const std::vector<int64_t> labels = classes ? std::vector<int64_t>{2, 0, 1} : std::vector<int64_t>{};
      const Outputs o = encode(w, x, offsets, labels);
      for (int64_t s = 0; s < 3; ++s) {
        const int64_t row = classes ? labels[s] : 0;
        Row mu = plus(row_of(w, "mu_token", row), sinusoidal(0));
        Row logvar = plus(row_of(w, "logvar_token", row), sinusoidal(1));
        for (int i = 0; !norm_first && i < 4; ++i) {
          mu = layer_norm(mu);
          logvar = layer_norm(logvar);
        }
        const std::string what = std::string(architecture_name(a)) + (norm_first ? " pre" : " post") + " sequence " +
                                 std::to_string(s);
        expect_near(o.mu, s, mu, what + " mu");
        expect_near(o.logvar, s, logvar, what + " logvar");
      }
    }
}

// MLD's stack of zero layers with linear_blocks [I | 0] (the skip's half
// zero): each layer as above, the skip projections pass x through, then
// encoder.norm; its tokens are global_motion_token's rows plus the learned
// table's rows 0 and 1.
TEST(EncoderClosedForm, MldStackOfZeroLayersWithIdentityProjections) {
  for (bool norm_first : {false, true}) {
    EncoderWeights w = zero_encoder(Architecture::mld, norm_first, 5);
    fill(w, "global_motion_token", 1);
    fill(w, "query_pos_encoder.pe", 2);
    fill(w, "skel_embedding.weight", 3);
    for (int j = 0; j < 2; ++j) {
      std::vector<float>& p = w.tensors.at("encoder.linear_blocks." + std::to_string(j) + ".weight").values;
      for (int n = 0; n < kD; ++n) p[n * 2 * kD + n] = 1.0f;
    }
    check_weights(w, "zero");
    std::vector<float> x;
    std::vector<int64_t> offsets;
    const Outputs o = encode(w, x, offsets);
    Row mu = plus(row_of(w, "global_motion_token", 0), row_of(w, "query_pos_encoder.pe", 0));
    Row logvar = plus(row_of(w, "global_motion_token", 1), row_of(w, "query_pos_encoder.pe", 1));
    for (int i = 0; i < (norm_first ? 1 : 11); ++i) {  // 2 norms x 5 layers post-norm, then encoder.norm
      mu = layer_norm(mu);
      logvar = layer_norm(logvar);
    }
    for (int64_t s = 0; s < 3; ++s) {
      expect_near(o.mu, s, mu, std::string(norm_first ? "pre" : "post") + " mu " + std::to_string(s));
      expect_near(o.logvar, s, logvar, std::string(norm_first ? "pre" : "post") + " logvar " + std::to_string(s));
    }
  }
}

// One pre-norm layer whose q and k are zero (every score 0: the softmax is
// uniform over the sequence's rows), v and out_proj the identity, and no
// feed-forward: mu = x_0 + mean over the sequence's rows r of LN(x_r), where
// the rows are the two tokens, then skel_embedding of each frame, each plus
// its position. Only the sequence's own rows may enter the mean.
TEST(EncoderClosedForm, UniformAttentionAveragesTheSequenceAlone) {
  EncoderWeights w = zero_encoder(Architecture::temos, /*norm_first=*/true, 1);
  fill(w, "mu_token", 1);
  fill(w, "logvar_token", 2);
  fill(w, "skel_embedding.weight", 3);
  fill(w, "skel_embedding.bias", 4);
  std::vector<float>& in_proj = w.tensors.at("seqTransEncoder.layers.0.self_attn.in_proj_weight").values;
  std::vector<float>& out_proj = w.tensors.at("seqTransEncoder.layers.0.self_attn.out_proj.weight").values;
  for (int n = 0; n < kD; ++n) {
    in_proj[(2 * kD + n) * kD + n] = 1.0f;
    out_proj[n * kD + n] = 1.0f;
  }
  check_weights(w, "uniform");
  std::vector<float> x;
  std::vector<int64_t> offsets;
  const Outputs o = encode(w, x, offsets);
  const std::vector<float>& we = w.tensors.at("skel_embedding.weight").values;
  const std::vector<float>& be = w.tensors.at("skel_embedding.bias").values;
  for (int64_t s = 0; s < 3; ++s) {
    std::vector<Row> rows{plus(row_of(w, "mu_token", 0), sinusoidal(0)),
                          plus(row_of(w, "logvar_token", 0), sinusoidal(1))};
    for (int64_t f = offsets[s]; f < offsets[s + 1]; ++f) {
      Row e(kD);
      for (int n = 0; n < kD; ++n) {
        e[n] = be[n];
        for (int k = 0; k < kInput; ++k) e[n] += double(we[n * kInput + k]) * x[f * kInput + k];
      }
      rows.push_back(plus(e, sinusoidal(static_cast<int64_t>(rows.size()))));
    }
    Row mean(kD, 0.0);
    for (const Row& r : rows) mean = plus(mean, layer_norm(r));
    for (double& v : mean) v /= static_cast<double>(rows.size());
    expect_near(o.mu, s, plus(rows[0], mean), "sequence " + std::to_string(s) + " mu");
    expect_near(o.logvar, s, plus(rows[1], mean), "sequence " + std::to_string(s) + " logvar");
  }
}

}  // namespace
}  // namespace kpe::encode
