// Shared helpers of the HDF5 I/O tests: a temporary folder per test, the
// message of an expected kpe::Error, finding a Python with h5py, and small
// corpus and KP fixtures.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <ostream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "engine/kp/catalog.h"
#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/kp_file.h"
#include "tests/support/temp_dir.h"

namespace kpe {
// Names compression parameters in test listings.
inline void PrintTo(KpCompression c, std::ostream* os) { *os << kp_compression_id(c); }
}  // namespace kpe

namespace kpe_test {

namespace fs = std::filesystem;

// The pool the readers and writers under test run on: two threads, as the
// machine has two cores.
inline kpe::ThreadPool& test_pool() {
  static kpe::ThreadPool pool(2);
  return pool;
}

// A copy of corpus `from` at `to` whose /joints is stored in chunks of
// `chunk` ([C, Jc, Kc]) with deflate, after HDF5's shuffle if `shuffle`;
// `extendible` makes its frames unlimited, so that C may pass them.
inline void copy_with_gzip_joints(const std::string& from, const std::string& to,
                                  const std::array<hsize_t, 3>& chunk, bool shuffle, bool extendible = false) {
  using namespace kpe;
  fs::copy_file(from, to);
  Hdf5Lock lock;
  const H5Handle file(H5Fopen(to.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  std::vector<float> joints;
  std::vector<hsize_t> shape;
  {
    const H5Handle old(H5Dopen2(file.get(), "joints", H5P_DEFAULT));
    shape = dataset_shape(old.get());
    joints.resize(shape[0] * shape[1] * shape[2]);
    ASSERT_GE(H5Dread(old.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, joints.data()), 0) << from;
  }
  H5Ldelete(file.get(), "joints", H5P_DEFAULT);
  const hsize_t unlimited[3] = {H5S_UNLIMITED, shape[1], shape[2]};
  const H5Handle space(H5Screate_simple(3, shape.data(), extendible ? unlimited : nullptr));
  const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.get(), 3, chunk.data());
  if (shuffle) H5Pset_shuffle(dcpl.get());
  H5Pset_deflate(dcpl.get(), 4);
  const H5Handle dataset(
      H5Dcreate2(file.get(), "joints", H5T_IEEE_F32LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  ASSERT_GE(H5Dwrite(dataset.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, joints.data()), 0) << to;
}

// The message of the kpe::Error `f` throws; a test failure if it throws none.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const kpe::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a kpe::Error";
  return {};
}

// Expects `message` to contain every one of `parts` (the file, the item, the
// problem).
inline void expect_mentions(const std::string& message, std::initializer_list<std::string> parts) {
  for (const std::string& part : parts)
    EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
}

inline std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A Python interpreter that imports h5py: $KPE_PYTHON, python3 on the PATH
// or Debian's /usr/bin/python3 (pyenv shims may lack h5py). nullopt if none.
inline std::optional<std::string> python_with_h5py() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("KPE_PYTHON")) candidates.push_back(env);
  candidates.push_back("python3");
  candidates.push_back("/usr/bin/python3");
  for (const std::string& python : candidates) {
    const std::string probe = python + " -c 'import h5py, numpy' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return python;
  }
  return std::nullopt;
}

// Runs `script` with `python` and the arguments; returns its standard output.
inline std::string run_python(const std::string& python, const TempDir& dir, const std::string& script,
                              const std::string& arguments) {
  const std::string script_path = dir.file("script.py");
  const std::string out_path = dir.file("script.out");
  write_text_file(script_path, script);
  const std::string command = python + " " + script_path + " " + arguments + " > " + out_path;
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return read_file_bytes(out_path);
}

// A kp17 corpus of sequences of the given lengths whose coordinates are
// distinct, reproducible values.
inline kpe::CorpusData kp17_corpus(const std::vector<int64_t>& lengths) {
  kpe::CorpusData data;
  data.skeleton = "kp17";
  data.num_joints = kpe::kNumJoints;
  for (size_t n = 0; n < lengths.size(); ++n) {
    data.offsets.push_back(data.offsets.back() + lengths[n]);
    data.names.push_back("sequence " + std::to_string(n));
  }
  data.joints.resize(static_cast<size_t>(data.offsets.back()) * kpe::kNumJoints * 3);
  for (size_t i = 0; i < data.joints.size(); ++i) data.joints[i] = 0.001f * static_cast<float>(i % 5000) - 1.0f;
  return data;
}

// Every sequence of the corpus at `path`, conformed to KP form.
inline kpe::MotionBatch read_whole_corpus(const std::string& path) {
  const kpe::CorpusReader reader = kpe::CorpusReader::open(path);
  return reader.read(0, reader.sequences(), test_pool());
}

// A KP header of the paper catalog.
inline kpe::KpFileHeader kp_header(kpe::KpCompression compression, bool with_indicators) {
  kpe::KpFileHeader h;
  for (const kpe::Phrase& p : kpe::Catalog::get(kpe::Profile::paper).phrases()) h.phrases.push_back(p.id());
  h.available.assign(h.phrases.size(), 1);
  h.available[3] = 0;
  h.threshold = 1e-4;
  h.profile = "paper";
  h.device = "test device";
  h.engine_version = "0.0-test";
  h.skeleton = "smpl";
  h.source = "/data/in.h5";
  h.compression = compression;
  h.with_indicators = with_indicators;
  return h;
}

// KP classes as extraction gives them: mostly runs of equal values per
// column, with -1, 0 and 1 all present.
inline std::vector<int8_t> kp_classes(int64_t frames, int width, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<int8_t> kp(static_cast<size_t>(frames) * width);
  std::vector<int8_t> current(width, 0);
  for (int64_t f = 0; f < frames; ++f)
    for (int c = 0; c < width; ++c) {
      if (rng() % 16 == 0) current[c] = static_cast<int8_t>(static_cast<int>(rng() % 3) - 1);
      kp[f * width + c] = current[c];
    }
  return kp;
}

inline std::vector<float> indicator_values(int64_t frames, int width, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0f, 0.01f);
  std::vector<float> v(static_cast<size_t>(frames) * width);
  for (float& x : v) x = normal(rng);
  return v;
}

}  // namespace kpe_test
