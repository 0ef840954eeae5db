// CorpusWriter: corpora streamed one sequence at a time in bounded memory,
// read back by CorpusReader (and h5py) with the same values, names, texts
// and per-sequence frame rates; each sequence conformed from its own rate;
// no file unless committed; bad sequences refused with one-line messages.
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "engine/base/shown_text.h"
#include "host/hdf5/corpus_writer.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "tests/support/test_hdf5_support.h"

namespace {

using namespace kpe_test;
using kpe::CorpusHeader;
using kpe::CorpusLayout;
using kpe::CorpusReader;
using kpe::CorpusWriter;
using kpe::MotionBatch;

constexpr int kJ = kpe::kNumJoints;
const CorpusHeader kKp17{"kp17", kJ, 30.0, "z", "m"};

// Frames of joints whose coordinates are distinct per sequence `seed`.
std::vector<float> sequence_values(int64_t frames, int seed) {
  std::vector<float> v(static_cast<size_t>(frames) * kJ * 3);
  for (size_t i = 0; i < v.size(); ++i) v[i] = 0.5f * static_cast<float>(seed) + 0.001f * static_cast<float>(i);
  return v;
}

// The whole /joints dataset, read with HDF5 itself.
std::vector<float> stored_joints(const std::string& path) {
  kpe::Hdf5Lock lock;
  const kpe::H5Handle file = kpe::open_hdf5_file(path).file;
  const kpe::H5Handle joints(H5Dopen2(file.get(), "joints", H5P_DEFAULT));
  const std::vector<hsize_t> shape = kpe::dataset_shape(joints.get());
  std::vector<float> out(shape[0] * shape[1] * shape[2]);
  if (!out.empty()) H5Dread(joints.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  return out;
}

struct JointsLayout {
  H5D_layout_t layout;
  std::vector<hsize_t> chunk;
  std::vector<std::string> filters;
};

JointsLayout joints_layout(const std::string& path) {
  kpe::Hdf5Lock lock;
  const kpe::H5Handle file = kpe::open_hdf5_file(path).file;
  const kpe::H5Handle joints(H5Dopen2(file.get(), "joints", H5P_DEFAULT));
  const kpe::H5Handle dcpl(H5Dget_create_plist(joints.get()));
  JointsLayout out{H5Pget_layout(dcpl.get()), {}, {}};
  if (out.layout == H5D_CHUNKED) {
    out.chunk.resize(3);
    H5Pget_chunk(dcpl.get(), 3, out.chunk.data());
    out.filters = kpe::dataset_filters(joints.get());
  }
  return out;
}

// Adds (or replaces nothing: the corpus must lack it) a /fps dataset of
// `type` holding `values`, as an importer or h5py script would.
void add_fps_dataset(const std::string& path, const std::vector<double>& values, hid_t type = H5T_IEEE_F64LE) {
  kpe::Hdf5Lock lock;
  const kpe::H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  ASSERT_TRUE(file.valid());
  kpe::write_vector_dataset(file.get(), "fps", type, H5T_NATIVE_DOUBLE, values.data(), values.size(), path);
}

TEST(CorpusWriter, HundredsOfSequencesAtTheirOwnRatesRoundTrip) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  const double rates[] = {20, 24, 25, 30, 50, 59.94, 60, 120};
  std::vector<std::vector<float>> sequences;
  std::vector<std::optional<double>> fps;
  std::vector<std::string> names, texts;
  {
    CorpusWriter writer(path, kKp17, false, {.chunk_frames = 64});
    for (int n = 0; n < 300; ++n) {
      const int64_t frames = 8 + (n * 37) % 150;
      sequences.push_back(sequence_values(frames, n));
      fps.push_back(n % 9 == 0 ? std::nullopt : std::optional(rates[n % 8]));
      names.push_back("clip " + std::to_string(n));
      texts.push_back(n % 5 == 0 ? "" : "a person does thing " + std::to_string(n));
      writer.append(names.back(), sequences.back(), fps.back(),
                    n % 5 == 0 ? std::nullopt : std::optional(texts.back()));
      ASSERT_LE(writer.buffered_frames(), writer.chunk_frames());
    }
    EXPECT_EQ(writer.sequences(), 300);
    EXPECT_EQ(dir.entries().size(), 1u);  // the temporary file only
    EXPECT_FALSE(std::filesystem::exists(path));
    writer.commit();
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"c.h5"});

  const CorpusReader reader = CorpusReader::open(path);
  ASSERT_EQ(reader.sequences(), 300);
  EXPECT_EQ(reader.names(), names);
  EXPECT_EQ(reader.texts(), texts);
  EXPECT_EQ(reader.format().fps, 30.0);
  std::vector<float> all;
  std::vector<int64_t> offsets{0};
  int64_t kp_total = 0;
  for (int n = 0; n < 300; ++n) {
    const double rate = fps[n].value_or(30.0);
    const int64_t frames = static_cast<int64_t>(sequences[n].size() / (kJ * 3));
    EXPECT_EQ(reader.sequence_fps()[n], rate);
    EXPECT_EQ(reader.sequence_format(n).fps, rate);
    // frames at k/30 s up to the last source frame's time (T-1)/rate
    const int64_t expected = static_cast<int64_t>(std::floor((frames - 1) * 30.0 / rate + 1e-6)) + 1;
    EXPECT_EQ(reader.kp_lengths()[n], expected) << n;
    kp_total += expected;
    all.insert(all.end(), sequences[n].begin(), sequences[n].end());
    offsets.push_back(offsets.back() + frames);
  }
  EXPECT_EQ(reader.max_fps(), 120.0);
  EXPECT_EQ(reader.source_offsets(), offsets);
  EXPECT_EQ(reader.kp_frames(0, 300), kp_total);
  EXPECT_EQ(stored_joints(path), all);
  const MotionBatch batch = reader.read(0, 300, kpe_test::test_pool());
  EXPECT_EQ(batch.frames(), kp_total);
  EXPECT_EQ(batch.offsets.back(), kp_total);
  // A later batch alone gives the same frames as the whole read.
  const MotionBatch tail = reader.read(250, 50, kpe_test::test_pool());
  const int64_t tail_start = batch.offsets[250];
  EXPECT_EQ(tail.joints, std::vector<float>(batch.joints.begin() + tail_start * kJ * 3, batch.joints.end()));
  EXPECT_EQ(tail.frames(), reader.kp_frames(250, 50));
}

// x(t) = slope(j, c) * t at source frame t: resampled to k/30 s, KP frame k
// holds slope * k * rate / 30 (linear interpolation of a linear function).
TEST(CorpusWriter, EachSequenceIsResampledFromItsOwnRate) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  const auto linear = [](int64_t frames) {
    std::vector<float> v(static_cast<size_t>(frames) * kJ * 3);
    for (int64_t t = 0; t < frames; ++t)
      for (int j = 0; j < kJ; ++j)
        for (int c = 0; c < 3; ++c) v[(t * kJ + j) * 3 + c] = static_cast<float>(t) * (1.0f + j + 0.1f * c);
    return v;
  };
  {
    CorpusWriter writer(path, kKp17, false);
    writer.append("sixty", linear(9), 60.0);   // KP frames at source 0, 2, 4, 6, 8
    writer.append("twenty", linear(7), 20.0);  // KP frames at source 0, 2/3, .., 6: 10 frames
    writer.append("root", linear(4));          // the root 30 fps: as stored
    writer.commit();
  }
  const CorpusReader reader = CorpusReader::open(path);
  EXPECT_EQ(reader.kp_lengths(), (std::vector<int64_t>{5, 10, 4}));
  EXPECT_EQ(reader.kp_frames(1, 2), 14);
  const MotionBatch b = reader.read(0, 3, kpe_test::test_pool());
  ASSERT_EQ(b.offsets, (std::vector<int64_t>{0, 5, 15, 19}));
  const double hand_times[3][10] = {{0, 2, 4, 6, 8},
                                    {0, 2 / 3.0, 4 / 3.0, 2, 8 / 3.0, 10 / 3.0, 4, 14 / 3.0, 16 / 3.0, 6},
                                    {0, 1, 2, 3}};
  for (int n = 0; n < 3; ++n)
    for (int64_t k = 0; k < b.offsets[n + 1] - b.offsets[n]; ++k)
      for (int j = 0; j < kJ; ++j)
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(b.joints[((b.offsets[n] + k) * kJ + j) * 3 + c], hand_times[n][k] * (1.0 + j + 0.1 * c), 1e-4)
              << "sequence " << n << " frame " << k;
  MotionBatch one;
  reader.read_into(1, 1, one, kpe_test::test_pool());
  EXPECT_EQ(one.joints, std::vector<float>(b.joints.begin() + 5 * kJ * 3, b.joints.begin() + 15 * kJ * 3));
}

TEST(CorpusWriter, BufferedFramesNeverExceedTheChunk) {
  TempDir dir;
  CorpusWriter writer(dir.file("c.h5"), kKp17, false, {.chunk_frames = 10});
  for (int64_t frames : {3, 9, 10, 25, 2, 41}) {
    writer.append("s" + std::to_string(frames), sequence_values(frames, 1));
    EXPECT_LE(writer.buffered_frames(), 10);
  }
  EXPECT_EQ(writer.frames(), 90);
  EXPECT_EQ(writer.buffered_frames(), 0);  // 90 frames: 9 whole chunks written
  writer.commit();
  const JointsLayout layout = joints_layout(dir.file("c.h5"));
  EXPECT_EQ(layout.layout, H5D_CHUNKED);
  EXPECT_EQ(layout.chunk, (std::vector<hsize_t>{10, kJ, 3}));
  EXPECT_TRUE(layout.filters.empty());
}

TEST(CorpusWriter, GzipChunksAndAKnownTotalGiveTheWholeCorpusLayouts) {
  TempDir dir;
  const std::vector<float> values = sequence_values(30, 2);
  {
    CorpusWriter gz(dir.file("gz.h5"), kKp17, false, {.chunk_frames = 16, .gzip_level = 4});
    gz.append("a", values);
    gz.commit();
  }
  EXPECT_EQ(joints_layout(dir.file("gz.h5")).filters, std::vector<std::string>{"deflate"});
  EXPECT_EQ(stored_joints(dir.file("gz.h5")), values);
  {
    CorpusWriter fixed(dir.file("fixed.h5"), kKp17, false, {.chunk_frames = 16, .total_frames = 30});
    fixed.append("a", values);
    fixed.commit();
  }
  EXPECT_EQ(joints_layout(dir.file("fixed.h5")).layout, H5D_CONTIGUOUS);
  EXPECT_EQ(stored_joints(dir.file("fixed.h5")), values);
  // write_corpus: contiguous, or chunks of 4,096 frames with gzip.
  kpe::write_corpus(dir.file("whole.h5"), kp17_corpus({5000, 30}), false);
  EXPECT_EQ(joints_layout(dir.file("whole.h5")).layout, H5D_CONTIGUOUS);
  kpe::write_corpus(dir.file("whole-gz.h5"), kp17_corpus({5000, 30}), false, 1);
  EXPECT_EQ(joints_layout(dir.file("whole-gz.h5")).chunk, (std::vector<hsize_t>{4096, kJ, 3}));
}

TEST(CorpusWriter, AKnownTotalMustBeMet) {
  TempDir dir;
  CorpusWriter writer(dir.file("c.h5"), kKp17, false, {.total_frames = 5});
  expect_mentions(error_of([&] { writer.append("long", sequence_values(6, 0)); }),
                  {dir.file("c.h5"), "sequence 'long'", "5 frames"});
  writer.append("short", sequence_values(3, 0));
  expect_mentions(error_of([&] { writer.commit(); }), {dir.file("c.h5"), "3 frames appended", "5"});
}

TEST(CorpusWriter, AWriterNotCommittedLeavesNothing) {
  TempDir dir;
  {
    CorpusWriter writer(dir.file("c.h5"), kKp17, false, {.chunk_frames = 4});
    writer.append("a", sequence_values(20, 0));
    EXPECT_EQ(dir.entries().size(), 1u);
  }
  EXPECT_TRUE(dir.entries().empty());
  // Nor does write_corpus when a sequence is refused half-way through.
  kpe::CorpusData data = kp17_corpus({4, 5});
  data.sequence_fps = {30, -1};
  expect_mentions(error_of([&] { kpe::write_corpus(dir.file("c.h5"), data, false); }),
                  {dir.file("c.h5"), "'/fps'", "sequence 'sequence 1'", "-1"});
  EXPECT_TRUE(dir.entries().empty());
}

TEST(CorpusWriter, AnExistingOutputIsKeptUnlessForced) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  write_text_file(path, "keep me");
  EXPECT_THROW(CorpusWriter(path, kKp17, false), kpe::OutputError);
  expect_mentions(error_of([&] { CorpusWriter(path, kKp17, false); }),
                  {path, "output exists (use --force to overwrite)"});
  {
    CorpusWriter writer(path, kKp17, true);
    writer.append("a", sequence_values(2, 0));
    EXPECT_EQ(read_file_bytes(path), "keep me");  // replaced only on commit
    writer.commit();
  }
  EXPECT_EQ(CorpusReader::open(path).names(), std::vector<std::string>{"a"});
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"c.h5"});
}

TEST(CorpusWriter, BadSequencesAreRefusedAndTheRestIsWritten) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  CorpusWriter writer(path, kKp17, false);
  const auto refused = [&](const std::string& name, const std::vector<float>& joints, std::optional<double> fps,
                           std::initializer_list<std::string> mentions) {
    try {
      writer.append(name, joints, fps);
      ADD_FAILURE() << name << " was not refused";
    } catch (const kpe::InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      expect_mentions(message, {path, "sequence " + kpe::shown_text(name)});
      expect_mentions(message, mentions);
    }
  };
  refused("one", sequence_values(1, 0), std::nullopt, {"1 frame (at least 2 needed)"});
  std::vector<float> nan = sequence_values(4, 0);
  nan[(2 * kJ + 5) * 3 + 1] = std::numeric_limits<float>::quiet_NaN();
  refused("nan", nan, std::nullopt, {"frame 2 joint 5: non-finite coordinate"});
  std::vector<float> inf = sequence_values(3, 0);
  inf.back() = std::numeric_limits<float>::infinity();
  refused("inf", inf, std::nullopt, {"frame 2 joint 16: non-finite coordinate"});
  std::vector<float> huge = sequence_values(3, 0);
  huge[(1 * kJ + 2) * 3] = 3e38f;
  refused("huge", huge, std::nullopt, {"frame 1 joint 2: coordinate 3e+38 (3e+38 m) is beyond the 10 km"});
  refused("r\xffn", sequence_values(3, 0), std::nullopt, {R"(sequence 'r\xffn': the name is not valid UTF-8)"});
  refused("ragged", std::vector<float>(2 * kJ * 3 + 4, 0.0f), std::nullopt, {"not a whole number of frames of 17 x 3"});
  refused("zero", sequence_values(4, 0), 0.0, {"'/fps'", "positive number"});
  refused("notanumber", sequence_values(4, 0), std::nan(""), {"'/fps'", "positive number"});
  refused("fast", sequence_values(2, 0), 60.0, {"1 frame(s) at 30 fps"});
  writer.append("good", sequence_values(3, 0));
  writer.commit();
  EXPECT_EQ(CorpusReader::open(path).names(), std::vector<std::string>{"good"});
  EXPECT_THROW(writer.append("late", sequence_values(3, 0)), kpe::Error);
  EXPECT_THROW(writer.commit(), kpe::Error);
}

// HDF5 stores names and texts as NUL-terminated strings: a NUL byte would
// cut one silently ("a\0b" and "a\0c" would both be "a"), and a text that
// is not UTF-8 would make every reader refuse the corpus. Both are refused
// for whatever writes a corpus (import, decode --to-corpus, write_corpus).
TEST(CorpusWriter, NamesAndTextsThatHdf5CannotHoldAreRefused) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  CorpusWriter writer(path, kKp17, false);
  const auto refused = [&](const std::string& name, std::optional<std::string> text, const std::string& problem) {
    expect_mentions(error_of([&] { writer.append(name, sequence_values(3, 0), std::nullopt, text); }),
                    {path, "sequence " + kpe::shown_text(name) + ": " + problem});
  };
  refused(std::string("a\0b", 3), std::nullopt, "the name holds a NUL byte (at byte 1)");
  refused("a", std::string("walks\0", 6), "the text holds a NUL byte (at byte 5)");
  refused("a", "caf\xe9", "the text is not valid UTF-8");
  writer.append("a", sequence_values(3, 0), std::nullopt, "walks");
  writer.commit();
  EXPECT_EQ(CorpusReader::open(path).names(), std::vector<std::string>{"a"});
}

TEST(CorpusWriter, TheHeaderIsCheckedFirst) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  CorpusHeader header = kKp17;
  header.skeleton = "robot";
  expect_mentions(error_of([&] { CorpusWriter(path, header, false); }), {path, "robot"});
  header = kKp17;
  header.num_joints = 22;
  expect_mentions(error_of([&] { CorpusWriter(path, header, false); }), {path, "22 joints", "kp17"});
  header = kKp17;
  header.fps = -5;
  EXPECT_THROW(CorpusWriter(path, header, false), kpe::InputError);
  header = kKp17;
  header.units = "furlongs";
  expect_mentions(error_of([&] { CorpusWriter(path, header, false); }), {path, "units", "furlongs"});
  EXPECT_TRUE(dir.entries().empty());
}

// ------------------------------------------------------ /fps read checks

TEST(CorpusFps, AnIntegerFpsDatasetIsRead) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  kpe::write_corpus(path, kp17_corpus({9, 9}), false);
  add_fps_dataset(path, {60, 30}, H5T_STD_I32LE);
  const CorpusReader reader = CorpusReader::open(path);
  EXPECT_EQ(reader.sequence_fps(), (std::vector<double>{60, 30}));
  EXPECT_EQ(reader.kp_lengths(), (std::vector<int64_t>{5, 9}));
  EXPECT_EQ(reader.max_fps(), 60);
}

TEST(CorpusFps, WrongCountIsRefused) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  kpe::write_corpus(path, kp17_corpus({4, 4}), false);
  add_fps_dataset(path, {30});
  expect_mentions(error_of([&] { CorpusReader::open(path); }), {path, "'/fps' has 1 entries but '/names' has 2"});
}

TEST(CorpusFps, ARateThatIsNotPositiveNamesTheSequence) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  kpe::write_corpus(path, kp17_corpus({4, 4}), false);
  add_fps_dataset(path, {30, -2});
  EXPECT_THROW(CorpusReader::open(path), kpe::InputError);
  expect_mentions(error_of([&] { CorpusReader::open(path); }),
                  {path, "dataset '/fps'", "sequence 'sequence 1'", "positive number, not -2"});
}

TEST(CorpusFps, ARateTooHighForTheSequenceNamesIt) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  kpe::write_corpus(path, kp17_corpus({4, 2}), false);
  add_fps_dataset(path, {30, 90});
  expect_mentions(error_of([&] { CorpusReader::open(path); }),
                  {path, "sequence 'sequence 1'", "1 frame(s) at 30 fps"});
}

TEST(CorpusFps, TextIsNotARate) {
  TempDir dir;
  const std::string path = dir.file("c.h5");
  kpe::write_corpus(path, kp17_corpus({4}), false);
  {
    kpe::Hdf5Lock lock;
    const kpe::H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    kpe::write_string_dataset(file.get(), "fps", std::vector<std::string>{"30"}, path);
  }
  expect_mentions(error_of([&] { CorpusReader::open(path); }), {path, "'/fps' must hold numbers"});
}

// ------------------------------------------------------ error categories

TEST(CorpusErrors, BadInputIsAnInputErrorAndAnUnwritableOutputAnOutputError) {
  TempDir dir;
  const std::string corpus = dir.file("c.h5");
  kpe::write_corpus(corpus, kp17_corpus({2000, 3000}), false);
  std::filesystem::resize_file(corpus, std::filesystem::file_size(corpus) / 2);
  EXPECT_THROW(CorpusReader::open(corpus), kpe::InputError);
  write_text_file(dir.file("t.h5"), "not hdf5");
  EXPECT_THROW(CorpusReader::open(dir.file("t.h5")), kpe::InputError);
  EXPECT_THROW(CorpusReader::open(dir.file("none.h5")), kpe::InputError);
  EXPECT_THROW(kpe::KpReader::open(dir.file("t.h5")), kpe::InputError);

  const std::string nowhere = dir.file("no-such-folder/c.h5");
  EXPECT_THROW(kpe::write_corpus(nowhere, kp17_corpus({2}), false), kpe::OutputError);
  EXPECT_THROW(CorpusWriter(nowhere, kKp17, false), kpe::OutputError);
  const std::string under_a_file = dir.file("t.h5") + "/c.h5";
  EXPECT_THROW(CorpusWriter(under_a_file, kKp17, false), kpe::OutputError);
  EXPECT_THROW(kpe::KpWriter(nowhere, kp_header(kpe::KpCompression::none, false), false, kpe_test::test_pool()), kpe::OutputError);
}

// ------------------------------------------------------ h5py

const char* kReadStreamedCorpusScript = R"(
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], 'r') as f:
    j = f['joints']
    print(j.shape[0], j.shape[1], j.shape[2], j.chunks[0])
    print(repr(float(j[:].astype(np.float64).sum())))
    print(' '.join(str(int(o)) for o in f['offsets'][:]))
    print(' '.join(repr(float(r)) for r in f['fps'][:]))
    print('|'.join(n.decode() if isinstance(n, bytes) else n for n in f['names'][:]))
    print('|'.join(t.decode() if isinstance(t, bytes) else t for t in f['texts'][:]))
    print(f.attrs['skeleton'], float(f.attrs['fps']), f.attrs['up_axis'], f.attrs['units'])
)";

TEST(CorpusWriter, H5pyReadsAStreamedCorpus) {
  static const std::optional<std::string> python = python_with_h5py();
  if (!python) GTEST_SKIP() << "no Python with h5py";
  TempDir dir;
  const std::string path = dir.file("c.h5");
  double sum = 0;
  {
    CorpusWriter writer(path, {"smpl", 24, 30.0, "y", "cm"}, false, {.chunk_frames = 8});
    for (int n = 0; n < 3; ++n) {
      std::vector<float> v(static_cast<size_t>(5 + 4 * n) * 24 * 3);
      for (size_t i = 0; i < v.size(); ++i) v[i] = 0.25f * static_cast<float>(i % 7) + static_cast<float>(n);
      for (float x : v) sum += x;
      writer.append(n == 1 ? "walk ü" : "clip" + std::to_string(n), v,
                    n == 2 ? std::optional(59.94) : std::nullopt,
                    n == 0 ? std::optional<std::string>("a person walks") : std::nullopt);
    }
    writer.commit();
  }
  std::istringstream out(run_python(*python, dir, kReadStreamedCorpusScript, path));
  std::string line;
  std::getline(out, line);
  EXPECT_EQ(line, "27 24 3 8");
  std::getline(out, line);
  EXPECT_DOUBLE_EQ(std::stod(line), sum);
  std::getline(out, line);
  EXPECT_EQ(line, "0 5 14 27");
  std::getline(out, line);
  EXPECT_EQ(line, "30.0 30.0 59.94");
  std::getline(out, line);
  EXPECT_EQ(line, "clip0|walk ü|clip2");
  std::getline(out, line);
  EXPECT_EQ(line, "a person walks||");
  std::getline(out, line);
  EXPECT_EQ(line, "smpl 30.0 y cm");
}

}  // namespace
