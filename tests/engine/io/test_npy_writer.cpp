// The .npy writer: the header NumPy writes for a float32 array (bytes
// compared with np.save's output for the same shape, written out by hand),
// and engine/io/npy.h reading the values back.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/io/byte_reader.h"
#include "engine/io/npy.h"
#include "engine/io/npy_writer.h"

namespace {

TEST(NpyWriter, HeaderAsNumpyWritesItAndValuesReadBack) {
  const std::vector<float> values = {0.5f, -1.25f, 3e-8f, 1e20f, 0.0f, -0.0f};
  const int64_t shape[3] = {1, 2, 3};
  const std::string bytes = kpe::npy_float32_bytes(shape, values);
  // np.save(f, np.zeros((1, 2, 3), np.float32)): a 128-byte header.
  const std::string header = std::string("\x93NUMPY\x01\x00\x76\x00", 10) +
                             "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3), }" +
                             std::string(128 - 10 - 62 - 1, ' ') + "\n";
  ASSERT_EQ(bytes.substr(0, 128), header);
  EXPECT_EQ(bytes.size(), 128 + values.size() * 4);
  kpe::MemoryByteReader in(std::as_bytes(std::span(bytes.data(), bytes.size())), "x.npy");
  const kpe::NpyArray<float> back = kpe::read_npy<float>(in);
  EXPECT_EQ(back.shape, (std::vector<int64_t>{1, 2, 3}));
  EXPECT_EQ(back.data, values);
  const int64_t one[1] = {6};
  EXPECT_NE(kpe::npy_float32_bytes(one, values).find("'shape': (6,), }"), std::string::npos);
  const int64_t wrong[1] = {5};
  EXPECT_THROW(kpe::npy_float32_bytes(wrong, values), kpe::Error);
}

}  // namespace
