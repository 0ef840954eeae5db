// KP files: KpWriter -> KpReader round trips in every compression mode
// (read through HDF5's own filters), atomic output, and the writer's checks.
#include "host/hdf5/h5.h"
#include "tests/support/test_hdf5_support.h"

namespace {

using namespace kpe_test;
using kpe::KpCompression;
using kpe::KpFileHeader;
using kpe::KpReader;
using kpe::KpWriter;

constexpr int kWidth = kpe::kNumPhrases;

// Rows written in appends of these sizes: a single row, one short of a
// chunk, one past a chunk, and a batch over two chunks.
const std::vector<int64_t> kAppendSizes = {1, 4095, 4097, 10000};

struct Written {
  std::vector<int8_t> kp;
  std::vector<float> indicators;
  std::vector<int64_t> offsets{0};
  std::vector<std::string> names;
};

// Appends kAppendSizes batches, each of one or two sequences.
Written write_batches(KpWriter& writer, bool with_indicators) {
  Written w;
  int64_t total = 0;
  for (size_t a = 0; a < kAppendSizes.size(); ++a) {
    const int64_t frames = kAppendSizes[a];
    const std::vector<int8_t> kp = kp_classes(frames, kWidth, 100 + a);
    const std::vector<float> ind = with_indicators ? indicator_values(frames, kWidth, 200 + a) : std::vector<float>{};
    std::vector<int64_t> offsets = {0, frames};
    std::vector<std::string> names = {"batch " + std::to_string(a)};
    if (frames > 1) {
      offsets = {0, frames / 3, frames};
      names = {"batch " + std::to_string(a) + " first", "batch " + std::to_string(a) + " second"};
    }
    writer.append(kp.data(), with_indicators ? ind.data() : nullptr, frames, offsets, names);
    w.kp.insert(w.kp.end(), kp.begin(), kp.end());
    w.indicators.insert(w.indicators.end(), ind.begin(), ind.end());
    for (size_t i = 1; i < offsets.size(); ++i) w.offsets.push_back(total + offsets[i]);
    w.names.insert(w.names.end(), names.begin(), names.end());
    total += frames;
  }
  return w;
}

void expect_header_kept(const KpFileHeader& written, const KpReader& reader) {
  const KpFileHeader& h = reader.header();
  EXPECT_EQ(h.phrases, written.phrases);
  EXPECT_EQ(h.available, written.available);
  EXPECT_EQ(h.threshold, written.threshold);
  EXPECT_EQ(h.profile, written.profile);
  EXPECT_EQ(h.device, written.device);
  EXPECT_EQ(h.engine_version, written.engine_version);
  EXPECT_EQ(h.skeleton, written.skeleton);
  EXPECT_EQ(h.source, written.source);
  EXPECT_EQ(h.compression, written.compression);
  EXPECT_EQ(h.with_indicators, written.with_indicators);
  EXPECT_EQ(reader.fps(), 30.0);
}

struct RoundTripCase {
  KpCompression compression;
  bool with_indicators;
  bool sized;  // total frame count known upfront
};

void PrintTo(const RoundTripCase& c, std::ostream* os) {
  *os << kpe::kp_compression_id(c.compression) << (c.with_indicators ? " with indicators" : "")
      << (c.sized ? ", sized" : "");
}

std::string case_name(const ::testing::TestParamInfo<RoundTripCase>& info) {
  std::string name(kpe::kp_compression_id(info.param.compression));
  for (char& c : name)
    if (c == '+') c = '_';
  return name + (info.param.with_indicators ? "_indicators" : "") + (info.param.sized ? "_sized" : "");
}

class Hdf5KpRoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(Hdf5KpRoundTrip, ReadsBackWhatWasWritten) {
  const RoundTripCase param = GetParam();
  TempDir dir;
  const std::string path = dir.file("out.kp.h5");
  KpFileHeader header = kp_header(param.compression, param.with_indicators);
  int64_t total = 0;
  for (int64_t s : kAppendSizes) total += s;
  if (param.sized) header.total_frames = total;
  Written w;
  {
    KpWriter writer(path, header, false, test_pool());
    w = write_batches(writer, param.with_indicators);
    EXPECT_FALSE(fs::exists(path));  // not before commit
    writer.commit();
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.kp.h5"});

  const KpReader reader = KpReader::open(path);
  expect_header_kept(header, reader);
  EXPECT_EQ(reader.frames(), total);
  EXPECT_EQ(reader.offsets(), w.offsets);
  EXPECT_EQ(reader.names(), w.names);
  EXPECT_EQ(reader.read_kp(0, total), w.kp);
  const std::vector<int8_t> middle = reader.read_kp(4000, 300);
  EXPECT_TRUE(std::equal(middle.begin(), middle.end(), w.kp.begin() + 4000 * kWidth));
  if (param.with_indicators) {
    EXPECT_EQ(reader.read_indicators(0, total), w.indicators);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Modes, Hdf5KpRoundTrip,
    ::testing::Values(RoundTripCase{KpCompression::none, false, false},
                      RoundTripCase{KpCompression::scaleoffset, false, false},
                      RoundTripCase{KpCompression::scaleoffset_gzip, false, false},
                      RoundTripCase{KpCompression::gzip, false, false},
                      RoundTripCase{KpCompression::scaleoffset, true, false},
                      RoundTripCase{KpCompression::scaleoffset_gzip, true, true},
                      RoundTripCase{KpCompression::none, true, true},
                      RoundTripCase{KpCompression::scaleoffset, false, true}),
    case_name);

TEST(Hdf5Kp, ScaleOffsetStoresAboutTwoBitsPerClass) {
  TempDir dir;
  const std::string path = dir.file("out.kp.h5");
  KpWriter writer(path, kp_header(KpCompression::scaleoffset, false), false, test_pool());
  const std::vector<int8_t> kp = kp_classes(4 * kpe::kKpChunkFrames, kWidth, 5);
  writer.append(kp.data(), nullptr, 4 * kpe::kKpChunkFrames, std::vector<int64_t>{0, 4 * kpe::kKpChunkFrames},
                std::vector<std::string>{"s"});
  writer.commit();
  EXPECT_LT(fs::file_size(path), kp.size() / 4 + 100000);
}

TEST(Hdf5Kp, EmptyFileIsValid) {
  TempDir dir;
  const std::string path = dir.file("out.kp.h5");
  KpWriter(path, kp_header(KpCompression::scaleoffset, true), false, test_pool()).commit();
  const KpReader reader = KpReader::open(path);
  EXPECT_EQ(reader.frames(), 0);
  EXPECT_EQ(reader.sequences(), 0);
  EXPECT_EQ(reader.offsets(), std::vector<int64_t>{0});
}

TEST(Hdf5Kp, ShortSizedFileUsesOneShortChunk) {
  TempDir dir;
  const std::vector<int8_t> kp = kp_classes(10, kWidth, 9);
  const auto write = [&](const std::string& path, int64_t total_frames) {
    KpFileHeader header = kp_header(KpCompression::scaleoffset, false);
    header.total_frames = total_frames;
    KpWriter writer(path, header, false, test_pool());
    writer.append(kp.data(), nullptr, 10, std::vector<int64_t>{0, 4, 10}, std::vector<std::string>{"a", "b"});
    writer.commit();
  };
  write(dir.file("sized.h5"), 10);
  write(dir.file("unsized.h5"), -1);
  // The unsized file holds a whole 4,096-row chunk: 4096 x 392 x 2 bits.
  EXPECT_GT(fs::file_size(dir.file("unsized.h5")) - fs::file_size(dir.file("sized.h5")), 390000u);
  EXPECT_EQ(KpReader::open(dir.file("sized.h5")).read_kp(0, 10), kp);
  EXPECT_EQ(KpReader::open(dir.file("unsized.h5")).read_kp(0, 10), kp);
}

TEST(Hdf5Kp, ExistingOutputIsKeptWithoutForce) {
  TempDir dir;
  const std::string path = dir.file("out.kp.h5");
  write_text_file(path, "previous output");
  const std::string message = error_of([&] { KpWriter(path, kp_header(KpCompression::scaleoffset, false), false, test_pool()); });
  expect_mentions(message, {path, "output exists (use --force to overwrite)"});
  EXPECT_EQ(read_file_bytes(path), "previous output");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.kp.h5"});
}

TEST(Hdf5Kp, ExistingOutputIsReplacedWithForce) {
  TempDir dir;
  const std::string path = dir.file("out.kp.h5");
  write_text_file(path, "previous output");
  KpWriter writer(path, kp_header(KpCompression::scaleoffset, false), true, test_pool());
  EXPECT_EQ(read_file_bytes(path), "previous output");  // untouched until commit
  const std::vector<int8_t> kp = kp_classes(3, kWidth, 1);
  writer.append(kp.data(), nullptr, 3, std::vector<int64_t>{0, 3}, std::vector<std::string>{"a"});
  writer.commit();
  EXPECT_EQ(KpReader::open(path).read_kp(0, 3), kp);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.kp.h5"});
}

TEST(Hdf5Kp, WriterDestroyedWithoutCommitLeavesNothing) {
  TempDir dir;
  const std::string path = dir.file("out.kp.h5");
  try {
    KpWriter writer(path, kp_header(KpCompression::scaleoffset_gzip, true), false, test_pool());
    const std::vector<int8_t> kp = kp_classes(9000, kWidth, 1);
    const std::vector<float> ind = indicator_values(9000, kWidth, 1);
    writer.append(kp.data(), ind.data(), 9000, std::vector<int64_t>{0, 9000}, std::vector<std::string>{"a"});
    EXPECT_EQ(dir.entries().size(), 1u);  // the temporary file
    throw std::runtime_error("extraction failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Hdf5Kp, CommitWithFewerFramesThanAnnouncedFails) {
  TempDir dir;
  const std::string path = dir.file("out.kp.h5");
  KpFileHeader header = kp_header(KpCompression::scaleoffset, false);
  header.total_frames = 100;
  {
    KpWriter writer(path, header, false, test_pool());
    const std::vector<int8_t> kp = kp_classes(60, kWidth, 1);
    writer.append(kp.data(), nullptr, 60, std::vector<int64_t>{0, 60}, std::vector<std::string>{"a"});
    expect_mentions(error_of([&] { writer.commit(); }), {path, "wrote 60 frames but 100 were announced"});
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Hdf5Kp, AppendChecksItsArguments) {
  TempDir dir;
  const std::string path = dir.file("out.kp.h5");
  KpWriter writer(path, kp_header(KpCompression::scaleoffset, false), false, test_pool());
  const std::vector<int8_t> kp = kp_classes(4, kWidth, 1);
  const std::vector<float> ind(4 * kWidth);
  const std::vector<std::string> one = {"a"};
  expect_mentions(error_of([&] { writer.append(kp.data(), ind.data(), 4, std::vector<int64_t>{0, 4}, one); }),
                  {path, "indicators given"});
  expect_mentions(error_of([&] { writer.append(kp.data(), nullptr, 4, std::vector<int64_t>{0, 3}, one); }),
                  {path, "batch offsets must run from 0 to the batch's 4 frames"});
  expect_mentions(error_of([&] { writer.append(kp.data(), nullptr, 4, std::vector<int64_t>{0, 2, 4}, one); }),
                  {path, "1 names for 3 batch offsets"});
}

TEST(Hdf5Kp, SequencesMayComeInPieces) {
  TempDir dir;
  const std::string path = dir.file("out.kp.h5");
  const std::vector<int8_t> kp = kp_classes(12, kWidth, 5);
  const std::vector<float> ind = indicator_values(12, kWidth, 6);
  {
    KpWriter writer(path, kp_header(KpCompression::scaleoffset, true), false, test_pool());
    // "a" whole, "b" over three appends (one of them only a piece of it), then "c".
    const auto rows = [&](int64_t first) { return std::pair{kp.data() + first * kWidth, ind.data() + first * kWidth}; };
    writer.append(rows(0).first, rows(0).second, 5, std::vector<int64_t>{0, 3, 5},
                  std::vector<std::string>{"a", "b"}, true);
    writer.append(rows(5).first, rows(5).second, 2, std::vector<int64_t>{0, 2}, std::vector<std::string>{"b"}, true);
    writer.append(rows(7).first, rows(7).second, 5, std::vector<int64_t>{0, 1, 5},
                  std::vector<std::string>{"b", "c"});
    writer.commit();
  }
  const KpReader reader = KpReader::open(path);
  EXPECT_EQ(reader.offsets(), (std::vector<int64_t>{0, 3, 8, 12}));
  EXPECT_EQ(reader.names(), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(reader.read_kp(0, 12), kp);
  EXPECT_EQ(reader.read_indicators(0, 12), ind);
}

TEST(Hdf5Kp, AnOpenSequenceMustGoOnAndEnd) {
  TempDir dir;
  const std::vector<int8_t> kp = kp_classes(4, kWidth, 1);
  {
    const std::string path = dir.file("other.kp.h5");
    KpWriter writer(path, kp_header(KpCompression::scaleoffset, false), false, test_pool());
    writer.append(kp.data(), nullptr, 2, std::vector<int64_t>{0, 2}, std::vector<std::string>{"a"}, true);
    expect_mentions(error_of([&] {
                      writer.append(kp.data(), nullptr, 2, std::vector<int64_t>{0, 2}, std::vector<std::string>{"b"});
                    }),
                    {path, "sequence 'a' was left open", "starts with sequence 'b'"});
  }
  const std::string path = dir.file("open.kp.h5");
  KpWriter writer(path, kp_header(KpCompression::scaleoffset, false), false, test_pool());
  writer.append(kp.data(), nullptr, 2, std::vector<int64_t>{0, 2}, std::vector<std::string>{"a"}, true);
  expect_mentions(error_of([&] { writer.commit(); }), {path, "sequence 'a' was left open"});
  EXPECT_FALSE(fs::exists(path));
}

TEST(Hdf5Kp, HeaderMustDescribeEveryColumn) {
  TempDir dir;
  KpFileHeader header = kp_header(KpCompression::scaleoffset, false);
  header.available.pop_back();
  expect_mentions(error_of([&] { KpWriter(dir.file("o.h5"), header, false, test_pool()); }),
                  {dir.file("o.h5"), "391 availability flags for 392 phrases"});
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Hdf5Kp, MissingOutputFolderIsReported) {
  TempDir dir;
  const std::string path = dir.file("no/such/folder/out.h5");
  expect_mentions(error_of([&] { KpWriter(path, kp_header(KpCompression::scaleoffset, false), false, test_pool()); }),
                  {path, "does not exist"});
}

TEST(Hdf5Kp, ReaderRefusesACorpusFile) {
  TempDir dir;
  kpe::write_corpus(dir.file("c.h5"), kp17_corpus({2}), false);
  expect_mentions(error_of([&] { KpReader::open(dir.file("c.h5")); }), {dir.file("c.h5"), "missing dataset '/kp'"});
}

TEST(Hdf5Kp, ReadOutsideTheRowsFails) {
  TempDir dir;
  const std::string path = dir.file("out.kp.h5");
  KpWriter writer(path, kp_header(KpCompression::none, false), false, test_pool());
  const std::vector<int8_t> kp = kp_classes(5, kWidth, 1);
  writer.append(kp.data(), nullptr, 5, std::vector<int64_t>{0, 5}, std::vector<std::string>{"a"});
  writer.commit();
  const KpReader reader = KpReader::open(path);
  expect_mentions(error_of([&] { reader.read_kp(3, 3); }), {path, "outside '/kp'"});
  expect_mentions(error_of([&] { reader.read_indicators(0, 1); }), {path, "no dataset '/indicators'"});
}

TEST(Hdf5Kp, CompressionIdsRoundTrip) {
  for (KpCompression c : {KpCompression::none, KpCompression::scaleoffset, KpCompression::scaleoffset_gzip,
                          KpCompression::gzip})
    EXPECT_EQ(kpe::kp_compression_from_id(kpe::kp_compression_id(c)), c);
  expect_mentions(error_of([] { kpe::kp_compression_from_id("lzf"); }), {"unknown compression 'lzf'"});
}

}  // namespace
