// The CPU executor on the decoders' graphs beyond today's one memory token:
// the real cross-attention over memory_tokens >= 2 against closed forms.
#include <gtest/gtest.h>

#include "engine/base/thread_pool.h"
#include "engine/decode/cpu_decoder.h"
#include "engine/model/builders/decoder_graph.h"
#include "engine/model/cpu_executor.h"
#include "tests/engine/decode/decoder_fixtures.h"

namespace kpe::model {
namespace {

std::vector<std::string> all_decoder_fixtures() {
  std::vector<std::string> paths = test::decoder_fixture_paths();
  for (const std::string& p : test::mld_fixture_paths()) paths.push_back(p);
  return paths;
}

// Each latent repeated `tokens` times: [z, z, ...] per sequence.
std::vector<float> repeated_memory(const decode::Latents& l, int64_t tokens) {
  std::vector<float> m;
  for (int64_t s = 0; s < l.count(); ++s)
    for (int64_t t = 0; t < tokens; ++t)
      m.insert(m.end(), l.z.begin() + s * l.width, l.z.begin() + (s + 1) * l.width);
  return m;
}

// Softmax over identical keys weighs each 1 / M, and the M values are the
// same: attending to [z, z] (or [z, z, z]) is attending to z alone, which
// the one-token graph computes without a softmax. Only float rounding of
// the query path (whose result the softmax then ignores) and of the
// weighted sum separates them.
TEST(CpuExecutor, AttendingToRepeatedTokensEqualsAttendingToOne) {
  ThreadPool pool(2);
  for (const std::string& path : all_decoder_fixtures()) {
    const test::DecoderFixture f = test::load_decoder_fixture(path);
    const decode::Latents& l = f.latents;
    std::vector<float> one(f.expected.size());
    decode::CpuDecoder decoder(f.weights, pool);
    decoder.decode({l.z, l.lengths, l.labels}, one.data());
    EXPECT_EQ(test::first_mismatch(one, f.expected), -1) << path;
    for (int64_t tokens : {2, 3}) {
      CpuExecutor executor(build_decoder_graph(f.weights.config, tokens), f.weights.tensors, pool, 100);
      const std::vector<float> memory = repeated_memory(l, tokens);
      std::vector<float> many(one.size());
      float* const outputs[] = {many.data()};
      executor.run({.lengths = l.lengths, .labels = l.labels, .memory = memory.data()}, outputs);
      EXPECT_EQ(test::first_mismatch(many, one, 1e-5), -1) << path << " with " << tokens << " tokens";
    }
  }
}

}  // namespace
}  // namespace kpe::model
