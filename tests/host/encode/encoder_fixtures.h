// The PyTorch reference fixtures of tests/data/encode (made by
// tools/make_encoder_fixtures.py with the reference projects' own classes):
// each file is a weights file (/encoder, and /decoder for a VAE), a features
// file and the classes' outputs (/expected_mu, /expected_logvar,
// /expected_reconstruction) at once.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "host/decode/h5_arrays.h"
#include "host/hdf5/h5.h"

namespace kpe::test {

inline std::vector<std::string> encoder_fixture_paths() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(KPE_ENCODE_FIXTURES))
    if (entry.path().extension() == ".h5") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

// A dataset of a fixture, or an empty tensor when it has none.
inline decode::Tensor fixture_array(const std::string& path, const std::string& name) {
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path);
  if (!has_link(file.get(), name)) return {};
  return read_float_array(file.get(), name, path);
}

inline std::string fixture_stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace kpe::test
