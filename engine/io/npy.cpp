#include "engine/io/npy.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstring>
#include <limits>
#include <optional>

#include "engine/base/checked_size.h"
#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicBytes = 6;

[[noreturn]] void fail(const ByteReader& in, const std::string& problem) {
  throw InputError(in.name() + ": " + problem);
}

void read_exactly(ByteReader& in, void* out, size_t bytes, const char* what) {
  if (in.read({static_cast<std::byte*>(out), bytes}) != bytes) fail(in, std::string("truncated ") + what);
}

// The header is a Python dict literal such as
//   {'descr': '<f4', 'fortran_order': False, 'shape': (3, 22, 3), }
// This reads the three keys NumPy writes; values of any other form (a list
// descr of a structured dtype, for one) are kept as raw text.
class HeaderParser {
 public:
  HeaderParser(const ByteReader& in, std::string text) : in_(in), text_(std::move(text)) {}

  NpyHeader parse() {
    NpyHeader h;
    bool descr = false, order = false, shape = false;
    expect('{');
    while (!peek('}')) {
      const std::string key = quoted();
      expect(':');
      if (key == "descr") {
        h.descr = peek('\'') || peek('"') ? quoted() : raw_value();
        descr = true;
      } else if (key == "fortran_order") {
        h.fortran_order = boolean();
        order = true;
      } else if (key == "shape") {
        h.shape = tuple();
        shape = true;
      } else {
        raw_value();
      }
      if (!peek('}')) expect(',');
    }
    if (!descr || !order || !shape)
      fail(in_, std::string(".npy header lacks '") + (!descr ? "descr" : !order ? "fortran_order" : "shape") +
                    "'");
    return h;
  }

 private:
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool peek(char c) {
    skip_space();
    return pos_ < text_.size() && text_[pos_] == c;
  }
  [[noreturn]] void bad(const std::string& what) {
    fail(in_, ".npy header: " + what + " at character " + std::to_string(pos_));
  }
  void expect(char c) {
    if (!peek(c)) bad(std::string("expected '") + c + "'");
    ++pos_;
  }
  std::string quoted() {
    skip_space();
    if (pos_ >= text_.size() || (text_[pos_] != '\'' && text_[pos_] != '"')) bad("expected a string");
    const char quote = text_[pos_++];
    const size_t end = text_.find(quote, pos_);
    if (end == std::string::npos) bad("unterminated string");
    std::string s = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return s;
  }
  bool boolean() {
    skip_space();
    for (const auto& [word, value] : {std::pair{"True", true}, std::pair{"False", false}})
      if (text_.compare(pos_, std::strlen(word), word) == 0) {
        pos_ += std::strlen(word);
        return value;
      }
    bad("expected True or False");
  }
  std::vector<int64_t> tuple() {
    std::vector<int64_t> dims;
    expect('(');
    while (!peek(')')) {
      skip_space();
      const size_t start = pos_;
      while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
      if (pos_ == start || pos_ - start > 18) bad("expected a dimension");
      dims.push_back(std::stoll(text_.substr(start, pos_ - start)));
      if (!peek(')')) expect(',');
    }
    ++pos_;
    return dims;
  }
  // A value up to the next top-level ',' or '}', brackets balanced.
  std::string raw_value() {
    skip_space();
    const size_t start = pos_;
    int depth = 0;
    for (; pos_ < text_.size(); ++pos_) {
      const char c = text_[pos_];
      if (c == '(' || c == '[' || c == '{') ++depth;
      if (c == ')' || c == ']' || c == '}') {
        if (depth == 0) break;
        --depth;
      }
      if (c == ',' && depth == 0) break;
    }
    if (pos_ >= text_.size()) bad("unterminated value");
    return text_.substr(start, pos_ - start);
  }

  const ByteReader& in_;
  std::string text_;
  size_t pos_ = 0;
};

enum class Kind { floating, signed_int, unsigned_int, boolean };

struct Dtype {
  Kind kind;
  size_t bytes;
  bool swap;  // stored in the other byte order than this machine's
};

Dtype parse_dtype(const ByteReader& in, const std::string& descr) {
  const auto unsupported = [&](const std::string& why) -> Dtype {
    fail(in, "unsupported dtype " + shown_text(descr) + (why.empty() ? "" : " (" + why + ")"));
  };
  if (descr.size() < 2) return unsupported("");
  const char order = descr[0];
  if (order != '<' && order != '>' && order != '|' && order != '=') {
    if (descr[0] == '[') return unsupported("a structured record, not numbers");
    return unsupported("");
  }
  const char code = descr[1];
  if (code == 'O') return unsupported("an object array: pickled Python objects, not numbers");
  const std::string digits = descr.substr(2);
  if (digits.empty() || digits.size() > 2 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    return unsupported("");
  const size_t bytes = std::stoul(digits);
  std::optional<Kind> kind;
  if (code == 'f' && (bytes == 4 || bytes == 8)) kind = Kind::floating;
  if (code == 'i' && (bytes == 1 || bytes == 2 || bytes == 4 || bytes == 8)) kind = Kind::signed_int;
  if (code == 'u' && (bytes == 1 || bytes == 2 || bytes == 4 || bytes == 8)) kind = Kind::unsigned_int;
  if (code == 'b' && bytes == 1) kind = Kind::boolean;
  if (!kind) return unsupported(code == 'c' ? "complex numbers" : "");
  if (order == '|' && bytes != 1) return unsupported("no byte order for a multi-byte type");
  const bool little = std::endian::native == std::endian::little;
  const bool swap = bytes > 1 && ((order == '<' && !little) || (order == '>' && little));
  return {*kind, bytes, swap};
}

template <class T>
T value_at(const std::byte* p, const Dtype& d) {
  std::byte b[8];
  std::memcpy(b, p, d.bytes);
  if (d.swap) std::reverse(b, b + d.bytes);
  const auto as = [&b]<class S>(S) {
    S s;
    std::memcpy(&s, b, sizeof s);
    return static_cast<T>(s);
  };
  switch (d.kind) {
    case Kind::floating: return d.bytes == 4 ? as(float{}) : as(double{});
    case Kind::boolean: return as(uint8_t{}) != 0 ? T(1) : T(0);
    case Kind::signed_int:
      switch (d.bytes) {
        case 1: return as(int8_t{});
        case 2: return as(int16_t{});
        case 4: return as(int32_t{});
        default: return as(int64_t{});
      }
    case Kind::unsigned_int:
      switch (d.bytes) {
        case 1: return as(uint8_t{});
        case 2: return as(uint16_t{});
        case 4: return as(uint32_t{});
        default: return as(uint64_t{});
      }
  }
  return T(0);
}

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

// Values of the shape, refusing a product beyond what memory could hold
// (8 bytes a value, the widest dtype, must not overflow either).
uint64_t element_count(const ByteReader& in, const std::vector<int64_t>& shape) {
  const std::vector<uint64_t> extents(shape.begin(), shape.end());  // the header's digits: never negative
  const std::optional<uint64_t> count = checked_product(extents, std::numeric_limits<uint64_t>::max() / 8);
  if (!count) fail(in, ".npy shape " + shape_text(shape) + " is too large");
  return *count;
}

// Fortran (column-major) values of `shape` into C order.
template <class T>
std::vector<T> to_c_order(const std::vector<T>& fortran, const std::vector<int64_t>& shape) {
  if (shape.size() < 2) return fortran;
  const size_t rank = shape.size();
  std::vector<uint64_t> stride(rank, 1);  // of each index in the Fortran layout
  for (size_t k = 1; k < rank; ++k) stride[k] = stride[k - 1] * static_cast<uint64_t>(shape[k - 1]);
  std::vector<T> out(fortran.size());
  std::vector<int64_t> index(rank, 0);
  uint64_t source = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    out[i] = fortran[source];
    // Next C-order index: the last dimension runs fastest.
    for (size_t k = rank; k-- > 0;) {
      source += stride[k];
      if (++index[k] < shape[k]) break;
      source -= stride[k] * static_cast<uint64_t>(shape[k]);
      index[k] = 0;
    }
  }
  return out;
}

}  // namespace

NpyHeader read_npy_header(ByteReader& in) {
  unsigned char preamble[kMagicBytes + 2];
  if (in.read({reinterpret_cast<std::byte*>(preamble), sizeof preamble}) != sizeof preamble ||
      std::memcmp(preamble, kMagic, kMagicBytes) != 0)
    fail(in, "not a .npy file (bad magic)");
  const int major = preamble[kMagicBytes], minor = preamble[kMagicBytes + 1];
  if (major < 1 || major > 3)
    fail(in, "unsupported .npy version " + std::to_string(major) + "." + std::to_string(minor));
  unsigned char length_bytes[4] = {};
  const size_t length_size = major == 1 ? 2 : 4;
  read_exactly(in, length_bytes, length_size, ".npy header");
  uint64_t length = 0;
  for (size_t i = length_size; i-- > 0;) length = (length << 8) | length_bytes[i];
  const uint64_t preamble_bytes = sizeof preamble + length_size;
  if (preamble_bytes + length > in.size()) fail(in, "truncated .npy header");
  std::string text(length, '\0');
  read_exactly(in, text.data(), text.size(), ".npy header");
  NpyHeader header = HeaderParser(in, std::move(text)).parse();
  header.data_offset = preamble_bytes + length;
  return header;
}

template <class T>
NpyArray<T> read_npy_data(ByteReader& in, const NpyHeader& header) {
  const Dtype dtype = parse_dtype(in, header.descr);
  const uint64_t count = element_count(in, header.shape);
  const uint64_t bytes = count * dtype.bytes;  // element_count leaves room for 8 bytes an element
  const uint64_t stored = in.size() - header.data_offset;
  if (stored != bytes)
    fail(in, std::string(stored < bytes ? "truncated .npy data" : ".npy data longer than its shape") +
                 ": shape " + shape_text(header.shape) + " of '" + header.descr + "' needs " +
                 std::to_string(bytes) + " bytes, " + std::to_string(stored) + " follow the header");
  NpyArray<T> out;
  out.shape = header.shape;
  out.data.resize(count);
  if (dtype.kind == Kind::floating && dtype.bytes == sizeof(T) && !dtype.swap) {
    read_exactly(in, out.data.data(), bytes, ".npy data");  // the common case: no conversion
  } else {
    // Converted a piece at a time as it is read: the file's bytes are never
    // held beside the values (an .npz member inflates as it is read).
    constexpr uint64_t kPieceElements = uint64_t{1} << 16;
    std::vector<std::byte> raw(std::min(count, kPieceElements) * dtype.bytes);
    for (uint64_t first = 0; first < count; first += kPieceElements) {
      const uint64_t n = std::min(kPieceElements, count - first);
      read_exactly(in, raw.data(), n * dtype.bytes, ".npy data");
      for (uint64_t i = 0; i < n; ++i) out.data[first + i] = value_at<T>(raw.data() + i * dtype.bytes, dtype);
    }
  }
  if (header.fortran_order) out.data = to_c_order(out.data, out.shape);
  return out;
}

template <class T>
NpyArray<T> read_npy(ByteReader& in) {
  const NpyHeader header = read_npy_header(in);
  return read_npy_data<T>(in, header);
}

template <class T>
NpyArray<T> read_npy_file(const std::string& path) {
  FileByteReader in(path);
  return read_npy<T>(in);
}

template NpyArray<float> read_npy_data<float>(ByteReader&, const NpyHeader&);
template NpyArray<double> read_npy_data<double>(ByteReader&, const NpyHeader&);
template NpyArray<float> read_npy<float>(ByteReader&);
template NpyArray<double> read_npy<double>(ByteReader&);
template NpyArray<float> read_npy_file<float>(const std::string&);
template NpyArray<double> read_npy_file<double>(const std::string&);

}  // namespace kpe
