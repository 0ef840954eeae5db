// Corpus files: round trips through write_corpus and CorpusReader and the
// conforming to KP form (resampling, axes, units, skeleton joints); every
// kind of bad input: test_hdf5_corpus_bad_input.cpp.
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
  EXPECT_EQ(read_whole_corpus(dir.file("c.h5")).joints, data.joints);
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
  const MotionBatch b = read_whole_corpus(dir.file("c.h5"));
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
  const MotionBatch b = read_whole_corpus(dir.file("c.h5"));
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
  EXPECT_FLOAT_EQ(read_whole_corpus(dir.file("c.h5")).joints[5], 1.5f);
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
  const MotionBatch b = read_whole_corpus(dir.file("c.h5"));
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

}  // namespace
