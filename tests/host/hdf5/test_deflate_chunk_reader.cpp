// A gzip-chunked /joints read by the parallel inflate path
// (DeflateChunkReader) gives the frames HDF5 reads from a contiguous copy,
// for any chunk size and any batches, chunks never written read as the fill
// value, and a damaged chunk is an error naming it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <zlib.h>

#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "engine/motion/synthetic_motion.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/deflate_chunk_reader.h"
#include "host/hdf5/h5.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using kpe_test::TempDir;

CorpusData walks(const std::vector<int64_t>& lengths) {
  CorpusData data;
  data.skeleton = "kp17";
  data.num_joints = kNumJoints;
  for (size_t n = 0; n < lengths.size(); ++n) {
    const std::vector<float> walk = synthetic_walk(lengths[n], 21 + n);
    data.joints.insert(data.joints.end(), walk.begin(), walk.end());
    data.offsets.push_back(data.offsets.back() + lengths[n]);
    data.names.push_back("walk " + std::to_string(n));
  }
  return data;
}

// Every batch of plan_split_batches at `budget` KP frames, concatenated.
std::vector<float> read_all(const std::string& path, int64_t budget) {
  const CorpusReader reader = CorpusReader::open(path);
  ThreadPool pool(2);
  MotionBatch batch;
  std::vector<float> out;
  for (const SequenceRange& range : plan_split_batches(reader.kp_lengths(), budget)) {
    reader.read_into(range, batch, pool);
    out.insert(out.end(), batch.joints.begin(), batch.joints.end());
  }
  return out;
}

// The /joints of `path`, opened read-only under the HDF5 lock, and its
// DeflateChunkReader (null when the layout is for H5Dread).
struct OpenJoints {
  explicit OpenJoints(const std::string& path)
      : file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)),
        joints(H5Dopen2(file.get(), "joints", H5P_DEFAULT)),
        reader(DeflateChunkReader::open(joints.get(), path)) {}
  Hdf5Lock lock;
  H5Handle file, joints;
  std::unique_ptr<DeflateChunkReader> reader;
};

bool uses_parallel_inflate(const std::string& path) { return OpenJoints(path).reader != nullptr; }

TEST(DeflateChunks, ReadAsContiguousForAnyChunkAndBatch) {
  TempDir dir;
  const CorpusData data = walks({700, 3, 1200, 45, 2});
  write_corpus(dir.file("plain.h5"), data, false);
  EXPECT_FALSE(uses_parallel_inflate(dir.file("plain.h5")));
  // Chunks smaller than a batch, about one, larger than all (a partial
  // last chunk in every case).
  for (int64_t chunk : {7, 250, 5000}) {
    const std::string gz = dir.file("gz" + std::to_string(chunk) + ".h5");
    write_corpus(gz, data, false, 4, chunk);
    ASSERT_TRUE(uses_parallel_inflate(gz));
    for (int64_t budget : {1, 13, 300, 100000}) {
      SCOPED_TRACE("chunks of " + std::to_string(chunk) + ", batches of " + std::to_string(budget));
      const std::vector<float> expected = read_all(dir.file("plain.h5"), budget), got = read_all(gz, budget);
      ASSERT_EQ(got.size(), expected.size());
      EXPECT_EQ(0, std::memcmp(got.data(), expected.data(), got.size() * sizeof(float)));
    }
  }
}

// Chunks across joints and coordinates (h5py's default for a gzip /joints
// is one joint coordinate per chunk), edge chunks that pass the dataset on
// every axis, and the shuffle filter.
TEST(DeflateChunks, ChunksOfAnyShapeAndShuffleReadAsContiguous) {
  TempDir dir;
  const CorpusData data = walks({700, 3, 1200, 45, 2});
  write_corpus(dir.file("plain.h5"), data, false);
  const std::vector<std::pair<std::array<hsize_t, 3>, bool>> layouts = {
      {{250, 1, 1}, false}, {{250, 4, 2}, false}, {{9, 17, 1}, true}, {{600, 17, 3}, true}, {{1950, 17, 3}, true}, {{64, 5, 3}, true}};
  for (const auto& [chunk, shuffle] : layouts) {
    const std::string gz = dir.file("gz" + std::to_string(chunk[0]) + "x" + std::to_string(chunk[1]) + "x" +
                                    std::to_string(chunk[2]) + (shuffle ? "s" : "") + ".h5");
    ASSERT_NO_FATAL_FAILURE(kpe_test::copy_with_gzip_joints(dir.file("plain.h5"), gz, chunk, shuffle));
    ASSERT_TRUE(uses_parallel_inflate(gz));
    for (int64_t budget : {7, 100000}) {
      SCOPED_TRACE(gz + ", batches of " + std::to_string(budget));
      const std::vector<float> expected = read_all(dir.file("plain.h5"), budget), got = read_all(gz, budget);
      ASSERT_EQ(got.size(), expected.size());
      EXPECT_EQ(0, std::memcmp(got.data(), expected.data(), got.size() * sizeof(float)));
    }
  }
}

// Chunks for which HDF5 skipped a filter (its filter mask; HDF5 writes such
// chunks when an optional filter fails) read as HDF5 reads them.
TEST(DeflateChunks, SkippedFiltersReadAsHdf5ReadsThem) {
  TempDir dir;
  const std::string path = dir.file("skipped.h5");
  constexpr hsize_t kFrames = 40, kChunk = 10;
  {
    Hdf5Lock lock;
    const H5Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    const hsize_t dims[3] = {kFrames, kNumJoints, 3}, chunk[3] = {kChunk, kNumJoints, 3};
    const H5Handle space(H5Screate_simple(3, dims, nullptr));
    const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), 3, chunk);
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), 4);
    const H5Handle joints(
        H5Dcreate2(file.get(), "joints", H5T_IEEE_F32LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
    const size_t floats = kChunk * kNumJoints * 3;
    std::vector<float> values(floats);
    for (size_t i = 0; i < floats; ++i) values[i] = 0.5f + static_cast<float>(i);
    std::vector<uint8_t> plain(floats * 4), shuffled(floats * 4);
    std::memcpy(plain.data(), values.data(), plain.size());
    for (size_t i = 0; i < floats; ++i)
      for (size_t b = 0; b < 4; ++b) shuffled[b * floats + i] = plain[i * 4 + b];
    std::vector<uint8_t> deflated(compressBound(plain.size()));
    uLongf size = deflated.size();
    compress2(deflated.data(), &size, plain.data(), plain.size(), 4);
    deflated.resize(size);
    // Chunk 0: shuffle skipped, deflated; 1: deflate skipped, shuffled;
    // 2: both skipped; 3: never written.
    const hsize_t at0[3] = {0, 0, 0}, at1[3] = {kChunk, 0, 0}, at2[3] = {2 * kChunk, 0, 0};
    H5Dwrite_chunk(joints.get(), H5P_DEFAULT, 1u, at0, deflated.size(), deflated.data());
    H5Dwrite_chunk(joints.get(), H5P_DEFAULT, 2u, at1, shuffled.size(), shuffled.data());
    H5Dwrite_chunk(joints.get(), H5P_DEFAULT, 3u, at2, plain.size(), plain.data());
  }
  const OpenJoints open(path);
  std::vector<float> expected(kFrames * kNumJoints * 3), got(expected.size());
  ASSERT_GE(H5Dread(open.joints.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, expected.data()), 0);
  ASSERT_EQ(expected[kChunk * kNumJoints * 3 + 1], 1.5f);  // HDF5 undid the shuffle of chunk 1
  ASSERT_NE(open.reader, nullptr);
  ThreadPool pool(2);
  open.reader->read(0, kFrames, got.data(), pool);
  EXPECT_EQ(0, std::memcmp(got.data(), expected.data(), got.size() * sizeof(float)));
}

// A deflate /joints of `frames` frames in chunks of 100, of which only the
// first chunk is written (all 1.5) and the second holds `second` as its
// stored bytes; the rest is the fill value 0.25. The file starts with a
// user block of `user_block` bytes (HDF5's addresses start after it).
void write_partly(const std::string& path, int64_t frames, const std::vector<uint8_t>& second,
                  hsize_t user_block = 0) {
  Hdf5Lock lock;
  const H5Handle fcpl(H5Pcreate(H5P_FILE_CREATE));
  H5Pset_userblock(fcpl.get(), user_block);
  const H5Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT));
  const hsize_t dims[3] = {static_cast<hsize_t>(frames), kNumJoints, 3}, chunk[3] = {100, kNumJoints, 3};
  const H5Handle space(H5Screate_simple(3, dims, nullptr));
  const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.get(), 3, chunk);
  H5Pset_deflate(dcpl.get(), 4);
  const float fill = 0.25f;
  H5Pset_fill_value(dcpl.get(), H5T_NATIVE_FLOAT, &fill);
  const H5Handle joints(
      H5Dcreate2(file.get(), "joints", H5T_IEEE_F32LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  const std::vector<float> ones(100 * kNumJoints * 3, 1.5f);
  const hsize_t count[3] = {100, kNumJoints, 3}, start[3] = {0, 0, 0};
  const H5Handle mem(H5Screate_simple(3, count, nullptr));
  H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  H5Dwrite(joints.get(), H5T_NATIVE_FLOAT, mem.get(), space.get(), H5P_DEFAULT, ones.data());
  if (!second.empty()) {
    const hsize_t offset[3] = {100, 0, 0};
    H5Dwrite_chunk(joints.get(), H5P_DEFAULT, 0, offset, second.size(), second.data());
  }
}

// Also with a user block before the HDF5 data: the reader reads chunks
// from the file itself, at HDF5's addresses plus the block.
TEST(DeflateChunks, UnwrittenChunksReadAsTheFillValue) {
  for (hsize_t user_block : {0, 512, 4096}) {
    SCOPED_TRACE("user block of " + std::to_string(user_block) + " bytes");
    TempDir dir;
    const std::string path = dir.file("partly.h5");
    write_partly(path, 350, {}, user_block);
    const OpenJoints open(path);
    DeflateChunkReader* const reader = open.reader.get();
    ASSERT_NE(reader, nullptr);
    ThreadPool pool(2);
    std::vector<float> frames(350 * kNumJoints * 3);
    constexpr int64_t kFloats = kNumJoints * 3;
    reader->read(0, 150, frames.data(), pool);                    // ends inside chunk 1
    reader->read(150, 200, frames.data() + 150 * kFloats, pool);  // starts in the kept chunk
    for (int64_t f = 0; f < 350; ++f) ASSERT_EQ(frames[f * kFloats + 5], f < 100 ? 1.5f : 0.25f) << f;
  }
}

// A file cut short under a run, after HDF5 read its chunk index: a chunk
// past the new end is an error naming it, not zeros.
TEST(DeflateChunks, ChunkPastTheEndOfTheFileIsNamed) {
  TempDir dir;
  const std::string path = dir.file("cut.h5");
  write_corpus(path, walks({500}), false, 4, 100);
  const OpenJoints open(path);
  DeflateChunkReader* const reader = open.reader.get();
  ASSERT_NE(reader, nullptr);
  ThreadPool pool(2);
  std::vector<float> frames(500 * kNumJoints * 3);
  reader->read(0, 50, frames.data(), pool);  // chunk 0, and chunk 1 ahead
  ASSERT_EQ(0, truncate(path.c_str(), 1024));
  try {
    reader->read(50, 200, frames.data(), pool);
    FAIL() << "no error";
  } catch (const InputError& e) {
    kpe_test::expect_mentions(e.what(), {path, "'/joints'", "chunk at frame 200", "past the end of the file"});
  }
}

TEST(DeflateChunks, DamagedChunkIsNamed) {
  TempDir dir;
  const std::string path = dir.file("damaged.h5");
  write_partly(path, 300, std::vector<uint8_t>(500, 0x5a));
  const OpenJoints open(path);
  DeflateChunkReader* const reader = open.reader.get();
  ThreadPool pool(2);
  std::vector<float> frames(300 * kNumJoints * 3);
  try {
    reader->read(0, 300, frames.data(), pool);
    FAIL() << "no error";
  } catch (const InputError& e) {
    kpe_test::expect_mentions(e.what(), {path, "'/joints'", "chunk at frame 100", "inflate"});
  }
}

}  // namespace
}  // namespace kpe
