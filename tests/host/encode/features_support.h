// Features files as a user writes them (/x, /offsets, optional /names and
// /labels), for the tests of reading and encoding them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/decode/h5_arrays.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"

namespace kpe::test {

struct Features {
  int width = 0;
  std::vector<float> x;  // [offsets.back(), width]
  std::vector<int64_t> offsets;
  std::vector<std::string> names;  // empty: no /names
  std::vector<int64_t> labels;     // empty: no /labels
};

// Writes `f` at `path` (replacing it), /x under `rows_name`.
inline void write_features(const std::string& path, const Features& f, const std::string& rows_name = "x") {
  Hdf5Lock lock;
  const H5Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  write_float_array(file.get(), rows_name, {static_cast<int64_t>(f.x.size()) / f.width, f.width}, f.x.data(), path);
  write_vector_dataset(file.get(), "offsets", H5T_STD_I64LE, H5T_NATIVE_INT64, f.offsets.data(), f.offsets.size(),
                       path);
  if (!f.names.empty()) write_string_dataset(file.get(), "names", f.names, path);
  if (!f.labels.empty())
    write_vector_dataset(file.get(), "labels", H5T_STD_I64LE, H5T_NATIVE_INT64, f.labels.data(), f.labels.size(),
                         path);
}

// Deletes dataset `name` of the file root.
inline void delete_dataset(const std::string& path, const std::string& name) {
  Hdf5Lock lock;
  const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  H5Ldelete(file.get(), name.c_str(), H5P_DEFAULT);
}

// Three sequences of 2, 3 and 1 frames of width 5, values 0.1 * (row * 5 + column).
inline Features three_sequences() {
  Features f;
  f.width = 5;
  f.offsets = {0, 2, 5, 6};
  for (int i = 0; i < 30; ++i) f.x.push_back(0.1f * static_cast<float>(i));
  f.names = {"walk", "run", "jump"};
  return f;
}

// A dataset of a file (a fixture's /expected_mu), or an empty tensor when it has none.
inline decode::Tensor file_array(const std::string& path, const std::string& name) {
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path).file;
  if (!has_link(file.get(), name)) return {};
  return read_float_array(file.get(), name, path);
}

}  // namespace kpe::test
