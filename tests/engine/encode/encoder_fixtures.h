// The PyTorch reference fixtures of tests/data/encode
// (tools/make_encoder_fixtures.py, from TEMOS's, TMR's, ACTOR's and MLD's
// own classes): each file is a weights file (/encoder), a features file and
// the reference mu and logvar at once. The weights are read by the weights
// file reader (tested on its own in tests/host/encode/test_encode_files),
// the rest with the HDF5 helpers.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/encode/encoder.h"
#include "engine/encode/encoder_weights.h"
#include "host/decode/h5_arrays.h"
#include "host/encode/encoder_file.h"
#include "host/hdf5/h5.h"

namespace kpe::test {

struct EncoderFixture {
  std::string path;
  encode::EncoderWeights weights;
  std::vector<float> x;  // [frames, input_dim]
  std::vector<int64_t> offsets, labels;
  std::vector<float> expected_mu, expected_logvar;  // [N, d_model]; logvar empty without one

  encode::EncodeBatch batch() const { return {x, offsets, labels}; }
  int64_t count() const { return static_cast<int64_t>(offsets.size()) - 1; }
};

inline std::vector<std::string> encoder_fixture_paths() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(KPE_ENCODE_FIXTURES))
    if (entry.path().extension() == ".h5") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

inline EncoderFixture load_encoder_fixture(const std::string& path) {
  EncoderFixture f{path, read_encoder_weights(path), {}, {}, {}, {}, {}};
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path);
  f.x = read_float_array(file.get(), "x", path).values;
  f.offsets = read_int64_dataset(file.get(), "offsets", path);
  if (has_link(file.get(), "labels")) f.labels = read_int64_dataset(file.get(), "labels", path);
  f.expected_mu = read_float_array(file.get(), "expected_mu", path).values;
  if (has_link(file.get(), "expected_logvar"))
    f.expected_logvar = read_float_array(file.get(), "expected_logvar", path).values;
  return f;
}

}  // namespace kpe::test
