// Corpus files: round trips through write_corpus and CorpusReader, the
// conforming to KP form (resampling, axes, units, skeleton joints), and
// every kind of bad input, each error naming the file and the item.
#include <cmath>
#include <cstring>
#include <limits>

#include "host/hdf5/h5.h"
#include "tests/support/test_hdf5_support.h"

namespace {

using namespace kpe_test;
using kpe::CorpusData;
using kpe::CorpusReader;
using kpe::MotionBatch;

MotionBatch read_all(const std::string& path) {
  const CorpusReader reader = CorpusReader::open(path);
  return reader.read(0, reader.sequences(), test_pool());
}

// A one-sequence kp17 corpus where coordinate c of joint j moves linearly:
// x(t) = slope(j, c) * t for source frame t.
CorpusData linear_motion(int64_t frames, double fps) {
  CorpusData data = kp17_corpus({frames});
  data.fps = fps;
  for (int64_t t = 0; t < frames; ++t)
    for (int j = 0; j < kpe::kNumJoints; ++j)
      for (int c = 0; c < 3; ++c)
        data.joints[(t * kpe::kNumJoints + j) * 3 + c] = static_cast<float>(t) * (1.0f + j + 0.1f * c);
  return data;
}

// Batches of plan_split_batches, read on their own, hold exactly the KP
// frames of the whole read (resampled at each sequence's own rate), with
// the neighbouring frame as halo where a sequence is split.
TEST(Hdf5Corpus, SplitBatchesReadTheFramesOfTheWholeRead) {
  TempDir dir;
  CorpusData data = kp17_corpus({40, 7, 90, 2, 61});
  data.sequence_fps = {30.0, 20.0, 60.0, 29.97, 12.5};
  const std::string path = dir.file("c.h5");
  kpe::write_corpus(path, data, false, 1);
  const CorpusReader reader = CorpusReader::open(path);
  const MotionBatch whole = reader.read(0, reader.sequences(), test_pool());
  constexpr int kWidth = kpe::kNumJoints * 3;
  for (int64_t budget : {1, 2, 5, 33, 1000}) {
    SCOPED_TRACE("budget " + std::to_string(budget));
    MotionBatch batch;
    for (const kpe::SequenceRange& range : kpe::plan_split_batches(reader.kp_lengths(), budget)) {
      reader.read_into(range, batch, test_pool());
      ASSERT_EQ(batch.frames(), range.frames + range.halo_before() + range.halo_after());
      ASSERT_EQ(batch.names.front(), data.names[range.first]);
      const int64_t first = whole.offsets[range.first] + range.begin - range.halo_before();
      ASSERT_EQ(0, std::memcmp(batch.joints.data(), whole.joints.data() + first * kWidth,
                               batch.joints.size() * sizeof(float)))
          << "sequences " << range.first << "+" << range.count << " from frame " << range.begin;
    }
  }
}

TEST(Hdf5Corpus, NonFiniteCoordinateIsFoundInASplitBatch) {
  TempDir dir;
  CorpusData data = kp17_corpus({50});
  data.fps = 90.0;  // KP frames interpolate source frames 3k and 3k + 1: 3k + 2 are checked all the same
  data.joints[(38 * kpe::kNumJoints + 3) * 3] = std::numeric_limits<float>::quiet_NaN();
  const std::string path = dir.file("c.h5");
  kpe::write_corpus(path, data, false);
  const CorpusReader reader = CorpusReader::open(path);
  MotionBatch batch;
  const std::string message = error_of([&] {
    for (const kpe::SequenceRange& range : kpe::plan_split_batches(reader.kp_lengths(), 4))
      reader.read_into(range, batch, test_pool());
  });
  expect_mentions(message, {path, "sequence 'sequence 0' frame 38 joint 3: non-finite coordinate"});
}

TEST(Hdf5Corpus, RoundTripKeepsValuesNamesTextsAndOffsets) {
  TempDir dir;
  CorpusData data = kp17_corpus({2, 5, 7});
  data.names = {"walk", "séquence ü", "jump"};
  data.texts = {"a person walks", "", "a person jumps high"};
  kpe::write_corpus(dir.file("c.h5"), data, false);

  const CorpusReader reader = CorpusReader::open(dir.file("c.h5"));
  EXPECT_EQ(reader.skeleton().name, "kp17");
  EXPECT_EQ(reader.sequences(), 3);
  EXPECT_EQ(reader.source_frames(), 14);
  EXPECT_EQ(reader.source_offsets(), data.offsets);
  EXPECT_EQ(reader.names(), data.names);
  EXPECT_EQ(reader.texts(), data.texts);
  EXPECT_EQ(reader.kp_frames(0, 3), 14);

  const MotionBatch all = reader.read(0, 3, test_pool());
  EXPECT_EQ(all.joints, data.joints);
  EXPECT_EQ(all.offsets, data.offsets);
  EXPECT_EQ(all.names, data.names);
  EXPECT_EQ(all.texts, data.texts);

  const MotionBatch tail = reader.read(1, 2, test_pool());
  EXPECT_EQ(tail.offsets, (std::vector<int64_t>{0, 5, 12}));
  EXPECT_EQ(tail.names, (std::vector<std::string>{"séquence ü", "jump"}));
  EXPECT_EQ(tail.texts, (std::vector<std::string>{"", "a person jumps high"}));
  EXPECT_EQ(tail.joints, std::vector<float>(data.joints.begin() + 2 * 51, data.joints.end()));
  EXPECT_EQ(reader.read(1, 0, test_pool()).sequences(), 0);
}

TEST(Hdf5Corpus, CompressedJointsReadTheSame) {
  TempDir dir;
  const CorpusData data = kp17_corpus({3, 4000, 300});
  kpe::write_corpus(dir.file("c.h5"), data, false, 1);
  EXPECT_EQ(read_all(dir.file("c.h5")).joints, data.joints);
}

TEST(Hdf5Corpus, Resamples60FpsToEveryOtherFrame) {
  TempDir dir;
  kpe::write_corpus(dir.file("c.h5"), linear_motion(9, 60.0), false);
  const CorpusReader reader = CorpusReader::open(dir.file("c.h5"));
  EXPECT_EQ(reader.kp_frames(0, 1), 5);  // times 0, 1/30, .., 4/30 = source frames 0, 2, .., 8
  const MotionBatch b = reader.read(0, 1, test_pool());
  ASSERT_EQ(b.offsets, (std::vector<int64_t>{0, 5}));
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < kpe::kNumJoints; ++j)
      for (int c = 0; c < 3; ++c)
        EXPECT_FLOAT_EQ(b.joints[(k * kpe::kNumJoints + j) * 3 + c], 2.0f * k * (1.0f + j + 0.1f * c));
}

TEST(Hdf5Corpus, Resamples20FpsByLinearInterpolation) {
  TempDir dir;
  kpe::write_corpus(dir.file("c.h5"), linear_motion(7, 20.0), false);
  const MotionBatch b = read_all(dir.file("c.h5"));
  // 7 frames at 20 fps span 0.3 s: 30 fps frames at k/30 for k = 0..9, which
  // fall on source position 2k/3; linear motion interpolates exactly.
  ASSERT_EQ(b.offsets, (std::vector<int64_t>{0, 10}));
  for (int k = 0; k < 10; ++k) {
    const float t = 2.0f * k / 3.0f;
    EXPECT_NEAR(b.joints[(k * kpe::kNumJoints + 0) * 3 + 0], t * 1.0f, 1e-5);
    EXPECT_NEAR(b.joints[(k * kpe::kNumJoints + 16) * 3 + 2], t * 17.2f, 1e-4);
  }
}

TEST(Hdf5Corpus, YUpBecomesZUp) {
  TempDir dir;
  CorpusData data = kp17_corpus({2});
  data.up_axis = "y";
  data.joints[0] = 1.0f, data.joints[1] = 2.0f, data.joints[2] = 3.0f;
  kpe::write_corpus(dir.file("c.h5"), data, false);
  const MotionBatch b = read_all(dir.file("c.h5"));
  EXPECT_EQ(b.joints[0], 1.0f);
  EXPECT_EQ(b.joints[1], -3.0f);
  EXPECT_EQ(b.joints[2], 2.0f);
}

// Conformance runs in parallel over sequences and, at 30 fps, over pieces of
// long ones: the result is the serial conformance of each sequence.
TEST(Hdf5Corpus, ParallelConformanceEqualsSerial) {
  TempDir dir;
  for (double fps : {30.0, 50.0}) {
    CorpusData data = kp17_corpus({5, 9000, 40, 4097, 3, 12000, 300});
    data.fps = fps;
    data.up_axis = "y";
    data.units = "cm";
    const std::string path = dir.file("c" + std::to_string(static_cast<int>(fps)) + ".h5");
    kpe::write_corpus(path, data, false);
    const kpe::SourceFormat format{fps, kpe::UpAxis::y, 0.01};
    std::vector<float> serial;
    for (size_t n = 0; n + 1 < data.offsets.size(); ++n) {
      const std::vector<float> one = kpe::conform_sequence(
          kpe::skeleton_by_name("kp17"), data.joints.data() + data.offsets[n] * kpe::kNumJoints * 3,
          data.offsets[n + 1] - data.offsets[n], kpe::kNumJoints, format);
      serial.insert(serial.end(), one.begin(), one.end());
    }
    const CorpusReader reader = CorpusReader::open(path);
    for (int threads : {1, 3}) {
      kpe::ThreadPool pool(threads);
      EXPECT_EQ(reader.read(0, reader.sequences(), pool).joints, serial) << fps << " fps, " << threads << " threads";
      // A batch that starts inside the corpus.
      EXPECT_EQ(reader.read(2, 4, pool).joints,
                std::vector<float>(serial.begin() + reader.kp_frames(0, 2) * kpe::kNumJoints * 3,
                                   serial.end() - reader.kp_frames(6, 1) * kpe::kNumJoints * 3));
    }
  }
}

TEST(Hdf5Corpus, FirstBadSequenceOfAParallelBatchIsNamed) {
  // Sequences 20 and 33 of 40 are bad, after a long sequence 5 split into
  // pieces: whichever a thread meets first, the error names 20.
  TempDir dir;
  std::vector<int64_t> lengths(40, 50);
  lengths[5] = 10000;
  CorpusData data = kp17_corpus(lengths);
  auto poison = [&](int n, int64_t frame, int joint) {
    data.joints[((data.offsets[n] + frame) * kpe::kNumJoints + joint) * 3 + 1] =
        std::numeric_limits<float>::quiet_NaN();
  };
  poison(20, 7, 3);
  poison(33, 0, 0);
  const std::string path = dir.file("c.h5");
  kpe::write_corpus(path, data, false);
  const CorpusReader reader = CorpusReader::open(path);
  for (int threads : {1, 2, 3})
    for (int repeat = 0; repeat < 5; ++repeat) {
      kpe::ThreadPool pool(threads);
      expect_mentions(error_of([&] { reader.read(0, reader.sequences(), pool); }),
                      {path + ": sequence 'sequence 20' frame 7 joint 3: non-finite coordinate"});
    }
  // Within one long sequence the first bad frame is named too.
  data = kp17_corpus(lengths);
  poison(5, 9000, 2);
  poison(5, 4200, 9);
  kpe::write_corpus(path, data, true);
  const CorpusReader again = CorpusReader::open(path);
  kpe::ThreadPool pool(3);
  expect_mentions(error_of([&] { again.read(0, again.sequences(), pool); }),
                  {path + ": sequence 'sequence 5' frame 4200 joint 9: non-finite coordinate"});
}

TEST(Hdf5Corpus, CentimetresBecomeMetres) {
  TempDir dir;
  CorpusData data = kp17_corpus({2});
  data.units = "cm";
  data.joints[5] = 150.0f;
  kpe::write_corpus(dir.file("c.h5"), data, false);
  EXPECT_FLOAT_EQ(read_all(dir.file("c.h5")).joints[5], 1.5f);
}

TEST(Hdf5Corpus, SmplJointsAreGatheredIntoKpOrder) {
  TempDir dir;
  CorpusData data;
  data.skeleton = "smpl";
  data.num_joints = 24;
  data.offsets = {0, 2};
  data.names = {"one"};
  data.joints.assign(2 * 24 * 3, 0.0f);
  for (int j = 0; j < 24; ++j) data.joints[j * 3] = static_cast<float>(j);  // x = source index
  kpe::write_corpus(dir.file("c.h5"), data, false);
  const MotionBatch b = read_all(dir.file("c.h5"));
  EXPECT_EQ(b.joints[kpe::index(kpe::Joint::head) * 3], 15.0f);
  EXPECT_EQ(b.joints[kpe::index(kpe::Joint::left_wrist) * 3], 20.0f);
  EXPECT_EQ(b.joints[kpe::index(kpe::Joint::left_eye) * 3], 0.0f);  // absent in smpl
}

TEST(Hdf5Corpus, WriteRefusesAnExistingOutputUnlessForced) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  write_text_file(path, "keep me");
  const std::string message = error_of([&] { kpe::write_corpus(path, kp17_corpus({2}), false); });
  expect_mentions(message, {path, "output exists (use --force to overwrite)"});
  EXPECT_EQ(read_file_bytes(path), "keep me");
  kpe::write_corpus(path, kp17_corpus({2}), true);
  EXPECT_EQ(CorpusReader::open(path).sequences(), 1);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"c.h5"});
}

TEST(Hdf5Corpus, WriteChecksTheDataFirst) {
  TempDir dir;
  CorpusData data = kp17_corpus({2, 1});
  expect_mentions(error_of([&] { kpe::write_corpus(dir.file("c.h5"), data, false); }),
                  {dir.file("c.h5"), "sequence 'sequence 1'", "1 frame"});
  EXPECT_TRUE(dir.entries().empty());
}

// ---------------------------------------------------------------- bad input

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
  return error_of([&] { read_all(path); });
}

class Hdf5CorpusBadInput : public ::testing::Test {
 protected:
  TempDir dir;
  std::string path = dir.file("bad.h5");
};

TEST_F(Hdf5CorpusBadInput, TheRawCorpusIsValidAsIs) {
  RawCorpus().write(path);
  EXPECT_EQ(read_all(path).offsets, (std::vector<int64_t>{0, 2, 6}));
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
  EXPECT_EQ(read_all((raw.write(path), path)).offsets, (std::vector<int64_t>{0, 2, 6}));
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
