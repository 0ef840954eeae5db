// Corpus files of every kind of bad input, each written piece by piece with
// one piece broken: the reader's error names the file and the item.
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "host/hdf5/h5.h"
#include "tests/support/test_hdf5_support.h"

namespace {

using namespace kpe_test;
using kpe::CorpusReader;

// A corpus file written piece by piece, so that each test can break one
// piece. Defaults: a valid kp17 corpus of sequences "walk" (2 frames) and
// "run" (4 frames).
struct RawCorpus {
  std::vector<hsize_t> joints_shape{6, 17, 3};
  hid_t joints_type = H5T_IEEE_F32LE;
  hid_t joints_storage = H5P_DEFAULT;  // a dataset creation property list: virtual, external
  std::vector<float> joints;  // empty: distinct finite values
  std::optional<std::vector<int64_t>> offsets = std::vector<int64_t>{0, 2, 6};
  hid_t offsets_type = H5T_STD_I32LE;
  std::optional<std::vector<std::string>> names = std::vector<std::string>{"walk", "run"};
  std::optional<std::string> skeleton = "kp17";
  std::optional<double> fps = 30.0;
  std::optional<std::string> fps_text;  // an fps attribute of the wrong type
  std::optional<std::string> units;

  void write(const std::string& path) const {
    kpe::Hdf5Lock lock;
    kpe::H5Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    hsize_t count = 1;
    for (hsize_t d : joints_shape) count *= d;
    std::vector<float> values = joints;
    if (values.empty())
      for (hsize_t i = 0; i < count; ++i) values.push_back(0.01f * static_cast<float>(i));
    const kpe::H5Handle space(H5Screate_simple(static_cast<int>(joints_shape.size()), joints_shape.data(), nullptr));
    const kpe::H5Handle dataset(H5Dcreate2(file.get(), "joints", joints_type, space.get(), H5P_DEFAULT,
                                           joints_storage, H5P_DEFAULT));
    H5Dwrite(dataset.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    if (offsets)
      kpe::write_vector_dataset(file.get(), "offsets", offsets_type, H5T_NATIVE_INT64, offsets->data(),
                                offsets->size(), path);
    if (names) kpe::write_string_dataset(file.get(), "names", *names, path);
    if (skeleton) kpe::write_string_attribute(file.get(), "skeleton", *skeleton, path);
    if (fps) kpe::write_double_attribute(file.get(), "fps", *fps, path);
    if (fps_text) kpe::write_string_attribute(file.get(), "fps", *fps_text, path);
    if (units) kpe::write_string_attribute(file.get(), "units", *units, path);
  }
};

std::string open_error(const RawCorpus& raw, const std::string& path) {
  raw.write(path);
  return error_of([&] { CorpusReader::open(path); });
}

std::string read_error(const RawCorpus& raw, const std::string& path) {
  raw.write(path);
  return error_of([&] { read_whole_corpus(path); });
}

class Hdf5CorpusBadInput : public ::testing::Test {
 protected:
  TempDir dir;
  std::string path = dir.file("bad.h5");
};

TEST_F(Hdf5CorpusBadInput, TheRawCorpusIsValidAsIs) {
  RawCorpus().write(path);
  EXPECT_EQ(read_whole_corpus(path).offsets, (std::vector<int64_t>{0, 2, 6}));
}

TEST_F(Hdf5CorpusBadInput, NanCoordinateNamesSequenceFrameAndJoint) {
  RawCorpus raw;
  raw.joints.assign(6 * 17 * 3, 0.5f);
  raw.joints[((2 + 1) * 17 + 4) * 3 + 1] = std::numeric_limits<float>::quiet_NaN();
  expect_mentions(read_error(raw, path), {path, "sequence 'run' frame 1 joint 4: non-finite coordinate"});
}

TEST_F(Hdf5CorpusBadInput, InfiniteCoordinate) {
  RawCorpus raw;
  raw.joints.assign(6 * 17 * 3, 0.5f);
  raw.joints[(0 * 17 + 16) * 3 + 2] = -std::numeric_limits<float>::infinity();
  expect_mentions(read_error(raw, path), {path, "sequence 'walk' frame 0 joint 16: non-finite coordinate"});
}

// 3e38 is finite, but squared distances of such coordinates overflow
// float32, and the CPU and Vulkan extractors then disagree.
TEST_F(Hdf5CorpusBadInput, CoordinateBeyondTenKilometres) {
  RawCorpus raw;
  raw.joints.assign(6 * 17 * 3, 0.5f);
  raw.joints[((2 + 3) * 17 + 7) * 3 + 0] = 3e38f;
  expect_mentions(read_error(raw, path),
                  {path, "sequence 'run' frame 3 joint 7: coordinate 3e+38", "beyond the 10 km"});
}

// The bound is in metres: 20,000 m in centimetres is refused, 9,000 m is not.
TEST_F(Hdf5CorpusBadInput, CoordinateBoundIsInMetresAfterUnits) {
  RawCorpus raw;
  raw.units = "cm";
  raw.joints.assign(6 * 17 * 3, 9e5f);
  EXPECT_EQ(read_whole_corpus((raw.write(path), path)).offsets, (std::vector<int64_t>{0, 2, 6}));
  raw.joints[(0 * 17 + 1) * 3 + 2] = -2e6f;
  expect_mentions(read_error(raw, path), {path, "sequence 'walk' frame 0 joint 1", "(-20000 m)", "10 km"});
}

TEST_F(Hdf5CorpusBadInput, JointsOfRankTwo) {
  RawCorpus raw;
  raw.joints_shape = {6, 51};
  expect_mentions(open_error(raw, path), {path, "'/joints'", "[frames, joints, 3]", "[6, 51]"});
}

TEST_F(Hdf5CorpusBadInput, JointsWithFourCoordinates) {
  RawCorpus raw;
  raw.joints_shape = {6, 17, 4};
  expect_mentions(open_error(raw, path), {path, "'/joints'", "[6, 17, 4]"});
}

TEST_F(Hdf5CorpusBadInput, JointCountTheSkeletonDoesNotTake) {
  RawCorpus raw;
  raw.joints_shape = {6, 22, 3};
  expect_mentions(open_error(raw, path), {path, "'/joints'", "22 joints", "skeleton 'kp17'"});
}

TEST_F(Hdf5CorpusBadInput, IntegerJoints) {
  RawCorpus raw;
  raw.joints_type = H5T_STD_I32LE;
  expect_mentions(open_error(raw, path), {path, "'/joints'", "float32 or float64", "int32"});
}

TEST_F(Hdf5CorpusBadInput, OffsetsThatDecrease) {
  RawCorpus raw;
  raw.offsets = std::vector<int64_t>{0, 4, 3, 6};
  raw.names = std::vector<std::string>{"a", "b", "c"};
  expect_mentions(open_error(raw, path), {path, "sequence 'b'", "'/offsets' decreases"});
}

// A virtual dataset whose source file is missing reads as zeros in HDF5:
// refused, whatever the source.
TEST_F(Hdf5CorpusBadInput, VirtualJoints) {
  RawCorpus raw;
  const hsize_t dims[3] = {6, 17, 3};
  const kpe::H5Handle space(H5Screate_simple(3, dims, nullptr));
  const kpe::H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_virtual(dcpl.get(), space.get(), dir.file("missing.h5").c_str(), "/joints", space.get());
  raw.joints_storage = dcpl.get();
  expect_mentions(open_error(raw, path), {path, "dataset '/joints' is a virtual dataset", "zeros"});
}

// External raw storage cut short reads as zeros past its end: refused.
TEST_F(Hdf5CorpusBadInput, ExternalJoints) {
  RawCorpus raw;
  const std::string external = dir.file("joints.raw");
  const kpe::H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_external(dcpl.get(), external.c_str(), 0, 6 * 17 * 3 * sizeof(float));
  raw.joints_storage = dcpl.get();
  raw.write(path);
  fs::resize_file(external, 100);
  expect_mentions(error_of([&] { CorpusReader::open(path); }),
                  {path, "dataset '/joints' is stored in external raw files"});
}

// Differences of these overflow int64 into a positive length: the check
// compares before subtracting.
TEST_F(Hdf5CorpusBadInput, OffsetsThatOverflowInt64) {
  RawCorpus raw;
  raw.offsets_type = H5T_STD_I64LE;
  raw.offsets = std::vector<int64_t>{0, std::numeric_limits<int64_t>::max(), -2, 6};
  raw.names = std::vector<std::string>{"a", "b", "c"};
  expect_mentions(open_error(raw, path), {path, "sequence 'a'", "entry 9223372036854775807", "6 frames"});
}

TEST_F(Hdf5CorpusBadInput, OffsetsThatDecreaseBelowZero) {
  RawCorpus raw;
  raw.offsets = std::vector<int64_t>{0, 2, -2, 6};
  raw.names = std::vector<std::string>{"a", "b", "c"};
  expect_mentions(open_error(raw, path), {path, "sequence 'b'", "'/offsets' decreases (2 then -2)"});
}

// h5py's .asstr() would fail on such a name in kpe's output.
TEST_F(Hdf5CorpusBadInput, NameThatIsNotUtf8) {
  RawCorpus raw;
  raw.names = std::vector<std::string>{"walk", "r\xffn"};
  expect_mentions(open_error(raw, path), {path, "dataset '/names' entry 1 is not valid UTF-8"});
}

TEST_F(Hdf5CorpusBadInput, OffsetsNotEndingAtTheFrameCount) {
  RawCorpus raw;
  raw.offsets = std::vector<int64_t>{0, 2, 5};
  expect_mentions(open_error(raw, path), {path, "'/offsets' ends at 5", "'/joints' has 6 frames"});
}

TEST_F(Hdf5CorpusBadInput, OffsetsNotStartingAtZero) {
  RawCorpus raw;
  raw.offsets = std::vector<int64_t>{1, 2, 6};
  expect_mentions(open_error(raw, path), {path, "'/offsets' must start at 0"});
}

TEST_F(Hdf5CorpusBadInput, SequenceOfOneFrame) {
  RawCorpus raw;
  raw.offsets = std::vector<int64_t>{0, 1, 6};
  expect_mentions(open_error(raw, path), {path, "sequence 'walk' has 1 frame"});
}

TEST_F(Hdf5CorpusBadInput, NamesNotMatchingOffsets) {
  RawCorpus raw;
  raw.names = std::vector<std::string>{"walk"};
  expect_mentions(open_error(raw, path), {path, "'/names' has 1 entries", "2 sequences"});
}

TEST_F(Hdf5CorpusBadInput, UnknownSkeleton) {
  RawCorpus raw;
  raw.skeleton = "robot";
  expect_mentions(open_error(raw, path), {path, "attribute 'skeleton'", "unknown skeleton 'robot'"});
}

TEST_F(Hdf5CorpusBadInput, MissingSkeleton) {
  RawCorpus raw;
  raw.skeleton.reset();
  expect_mentions(open_error(raw, path), {path, "missing attribute 'skeleton'"});
}

TEST_F(Hdf5CorpusBadInput, MissingFps) {
  RawCorpus raw;
  raw.fps.reset();
  expect_mentions(open_error(raw, path), {path, "missing attribute 'fps'"});
}

TEST_F(Hdf5CorpusBadInput, FpsNotPositive) {
  RawCorpus raw;
  raw.fps = 0.0;
  expect_mentions(open_error(raw, path), {path, "attribute 'fps' must be a positive number"});
}

TEST_F(Hdf5CorpusBadInput, FpsSoLowThatResamplingWouldExplode) {
  RawCorpus raw;
  raw.fps = 1e-5;
  expect_mentions(open_error(raw, path),
                  {path, "sequence 'walk': fps 1e-05 is below the lowest rate accepted, 1 fps",
                   "resampling its 2 frames to 30 fps would make 3000001"});
  raw.fps = 1.0;  // the lowest rate accepted: 30 frames of each source frame
  raw.write(path);
  EXPECT_EQ(CorpusReader::open(path).kp_lengths(), (std::vector<int64_t>{31, 91}));
}

TEST_F(Hdf5CorpusBadInput, FpsAsText) {
  RawCorpus raw;
  raw.fps.reset();
  raw.fps_text = "30";
  expect_mentions(open_error(raw, path), {path, "attribute 'fps' must be a number"});
}

TEST_F(Hdf5CorpusBadInput, MissingNames) {
  RawCorpus raw;
  raw.names.reset();
  expect_mentions(open_error(raw, path), {path, "missing dataset '/names'"});
}

TEST_F(Hdf5CorpusBadInput, MissingOffsets) {
  RawCorpus raw;
  raw.offsets.reset();
  expect_mentions(open_error(raw, path), {path, "missing dataset '/offsets'"});
}

TEST_F(Hdf5CorpusBadInput, TruncatedFile) {
  kpe::write_corpus(path, kp17_corpus({2000, 3000}), false);
  fs::resize_file(path, fs::file_size(path) / 2);
  expect_mentions(error_of([&] { CorpusReader::open(path); }), {path, "truncated"});
}

TEST_F(Hdf5CorpusBadInput, NotAnHdf5File) {
  write_text_file(path, "name,x,y,z\nwalk,1,2,3\n");
  expect_mentions(error_of([&] { CorpusReader::open(path); }), {path, "not an HDF5 file"});
}

TEST_F(Hdf5CorpusBadInput, NonexistentPath) {
  expect_mentions(error_of([&] { CorpusReader::open(dir.file("none.h5")); }),
                  {dir.file("none.h5"), "no such file"});
}

TEST_F(Hdf5CorpusBadInput, ReadOutsideTheCorpus) {
  RawCorpus().write(path);
  const CorpusReader reader = CorpusReader::open(path);
  expect_mentions(error_of([&] { reader.read(1, 2, test_pool()); }), {path, "outside the corpus"});
}

}  // namespace
