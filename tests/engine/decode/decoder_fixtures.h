// The PyTorch reference fixtures of tests/data/decode (actor, written by
// tools/make_decoder_fixtures.py) and tests/data/decode/mld (MLD's own
// MldVae, tools/make_mld_fixtures.py): each file is a weights file, a
// latents file and PyTorch's output (/expected) at once.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/decode/decoder_weights.h"
#include "engine/decode/latents.h"
#include "host/decode/decoder_file.h"
#include "host/decode/h5_arrays.h"
#include "host/decode/latents_file.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"

namespace kpe::test {

struct DecoderFixture {
  std::string path;
  decode::DecoderWeights weights;
  decode::Latents latents;
  std::vector<float> expected;  // [sum of lengths, output_dim]
};

inline std::vector<std::string> decoder_fixture_paths(const std::string& folder = KPE_DECODE_FIXTURES) {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.path().extension() == ".h5") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

inline std::vector<std::string> mld_fixture_paths() {
  return decoder_fixture_paths(std::string(KPE_DECODE_FIXTURES) + "/mld");
}

inline DecoderFixture load_decoder_fixture(const std::string& path) {
  DecoderFixture f{path, read_decoder_weights(path), {}, {}};
  f.latents = read_latents(path, f.weights.config);
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path).file;
  f.expected = read_float_array(file.get(), "expected", path).values;
  return f;
}

// The tolerance of the issue: 1e-4 absolute plus 1e-4 relative. Returns the
// index of the first value outside it, or -1.
inline int64_t first_mismatch(const std::vector<float>& actual, const std::vector<float>& expected,
                              double tolerance = 1e-4) {
  if (actual.size() != expected.size()) return 0;
  for (size_t i = 0; i < actual.size(); ++i)
    if (!(std::abs(double(actual[i]) - expected[i]) <= tolerance * (1.0 + std::abs(double(expected[i])))))
      return static_cast<int64_t>(i);
  return -1;
}

}  // namespace kpe::test
