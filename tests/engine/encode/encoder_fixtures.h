// The PyTorch reference fixtures of tests/data/encode
// (tools/make_encoder_fixtures.py, from TEMOS's, TMR's, ACTOR's and MLD's
// own classes): each file is a weights file (/encoder), a features file and
// the reference mu and logvar at once. Read here with the HDF5 helpers
// directly, so that the tests of the encoder do not depend on the reader
// of weights files they check nothing of.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/encode/encoder_weights.h"
#include "engine/model/weight_checks.h"
#include "host/decode/h5_arrays.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"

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
  EncoderFixture f{path, {}, {}, {}, {}, {}, {}};
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path).file;
  const H5Handle group = checked_h5(H5Gopen2(file.get(), "encoder", H5P_DEFAULT), path, "cannot open /encoder");
  encode::EncoderConfig& c = f.weights.config;
  auto number = [&](const char* name) { return read_number_attribute(group.get(), name, path); };
  c.architecture = encode::architecture_from_name(read_string_attribute(group.get(), "architecture", path, nullptr), path);
  c.d_model = static_cast<int>(number("d_model"));
  c.nhead = static_cast<int>(number("nhead"));
  c.num_layers = static_cast<int>(number("num_layers"));
  c.dim_feedforward = static_cast<int>(number("dim_feedforward"));
  c.input_dim = static_cast<int>(number("input_dim"));
  c.norm_first = number("norm_first") != 0;
  c.layer_norm_eps = static_cast<float>(number("layer_norm_eps"));
  c.activation = model::activation_from_name(read_string_attribute(group.get(), "activation", path, nullptr), "encoder", path);
  c.input = model::row_kind_from_name(read_string_attribute(group.get(), "input_kind", path, nullptr), "input_kind", path);
  for (const std::string& name : member_names(group.get()))
    f.weights.tensors[name] = read_float_array(group.get(), name, path);
  encode::check_weights(f.weights, path);
  f.x = read_float_array(file.get(), "x", path).values;
  f.offsets = read_int64_dataset(file.get(), "offsets", path);
  if (has_link(file.get(), "labels")) f.labels = read_int64_dataset(file.get(), "labels", path);
  f.expected_mu = read_float_array(file.get(), "expected_mu", path).values;
  if (has_link(file.get(), "expected_logvar"))
    f.expected_logvar = read_float_array(file.get(), "expected_logvar", path).values;
  return f;
}

}  // namespace kpe::test
