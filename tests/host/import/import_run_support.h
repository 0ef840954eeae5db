// What the import tests share: the corpus as `kpe import` wrote it, read
// back raw, and the request of a test import.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "host/hdf5/corpus_file.h"
#include "host/hdf5/corpus_writer.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "host/import/import_run.h"
#include "tests/host/import/import_fixtures.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe::import_run_test {

namespace fs = std::filesystem;
using kpe_test::npy_bytes;
using kpe_test::TempDir;
using kpe_test::write_file;

// The corpus as written: raw /joints and the import's own datasets.
struct Written {
  std::vector<std::string> names, texts;
  std::vector<double> fps;
  std::vector<int64_t> offsets;
  std::string skeleton;
  int num_joints = 0;
  std::vector<float> joints;
  std::vector<std::string> error_names, error_reasons, notes, texts_all;

  const float* at(int64_t sequence, int64_t frame, int joint) const {
    return joints.data() + ((offsets[sequence] + frame) * num_joints + joint) * 3;
  }
};

inline std::vector<std::string> optional_strings(hid_t file, const std::string& name, const std::string& path) {
  return has_link(file, name.substr(0, name.find('/'))) ? read_string_dataset(file, name, path, nullptr)
                                                         : std::vector<std::string>{};
}

inline Written read_written(const std::string& path) {
  const CorpusReader reader = CorpusReader::open(path);
  Written w;
  w.names = reader.names();
  w.texts = reader.texts();
  w.fps = reader.sequence_fps();
  w.offsets = reader.source_offsets();
  w.skeleton = reader.skeleton().name;
  w.num_joints = reader.num_joints();
  EXPECT_EQ(reader.format().up, UpAxis::z);
  EXPECT_EQ(reader.format().metres_per_unit, 1.0);
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path).file;
  w.joints.resize(static_cast<size_t>(reader.source_frames()) * w.num_joints * 3);
  const H5Handle joints(H5Dopen2(file.get(), "joints", H5P_DEFAULT));
  EXPECT_GE(H5Dread(joints.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, w.joints.data()), 0);
  w.error_names = optional_strings(file.get(), kImportErrorNames, path);
  w.error_reasons = optional_strings(file.get(), kImportErrorReasons, path);
  w.notes = optional_strings(file.get(), kImportNotes, path);
  w.texts_all = optional_strings(file.get(), kTextsAll, path);
  return w;
}

// Without the plausibility checks (--no-sanity): the files here are ramps
// of distinct values and hand-made poses that check conversion, not bodies.
// The checks are tested on bodies (test_import_plausibility.cpp) and on the
// real recordings.
inline ImportRequest request_for(std::vector<std::string> sources, const std::string& output) {
  ImportRequest r;
  r.sources = std::move(sources);
  r.output = output;
  r.quiet = true;
  r.threads = 2;
  r.check_plausibility = false;
  return r;
}

// [T, J, 3] values v(t, j, c) = t / 100 + j / 10 + c, distinct everywhere.
inline std::vector<float> ramp(int64_t frames, int joints, float shift = 0) {
  std::vector<float> v;
  for (int64_t t = 0; t < frames; ++t)
    for (int j = 0; j < joints; ++j)
      for (int c = 0; c < 3; ++c) v.push_back(shift + 0.01f * t + 0.1f * j + c);
  return v;
}

inline void expect_point(const float* got, std::array<double, 3> want, double tol = 1e-5) {
  EXPECT_NEAR(got[0], want[0], tol);
  EXPECT_NEAR(got[1], want[1], tol);
  EXPECT_NEAR(got[2], want[2], tol);
}

inline constexpr const char* kBvhUpNote = "BVH files taken as y up (--up-axis sets it)";
inline constexpr const char* kHumanml3dArraysNote =
    "arrays of 22 joints taken as skeleton humanml3d (--skeleton sets it), 20 fps, y up, metres (--fps, "
    "--up-axis, --units set them)";

// A y-up point in `scale` units to metres, z up: (x, y, z) -> (x, -z, y).
inline std::array<double, 3> z_up(const std::vector<double>& p, double scale = 1.0) {
  return {p[0] * scale, -p[2] * scale, p[1] * scale};
}

}  // namespace kpe::import_run_test
