#include "engine/io/npy_writer.h"

#include <bit>
#include <cstring>

#include "engine/base/error.h"

namespace kpe {

namespace {

// "(1, 2, 3)", "(6,)", "()": a Python tuple, as NumPy writes shapes.
std::string shape_tuple(std::span<const int64_t> shape) {
  std::string text = "(";
  for (size_t k = 0; k < shape.size(); ++k) {
    if (k) text += ", ";
    text += std::to_string(shape[k]);
  }
  return text + (shape.size() == 1 ? ",)" : ")");
}

}  // namespace

std::string npy_header_bytes(std::string_view descr, std::span<const int64_t> shape) {
  std::string header = "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': " +
                       shape_tuple(shape) + ", }";
  // magic (6) + version (2) + header length (2) + header + '\n': a multiple of 64.
  const size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  return out + header;
}

std::string npy_float32_bytes(std::span<const int64_t> shape, std::span<const float> values) {
  int64_t count = 1;
  for (int64_t n : shape) count *= n;
  if (count != static_cast<int64_t>(values.size()))
    throw Error("npy: shape " + shape_tuple(shape) + " does not hold " + std::to_string(values.size()) + " values");
  std::string out = npy_header_bytes("<f4", shape);
  const size_t data_at = out.size();
  out.resize(data_at + values.size() * sizeof(float));
  std::memcpy(out.data() + data_at, values.data(), values.size() * sizeof(float));
  if constexpr (std::endian::native == std::endian::big) {
    for (size_t i = data_at; i < out.size(); i += 4) {
      std::swap(out[i], out[i + 3]);
      std::swap(out[i + 1], out[i + 2]);
    }
  }
  return out;
}

}  // namespace kpe
