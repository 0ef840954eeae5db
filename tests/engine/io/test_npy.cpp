// The .npy reader: hand-written files of every header version, dtype, byte
// order and memory order it reads, every kind of bad file it refuses with a
// one-line InputError, and (when a Python with NumPy exists) files NumPy
// itself wrote.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/io/byte_reader.h"
#include "engine/io/npy.h"
#include "tests/support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using kpe::MemoryByteReader;
using kpe::NpyArray;

std::vector<std::byte> bytes_of(const std::string& s) {
  std::vector<std::byte> out(s.size());
  std::memcpy(out.data(), s.data(), s.size());
  return out;
}

// Value `v` as `bytes` bytes of type S, little- or big-endian.
template <class S>
std::string encoded(S v, bool big) {
  std::string s(sizeof v, '\0');
  std::memcpy(s.data(), &v, sizeof v);
  if (big == (std::endian::native == std::endian::little)) std::reverse(s.begin(), s.end());
  return s;
}

template <class S>
std::string encoded_all(const std::vector<S>& values, bool big = false) {
  std::string s;
  for (S v : values) s += encoded(v, big);
  return s;
}

// A .npy file of format `major`.0: magic, version, header length (2 bytes
// in 1.0, 4 in 2.0 and 3.0), the header dict padded with spaces and ended by
// a newline so that the data starts on a multiple of 64, then `data`.
std::string npy_file(int major, const std::string& dict, const std::string& data) {
  const size_t length_bytes = major == 1 ? 2 : 4;
  std::string header = dict;
  const size_t unpadded = 8 + length_bytes + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(major);
  out += '\0';
  for (size_t i = 0; i < length_bytes; ++i) out += static_cast<char>((header.size() >> (8 * i)) & 0xff);
  return out + header + data;
}

std::string dict(const std::string& descr, bool fortran, const std::string& shape) {
  return "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': " + shape +
         ", }";
}

template <class T>
NpyArray<T> parse(const std::string& file, const std::string& name = "test.npy") {
  const std::vector<std::byte> bytes = bytes_of(file);
  MemoryByteReader in(bytes, name);
  return kpe::read_npy<T>(in);
}

// The InputError message reading `file` gives; a test failure if none.
std::string refusal(const std::string& file) {
  try {
    parse<float>(file, "bad.npy");
  } catch (const kpe::InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("bad.npy: ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    return message;
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

void expect_contains(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
}

TEST(Npy, LittleEndianFloat32InEveryHeaderVersion) {
  const std::vector<float> values{1.5f, -2.0f, 3.25f, 0.0f, 1e-8f, 6.0f};
  for (int major : {1, 2, 3}) {
    const NpyArray<float> a = parse<float>(npy_file(major, dict("<f4", false, "(2, 3)"), encoded_all(values)));
    EXPECT_EQ(a.shape, (std::vector<int64_t>{2, 3})) << major;
    EXPECT_EQ(a.data, values) << major;
  }
}

TEST(Npy, BigEndianAndDoubleConvertToTheAskedType) {
  const std::vector<double> values{0.1, -2.5e300, 7.0};
  const std::string big = npy_file(1, dict(">f8", false, "(3,)"), encoded_all(values, true));
  EXPECT_EQ(parse<double>(big).data, values);
  const std::vector<float> as_float = parse<float>(big).data;
  EXPECT_EQ(as_float[0], 0.1f);
  EXPECT_EQ(as_float[2], 7.0f);
  const std::vector<float> f32{2.5f, -0.75f};
  EXPECT_EQ(parse<double>(npy_file(1, dict(">f4", false, "(2,)"), encoded_all(f32, true))).data,
            (std::vector<double>{2.5, -0.75}));
  EXPECT_EQ(parse<float>(npy_file(1, dict("<f8", false, "(2,)"), encoded_all<double>({2.5, -0.75}))).data, f32);
}

TEST(Npy, IntegersAndBooleans) {
  EXPECT_EQ(parse<double>(npy_file(1, dict("<i4", false, "(3,)"), encoded_all<int32_t>({-7, 0, 2000000000}))).data,
            (std::vector<double>{-7, 0, 2000000000}));
  EXPECT_EQ(parse<double>(npy_file(1, dict("<i8", false, "(2,)"), encoded_all<int64_t>({-1, 1LL << 40}))).data,
            (std::vector<double>{-1, 1099511627776.0}));
  EXPECT_EQ(parse<float>(npy_file(1, dict(">i2", false, "(2,)"), encoded_all<int16_t>({-300, 12}, true))).data,
            (std::vector<float>{-300, 12}));
  EXPECT_EQ(parse<float>(npy_file(1, dict(">u4", false, "(1,)"), encoded_all<uint32_t>({4000000000u}, true))).data,
            (std::vector<float>{4e9f}));
  EXPECT_EQ(parse<float>(npy_file(1, dict("|u1", false, "(2,)"), "\x05\xff")).data, (std::vector<float>{5, 255}));
  EXPECT_EQ(parse<float>(npy_file(1, dict("|i1", false, "(1,)"), "\xff")).data, (std::vector<float>{-1}));
  EXPECT_EQ(parse<float>(npy_file(1, dict("|b1", false, "(3,)"), std::string("\x01\x00\x01", 3))).data,
            (std::vector<float>{1, 0, 1}));
}

TEST(Npy, FortranOrderIsTransposedToCOrder) {
  // [[1, 2, 3], [4, 5, 6]] stored column by column.
  const NpyArray<float> m = parse<float>(npy_file(1, dict("<f4", true, "(2, 3)"), encoded_all<float>({1, 4, 2, 5, 3, 6})));
  EXPECT_EQ(m.shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(m.data, (std::vector<float>{1, 2, 3, 4, 5, 6}));
  // [2, 3, 4] with value i + 10 j + 100 k at [i][j][k]; Fortran order runs i fastest.
  std::vector<float> fortran;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 2; ++i) fortran.push_back(static_cast<float>(i + 10 * j + 100 * k));
  const NpyArray<float> a = parse<float>(npy_file(2, dict("<f4", true, "(2, 3, 4)"), encoded_all(fortran)));
  ASSERT_EQ(a.data.size(), 24u);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 4; ++k) EXPECT_EQ(a.data[(i * 3 + j) * 4 + k], i + 10 * j + 100 * k);
}

TEST(Npy, ScalarsEmptyArraysAndManyDimensions) {
  const NpyArray<double> scalar = parse<double>(npy_file(1, dict("<f8", false, "()"), encoded(3.5, false)));
  EXPECT_TRUE(scalar.shape.empty());
  EXPECT_EQ(scalar.data, std::vector<double>{3.5});
  const NpyArray<float> empty = parse<float>(npy_file(1, dict("<f4", false, "(0, 22, 3)"), ""));
  EXPECT_EQ(empty.shape, (std::vector<int64_t>{0, 22, 3}));
  EXPECT_TRUE(empty.data.empty());
  std::vector<float> values(2 * 1 * 2 * 1 * 3);
  for (size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i);
  const NpyArray<float> five = parse<float>(npy_file(1, dict("<f4", false, "(2, 1, 2, 1, 3)"), encoded_all(values)));
  EXPECT_EQ(five.shape, (std::vector<int64_t>{2, 1, 2, 1, 3}));
  EXPECT_EQ(five.data, values);
  // Keys in another order, double quotes, no trailing comma.
  const NpyArray<float> other = parse<float>(
      npy_file(1, "{\"shape\": (1,), \"fortran_order\": False, \"descr\": \"<f4\"}", encoded(2.0f, false)));
  EXPECT_EQ(other.data, std::vector<float>{2.0f});
}

TEST(Npy, BadFilesAreRefusedWithTheProblem) {
  const std::string good = npy_file(1, dict("<f4", false, "(2,)"), encoded_all<float>({1, 2}));
  expect_contains(refusal("PK\x03\x04 a zip, not an npy"), "not a .npy file (bad magic)");
  expect_contains(refusal(""), "bad magic");
  expect_contains(refusal(good.substr(0, 9)), "truncated .npy header");
  expect_contains(refusal(good.substr(0, 40)), "truncated .npy header");
  expect_contains(refusal(good.substr(0, good.size() - 1)), "truncated .npy data: shape [2] of '<f4' needs 8 bytes, 7");
  expect_contains(refusal(good + "x"), ".npy data longer than its shape");
  expect_contains(refusal(npy_file(1, dict("<f4", false, "(2, 3)"), encoded_all<float>({1, 2}))), "needs 24 bytes");
  std::string v4 = good;
  v4[6] = 4;
  expect_contains(refusal(v4), "unsupported .npy version 4.0");
  const std::string object = refusal(npy_file(1, dict("|O", false, "(1,)"), std::string(8, '\0')));
  expect_contains(object, "unsupported dtype '|O'");
  expect_contains(object, "object array");
  expect_contains(refusal(npy_file(1, "{'descr': [('x', '<f4')], 'fortran_order': False, 'shape': (1,), }", "abcd")),
                  "structured");
  expect_contains(refusal(npy_file(1, dict("<c8", false, "(1,)"), std::string(8, '\0'))), "complex");
  expect_contains(refusal(npy_file(1, dict("<f2", false, "(1,)"), "ab")), "unsupported dtype '<f2'");
  expect_contains(refusal(npy_file(1, dict("<U5", false, "(1,)"), std::string(20, '\0'))), "unsupported dtype '<U5'");
  expect_contains(refusal(npy_file(1, "{'descr': '<f4', 'fortran_order': False, }", "")), "lacks 'shape'");
  expect_contains(refusal(npy_file(1, "{'descr': '<f4', 'fortran_order': Maybe, 'shape': (1,), }", "")),
                  "expected True or False");
  expect_contains(refusal(npy_file(1, "{'descr': '<f4', 'fortran_order': False, 'shape': (x,), }", "")),
                  "expected a dimension");
  expect_contains(refusal(npy_file(1, dict("<f4", false, "(4294967296, 4294967296, 4294967296)"), "")),
                  "too large");
}

// A declared shape is checked against what follows the header before
// anything is sized from it: a product that would overflow (itself, or as
// bytes at 8 an element) and one that the file does not hold are refused.
TEST(Npy, HugeDeclaredShapesAreRefusedBeforeAnythingIsSized) {
  expect_contains(refusal(npy_file(1, dict("<f8", false, "(288230376151711744, 8)"), "")),
                  ".npy shape [288230376151711744, 8] is too large");
  expect_contains(refusal(npy_file(1, dict("<f4", false, "(4294967296, 4294967297)"), "")), "too large");
  expect_contains(refusal(npy_file(1, dict("<f4", false, "(1000000000000, 22, 3)"), encoded_all<float>({1, 2}))),
                  "truncated .npy data: shape [1000000000000, 22, 3] of '<f4' needs 264000000000000 bytes, 8 follow");
  // A zero extent holds nothing whatever the others declare.
  const NpyArray<float> empty = parse<float>(npy_file(1, dict("<f4", false, "(0, 999999999999999999)"), ""));
  EXPECT_EQ(empty.shape, (std::vector<int64_t>{0, 999999999999999999}));
  EXPECT_TRUE(empty.data.empty());
}

// Values that need converting are converted a piece at a time as they are
// read: more than one piece (65,536 values) converts as one does.
TEST(Npy, ConversionAcrossPiecesIsExact) {
  std::vector<double> values(3 * 65536 + 7);
  for (size_t i = 0; i < values.size(); ++i) values[i] = static_cast<double>(i) * 0.5 - 1000.0;
  const NpyArray<float> a = parse<float>(npy_file(1, dict(">f8", false, "(" + std::to_string(values.size()) + ",)"),
                                                  encoded_all<double>(values, true)));
  ASSERT_EQ(a.data.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) ASSERT_EQ(a.data[i], static_cast<float>(values[i])) << i;
}

TEST(Npy, FilesAreReadAndNamedInErrors) {
  kpe_test::TempDir dir;
  const std::string path = dir.file("a.npy");
  std::ofstream(path, std::ios::binary) << npy_file(1, dict("<f4", false, "(2,)"), encoded_all<float>({1, 2}));
  EXPECT_EQ(kpe::read_npy_file<float>(path).data, (std::vector<float>{1, 2}));
  std::ofstream(path, std::ios::binary) << "junk";
  try {
    kpe::read_npy_file<float>(path);
    ADD_FAILURE() << "junk was read";
  } catch (const kpe::InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": not a .npy file (bad magic)");
  }
  EXPECT_THROW(kpe::read_npy_file<float>(dir.file("none.npy")), kpe::InputError);
}

// A Python that imports NumPy, or nullopt.
std::optional<std::string> python_with_numpy() {
  for (const char* python : {"python3", "/usr/bin/python3"}) {
    const std::string probe = std::string(python) + " -c 'import numpy' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return python;
  }
  return std::nullopt;
}

// Arrays whose element [i0, i1, ...] is a known function of the index, saved
// by np.save in several dtypes and orders, plus a pickled object array.
const char* kSaveScript = R"(
import sys, numpy as np
d = sys.argv[1]
a = np.arange(2 * 3 * 4, dtype=np.float64).reshape(2, 3, 4) * 0.5 - 3
np.save(d + '/f4.npy', a.astype('<f4'))
np.save(d + '/f8_fortran.npy', np.asfortranarray(a))
np.save(d + '/big_f4.npy', a.astype('>f4'))
np.save(d + '/i8.npy', np.arange(10, dtype='<i8').reshape(5, 2) - 4)
np.save(d + '/rank4.npy', np.arange(24, dtype='<f4').reshape(1, 2, 3, 4))
np.save(d + '/object.npy', np.array([{'a': 1}], dtype=object), allow_pickle=True)
)";

TEST(Npy, FilesWrittenByNumPy) {
  static const std::optional<std::string> python = python_with_numpy();
  if (!python) GTEST_SKIP() << "no Python with NumPy";
  kpe_test::TempDir dir;
  const std::string script = dir.file("save.py");
  std::ofstream(script) << kSaveScript;
  ASSERT_EQ(std::system((*python + " " + script + " " + dir.file("")).c_str()), 0);
  std::vector<double> expected(24);
  for (int i = 0; i < 24; ++i) expected[i] = i * 0.5 - 3;
  for (const char* name : {"f4.npy", "f8_fortran.npy", "big_f4.npy"}) {
    const NpyArray<double> a = kpe::read_npy_file<double>(dir.file(name));
    EXPECT_EQ(a.shape, (std::vector<int64_t>{2, 3, 4})) << name;
    EXPECT_EQ(a.data, expected) << name;
  }
  const NpyArray<float> ints = kpe::read_npy_file<float>(dir.file("i8.npy"));
  EXPECT_EQ(ints.shape, (std::vector<int64_t>{5, 2}));
  EXPECT_EQ(ints.data, (std::vector<float>{-4, -3, -2, -1, 0, 1, 2, 3, 4, 5}));
  const NpyArray<float> rank4 = kpe::read_npy_file<float>(dir.file("rank4.npy"));
  EXPECT_EQ(rank4.shape, (std::vector<int64_t>{1, 2, 3, 4}));
  EXPECT_EQ(rank4.data[23], 23.0f);
  try {
    kpe::read_npy_file<float>(dir.file("object.npy"));
    ADD_FAILURE() << "an object array was read";
  } catch (const kpe::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported dtype '|O'"), std::string::npos) << e.what();
  }
}

}  // namespace
