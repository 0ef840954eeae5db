// NumPy's .npy arrays (format versions 1.0, 2.0 and 3.0), as HumanML3D and
// other motion sets ship their joints: little- or big-endian floats and
// integers, C or Fortran order, any rank, converted to float32 or float64 in
// C order. The parser reads from a ByteReader, so an .npz member (a zip
// entry) goes through the same code as a file.
//
// Every problem is a one-line InputError naming the source and the problem:
// a bad magic, a truncated header or data, an unsupported dtype (object
// arrays '|O', which is what a pickled non-array .npy holds; structured
// records; complex), data that does not match the shape.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/io/byte_reader.h"

namespace kpe {

struct NpyHeader {
  std::string descr;  // e.g. "<f4"
  bool fortran_order = false;
  std::vector<int64_t> shape;
  uint64_t data_offset = 0;  // bytes before the data
};

template <class T>
struct NpyArray {
  std::vector<int64_t> shape;
  std::vector<T> data;  // C order
};

// Reads the magic, version and header dictionary, leaving `in` at the data.
NpyHeader read_npy_header(ByteReader& in);

// The whole array as T (float or double): floats '<f4 >f4 <f8 >f8', integers
// 'i1..i8', 'u1..u8' and booleans '|b1' of either byte order.
template <class T>
NpyArray<T> read_npy(ByteReader& in);
// The data after read_npy_header(in) has read `header`.
template <class T>
NpyArray<T> read_npy_data(ByteReader& in, const NpyHeader& header);
template <class T>
NpyArray<T> read_npy_file(const std::string& path);

extern template NpyArray<float> read_npy_data<float>(ByteReader&, const NpyHeader&);
extern template NpyArray<double> read_npy_data<double>(ByteReader&, const NpyHeader&);
extern template NpyArray<float> read_npy<float>(ByteReader&);
extern template NpyArray<double> read_npy<double>(ByteReader&);
extern template NpyArray<float> read_npy_file<float>(const std::string&);
extern template NpyArray<double> read_npy_file<double>(const std::string&);

}  // namespace kpe
