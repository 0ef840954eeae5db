// Our int8 scale-offset encoder against HDF5's own filter: chunks written
// through H5Dwrite (HDF5 filters them) are read back raw with H5Dread_chunk
// and compared byte for byte with encode_scaleoffset_int8; chunks we encode
// and store with H5Dwrite_chunk must read back through HDF5's decoder.
#include <random>

#include "host/hdf5/h5.h"
#include "host/hdf5/scaleoffset_int8.h"
#include "tests/support/test_hdf5_support.h"

namespace {

using namespace kpe_test;

constexpr hsize_t kChunkRows = 64;
constexpr hsize_t kWidth = 392;
constexpr size_t kChunkValues = kChunkRows * kWidth;

// A [rows, 392] int8 dataset chunked by 64 rows with the scale-offset
// filter set up as KpWriter sets it up.
kpe::H5Handle scaleoffset_dataset(hid_t file, const char* name, hsize_t rows) {
  const hsize_t dims[2] = {rows, kWidth};
  const hsize_t chunk[2] = {kChunkRows, kWidth};
  const kpe::H5Handle space(H5Screate_simple(2, dims, nullptr));
  const kpe::H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.get(), 2, chunk);
  const int8_t fill = 0;
  H5Pset_fill_value(dcpl.get(), H5T_NATIVE_INT8, &fill);
  H5Pset_scaleoffset(dcpl.get(), H5Z_SO_INT, H5Z_SO_INT_MINBITS_DEFAULT);
  return kpe::H5Handle(
      H5Dcreate2(file, name, H5T_STD_I8LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
}

std::vector<uint8_t> raw_chunk(hid_t dataset, hsize_t first_row) {
  const hsize_t offset[2] = {first_row, 0};
  hsize_t bytes = 0;
  EXPECT_GE(H5Dget_chunk_storage_size(dataset, offset, &bytes), 0);
  std::vector<uint8_t> out(bytes);
  uint32_t filters = 0;
  EXPECT_GE(H5Dread_chunk(dataset, H5P_DEFAULT, offset, &filters, out.data()), 0);
  EXPECT_EQ(filters, 0u);
  return out;
}

// The values of one whole chunk: the rows the dataset has, then fill value 0.
std::vector<int8_t> padded_chunk(const std::vector<int8_t>& values, hsize_t first_row) {
  std::vector<int8_t> chunk(kChunkValues, 0);
  const size_t start = first_row * kWidth;
  std::copy(values.begin() + start, values.begin() + std::min(values.size(), start + kChunkValues),
            chunk.begin());
  return chunk;
}

// Writes `values` ([rows, 392]) through HDF5's filter and checks each
// stored chunk against our encoding of it.
void expect_same_chunks(const std::vector<int8_t>& values, const std::string& label) {
  SCOPED_TRACE(label);
  TempDir dir;
  const hsize_t rows = values.size() / kWidth;
  kpe::Hdf5Lock lock;
  const kpe::H5Handle file(H5Fcreate(dir.file("so.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  const kpe::H5Handle dataset = scaleoffset_dataset(file.get(), "kp", rows);
  ASSERT_GE(H5Dwrite(dataset.get(), H5T_NATIVE_INT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  H5Fflush(file.get(), H5F_SCOPE_GLOBAL);
  for (hsize_t row = 0; row < rows; row += kChunkRows) {
    SCOPED_TRACE("chunk at row " + std::to_string(row));
    const std::vector<int8_t> chunk = padded_chunk(values, row);
    EXPECT_EQ(raw_chunk(dataset.get(), row), kpe::encode_scaleoffset_int8(chunk, 0));
  }
}

std::vector<int8_t> random_values(hsize_t rows, int lo, int hi, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(lo, hi);
  std::vector<int8_t> v(rows * kWidth);
  for (int8_t& x : v) x = static_cast<int8_t>(value(rng));
  return v;
}

TEST(Hdf5ScaleOffset, RandomClassesMatchHdf5) {
  expect_same_chunks(random_values(3 * kChunkRows, -1, 1, 1), "-1..1");
}

TEST(Hdf5ScaleOffset, RealisticClassRunsMatchHdf5) {
  expect_same_chunks(kp_classes(2 * kChunkRows, kWidth, 7), "runs");
}

TEST(Hdf5ScaleOffset, PartialLastChunkMatchesHdf5) {
  expect_same_chunks(random_values(kChunkRows + 17, -1, 1, 2), "partial");
}

TEST(Hdf5ScaleOffset, AllZeroChunkMatchesHdf5) {
  expect_same_chunks(std::vector<int8_t>(kChunkValues, 0), "zeros");
}

TEST(Hdf5ScaleOffset, ConstantChunksMatchHdf5) {
  expect_same_chunks(std::vector<int8_t>(kChunkValues, 1), "ones");
  expect_same_chunks(std::vector<int8_t>(kChunkValues, -1), "minus ones");
  expect_same_chunks(std::vector<int8_t>(kChunkValues, -128), "minimum");
}

TEST(Hdf5ScaleOffset, OtherBitWidthsMatchHdf5) {
  expect_same_chunks(random_values(kChunkRows, 0, 1, 3), "0..1 (1 bit)");
  expect_same_chunks(random_values(kChunkRows, -5, 5, 4), "-5..5 (4 bits)");
  expect_same_chunks(random_values(kChunkRows, -60, 60, 5), "-60..60 (7 bits)");
  expect_same_chunks(random_values(kChunkRows, -128, 127, 6), "full range (raw)");
}

TEST(Hdf5ScaleOffset, ChunkSizeIsHeaderPlusPackedCodesPlusOne) {
  const std::vector<int8_t> values(kChunkValues, 1);
  EXPECT_EQ(kpe::encode_scaleoffset_int8(values, 0).size(),
            kpe::kScaleOffsetHeaderBytes + kChunkValues / 8 + 1);  // one bit each
}

// Chunks we store with H5Dwrite_chunk read back through HDF5's decoder,
// including the spans where HDF5's own encoder would lose data (127..253).
TEST(Hdf5ScaleOffset, OurChunksDecodeThroughHdf5) {
  TempDir dir;
  const std::vector<std::vector<int8_t>> chunks = {
      random_values(kChunkRows, -1, 1, 8),  random_values(kChunkRows, -100, 100, 9),
      std::vector<int8_t>(kChunkValues, 0), random_values(kChunkRows, -128, 127, 10),
      random_values(kChunkRows, 0, 126, 11)};
  kpe::Hdf5Lock lock;
  const kpe::H5Handle file(H5Fcreate(dir.file("so.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  const kpe::H5Handle dataset = scaleoffset_dataset(file.get(), "kp", chunks.size() * kChunkRows);
  std::vector<int8_t> expected;
  for (size_t c = 0; c < chunks.size(); ++c) {
    const std::vector<uint8_t> bytes = kpe::encode_scaleoffset_int8(chunks[c], 0);
    const hsize_t offset[2] = {c * kChunkRows, 0};
    ASSERT_GE(H5Dwrite_chunk(dataset.get(), H5P_DEFAULT, 0, offset, bytes.size(), bytes.data()), 0);
    expected.insert(expected.end(), chunks[c].begin(), chunks[c].end());
  }
  std::vector<int8_t> back(expected.size());
  ASSERT_GE(H5Dread(dataset.get(), H5T_NATIVE_INT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data()), 0);
  EXPECT_EQ(back, expected);
}

}  // namespace
