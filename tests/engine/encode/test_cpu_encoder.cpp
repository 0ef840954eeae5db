// The CPU encoder against PyTorch (the committed fixtures of every
// architecture, made by the reference projects' own classes), the exact
// independence of a sequence's mu from the rest of its batch, and closed
// forms computed here in double.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numeric>
#include <random>

#include "engine/decode/cpu_decoder.h"
#include "engine/encode/cpu_encoder.h"
#include "tests/engine/decode/decoder_fixtures.h"
#include "tests/engine/encode/encoder_fixtures.h"

namespace kpe::encode {
namespace {

using test::EncoderFixture;
using test::first_mismatch;
using test::load_encoder_fixture;

struct Encoded {
  std::vector<float> mu, logvar;
};

Encoded encode_with(Encoder& encoder, const EncodeBatch& batch) {
  const int64_t d = encoder.config().d_model;
  Encoded e{std::vector<float>(batch.count() * d), {}};
  if (encoder.config().has_logvar) e.logvar.resize(batch.count() * d);
  encoder.encode(batch, e.mu.data(), e.logvar.empty() ? nullptr : e.logvar.data());
  return e;
}

Encoded encode_all(const EncoderFixture& f, int threads, int64_t chunk_frames) {
  ThreadPool pool(threads);
  CpuEncoder encoder(f.weights, pool, chunk_frames);
  return encode_with(encoder, f.batch());
}

class PyTorchFixture : public ::testing::TestWithParam<std::string> {};

TEST_P(PyTorchFixture, CpuEncoderMatchesPyTorch) {
  const EncoderFixture f = load_encoder_fixture(GetParam());
  check_inputs(f.batch(), f.weights.config, f.path);
  EXPECT_EQ(f.expected_logvar.empty(), !f.weights.config.has_logvar) << f.path;
  // One chunk, chunks of a few sequences, a chunk per sequence; 1 and 2 threads.
  for (const auto& [threads, chunk] : {std::pair{2, int64_t{1024}}, {1, int64_t{7}}, {2, int64_t{1}}}) {
    const Encoded e = encode_all(f, threads, chunk);
    const int64_t bad_mu = first_mismatch(e.mu, f.expected_mu);
    EXPECT_EQ(bad_mu, -1) << f.path << " chunk " << chunk << ": mu value " << bad_mu << " is "
                          << (bad_mu >= 0 ? e.mu[bad_mu] : 0) << ", PyTorch "
                          << (bad_mu >= 0 ? f.expected_mu[bad_mu] : 0);
    const int64_t bad_logvar = first_mismatch(e.logvar, f.expected_logvar);
    EXPECT_EQ(bad_logvar, -1) << f.path << " chunk " << chunk << ": logvar value " << bad_logvar;
  }
}

std::string fixture_test_name(const ::testing::TestParamInfo<std::string>& info) {
  return std::filesystem::path(info.param).stem().string();
}

INSTANTIATE_TEST_SUITE_P(Fixtures, PyTorchFixture, ::testing::ValuesIn(test::encoder_fixture_paths()),
                         fixture_test_name);

TEST(CpuEncoder, FixturesCoverEveryArchitecture) {
  std::set<Architecture> seen;
  bool pre = false, post = false, no_logvar = false, one_and_300 = false;
  for (const std::string& path : test::encoder_fixture_paths()) {
    const EncoderFixture f = load_encoder_fixture(path);
    seen.insert(f.weights.config.architecture);
    (f.weights.config.norm_first ? pre : post) = true;
    no_logvar = no_logvar || !f.weights.config.has_logvar;
    for (int64_t s = 0; s < f.count(); ++s)
      one_and_300 = one_and_300 || f.offsets[s + 1] - f.offsets[s] == 1 || f.offsets[s + 1] - f.offsets[s] == 300;
  }
  EXPECT_EQ(seen.size(), 4u);
  EXPECT_TRUE(pre && post && no_logvar && one_and_300);
}

// The VAE fixtures: encode, then decode mu with the fixture's /decoder,
// equals the PyTorch VAE's decoder run on its own mu.
TEST(CpuEncoder, EncodeThenDecodeEqualsThePyTorchReconstruction) {
  int vaes = 0;
  for (const std::string& path : test::encoder_fixture_paths()) {
    std::vector<float> expected;
    {
      Hdf5Lock lock;
      const H5Handle file = open_hdf5_file(path).file;
      if (!has_link(file.get(), "decoder")) continue;
      expected = read_float_array(file.get(), "expected_reconstruction", path).values;
    }
    ++vaes;
    const EncoderFixture f = load_encoder_fixture(path);
    const decode::DecoderWeights decoder_weights = read_decoder_weights(path);
    const Encoded e = encode_all(f, 2, 1024);
    std::vector<int64_t> lengths;
    for (int64_t s = 0; s < f.count(); ++s) lengths.push_back(f.offsets[s + 1] - f.offsets[s]);
    ThreadPool pool(2);
    decode::CpuDecoder decoder(decoder_weights, pool);
    std::vector<float> out(expected.size());
    decoder.decode({e.mu, lengths, f.labels}, out.data());
    const int64_t bad = first_mismatch(out, expected);
    EXPECT_EQ(bad, -1) << path << ": value " << bad << " is " << (bad >= 0 ? out[bad] : 0) << ", PyTorch "
                       << (bad >= 0 ? expected[bad] : 0);
  }
  EXPECT_GE(vaes, 2);
}

// The rows of sequence s of a batch: its frames and its label.
struct Sequence {
  std::vector<float> x;
  int64_t frames, label;
};

EncodeBatch batch_of(const std::vector<Sequence>& sequences, std::vector<float>& x, std::vector<int64_t>& offsets,
                     std::vector<int64_t>& labels, bool labelled) {
  x.clear();
  offsets.assign(1, 0);
  labels.clear();
  for (const Sequence& s : sequences) {
    x.insert(x.end(), s.x.begin(), s.x.end());
    offsets.push_back(offsets.back() + s.frames);
    if (labelled) labels.push_back(s.label);
  }
  return {x, offsets, labels};
}

void expect_rows_equal(const std::vector<float>& all, int64_t row, const std::vector<float>& one, int64_t one_row,
                       int64_t d, const std::string& what) {
  EXPECT_EQ(std::memcmp(all.data() + row * d, one.data() + one_row * d, sizeof(float) * d), 0) << what;
}

// A sequence's mu and logvar are bit-identical alone, in its fixture's batch,
// and in shuffled batches of every fixture's sequences twice over, with
// chunks of 1, 7 and 1024 token rows and 1 or 2 threads.
TEST(CpuEncoder, SequenceOutputExactlyIndependentOfTheBatch) {
  std::mt19937 random(19);
  for (const std::string& path : test::encoder_fixture_paths()) {
    const EncoderFixture f = load_encoder_fixture(path);
    const int64_t d = f.weights.config.d_model, in = f.weights.config.input_dim;
    const bool labelled = !f.labels.empty();
    const Encoded together = encode_all(f, 2, 1024);
    std::vector<Sequence> sequences;
    for (int64_t s = 0; s < f.count(); ++s)
      sequences.push_back({std::vector<float>(f.x.begin() + f.offsets[s] * in, f.x.begin() + f.offsets[s + 1] * in),
                           f.offsets[s + 1] - f.offsets[s], labelled ? f.labels[s] : 0});
    std::vector<float> x;
    std::vector<int64_t> offsets, labels;
    for (int64_t s = 0; s < f.count(); ++s) {
      ThreadPool pool(1);
      CpuEncoder alone(f.weights, pool);
      const Encoded one = encode_with(alone, batch_of({sequences[s]}, x, offsets, labels, labelled));
      expect_rows_equal(together.mu, s, one.mu, 0, d, path + " mu of sequence " + std::to_string(s) + " alone");
      if (!one.logvar.empty())
        expect_rows_equal(together.logvar, s, one.logvar, 0, d, path + " logvar of " + std::to_string(s) + " alone");
    }
    std::vector<int64_t> order(2 * f.count());
    std::iota(order.begin(), order.end(), 0);
    for (int64_t chunk : {1, 7, 1024}) {
      std::shuffle(order.begin(), order.end(), random);
      std::vector<Sequence> shuffled;
      for (int64_t i : order) shuffled.push_back(sequences[i % f.count()]);
      ThreadPool pool(2);
      CpuEncoder encoder(f.weights, pool, chunk);
      const Encoded mixed = encode_with(encoder, batch_of(shuffled, x, offsets, labels, labelled));
      for (size_t i = 0; i < order.size(); ++i) {
        const std::string what = path + " chunk " + std::to_string(chunk) + " position " + std::to_string(i);
        expect_rows_equal(together.mu, order[i] % f.count(), mixed.mu, i, d, what + " mu");
        if (!mixed.logvar.empty()) expect_rows_equal(together.logvar, order[i] % f.count(), mixed.logvar, i, d, what);
      }
    }
  }
}

}  // namespace
}  // namespace kpe::encode
